//! Motion classification from the Poincaré points, the largest Lyapunov exponent and the
//! 0–1 test for chaos (`docs/dynamics-model.md`, [`crate::zero_one_test()`]):
//!
//! - `P<n>`: the points repeat with period n ≤ 32: max_k ‖x_{k+n} − x_k‖ ≤ τ, the smallest such
//!   n is reported (so the n points are the n clusters, each of spread ≤ τ), with
//!
//!   ```text
//!   τ = max(ρ · A, ε)
//!   ```
//!
//!   A the attractor's own size (half the peak-to-peak extent of the recorded orbit in the
//!   (λ, λ'/ω_m) plane, sampled at every step: the vibration amplitude, not the static
//!   deflection), ρ = `relative_tolerance`, and ε the integrator's accuracy: the distance
//!   between one period of the run's integrator and one period of a refined one (RK4 at twice
//!   the steps, dopri5 at a hundredth of rtol) from the same state, estimated per run by
//!   [`crate::regime`]. Two points closer than ε cannot be told apart by the integrator.
//! - `chaotic`: not periodic, λ₁·T > chaos_threshold per period of the section, and the 0–1
//!   test K ≥ `zero_one_chaotic_min` (both a positive exponent and an unbounded random walk).
//! - `quasi-periodic`: not periodic, |λ₁·T| ≤ chaos_threshold and K ≤ `zero_one_regular_max`
//!   (a neutral exponent and bounded, regular points).
//! - `unresolved`: not periodic and the exponent and K do not agree on one of these (a clearly
//!   negative exponent: the transient has not died out or the period exceeds 32; or λ₁ and K
//!   point different ways), or no exponent available.
//!
//! Defaults: ρ = 1e-4 (a converged periodic orbit repeats to ≈ 1e-9 of its amplitude; a
//! quasi-periodic set close to a resonance p/n misses its start after n returns by
//! 2π|nρ_rot − p|·A, which is below 1e-3·A only within 1.6e-4/n of the resonance), chaos_threshold
//! = 0.02 per period (the finite-time estimate of a zero exponent over 100 periods scatters by
//! O(1/100); a chaotic gear response has λ₁·T_m of order 0.1–1), K thresholds 0.8 and 0.2
//! (Gottwald & Melbourne 2009 report K within 0.1 of 0 or 1 for a few hundred samples away
//! from the edge of chaos).

use serde::{Deserialize, Serialize};

/// The class of a motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Motion {
    /// Period-n (n ≤ 32) in the Poincaré section.
    Periodic(u32),
    /// On an invariant closed curve (neutral largest exponent, K ≈ 0).
    QuasiPeriodic,
    /// Positive largest exponent and K ≈ 1.
    Chaotic,
    /// Not periodic up to the largest tested period and not neutral/positive, or no exponent.
    Unresolved,
    /// The label did not survive its checks: two successive record windows never agreed within
    /// the transient limit, or the refined integration changed the class or the points.
    Unconverged,
    /// The run failed (non-finite state); only in sweep records.
    Failed,
}

impl std::fmt::Display for Motion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Motion::Periodic(n) => write!(f, "P{n}"),
            Motion::QuasiPeriodic => write!(f, "quasi-periodic"),
            Motion::Chaotic => write!(f, "chaotic"),
            Motion::Unresolved => write!(f, "unresolved"),
            Motion::Unconverged => write!(f, "unconverged"),
            Motion::Failed => write!(f, "failed"),
        }
    }
}

impl std::str::FromStr for Motion {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "quasi-periodic" => Ok(Motion::QuasiPeriodic),
            "chaotic" => Ok(Motion::Chaotic),
            "unresolved" => Ok(Motion::Unresolved),
            "unconverged" => Ok(Motion::Unconverged),
            "failed" => Ok(Motion::Failed),
            _ => s
                .strip_prefix('P')
                .and_then(|n| n.parse().ok())
                .map(Motion::Periodic)
                .ok_or_else(|| format!("unknown motion `{s}`")),
        }
    }
}

