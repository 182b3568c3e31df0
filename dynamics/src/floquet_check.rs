//! The Floquet check of a P-n label: the brute-force run's periodic attractor is backed by the
//! periodic orbit found by shooting from its last Poincaré point, and by that orbit's Floquet
//! multipliers.
//!
//! ```text
//! u₀ = R x_K                      (the run's last Poincaré point, relative coordinates)
//! Newton on Pⁿ(u) − u = 0 from u₀ ([`crate::shooting::shoot`], dopri5 map with saltation)
//! d = min over cyclic shifts of max_k ‖p_k − q_k‖   (p: the orbit's n points, q: the run's last
//!                                                   n points, both in the (λ, λ'/ω_m) plane)
//! ```
//!
//! The label stands when Newton converges, the orbit's least period is n, the orbit is
//! Floquet-stable (max |μ| < 1) and d ≤ the accuracy check's shift tolerance (the run's points
//! are the same orbit up to the run's integration error). The least period is tested because a
//! P-m orbit is also a fixed point of Pⁿ for every multiple n of m: Newton on Pⁿ from a run
//! labelled P-n can converge to a P-m orbit (m | n, m < n) whose points lie within the shift
//! tolerance of the run's n points, which the distance d alone would let through. The orbit
//! repeats after m cycles when max_k ‖p_{k+m} − p_k‖ ≤ τ, the recurrence tolerance with which the
//! classifier found the run's n. Otherwise the run's P-n is not an attractor the model has: RK4's map has a
//! periodic attractor that the exact flow does not (an unstable orbit, or none nearby), and the
//! label becomes `unconverged` with the reason in [`FloquetStatus`]. The run's Poincaré point is
//! already on the attractor to the run's integration error, so Newton starts within ~1e-8 of
//! the orbit and needs 1–3 iterations (see the README's bifurcation section for the cost).
//!
//! Reference: R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer
//! 2010, §7.3 (shooting) and §7.4 (the monodromy matrix and the multipliers).

use serde::{Deserialize, Serialize};

use crate::classify::{cycle_distance, Motion};
use crate::floquet::Multiplier;
use crate::model::Model;
use crate::regime::{run_regime, RegimeRun, RegimeSettings};
use crate::shooting::{shoot, ShootingSettings};
use crate::simulation::{IntegratorSettings, RunLabel};
use crate::variational::PoincareMap;
use crate::State;

/// What the shooting said about a P-n label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FloquetStatus {
    /// The orbit was found, it is Floquet-stable and it is the run's orbit: the label stands.
    Stable,
    /// The orbit was found but max |μ| ≥ 1: the run's P-n is not a stable orbit of the flow.
    Unstable,
    /// Newton did not converge (or Φ − I was singular) from the run's point.
    NotConverged,
    /// Newton converged to an orbit farther from the run's points than the shift tolerance.
    OtherOrbit,
    /// Newton converged to an orbit whose least period is a proper divisor of the label's n
    /// (its points repeat within the recurrence tolerance after fewer mesh cycles).
    ShorterPeriod,
}

impl FloquetStatus {
    /// The name written to `regimes.csv`.
    pub fn name(self) -> &'static str {
        match self {
            FloquetStatus::Stable => "stable",
            FloquetStatus::Unstable => "unstable",
            FloquetStatus::NotConverged => "not-converged",
            FloquetStatus::OtherOrbit => "other-orbit",
            FloquetStatus::ShorterPeriod => "shorter-period",
        }
    }
}

/// The Floquet check of one P-n label.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FloquetCheck {
    /// The verdict.
    pub status: FloquetStatus,
    /// n, mesh cycles.
    pub period_mesh_cycles: usize,
    /// The shot orbit's least period, mesh cycles: the smallest m | n with
    /// max_k ‖p_{k+m} − p_k‖ ≤ τ (None if Newton did not converge).
    #[serde(default)]
    pub orbit_period_mesh_cycles: Option<usize>,
    /// max |μ| (None if Newton did not converge).
    pub max_abs_multiplier: Option<f64>,
    /// The 10 multipliers, largest modulus first (empty if Newton did not converge).
    pub multipliers: Vec<Multiplier>,
    /// Newton iterations made (those of the failed attempt if it failed).
    pub newton_iterations: usize,
    /// ‖Pⁿ(u) − u‖/‖u‖ at the orbit (None if not converged).
    pub newton_residual: Option<f64>,
    /// d: the largest distance of the orbit's n points from the run's (cyclic shift chosen), m.
    pub orbit_shift_m: Option<f64>,
    /// The largest d that passes (the accuracy check's shift tolerance), m.
    pub shift_tolerance_m: f64,
    /// The error message of a failed Newton run.
    pub error: Option<String>,
}

impl FloquetCheck {
    /// Whether the P-n label stands.
    pub fn passed(&self) -> bool {
        self.status == FloquetStatus::Stable
    }
}

/// The shooting settings of a label check: the orbit starts at the run's own Poincaré point, so
/// Newton needs one or two iterations; 12 is the limit before the label is refused.
pub fn label_check_settings() -> ShootingSettings {
    ShootingSettings {
        max_iterations: 12,
        ..ShootingSettings::default()
    }
}

