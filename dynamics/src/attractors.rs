//! Every attractor of one parameter value, not the first one found: K labelled runs from K
//! initial states, grouped into distinct attractors with their basin shares.
//!
//! The K starts of value v_i (in this order):
//!
//! ```text
//! 0  zero:    x = 0 (rest)
//! 1  up:      the state of a slow up-sweep arriving at v_i: u_{i−1}, where u_{−1} = 0 and
//!             u_j = T periods at v_j from u_{j−1} (T = the transient periods)
//! 2  down:    the same from the top of the grid: d_{i+1}, d_N = 0, d_j = T periods at v_j from d_{j+1}
//! k ≥ 3 random: the zero run's final Poincaré state x_c moved so that
//!             Δλ = a, Δλ' = b, a = S(2r₁ − 1), b = S ω_m (2r₂ − 1), S = 2 max(A₀, A₁, A₂)
//!             (A: the orbit amplitudes of the first three runs, r uniform in [0, 1) from a
//!             SplitMix64 generator seeded by (i, k): the same states in every shard and run)
//! ```
//!
//! The random move is the smallest change of the relative coordinates (rigid rotation zero)
//! with that Δλ and Δλ': Δu = a g_u/|g_u|² in the positions and b g_u/|g_u|² in the
//! velocities, g_u = ∂λ/∂u. The chains are computed on the whole grid (not the shard), so a
//! value's starts do not depend on how the sweep is sharded or resumed.
//!
//! Two runs are the same attractor when both are P-n with the same n and their last n Poincaré
//! points agree within the larger of their recurrence tolerances τ (up to a cyclic shift,
//! [`cycle_distance`]); non-periodic runs are grouped by class (all chaotic runs are one
//! attractor, and so on: the exponent and K do not separate two chaotic attractors). The basin
//! share of an attractor is the fraction of the K starts that reached it. Attractors are
//! numbered in the order of the first start that reached them.

use serde::{Deserialize, Serialize};

use crate::classify::{cycle_distance, Motion};
use crate::model::{Model, State, NDOF};
use crate::regime::RegimeRun;
use crate::relative_coordinates::{RelState, RelativeCoordinates, NREL};

/// Where a start state comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StartKind {
    /// x = 0.
    Zero,
    /// The slow up-sweep's state arriving at the value.
    Up,
    /// The slow down-sweep's state arriving at the value.
    Down,
    /// Random start number k (k ≥ 3).
    Random(usize),
    /// The previous value's final state of a `--continuation` sweep.
    Continuation,
}

impl std::fmt::Display for StartKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartKind::Zero => write!(f, "zero"),
            StartKind::Up => write!(f, "up"),
            StartKind::Down => write!(f, "down"),
            StartKind::Random(k) => write!(f, "random{k}"),
            StartKind::Continuation => write!(f, "continuation"),
        }
    }
}

/// The kind of start k of K.
pub fn start_kind(k: usize) -> StartKind {
    match k {
        0 => StartKind::Zero,
        1 => StartKind::Up,
        2 => StartKind::Down,
        k => StartKind::Random(k),
    }
}

/// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", OOPSLA
/// 2014): a reproducible stream from one 64-bit seed.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) (53 random bits).
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The random start k of value index i (see the module doc): `center` moved by Δλ = a,
/// Δλ' = b with a = S(2r₁ − 1), b = S ω_m(2r₂ − 1), S = `scale_m`.
pub fn random_start(model: &Model, center: &State, scale_m: f64, index: usize, k: usize) -> State {
    let mut rng = SplitMix64(((index as u64) << 20) ^ (k as u64) ^ 0x5EED_FACE_6EA2_0000);
    let (r1, r2) = (rng.next_f64(), rng.next_f64());
    let w = std::f64::consts::TAU * model.mesh_frequency_hz;
    let a = scale_m * (2.0 * r1 - 1.0);
    let b = scale_m * w * (2.0 * r2 - 1.0);
    let rc = RelativeCoordinates::new(model);
    // g_u: ∂λ/∂u of the 5 relative positions (embed is linear; λ = g·q − e).
    let mut gu = [0.0; 5];
    for (i, g) in gu.iter_mut().enumerate() {
        let mut e = RelState::zeros();
        e[i] = 1.0;
        let x = rc.embed(&e);
        *g = (0..NDOF).map(|j| model.mesh_direction[j] * x[j]).sum();
    }
    let g2: f64 = gu.iter().map(|g| g * g).sum();
    let mut u = rc.reduce(center);
    for i in 0..5 {
        u[i] += a * gu[i] / g2;
        u[i + NREL / 2] += b * gu[i] / g2;
    }
    rc.embed(&u)
}

/// One distinct attractor of a value: the starts that reached it and the run that stands for it
/// (the first of them).
#[derive(Debug, Clone, PartialEq)]
pub struct AttractorGroup {
    /// Indices (0..K) of the starts that reached it, ascending.
    pub starts: Vec<usize>,
}

/// The class of a start's outcome used for grouping: the run's label, or `Failed`.
fn motion_of(r: &Result<RegimeRun, String>) -> Motion {
    match r {
        Ok(run) => run.regime.motion,
        Err(_) => Motion::Failed,
    }
}

/// Whether two outcomes are the same attractor (see the module doc).
pub fn same_attractor(
    model: &Model,
    a: &Result<RegimeRun, String>,
    b: &Result<RegimeRun, String>,
) -> bool {
    match (a, b) {
        (Ok(x), Ok(y)) => match (x.regime.motion, y.regime.motion) {
            (Motion::Periodic(n), Motion::Periodic(m)) if n == m => {
                let f = model.mesh_frequency_hz;
                let pa = x.output.poincare.plane_points(f);
                let pb = y.output.poincare.plane_points(f);
                cycle_distance(&pa, &pb, n as usize)
                    <= x.regime.tolerance_m.max(y.regime.tolerance_m)
            }
            (Motion::Periodic(_), _) | (_, Motion::Periodic(_)) => false,
            (p, q) => p == q,
        },
        _ => motion_of(a) == motion_of(b),
    }
}

/// Groups the K outcomes into distinct attractors, numbered by their first start.
pub fn group_attractors(
    model: &Model,
    outcomes: &[Result<RegimeRun, String>],
) -> Vec<AttractorGroup> {
    let mut groups: Vec<AttractorGroup> = Vec::new();
    for (k, r) in outcomes.iter().enumerate() {
        match groups
            .iter_mut()
            .find(|g| same_attractor(model, &outcomes[g.starts[0]], r))
        {
            Some(g) => g.starts.push(k),
            None => groups.push(AttractorGroup { starts: vec![k] }),
        }
    }
    groups
}
