//! Pseudo-arclength continuation of a periodic orbit in a model parameter, from a shooting
//! solution, with the stability of every point from its Floquet multipliers and the
//! bifurcation points located on the way ([`crate::continuation_events`]).
//!
//! ```text
//! unknowns  z = (w, s),   w = D u / U,   s = p / P     (u: relative Poincaré point,
//!           D = diag(1, …, 1/ω_m, …) of the start, U = ‖D u₀‖, P = |p₀|, or |p_end| if p₀ = 0)
//! residual  G(u, p) = Pⁿ(u; p) − u
//! Jacobian  [Φ − I | ∂G/∂p],   ∂G/∂p ≈ (Pⁿ(u; p + h) − Pⁿ(u; p − h)) / 2h,
//!           h = 10⁻⁵ max(|p|, P/100)  (one-sided at the end of the parameter's range)
//! tangent   [D(Φ − I)D⁻¹ | D ∂G/∂p · P/U] t = 0,  tᵀ t_prev > 0,  ‖t‖ = 1
//! predictor z̃ = z_k + Δσ t_k
//! corrector Newton on  G(z) = 0,  t_kᵀ (z − z̃) = 0           (Keller's arclength), after
//!           chord–Broyden iterations from the previous point's Jacobian (Tracer::correct_near)
//! step      Δσ × 1.5 after ≤ 2 corrector iterations (chord ones counted half), × ½
//!           after ≥ 5, on a failure, or when t_{k+1}ᵀ t_k < 0.95 (the branch turns
//!           within the step); Δσ_min ≤ Δσ ≤ Δσ_max
//! ```
//!
//! Φ is the monodromy matrix of the variational equation with saltation
//! ([`PoincareMap::map_with_jacobian`]); ∂G/∂p is a central difference of the map, because
//! the parameter enters the model builder (the speed changes the mesh period and the
//! excitation, the support stiffness K), where no variational equation in p exists. Its
//! truncation error is O(h²) ≈ 10⁻¹⁰ relative and its rounding ≈ rtol/h ≈ 10⁻⁶ relative: it only
//! slows Newton's convergence, the corrected points solve G = 0 to the shooting tolerance.
//! The branch ends where it leaves the interval between `from` and `to`; the last point is
//! corrected onto that end (constraint s = s_end instead of the arclength).
//!
//! Reference: H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
//! problems", in *Applications of Bifurcation Theory*, Academic Press 1977, 359–384; R. Seydel,
//! *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010, §4.4–4.5, §7.3.

use nalgebra::{SMatrix, SVector};
use serde::Serialize;

use crate::arclength_steps::trace;
use crate::branch_switching::switch_at_period_doubling;
use crate::continuation_events::{BifurcationKind, BifurcationPoint};
use crate::error::{DynamicsError, Result};
use crate::floquet::{max_abs, multipliers, Multiplier};
use crate::model::{Model, State, NSTATE};
use crate::model_param::ModelParam;
use crate::orbit_statistics::{orbit_statistics, OrbitStatistics};
use crate::params::DynamicsParams;
use crate::relative_coordinates::{RelMatrix, RelState, RelativeCoordinates, NREL};
use crate::shooting::{find_periodic_orbit, ShootingSettings};
use crate::variational::{MapSettings, OrbitSample, PoincareMap};
use table::StiffnessTable;

/// Unknowns of the extended system: 10 relative coordinates and the parameter.
pub(crate) const NEXT: usize = NREL + 1;
/// A vector of the extended system (normalized coordinates).
pub(crate) type ExtVector = SVector<f64, NEXT>;
pub(crate) type ExtMatrix = SMatrix<f64, NEXT, NEXT>;

