//! Two-parameter continuation of a codimension-1 point (fold, period doubling, Neimark–Sacker,
//! grazing) of a periodic orbit: the curve in the plane (x, y) along which the point persists,
//! by pseudo-arclength on the extended system of the orbit and its defining condition.
//!
//! ```text
//! unknowns   z = (w, s_x, s_y),  w = D u / U,  s_x = x / X,  s_y = y / Y
//!            (u: relative Poincaré point; D = diag(1, …, 1/ω_m, …); U = ‖D u_seed‖;
//!             X, Y: the widths of the plane's box)
//! equations  F(z) = D(Pⁿ(u; x, y) − u)/U = 0            (10)
//!            ψ(z) = 0                                    (1: [`crate::curve_conditions`])
//!            tᵀ(z − z̃) = 0                               (1: Keller's arclength)
//! Jacobian   ⎡ D(Φ − I)D⁻¹   D ∂ₓG·X/U   D ∂ᵧG·Y/U ⎤     Φ: variational equation with saltation
//!            ⎣        ∇_z ψ (central differences)      ⎦
//! tangent    [J; t_prevᵀ] t = e₁₂,  ‖t‖ = 1
//! ```
//!
//! ∂G/∂x and ∂G/∂y are central differences of the map with h = 10⁻⁵ max(|p|, box width), as
//! in [`crate::continuation`] (the parameters enter the model builder, where no variational
//! equation exists). ∇ψ is a central difference in each of the 12 normalized unknowns with
//! step `gradient_step` (10⁻⁵ by default): ψ of a fold, period doubling or Neimark–Sacker
//! point needs Φ at the
//! displaced point, so every corrector iteration integrates 25 monodromies and 4 maps (in
//! parallel). The truncation error is O(h²) ≈ 10⁻¹⁰ and the rounding ≈ rtol/h ≈ 10⁻⁶
//! relative; an inexact gradient only slows Newton, it does not move the solution: a point
//! is accepted when ‖F‖ ≤ `tolerance` and |ψ| ≤ `test_tolerance`, evaluated, not estimated.
//!
//! The curve is traced from the seed both ways until it leaves the box (the last point
//! corrected onto the box edge), `max_points` is reached, or the step falls below `min_step`
//! (the curve is lost there: [`CurveEnd::Lost`] says where and why, nothing is hidden).
//! The seed is a point located by a one-parameter continuation; it is first corrected onto
//! the curve at its own y.
//!
//! References: Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer
//! 2004, §10.3 (continuation of codim-1 bifurcations of cycles); H. B. Keller 1977
//! (pseudo-arclength); W. Govaerts, SIAM 2000, §3.4 (minimally augmented systems).

use serde::Serialize;

use crate::curve_conditions::{Border, CurveCondition};
use crate::curve_system::{CurveSystem, ZVector};
use crate::error::{DynamicsError, Result};
use crate::floquet::Multiplier;
use crate::model::{Model, State};
use crate::model_param::ModelParam;
use crate::params::DynamicsParams;
use crate::relative_coordinates::{RelativeCoordinates, NREL};
use crate::variational::{MapSettings, PoincareMap};
use table::StiffnessTable;

/// The plane a curve lives in: the model, the two parameters and the box.
#[derive(Debug, Clone, Copy)]
pub struct CurvePlane<'a> {
    /// The parameters (x and y are applied over them at every evaluation).
    pub params: &'a DynamicsParams,
    /// The stiffness table.
    pub table: &'a StiffnessTable,
    /// The table's name, for errors.
    pub source: &'a str,
    /// The x parameter.
    pub x_param: ModelParam,
    /// The y parameter (not the x one).
    pub y_param: ModelParam,
    /// The box in x, (low, high).
    pub x_range: (f64, f64),
    /// The box in y, (low, high).
    pub y_range: (f64, f64),
}

/// Settings of a curve continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSettings {
    /// How the map is integrated.
    pub map: MapSettings,
    /// ‖F‖ every point reaches (relative: ‖D(Pⁿ(u) − u)‖/‖D u‖).
    pub tolerance: f64,
    /// |ψ| every point reaches (ψ is dimensionless: module doc of
    /// [`crate::curve_conditions`]).
    pub test_tolerance: f64,
    /// Corrector iterations per step.
    pub max_corrector_iterations: usize,
    /// First arclength step (normalized: 0.02 moves ≲ 2 % of the box).
    pub initial_step: f64,
    /// Smallest step before the curve is reported lost.
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Points per leg (each way from the seed).
    pub max_points: usize,
    /// Samples per mesh period for λ min/max (grazing).
    pub samples_per_period: usize,
    /// Central-difference step of ∇ψ in the normalized unknowns.
    pub gradient_step: f64,
}