/// Tolerances of the classification.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClassifySettings {
    /// Largest period tested.
    pub max_period: usize,
    /// ρ: the recurrence tolerance as a share of the attractor's size A.
    pub relative_tolerance: f64,
    /// λ₁ per section period above which the motion may be chaotic.
    pub chaos_threshold: f64,
    /// Smallest 0–1 test value K of a chaotic label.
    pub zero_one_chaotic_min: f64,
    /// Largest 0–1 test value K of a quasi-periodic label.
    pub zero_one_regular_max: f64,
}

impl Default for ClassifySettings {
    fn default() -> Self {
        Self {
            max_period: 32,
            relative_tolerance: 1e-4,
            chaos_threshold: 0.02,
            zero_one_chaotic_min: 0.8,
            zero_one_regular_max: 0.2,
        }
    }
}

/// What the classification is given besides the points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    /// A: the attractor's size (unit of the points), ≥ 0.
    pub attractor_size: f64,
    /// ε: the integrator's accuracy (unit of the points), ≥ 0.
    pub accuracy_floor: f64,
    /// λ₁ per section period, if known.
    pub lyapunov_per_period: Option<f64>,
    /// The 0–1 test value K, if known (`None` also for a series without fluctuation).
    pub zero_one_k: Option<f64>,
}

/// The outcome with the numbers that decided it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    /// The class.
    pub motion: Motion,
    /// max_k ‖x_{k+n} − x_k‖ for the reported n (or for n = 1 if not periodic).
    pub recurrence_distance: f64,
    /// The tolerance τ = max(ρ·A, ε) it was compared with.
    pub tolerance: f64,
}

fn dist<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The largest distance of the points from their centroid (half the set's diameter within a
/// factor 2; O(n)).
pub fn set_radius<const D: usize>(points: &[[f64; D]]) -> f64 {
    let n = points.len().max(1) as f64;
    let mut centroid = [0.0; D];
    for p in points {
        for i in 0..D {
            centroid[i] += p[i] / n;
        }
    }
    points
        .iter()
        .map(|p| dist(p, &centroid))
        .fold(0.0, f64::max)
}

/// Classifies a Poincaré set (points in order of the return map) with its evidence.
pub fn classify<const D: usize>(
    points: &[[f64; D]],
    evidence: &Evidence,
    settings: &ClassifySettings,
) -> Classification {
    let n = points.len();
    let tol = (settings.relative_tolerance * evidence.attractor_size).max(evidence.accuracy_floor);
    let mut first = f64::NAN;
    for period in 1..=settings.max_period {
        if n < 2 * period {
            break;
        }
        let d = (0..n - period)
            .map(|k| dist(&points[k + period], &points[k]))
            .fold(0.0, f64::max);
        if period == 1 {
            first = d;
        }
        if d <= tol {
            return Classification {
                motion: Motion::Periodic(period as u32),
                recurrence_distance: d,
                tolerance: tol,
            };
        }
    }
    let s = settings;
    let motion = match (evidence.lyapunov_per_period, evidence.zero_one_k) {
        (Some(l), Some(k)) if l > s.chaos_threshold && k >= s.zero_one_chaotic_min => {
            Motion::Chaotic
        }
        (Some(l), Some(k)) if l.abs() <= s.chaos_threshold && k <= s.zero_one_regular_max => {
            Motion::QuasiPeriodic
        }
        _ => Motion::Unresolved,
    };
    Classification {
        motion,
        recurrence_distance: first,
        tolerance: tol,
    }
}

/// The largest distance between two periodic point sets of period `n` (their last n points),
/// minimised over the cyclic shift that pairs them (the phase of a P-n orbit in the section
/// depends on where the record starts).
pub fn cycle_distance<const D: usize>(a: &[[f64; D]], b: &[[f64; D]], n: usize) -> f64 {
    if n == 0 || a.len() < n || b.len() < n {
        return f64::INFINITY;
    }
    let a = &a[a.len() - n..];
    let b = &b[b.len() - n..];
    (0..n)
        .map(|shift| {
            (0..n)
                .map(|i| dist(&a[i], &b[(i + shift) % n]))
                .fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min)
}
