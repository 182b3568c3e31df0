//! Periodic orbits by shooting: Newton's method on the n-period stroboscopic map in relative
//! coordinates, with the monodromy matrix from the variational equation and saltation
//! ([`PoincareMap::map_with_jacobian`]), a backtracking line search, and the Floquet
//! multipliers of the converged orbit.
//!
//! ```text
//! G(u) = Pⁿ(u) − u = 0                     (u: relative coordinates, rigid rotation removed)
//! (Φ(u_k) − I) δ_k = −G(u_k),   u_{k+1} = u_k + α_k δ_k
//! α_k = 1, ½, ¼, … until ‖G(u_k + α δ_k)‖ ≤ (1 − α/4)‖G(u_k)‖ (Armijo-type; the smallest
//!       α = 2⁻⁶ is taken if none decreases it)
//! converged when ‖G(u_k)‖ ≤ tol·‖u_k‖     (norms weigh velocities by 1/ω_m)
//! ```
//!
//! The linear system is solved in the weighted coordinates (D(Φ − I)D⁻¹, D = diag of
//! [`RelativeCoordinates::weight`](crate::RelativeCoordinates::weight)) by LU with partial pivoting. "Orbit size" ‖u‖ is the
//! weighted norm of the Poincaré point itself (it includes the static deflection under load).
//!
//! The period n, when not given, is read from the stroboscopic points of a run after a
//! transient: the smallest n ≤ n_max whose largest recurrence distance max_k ‖u_{k+n} − u_k‖
//! is within 10× of the smallest over all n (or below 10⁻⁶ of the set's size). A converged
//! orbit is then checked for a shorter true period (a P1 solved as a fixed point of P²).
//!
//! Reference: R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer
//! 2010, §7.3 (shooting for periodic solutions, the monodromy matrix).

use crate::error::{DynamicsError, Result};
use crate::floquet::{max_abs, multipliers, Multiplier};
use crate::model::{Model, State};
use crate::relative_coordinates::{RelMatrix, RelState};
use crate::variational::{MapSettings, PoincareMap};

/// Settings of the orbit search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingSettings {
    /// How the map is integrated.
    pub map: MapSettings,
    /// Mesh periods simulated from the initial state before the search.
    pub transient_periods: usize,
    /// Largest period considered when none is given, mesh cycles.
    pub max_period: usize,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Relative residual ‖Pⁿ(u) − u‖/‖u‖ to reach.
    pub tolerance: f64,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        Self {
            map: MapSettings::default(),
            transient_periods: 300,
            max_period: 32,
            max_iterations: 40,
            tolerance: 1e-10,
        }
    }
}

/// A periodic orbit found by shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// n: the period in mesh cycles (the smallest for which the point recurs).
    pub period_mesh_cycles: usize,
    /// The Poincaré point x(0) (12 states, rigid rotation zero), m and m/s.
    pub state: State,
    /// The same point in relative coordinates.
    pub relative_state: RelState,
    /// The monodromy matrix Φ = ∂Pⁿ/∂u at the point (relative coordinates, SI).
    pub monodromy: RelMatrix,
    /// The 10 Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    /// max |μ|.
    pub max_abs_multiplier: f64,
    /// max |μ| < 1.
    pub stable: bool,
    /// Newton iterations made.
    pub newton_iterations: usize,
    /// ‖Pⁿ(u) − u‖/‖u‖ at the returned point.
    pub newton_residual: f64,
    /// ‖Pⁿ(u) − u‖ at the returned point, m (weighted norm).
    pub residual_m: f64,
}

fn param_label(model: &Model) -> (String, f64) {
    ("speed-rpm".into(), model.params.pinion_speed_rpm)
}