impl Default for CurveSettings {
    fn default() -> Self {
        Self {
            map: MapSettings::default(),
            tolerance: 1e-10,
            test_tolerance: 1e-9,
            max_corrector_iterations: 8,
            initial_step: 0.02,
            min_step: 1e-4,
            max_step: 0.1,
            max_points: 200,
            samples_per_period: 1024,
            gradient_step: 1e-5,
        }
    }
}

/// Where a curve is started: a located codimension-1 point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSeed {
    /// Its condition.
    pub condition: CurveCondition,
    /// The orbit's period n, mesh cycles.
    pub period_mesh_cycles: usize,
    /// The orbit's Poincaré point x(0) (12 states), m and m/s.
    pub state: State,
    /// x at the point.
    pub x: f64,
    /// y at the point.
    pub y: f64,
}

/// A corrected point of a continued curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuedPoint {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// The orbit's Poincaré point x(0) (12 states, rigid rotation zero), m and m/s.
    pub state: State,
    /// ψ at the point (the defining condition's residual, dimensionless).
    pub test_residual: f64,
    /// ‖D(Pⁿ(u) − u)‖/‖D u‖ at the point.
    pub newton_residual: f64,
    /// The 10 Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    /// max |μ|.
    pub max_abs_multiplier: f64,
    #[serde(skip)]
    pub(crate) z: ZVector,
    #[serde(skip)]
    pub(crate) tangent: ZVector,
    #[serde(skip)]
    pub(crate) border: Option<Border>,
}

/// How one end of a continued curve came about.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CurveEnd {
    /// It left the box (its last point lies on the box edge).
    Boundary,
    /// `max_points` was reached.
    MaxPoints,
    /// The step fell below `min_step` at (x, y): the corrector did not converge there.
    Lost {
        /// x of the last point.
        x: f64,
        /// y of the last point.
        y: f64,
    },
}

/// A continued curve: its points from one end through the seed to the other.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuedCurve {
    /// The condition.
    pub condition: CurveCondition,
    /// n, mesh cycles.
    pub period_mesh_cycles: usize,
    /// The points in arclength order.
    pub points: Vec<ContinuedPoint>,
    /// The index of the seed's corrected point in `points`.
    pub seed_index: usize,
    /// How the first point's end came about (the backward leg).
    pub start: CurveEnd,
    /// How the last point's end came about (the forward leg).
    pub finish: CurveEnd,
    /// The seed the curve's normalization was built from.
    #[serde(skip)]
    seed: CurveSeed,
}

impl CurveSystem<'_> {
    fn inside(&self, x: f64, y: f64) -> bool {
        let (xr, yr) = (self.plane.x_range, self.plane.y_range);
        x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1
    }

    /// Steps from `first` along `dir` × its tangent until the curve ends.
    fn leg(&self, first: &ContinuedPoint, dir: f64) -> Result<(Vec<ContinuedPoint>, CurveEnd)> {
        let s = &self.settings;
        let mut points: Vec<ContinuedPoint> = Vec::new();
        let mut last = first.clone();
        last.tangent *= dir;
        let mut ds = s.initial_step;
        while points.len() < s.max_points {
            let (z, t) = (last.z, last.tangent);
            let pred = z + t * ds;
            let (xp, yp) = self.xy_of(&pred);
            let step = if self.inside(xp, yp) {
                self.correct(&pred, &t, t.dot(&pred), &t, last.border.as_ref())?
                    .map(|p| (p, false))
            } else {
                // Onto the box edge the predictor crosses first.
                let (xr, yr) = (self.plane.x_range, self.plane.y_range);
                let cands = [
                    (NREL, xr.0 / self.x_scale),
                    (NREL, xr.1 / self.x_scale),
                    (NREL + 1, yr.0 / self.y_scale),
                    (NREL + 1, yr.1 / self.y_scale),
                ];
                let mut best: Option<(f64, usize, f64)> = None;
                for (k, edge) in cands {
                    let dk = pred[k] - z[k];
                    if dk == 0.0 {
                        continue;
                    }
                    let frac = (edge - z[k]) / dk;
                    if (0.0..=1.0).contains(&frac) && best.is_none_or(|b| frac < b.0) {
                        best = Some((frac, k, edge));
                    }
                }
                match best {
                    // The leg starts on the edge and leaves the box at once (a seed on a row
                    // at the box's edge): it ends there, with no point of its own.
                    Some((frac, _, _)) if frac <= 1e-9 => {
                        return Ok((points, CurveEnd::Boundary));
                    }
                    Some((frac, k, edge)) => {
                        let mut e = ZVector::zeros();
                        e[k] = 1.0;
                        let guess = z + (pred - z) * frac;
                        self.correct(&guess, &e, edge, &t, last.border.as_ref())?
                            .map(|p| (p, true))
                    }
                    None => None,
                }
            };
            let accepted = step.filter(|(p, _)| p.tangent.dot(&t) >= 0.9 || ds <= s.min_step);
            let Some((p, end)) = accepted else {
                ds *= 0.5;
                if ds < s.min_step {
                    let (x, y) = (last.x, last.y);
                    return Ok((points, CurveEnd::Lost { x, y }));
                }
                continue;
            };
            points.push(p.clone());
            if end {
                return Ok((points, CurveEnd::Boundary));
            }
            last = p;
            ds = (ds * 1.5).min(s.max_step);
        }
        Ok((points, CurveEnd::MaxPoints))
    }
}