/// A labelled run's regime after its label check: a P-n whose orbit cannot be shot, is
/// Floquet-unstable or lies elsewhere becomes [`Motion::Unconverged`]; other labels stand.
pub fn checked_regime(
    model: &Model,
    run: &RegimeRun,
) -> (crate::regime::Regime, Option<FloquetCheck>) {
    let floquet = check_periodic_label(model, run, &label_check_settings());
    let mut regime = run.regime.clone();
    if floquet.as_ref().is_some_and(|f| !f.passed()) {
        regime.motion = Motion::Unconverged;
    }
    (regime, floquet)
}

/// One labelled run from `initial` ([`run_regime`]) with its label checked
/// ([`checked_regime`]): the run with the checked regime in place of the brute-force one, and
/// the Floquet check of a P-n label. What `facegear dynamics` and the Python `dynamics` report,
/// so a single run's P-n is backed by its orbit as a sweep's or a map's is.
///
/// # Errors
/// Those of [`run_regime`]; a failed shooting is not an error (the label becomes
/// `unconverged`, the check says why).
pub fn run_checked_regime(
    model: &Model,
    settings: &IntegratorSettings,
    rs: &RegimeSettings,
    initial: &State,
    label: &RunLabel,
) -> crate::Result<(RegimeRun, Option<FloquetCheck>)> {
    let mut run = run_regime(model, settings, rs, initial, label)?;
    let (regime, floquet) = checked_regime(model, &run);
    run.regime = regime;
    Ok((run, floquet))
}

/// Shoots the P-n orbit of a periodic run from its last Poincaré point and checks it (see the
/// module doc). `None` if the run's label is not P-n (nothing to check).
pub fn check_periodic_label(
    model: &Model,
    run: &RegimeRun,
    settings: &ShootingSettings,
) -> Option<FloquetCheck> {
    let n = match run.regime.motion {
        Motion::Periodic(n) => n as usize,
        _ => return None,
    };
    let tolerance = run.regime.accuracy.shift_tolerance_m;
    let x = *run.output.poincare.states.last()?;
    let map = PoincareMap::new(model, settings.map);
    let rc = *map.coords();
    let failed = |iterations: usize, e: String| FloquetCheck {
        status: FloquetStatus::NotConverged,
        period_mesh_cycles: n,
        orbit_period_mesh_cycles: None,
        max_abs_multiplier: None,
        multipliers: Vec::new(),
        newton_iterations: iterations,
        newton_residual: None,
        orbit_shift_m: None,
        shift_tolerance_m: tolerance,
        error: Some(e),
    };
    let orbit = match shoot(&map, &rc.reduce(&x), n, settings) {
        Ok(o) => o,
        Err(e) => {
            let it = match &e {
                crate::error::DynamicsError::ShootingNotConverged { iterations, .. } => *iterations,
                _ => 0,
            };
            return Some(failed(it, e.to_string()));
        }
    };
    // The orbit's n points in the (λ, λ'/ω_m) plane.
    let w = std::f64::consts::TAU * model.mesh_frequency_hz;
    let ex = model.excitation_at(0.0);
    let mut points = Vec::with_capacity(n);
    let mut y = orbit.state;
    for k in 0..n {
        if k > 0 {
            match map.advance(&y, 1) {
                Ok(next) => y = next,
                Err(e) => return Some(failed(orbit.newton_iterations, e.to_string())),
            }
        }
        let (l, dl) = model.mesh_deflection(&y, &ex);
        points.push([l, dl / w]);
    }
    let run_points = run.output.poincare.plane_points(model.mesh_frequency_hz);
    let d = cycle_distance(&points, &run_points, n);
    let least = least_period(&points, run.regime.tolerance_m);
    let status = if least < n {
        FloquetStatus::ShorterPeriod
    } else if !orbit.stable {
        FloquetStatus::Unstable
    } else if d > tolerance || !d.is_finite() {
        FloquetStatus::OtherOrbit
    } else {
        FloquetStatus::Stable
    };
    Some(FloquetCheck {
        status,
        period_mesh_cycles: n,
        orbit_period_mesh_cycles: Some(least),
        max_abs_multiplier: Some(orbit.max_abs_multiplier),
        multipliers: orbit.multipliers,
        newton_iterations: orbit.newton_iterations,
        newton_residual: Some(orbit.newton_residual),
        orbit_shift_m: Some(d),
        shift_tolerance_m: tolerance,
        error: None,
    })
}

/// The least period of a periodic orbit's n Poincaré points in the (λ, λ'/ω_m) plane: the
/// smallest m dividing n with max_k ‖p_{(k+m) mod n} − p_k‖ ≤ `tolerance_m` (n if none).
pub fn least_period(points: &[[f64; 2]], tolerance_m: f64) -> usize {
    let n = points.len();
    (1..n)
        .filter(|m| n.is_multiple_of(*m))
        .find(|&m| {
            (0..n).all(|k| {
                let (p, q) = (points[k], points[(k + m) % n]);
                (p[0] - q[0]).hypot(p[1] - q[1]) <= tolerance_m
            })
        })
        .unwrap_or(n)
}