/// Newton's method on Pⁿ(u) − u from `u0`.
///
/// # Errors
/// [`DynamicsError::ShootingNotConverged`] if the tolerance is not reached within
/// `max_iterations`; [`DynamicsError::MonodromyDegenerate`] if Φ − I is singular or its
/// eigenvalues cannot be computed; the integrator's errors.
pub fn shoot(
    map: &PoincareMap,
    u0: &RelState,
    period: usize,
    settings: &ShootingSettings,
) -> Result<PeriodicOrbit> {
    let rc = *map.coords();
    let (param, param_value) = param_label(map.model());
    let degenerate = |what: String| DynamicsError::MonodromyDegenerate {
        period,
        what,
        param: param.clone(),
        param_value,
    };
    let mut u = *u0;
    let (mut pu, mut phi) = map.map_with_jacobian(&u, period)?;
    let mut g = pu - u;
    let mut iterations = 0;
    loop {
        let res = rc.norm_m(&g);
        let size = rc.norm_m(&u);
        let rel = res / size;
        if rel <= settings.tolerance {
            // Eigenvalues of the weighted Φ: on the SI matrix (velocity rows ~ω_m times the
            // position rows) the Schur form loses up to ~2e-8 in the multipliers.
            let mu = multipliers(&rc.weighted(&phi))
                .ok_or_else(|| degenerate("the Schur iteration on Φ did not converge".into()))?;
            let m = max_abs(&mu);
            return Ok(PeriodicOrbit {
                period_mesh_cycles: period,
                state: rc.embed(&u),
                relative_state: u,
                monodromy: phi,
                max_abs_multiplier: m,
                stable: m < 1.0,
                multipliers: mu,
                newton_iterations: iterations,
                newton_residual: rel,
                residual_m: res,
            });
        }
        if iterations >= settings.max_iterations || !rel.is_finite() {
            return Err(DynamicsError::ShootingNotConverged {
                period,
                iterations,
                residual: rel,
                tolerance: settings.tolerance,
                param,
                param_value,
            });
        }
        iterations += 1;
        // (Φ − I) δ = −G in the weighted coordinates.
        let a = rc.weighted(&(phi - RelMatrix::identity()));
        let rhs = RelState::from_fn(|i, _| -g[i] * rc.weight(i));
        let dw = a
            .lu()
            .solve(&rhs)
            .ok_or_else(|| degenerate("Φ − I is singular (a multiplier at +1)".into()))?;
        let delta = RelState::from_fn(|i, _| dw[i] / rc.weight(i));
        let mut alpha = 1.0;
        let mut trial = u + delta;
        loop {
            let g_trial = map.map(&trial, period)? - trial;
            if rc.norm_m(&g_trial) <= (1.0 - 0.25 * alpha) * res || alpha <= 1.0 / 64.0 {
                break;
            }
            alpha *= 0.5;
            trial = u + delta * alpha;
        }
        u = trial;
        (pu, phi) = map.map_with_jacobian(&u, period)?;
        g = pu - u;
    }
}

/// The period read from stroboscopic points (see the module doc); `None` if there are fewer
/// than two points per candidate.
pub fn detect_period(map: &PoincareMap, points: &[RelState], max_period: usize) -> Option<usize> {
    let rc = map.coords();
    let n_max = max_period.min(points.len() / 2);
    if n_max == 0 {
        return None;
    }
    let d: Vec<f64> = (1..=n_max)
        .map(|n| {
            (0..points.len() - n)
                .map(|k| rc.norm_m(&(points[k + n] - points[k])))
                .fold(0.0, f64::max)
        })
        .collect();
    let size = points.iter().map(|p| rc.norm_m(p)).fold(0.0, f64::max);
    let d_min = d.iter().copied().fold(f64::INFINITY, f64::min);
    let threshold = (10.0 * d_min).max(1e-6 * size);
    d.iter().position(|&v| v <= threshold).map(|i| i + 1)
}

/// The periodic orbit reached from `initial` (12 states at t = 0): `transient_periods`
/// periods are simulated, the period is detected when `period` is `None`, and the orbit is
/// found by [`shoot`] and reduced to its smallest period.
///
/// # Errors
/// As [`shoot`]; [`DynamicsError::Setting`] for a period of 0.
pub fn find_periodic_orbit(
    model: &Model,
    initial: &State,
    period: Option<usize>,
    settings: &ShootingSettings,
) -> Result<PeriodicOrbit> {
    if period == Some(0) || settings.max_period == 0 {
        return Err(DynamicsError::Setting {
            name: "period",
            value: "0".into(),
            valid: "a number of mesh cycles ≥ 1".into(),
        });
    }
    let map = PoincareMap::new(model, settings.map);
    let rc = *map.coords();
    let mut x = map.advance(initial, settings.transient_periods)?;
    let n = match period {
        Some(n) => n,
        None => {
            let mut points = Vec::with_capacity(2 * settings.max_period + 1);
            points.push(rc.reduce(&x));
            for _ in 0..2 * settings.max_period {
                x = map.advance(&x, 1)?;
                points.push(rc.reduce(&x));
            }
            detect_period(&map, &points, settings.max_period).unwrap_or(1)
        }
    };
    let orbit = shoot(&map, &rc.reduce(&x), n, settings)?;
    // A shorter true period: the smallest divisor m of n at which the point recurs.
    let mut y = orbit.state;
    let size = rc.norm_m(&orbit.relative_state);
    for m in 1..n {
        y = map.advance(&y, 1)?;
        if n % m == 0 && rc.norm_m(&(rc.reduce(&y) - orbit.relative_state)) <= 1e-6 * size {
            return shoot(&map, &orbit.relative_state, m, settings);
        }
    }
    Ok(orbit)
}