fn check(plane: &CurvePlane<'_>, seed: &CurveSeed, s: &CurveSettings) -> Result<()> {
    let bad = |name: &'static str, value: String, valid: &str| {
        Err(DynamicsError::Setting {
            name,
            value,
            valid: valid.into(),
        })
    };
    if plane.x_param == plane.y_param {
        return bad(
            "curve y parameter",
            plane.y_param.name().into(),
            "a parameter other than x",
        );
    }
    for (name, (lo, hi)) in [
        ("curve x range", plane.x_range),
        ("curve y range", plane.y_range),
    ] {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return bad(
                name,
                format!("[{lo}, {hi}]"),
                "two finite values, low < high",
            );
        }
    }
    let (xr, yr) = (plane.x_range, plane.y_range);
    if !(seed.x >= xr.0 && seed.x <= xr.1 && seed.y >= yr.0 && seed.y <= yr.1) {
        return bad(
            "curve seed",
            format!("({}, {})", seed.x, seed.y),
            "a point inside the box",
        );
    }
    if seed.period_mesh_cycles == 0 {
        return bad(
            "curve seed period",
            "0".into(),
            "a number of mesh cycles ≥ 1",
        );
    }
    if !(s.min_step > 0.0 && s.min_step <= s.initial_step && s.initial_step <= s.max_step) {
        return bad(
            "curve initial_step",
            s.initial_step.to_string(),
            "0 < min_step ≤ initial_step ≤ max_step",
        );
    }
    if !(s.gradient_step > 0.0 && s.gradient_step < 1e-2) {
        return bad(
            "curve gradient_step",
            s.gradient_step.to_string(),
            "0 < h < 0.01",
        );
    }
    if s.samples_per_period < 16 {
        return bad(
            "curve samples_per_period",
            s.samples_per_period.to_string(),
            "an integer ≥ 16",
        );
    }
    Ok(())
}

fn system<'a>(
    plane: &CurvePlane<'a>,
    seed: &CurveSeed,
    settings: &CurveSettings,
) -> Result<CurveSystem<'a>> {
    check(plane, seed, settings)?;
    let p = plane.x_param.apply(plane.params, seed.x, plane.source)?;
    let p = plane.y_param.apply(&p, seed.y, plane.source)?;
    let model = Model::new(&p, plane.table, plane.source)?;
    let coords = RelativeCoordinates::new(&model);
    let u = coords.reduce(&seed.state);
    Ok(CurveSystem {
        plane: *plane,
        condition: seed.condition,
        period: seed.period_mesh_cycles,
        coords,
        u_scale: coords.norm_m(&u),
        x_scale: plane.x_range.1 - plane.x_range.0,
        y_scale: plane.y_range.1 - plane.y_range.0,
        settings: *settings,
    })
}