/// Settings of a continuation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationSettings {
    /// How the map is integrated.
    pub map: MapSettings,
    /// Mesh periods simulated from rest before the first orbit is shot.
    pub transient_periods: usize,
    /// Relative residual ‖D(Pⁿ(u) − u)‖/‖D u‖ every point reaches.
    pub tolerance: f64,
    /// Corrector iterations allowed per step.
    pub max_corrector_iterations: usize,
    /// Chord iterations tried per step before Newton (0: Newton only): each solves with the
    /// previous point's Jacobian, updated by Broyden's formula, and costs one map of the state,
    /// where a Newton iteration integrates the monodromy and two maps more.
    pub chord_iterations: usize,
    /// First arclength step Δσ (normalized units: 0.01 moves p by ≲ 1 %).
    pub initial_step: f64,
    /// Smallest Δσ before the run gives up.
    pub min_step: f64,
    /// Largest Δσ.
    pub max_step: f64,
    /// Branch points allowed (the run stops there, saying so in [`Branch::complete`]).
    pub max_points: usize,
    /// Samples per mesh period for λ min/max/rms and the dynamic factor.
    pub samples_per_period: usize,
    /// Bifurcation points are located until the arclength bracket is below this (normalized
    /// units, so |Δp|/P is at most this).
    pub location_tolerance: f64,
    /// Branches traced in all, the first included: at each located period doubling of a traced
    /// branch the run switches onto the 2n-branch born there ([`crate::branch_switching`])
    /// while fewer than this many branches exist (1: no switching).
    pub max_branches: usize,
    /// The largest period (mesh cycles) switched onto.
    pub max_period: usize,
}

impl Default for ContinuationSettings {
    fn default() -> Self {
        Self {
            map: MapSettings::default(),
            transient_periods: 300,
            tolerance: 1e-10,
            max_corrector_iterations: 8,
            chord_iterations: 6,
            initial_step: 0.005,
            min_step: 1e-6,
            max_step: 0.02,
            max_points: 2000,
            samples_per_period: 1024,
            location_tolerance: 1e-7,
            max_branches: 1,
            max_period: 8,
        }
    }
}

/// One corrected point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// The parameter's value (rpm for speed-rpm, N/m for the support stiffness).
    pub param_value: f64,
    /// The Poincaré point x(0) (12 states, rigid rotation zero), m and m/s.
    pub state: State,
    /// The 10 Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    /// λ at the n Poincaré sections t = k·T_m of the orbit (k = 0…n−1), m: what a brute-force
    /// diagram plots.
    pub poincare_lambda_m: Vec<f64>,
    /// max |μ|.
    pub max_abs_multiplier: f64,
    /// max |μ| < 1.
    pub stable: bool,
    /// The parameter component ds/dσ of the unit tangent (its sign change marks a fold).
    pub tangent_param: f64,
    /// ‖D(Pⁿ(u) − u)‖/‖D u‖ at the point.
    pub newton_residual: f64,
    /// λ range, rms, contact loss and dynamic factor of the orbit; λ min/max refined by a
    /// parabola through the three samples around the extreme sample.
    pub statistics: OrbitStatistics,
    #[serde(skip)]
    pub(crate) z: ExtVector,
    #[serde(skip)]
    pub(crate) tangent: ExtVector,
    /// [D(Φ − I)D⁻¹ | D ∂G/∂p · P/U] at the point (its last row unused): the next step's
    /// chord iterations solve with it.
    #[serde(skip)]
    pub(crate) jacobian: ExtMatrix,
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Branch {
    /// The branch id (0 for the branch shot at `from` by [`continue_branches`], then the switched
    /// ones in the order found).
    pub id: usize,
    /// The parameter.
    pub param: ModelParam,
    /// n, mesh cycles.
    pub period_mesh_cycles: usize,
    /// The points in arclength order.
    pub points: Vec<BranchPoint>,
    /// The located bifurcation points in arclength order.
    pub bifurcations: Vec<BifurcationPoint>,
    /// Whether the branch reached an end of the interval or rejoined an orbit of half its
    /// period (false: `max_points` was reached).
    pub complete: bool,
    /// The branch this one was switched from at a period doubling, and the parameter there.
    pub parent: Option<(usize, f64)>,
    /// The parameter where a switched 2n-branch met an n-orbit again and was ended (a second
    /// period doubling of the parent, the other end of a bubble).
    pub rejoined_at: Option<f64>,
    /// The parameter where the continuation lost a switched branch (the arclength step fell
    /// below `min_step`); the branch ends there, the run keeps the others.
    pub lost_at: Option<f64>,
}