/// The seed corrected onto the curve at its own y, with its tangent.
fn corrected_seed(sys: &CurveSystem<'_>, seed: &CurveSeed) -> Result<ContinuedPoint> {
    let z0 = sys.z_of(&sys.coords.reduce(&seed.state), seed.x, seed.y);
    let border = if sys.condition.is_bordered() {
        let model = sys
            .model_at(seed.x, seed.y)?
            .ok_or_else(|| sys.lost(seed.x, seed.y, "the seed is outside the parameters' range"))?;
        let map = PoincareMap::new(&model, sys.settings.map);
        let (_, phi) = map.map_with_jacobian(&sys.u_of(&z0), sys.period)?;
        Some(
            Border::of(&sys.condition.shifted(&sys.coords.weighted(&phi)))
                .ok_or_else(|| sys.lost(seed.x, seed.y, "the SVD of Φ ± I did not converge"))?,
        )
    } else {
        None
    };
    let mut e_y = ZVector::zeros();
    e_y[NREL + 1] = 1.0;
    let mut e_x = ZVector::zeros();
    e_x[NREL] = 1.0;
    // The tangent is oriented towards +x (or +y, should the curve be vertical there).
    for orient in [e_x, e_y] {
        match sys.correct(&z0, &e_y, z0[NREL + 1], &orient, border.as_ref()) {
            Ok(Some(p)) => return Ok(p),
            Ok(None) => {
                return Err(sys.lost(
                    seed.x,
                    seed.y,
                    "the seed does not correct onto the curve at its own y",
                ))
            }
            Err(DynamicsError::CurveNotConverged { .. }) => continue,
            Err(e) => return Err(e),
        }
    }
    Err(sys.lost(
        seed.x,
        seed.y,
        "the extended Jacobian is singular at the seed",
    ))
}

/// Continues the codimension-1 point `seed` in the plane's two parameters (module doc): both
/// ways from the seed until the curve leaves the box, `max_points` per leg, or is lost.
///
/// # Errors
/// [`DynamicsError::Setting`] for a bad box, seed or settings;
/// [`DynamicsError::CurveNotConverged`] if the seed does not correct onto the curve; the
/// integrator's errors at the seed.
pub fn continue_curve(
    plane: &CurvePlane<'_>,
    seed: &CurveSeed,
    settings: &CurveSettings,
) -> Result<ContinuedCurve> {
    let sys = system(plane, seed, settings)?;
    let first = corrected_seed(&sys, seed)?;
    let ((back, start), (fwd, finish)) = {
        let (b, f) = rayon::join(|| sys.leg(&first, -1.0), || sys.leg(&first, 1.0));
        (b?, f?)
    };
    let seed_index = back.len();
    let mut points: Vec<ContinuedPoint> = back.into_iter().rev().collect();
    points.push(first);
    points.extend(fwd);
    Ok(ContinuedCurve {
        condition: seed.condition,
        period_mesh_cycles: seed.period_mesh_cycles,
        points,
        seed_index,
        start,
        finish,
        seed: *seed,
    })
}

/// The points of `curve` at y = `y` (one per crossing, in curve order): each corrected onto
/// the curve with y fixed, from the chord between the two curve points around it.
///
/// # Errors
/// [`DynamicsError::CurveNotConverged`] if a crossing does not correct; as
/// [`continue_curve`] for the plane.
pub fn curve_points_at_y(
    plane: &CurvePlane<'_>,
    curve: &ContinuedCurve,
    y: f64,
    settings: &CurveSettings,
) -> Result<Vec<ContinuedPoint>> {
    let sys = system(plane, &curve.seed, settings)?;
    let mut e_y = ZVector::zeros();
    e_y[NREL + 1] = 1.0;
    let mut out = Vec::new();
    for w in curve.points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if (a.y - y) * (b.y - y) > 0.0 || a.y == b.y {
            continue;
        }
        if b.y == y && out.last().is_some_and(|p: &ContinuedPoint| p.y == y) {
            continue;
        }
        let frac = (y - a.y) / (b.y - a.y);
        let (za, zb) = (a.z, b.z);
        let guess = za + (zb - za) * frac;
        let orient = zb - za;
        let p = sys
            .correct(&guess, &e_y, y / sys.y_scale, &orient, a.border.as_ref())?
            .ok_or_else(|| {
                sys.lost(
                    guess[NREL] * sys.x_scale,
                    y,
                    "the crossing does not correct",
                )
            })?;
        out.push(p);
    }
    Ok(out)
}