/// The extended system of one branch: the model builder, the scales and the settings.
#[derive(Clone, Copy)]
pub(crate) struct Tracer<'a> {
    params: &'a DynamicsParams,
    table: &'a StiffnessTable,
    source: &'a str,
    param: ModelParam,
    pub(crate) period: usize,
    pub(crate) coords: RelativeCoordinates,
    pub(crate) u_scale: f64,
    pub(crate) p_scale: f64,
    pub(crate) settings: ContinuationSettings,
}

impl Tracer<'_> {
    /// The same extended system for the period-`period` map.
    pub(crate) fn with_period(&self, period: usize) -> Self {
        Tracer { period, ..*self }
    }

    pub(crate) fn model_at(&self, p: f64) -> Result<Model> {
        Model::new(
            &self.param.apply(self.params, p, self.source)?,
            self.table,
            self.source,
        )
    }

    pub(crate) fn param_of(&self, z: &ExtVector) -> f64 {
        z[NREL] * self.p_scale
    }

    pub(crate) fn u_of(&self, z: &ExtVector) -> RelState {
        RelState::from_fn(|i, _| z[i] * self.u_scale / self.coords.weight(i))
    }

    fn z_of(&self, u: &RelState, p: f64) -> ExtVector {
        ExtVector::from_fn(|i, _| {
            if i < NREL {
                u[i] * self.coords.weight(i) / self.u_scale
            } else {
                p / self.p_scale
            }
        })
    }

    pub(crate) fn degenerate(&self, p: f64, what: String) -> DynamicsError {
        DynamicsError::MonodromyDegenerate {
            period: self.period,
            what,
            param: self.param.name().into(),
            param_value: p,
        }
    }

    /// Pⁿ(u; q), or `None` where q leaves the parameter's range.
    pub(crate) fn map_at(&self, u: &RelState, q: f64) -> Result<Option<RelState>> {
        match self.model_at(q) {
            Ok(m) => Ok(Some(
                PoincareMap::new(&m, self.settings.map).map(u, self.period)?,
            )),
            Err(DynamicsError::ConfigOutOfRange { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }

    /// The difference step h = 10⁻⁵ max(|p|, P/100).
    fn step_h(&self, p: f64) -> f64 {
        1e-5 * p.abs().max(0.01 * self.p_scale)
    }

    /// ∂Pⁿ(u; p)/∂p from Pⁿ at p ± h (`plus`, `minus`, computed beside the monodromy): the
    /// central difference; one-sided (second order, (−3Pⁿ(p) + 4Pⁿ(p + h) − Pⁿ(p + 2h)) / 2h,
    /// or its mirror) where p ∓ h leaves the parameter's range (a damping ratio or a backlash
    /// continued from 0).
    fn map_derivative(
        &self,
        u: &RelState,
        p: f64,
        pu: &RelState,
        (plus, minus): (Option<RelState>, Option<RelState>),
    ) -> Result<RelState> {
        let h = self.step_h(p);
        let narrow = || self.degenerate(p, "the parameter range is narrower than 2h".into());
        match (plus, minus) {
            (Some(plus), Some(minus)) => Ok((plus - minus) / (2.0 * h)),
            (Some(plus), None) => {
                let plus2 = self.map_at(u, p + 2.0 * h)?.ok_or_else(narrow)?;
                Ok((plus * 4.0 - pu * 3.0 - plus2) / (2.0 * h))
            }
            (None, Some(minus)) => {
                let minus2 = self.map_at(u, p - 2.0 * h)?.ok_or_else(narrow)?;
                Ok((pu * 3.0 - minus * 4.0 + minus2) / (2.0 * h))
            }
            (None, None) => Err(narrow()),
        }
    }

    /// The normalized residual and the Jacobian's first 10 rows, with Φ.
    pub(crate) fn evaluate(
        &self,
        z: &ExtVector,
    ) -> Result<(SVector<f64, NREL>, ExtMatrix, RelMatrix)> {
        let p = self.param_of(z);
        let u = self.u_of(z);
        let model = self.model_at(p)?;
        let map = PoincareMap::new(&model, self.settings.map);
        // The monodromy's columns shared between the two cores, the two maps of the parameter
        // difference beside the smaller share.
        let h = self.step_h(p);
        let ((pu, phi), (plus, minus)) =
            map.map_with_jacobian_on_two_cores(&u, self.period, || {
                let (plus, minus) =
                    rayon::join(|| self.map_at(&u, p + h), || self.map_at(&u, p - h));
                Ok((plus, minus))
            })?;
        let dg_dp = self.map_derivative(&u, p, &pu, (plus?, minus?))?;
        let d = |i: usize| self.coords.weight(i) / self.u_scale;
        let f = self.scaled_residual(&u, &pu);
        let mut jac = ExtMatrix::zeros();
        for i in 0..NREL {
            for j in 0..NREL {
                let a = phi[(i, j)] - if i == j { 1.0 } else { 0.0 };
                jac[(i, j)] = a * d(i) / d(j);
            }
            jac[(i, NREL)] = dg_dp[i] * d(i) * self.p_scale;
        }
        Ok((f, jac, phi))
    }

    /// The scaled residual D(Pⁿ(u; p) − u)/U at z alone (one map), or `None` where p leaves
    /// the parameter's range or the map fails (the caller falls back to Newton).
    fn residual(&self, z: &ExtVector) -> Result<Option<SVector<f64, NREL>>> {
        let p = self.param_of(z);
        let u = self.u_of(z);
        let pu = match self.map_at(&u, p) {
            Ok(Some(pu)) => pu,
            Ok(None)
            | Err(DynamicsError::NonFiniteState { .. })
            | Err(DynamicsError::StepSizeTooSmall { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        Ok(Some(self.scaled_residual(&u, &pu)))
    }

    /// G = D(Pⁿ(u) − u)/U, the residual in the scaled unknowns, from u and its image.
    fn scaled_residual(&self, u: &RelState, pu: &RelState) -> SVector<f64, NREL> {
        SVector::<f64, NREL>::from_fn(|i, _| {
            (pu[i] - u[i]) * (self.coords.weight(i) / self.u_scale)
        })
    }

    /// Newton on G = 0 with the linear constraint cᵀ z = target from `guess`, each step halved
    /// (to 1/64 at most) while it does not lower the residual by Armijo's 1 − α/4; the point
    /// with its tangent (oriented along `orient`) and the iterations it took (halvings
    /// included), or `None` if it does not converge.
    pub(crate) fn correct(
        &self,
        guess: &ExtVector,
        c: &ExtVector,
        target: f64,
        orient: &ExtVector,
    ) -> Result<Option<(BranchPoint, usize)>> {
        self.correct_near(guess, c, target, orient, None)
    }

    /// [`Tracer::correct`] that first tries chord iterations from `near`, a branch point's
    /// Jacobian close to the solution (the previous point's): z ← z − A⁻¹ F(z), F = (G(z);
    /// cᵀz − target), A = [J_near; cᵀ] at first and then updated by Broyden's rank-one
    /// formula A ← A + (y − A s) sᵀ/(sᵀs) after each step s (y the change of F; the
    /// constraint row is exact and is not updated). Each costs one map Pⁿ(u; p) and no
    /// monodromy; they go on while the residual falls at least by half per iteration.
    /// Newton then starts where they stop: at a converged chord point
    /// its first evaluation is the monodromy and tangent the point needs, so a step costs one
    /// monodromy instead of one per Newton iteration. The iterations reported are the chord
    /// ones halved (rounded up) plus Newton's: what the step-size control reads.
    /// (The Newton–chord method: Seydel 2010, §4.4; AUTO's and MATCONT's correctors offer it.)
    pub(crate) fn correct_near(
        &self,
        guess: &ExtVector,
        c: &ExtVector,
        target: f64,
        orient: &ExtVector,
        near: Option<&ExtMatrix>,
    ) -> Result<Option<(BranchPoint, usize)>> {
        let mut z = *guess;
        let mut chord_steps: usize = 0;
        if let Some(j_near) = near {
            let mut a = *j_near;
            a.set_row(NREL, &c.transpose());
            // The last iterate, its residual F = (G; cᵀz − target) and its norm: Newton
            // starts from the better of it and the current one.
            let mut last: Option<(ExtVector, ExtVector, f64)> = None;
            for _ in 0..=self.settings.chord_iterations {
                let Some(f) = self.residual(&z)? else {
                    break;
                };
                let rel = f.norm() / z.rows(0, NREL).norm();
                let mut big_f = ExtVector::zeros();
                big_f.rows_mut(0, NREL).copy_from(&f);
                big_f[NREL] = c.dot(&z) - target;
                if !rel.is_finite() {
                    break;
                }
                if let Some((z_prev, f_prev, rel_prev)) = &last {
                    if rel > 0.5 * rel_prev {
                        if rel >= *rel_prev {
                            z = *z_prev;
                        }
                        break;
                    }
                    // Broyden's update: A s = y for the step s just taken (the constraint
                    // row is exact and stays).
                    let s_step = z - z_prev;
                    let y = big_f - f_prev;
                    let ss = s_step.dot(&s_step);
                    if ss > 0.0 {
                        let mut du = (y - a * s_step) / ss;
                        du[NREL] = 0.0;
                        a += du * s_step.transpose();
                    }
                }
                if rel <= self.settings.tolerance && big_f[NREL].abs() <= 1e-12
                    || chord_steps == self.settings.chord_iterations
                {
                    break;
                }
                let Some(dz) = a.lu().solve(&(-big_f)) else {
                    break;
                };
                last = Some((z, big_f, rel));
                z += dz;
                chord_steps += 1;
            }
        }
        let chord_effort = chord_steps.div_ceil(2);
        // The last Newton step (from, step, residual there, fraction taken): a step that does
        // not lower the residual by Armijo's 1 − α/4 is halved, up to 1/64 (as the shooting
        // does). Near a grazing the map is not smooth, and full steps cycle between the two
        // sides of its kink. The check costs nothing on a step that is accepted: the residual
        // is the next iteration's own evaluation.
        let mut last_step: Option<(ExtVector, ExtVector, f64, f64)> = None;
        for it in 0..=self.settings.max_corrector_iterations {
            let (f, mut jac, phi) = match self.evaluate(&z) {
                Ok(v) => v,
                Err(DynamicsError::ConfigOutOfRange { .. }) => return Ok(None),
                Err(e @ DynamicsError::NonFiniteState { .. })
                | Err(e @ DynamicsError::StepSizeTooSmall { .. }) => {
                    if it == 0 {
                        return Err(e);
                    }
                    return Ok(None);
                }
                Err(e) => return Err(e),
            };
            let size = z.rows(0, NREL).norm();
            let rel = f.norm() / size;
            if !rel.is_finite() {
                return Ok(None);
            }
            let g_c = c.dot(&z) - target;
            if rel <= self.settings.tolerance && g_c.abs() <= 1e-12 {
                let point = self.finish(&z, &jac, &phi, orient, rel)?;
                return Ok(Some((point, chord_effort + it)));
            }
            if it == self.settings.max_corrector_iterations {
                break;
            }
            if let Some((from, dz, rel_from, alpha)) = last_step {
                if rel > (1.0 - 0.25 * alpha) * rel_from && alpha > 1.0 / 64.0 {
                    let alpha = 0.5 * alpha;
                    z = from + dz * alpha;
                    last_step = Some((from, dz, rel_from, alpha));
                    continue;
                }
            }
            let mut rhs = ExtVector::zeros();
            rhs.rows_mut(0, NREL).copy_from(&(-f));
            rhs[NREL] = -g_c;
            jac.set_row(NREL, &c.transpose());
            let Some(dz) = jac.lu().solve(&rhs) else {
                return Ok(None);
            };
            last_step = Some((z, dz, rel, 1.0));
            z += dz;
        }
        Ok(None)
    }

    /// The tangent, multipliers and statistics of a converged point.
    fn finish(
        &self,
        z: &ExtVector,
        jac: &ExtMatrix,
        phi: &RelMatrix,
        orient: &ExtVector,
        residual: f64,
    ) -> Result<BranchPoint> {
        let p = self.param_of(z);
        let mut a = *jac;
        a.set_row(NREL, &orient.transpose());
        let mut e = ExtVector::zeros();
        e[NREL] = 1.0;
        let t = a
            .lu()
            .solve(&e)
            .ok_or_else(|| self.degenerate(p, "the extended Jacobian is singular".into()))?;
        let t = t / t.norm();
        let mu = multipliers(&self.coords.weighted(phi)).ok_or_else(|| {
            self.degenerate(p, "the Schur iteration on Φ did not converge".into())
        })?;
        let m = max_abs(&mu);
        let model = self.model_at(p)?;
        let map = PoincareMap::new(&model, self.settings.map);
        let state = self.coords.embed(&self.u_of(z));
        let samples = map.sample(&state, self.period, self.settings.samples_per_period)?;
        let mut statistics = orbit_statistics(&model, &samples)
            .ok_or_else(|| self.degenerate(p, "the orbit has no samples".into()))?;
        let per = self.settings.samples_per_period;
        let poincare_lambda_m = (0..self.period)
            .filter_map(|k| samples.get(k * per).map(|q| q.lambda_m))
            .collect();
        let (lo, hi) = refined_extrema(&samples);
        statistics.lambda_min_m = lo;
        statistics.lambda_max_m = hi;
        Ok(BranchPoint {
            param_value: p,
            state,
            poincare_lambda_m,
            max_abs_multiplier: m,
            stable: m < 1.0,
            multipliers: mu,
            tangent_param: t[NREL],
            newton_residual: residual,
            statistics,
            z: *z,
            tangent: t,
            jacobian: *jac,
        })
    }

    /// The half backlash b of the model at `p`, m.
    pub(crate) fn half_backlash_m(&self, p: f64) -> Result<f64> {
        Ok(self.model_at(p)?.half_backlash_m)
    }
}

/// λ min and max of uniform samples of whole periods of an orbit, each refined by the vertex
/// of the parabola through the extreme sample and its two (cyclic) neighbours:
/// y₀ − (y₊ − y₋)² / (8 (y₊ − 2y₀ + y₋)); error O(h³) against O(h²) for the bare sample.
pub fn refined_extrema(samples: &[OrbitSample]) -> (f64, f64) {
    let n = samples.len();
    let y = |i: usize| samples[i % n].lambda_m;
    let refine = |i: usize| {
        let (ym, y0, yp) = (y(i + n - 1), y(i), y(i + 1));
        let curv = yp - 2.0 * y0 + ym;
        if curv == 0.0 || n < 3 {
            y0
        } else {
            y0 - (yp - ym).powi(2) / (8.0 * curv)
        }
    };
    let (mut imin, mut imax) = (0, 0);
    for i in 0..n {
        if y(i) < y(imin) {
            imin = i;
        }
        if y(i) > y(imax) {
            imax = i;
        }
    }
    (refine(imin), refine(imax))
}

/// What to continue: the parameter, the interval and the orbit's period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContinuationSpec {
    /// The parameter.
    pub param: ModelParam,
    /// Start value (the orbit is shot there).
    pub from: f64,
    /// End value (either side of `from`).
    pub to: f64,
    /// n, mesh cycles; `None`: read from the simulated Poincaré points.
    pub period: Option<usize>,
}

/// Continues the period-`period` orbit (n found from the simulated motion when `None`) in
/// `param` from `from` to `to` (either order): the orbit is shot at `from` after
/// `transient_periods` from rest, then traced by pseudo-arclength steps until it leaves the
/// interval, with folds, period doublings, Neimark–Sacker points and grazings located; then,
/// up to `settings.max_branches` branches and `settings.max_period`, the 2n-branch born at each
/// located period doubling is traced the same way (branch 0 first, then the switched ones in
/// the order found: [`crate::branch_switching`]).
///
/// # Errors
/// [`DynamicsError::Setting`] for a bad interval or settings; the shooting errors at `from`;
/// [`DynamicsError::MonodromyDegenerate`] if the step falls below `min_step` on branch 0
/// (naming the parameter value where the branch was lost; a switched branch lost that way ends
/// there, in its `lost_at`).
pub fn continue_branches(
    params: &DynamicsParams,
    table: &StiffnessTable,
    source: &str,
    spec: &ContinuationSpec,
    settings: &ContinuationSettings,
) -> Result<Vec<Branch>> {
    let ContinuationSpec {
        param,
        from,
        to,
        period,
    } = *spec;
    check_settings(from, to, settings)?;
    // Both ends inside the parameter's range, before any work.
    param.apply(params, to, source)?;
    let model0 = Model::new(&param.apply(params, from, source)?, table, source)?;
    let shooting = ShootingSettings {
        map: settings.map,
        transient_periods: settings.transient_periods,
        tolerance: settings.tolerance,
        ..ShootingSettings::default()
    };
    let orbit = find_periodic_orbit(&model0, &[0.0; NSTATE], period, &shooting)?;
    let coords = RelativeCoordinates::new(&model0);
    let tracer = Tracer {
        params,
        table,
        source,
        param,
        period: orbit.period_mesh_cycles,
        coords,
        u_scale: coords.norm_m(&orbit.relative_state),
        p_scale: if from != 0.0 { from.abs() } else { to.abs() },
        settings: *settings,
    };
    let dir = (to - from).signum();
    let (lo, hi) = (from.min(to), from.max(to));
    let z0 = tracer.z_of(&orbit.relative_state, from);
    let mut e_s = ExtVector::zeros();
    e_s[NREL] = 1.0;
    let orient0 = e_s * dir;
    let (first, _) = tracer
        .correct(&z0, &e_s, z0[NREL], &orient0)?
        .ok_or_else(|| tracer.degenerate(from, "the start orbit does not correct".into()))?;
    let traced = trace(&tracer, first, lo, hi, None)?;
    let mut branches = vec![Branch {
        id: 0,
        param,
        period_mesh_cycles: tracer.period,
        points: traced.points,
        bifurcations: traced.bifurcations,
        complete: traced.complete,
        parent: None,
        rejoined_at: None,
        lost_at: None,
    }];
    // Branch switching: every located period doubling of every traced branch, in order,
    // while branches may be added; a PD where a switched branch already rejoined its parent
    // is the other end of that branch and is not switched again.
    let mut next = 0;
    while next < branches.len() && branches.len() < settings.max_branches {
        let (id, period) = (branches[next].id, branches[next].period_mesh_cycles);
        let pds: Vec<BifurcationPoint> = branches[next]
            .bifurcations
            .iter()
            .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
            .cloned()
            .collect();
        next += 1;
        if 2 * period > settings.max_period {
            continue;
        }
        let n_tracer = tracer.with_period(period);
        let tracer_2n = tracer.with_period(2 * period);
        for pd in pds.iter() {
            if branches.len() >= settings.max_branches {
                break;
            }
            // A child that rejoined the parent did so at the parent's PD nearest its estimate.
            let nearest_pd = |r: f64| {
                pds.iter()
                    .map(|q| q.param_value)
                    .min_by(|a, b| (a - r).abs().total_cmp(&(b - r).abs()))
            };
            let known = branches.iter().any(|b| {
                b.parent.is_some_and(|(pid, _)| pid == id)
                    && b.rejoined_at.and_then(nearest_pd) == Some(pd.param_value)
            });
            if known {
                continue;
            }
            let Some(start) = switch_at_period_doubling(&n_tracer, &tracer_2n, pd)? else {
                continue;
            };
            let traced = trace(&tracer_2n, start, lo, hi, Some(&n_tracer))?;
            branches.push(Branch {
                id: branches.len(),
                param,
                period_mesh_cycles: 2 * period,
                points: traced.points,
                bifurcations: traced.bifurcations,
                complete: traced.complete,
                parent: Some((id, pd.param_value)),
                rejoined_at: traced.rejoined_at,
                lost_at: traced.lost_at,
            });
        }
    }
    Ok(branches)
}

fn check_settings(from: f64, to: f64, s: &ContinuationSettings) -> Result<()> {
    let bad = |name: &'static str, value: String, valid: &str| {
        Err(DynamicsError::Setting {
            name,
            value,
            valid: valid.into(),
        })
    };
    if !from.is_finite() {
        return bad("from", format!("{from:?}"), "a finite number");
    }
    if !(to.is_finite() && to != from) {
        return bad("to", format!("{to:?}"), "a finite number other than from");
    }
    if !(s.min_step > 0.0 && s.min_step <= s.initial_step && s.initial_step <= s.max_step) {
        return bad(
            "initial_step",
            s.initial_step.to_string(),
            "0 < min_step ≤ initial_step ≤ max_step",
        );
    }
    if s.samples_per_period < 16 {
        return bad(
            "samples_per_period",
            s.samples_per_period.to_string(),
            "an integer ≥ 16",
        );
    }
    if s.max_points < 2 {
        return bad("max_points", s.max_points.to_string(), "an integer ≥ 2");
    }
    Ok(())
}
