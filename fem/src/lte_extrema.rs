//! The peak-to-peak loaded transmission error as a converged quantity: the extremes of e(φ)
//! over the mesh cycle located between the cycle's N positions by a few extra contact solves.
//!
//! # Why N samples are not enough
//!
//! The loaded TE e(φ) of a relieved flank has kinks: where a relieved tip stops (or starts)
//! touching under load, the load switches between one and two pairs and e(φ) turns with a jump
//! in slope. Its maximum sits at such a kink, between two positions of the cycle; the sampled
//! peak-to-peak max_m e_m − min_m e_m then misses it by up to |e′|·Δφ, and as a relief's amount
//! or start moves the kink across a position the sampled value jumps: a relief map of sampled
//! peak-to-peaks is not smooth, and a finer map does not reproduce its minimum.
//!
//! # The refinement
//!
//! Around each sampled extreme (the global one, and up to [`MAX_TRACKS`] − 1 other local
//! extremes of the same kind within the largest jump between neighbouring samples of it, which a
//! peak between positions could overtake) a pattern search halves the step: at level ℓ the
//! positions φ* ± Δφ/2^ℓ are solved and the best of the three is kept. When φ* stays best at step
//! h, the extreme lies within (φ* − h, φ* + h); with the drops Δ₋ = e* − e(φ* − h) and
//! Δ₊ = e* − e(φ* + h) ≥ 0, a slope bounded by the steeper side's Δ/h lets the true extreme rise
//! above e* by at most
//!
//! ```text
//! b = (max(Δ₋, Δ₊) − min(Δ₋, Δ₊)) / 2        (exact for a kink with equal slopes, 0 for a
//!                                            symmetric smooth peak, O(h²) for a smooth one)
//! ```
//!
//! and a track that moved has b = its last gain. The bound on the peak-to-peak is
//! max_t (e_t + b_t) − max_t e_t for the maxima plus the same for the minima; the refinement stops
//! when it is at most the stated tolerance (`converged`) or after `max_levels` levels
//! (`unconverged`, the bound reached reported). A spike of e(φ) narrower than the step (a jump
//! up and down) keeps b large and is reported unconverged.

use std::collections::HashMap;

use crate::error::FemError;

/// At most this many sampled extremes of each kind are refined.
pub const MAX_TRACKS: usize = 3;

/// How far the extremes are refined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtremaSettings {
    /// The bound on the peak-to-peak's remaining error at which the refinement stops \[m\], > 0.
    pub tolerance_m: f64,
    /// The most halvings of the position step (0: the sampled peak-to-peak alone).
    pub max_levels: usize,
}

impl Default for ExtremaSettings {
    /// 20 nm (0.2 % of the spur validation pair's 12 µm, 1 % of the seed face gear's 2 µm,
    /// a fiftieth of the ~1 µm jumps of a sampled map) within 10 halvings (a step of 1/(1024·N)
    /// of the cycle). The bound halves with each level at a kink (measured on the spur pair:
    /// 15–70 nm after 8 levels from 16 positions).
    fn default() -> Self {
        Self {
            tolerance_m: 20e-9,
            max_levels: 10,
        }
    }
}

impl ExtremaSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] for a tolerance that is not finite and > 0, or more than 16
    /// levels (2^16·N positions).
    pub fn check(&self) -> Result<(), FemError> {
        if !(self.tolerance_m.is_finite() && self.tolerance_m > 0.0) {
            return Err(FemError::InvalidSetting {
                key: "peak_to_peak_tolerance_m",
                value: self.tolerance_m,
                valid: "finite and > 0",
            });
        }
        if self.max_levels > 16 {
            return Err(FemError::InvalidSetting {
                key: "peak_to_peak_max_levels",
                value: self.max_levels as f64,
                valid: "0 to 16",
            });
        }
        Ok(())
    }
}

/// The refined peak-to-peak of one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergedPeakToPeak {
    /// max e − min e over the sampled and the refined positions \[m\].
    pub peak_to_peak_m: f64,
    /// max e − min e over the cycle's N positions alone \[m\].
    pub sampled_peak_to_peak_m: f64,
    /// The bound on the remaining error of `peak_to_peak_m` when the refinement stopped \[m\]
    /// (see the module doc).
    pub error_bound_m: f64,
    /// Whether `error_bound_m` ≤ the tolerance.
    pub converged: bool,
    /// Halvings done.
    pub levels: usize,
    /// Contact solves beyond the cycle's positions.
    pub extra_solves: usize,
    /// Mesh phase of the maximum and of the minimum (in cycles, over [0, cycles)).
    pub max_phase: f64,
    /// Mesh phase of the minimum.
    pub min_phase: f64,
}

/// `solve(positions, indices)`: the loaded TE \[m\] at positions `indices` of a cycle of
/// `positions` per mesh cycle.
pub type LoadedTeAt<'a> = dyn Fn(usize, &[usize]) -> Result<Vec<f64>, FemError> + 'a;

/// One refined extreme.
#[derive(Debug, Clone, Copy)]
struct Track {
    /// Index at the finest resolution.
    at: usize,
    value: f64,
    bound: f64,
}

/// Refines the peak-to-peak of the loaded TE `samples` (e at positions m = 0..len, N per mesh
/// cycle, `samples.len()` a multiple of N: the cycles of a revolution, periodic over them).
/// `solve(positions, indices)` returns e at positions `indices` of a cycle discretised with
/// `positions` per mesh cycle (always N·2^max_levels here, so an index i is phase i/positions).
///
/// # Errors
/// [`FemError::InvalidSetting`] for bad settings or fewer than 3 samples, and `solve`'s errors.
pub fn refine_peak_to_peak(
    samples: &[f64],
    positions_per_cycle: usize,
    settings: &ExtremaSettings,
    solve: &LoadedTeAt<'_>,
) -> Result<ConvergedPeakToPeak, FemError> {
    settings.check()?;
    let total = samples.len();
    if total < 3 || positions_per_cycle == 0 || !total.is_multiple_of(positions_per_cycle) {
        return Err(FemError::InvalidSetting {
            key: "fem.positions",
            value: total as f64,
            valid: "at least 3 samples, whole mesh cycles",
        });
    }
    let scale = 1usize << settings.max_levels;
    let fine_total = total * scale;
    let fine_positions = positions_per_cycle * scale;
    let mut known: HashMap<usize, f64> = (0..total).map(|m| (m * scale, samples[m])).collect();
    let jump = (0..total)
        .map(|m| (samples[(m + 1) % total] - samples[m]).abs())
        .fold(0.0, f64::max);
    // Sign +1 tracks maxima, −1 minima (a minimum of e is a maximum of −e).
    let start = |sign: f64| -> Vec<Track> {
        let v = |m: usize| sign * samples[m % total];
        let best = (0..total).map(v).fold(f64::NEG_INFINITY, f64::max);
        let mut local: Vec<usize> = (0..total)
            .filter(|&m| v(m) >= v(m + total - 1) && v(m) >= v(m + 1) && v(m) >= best - jump)
            .collect();
        local.sort_by(|&a, &b| v(b).total_cmp(&v(a)));
        local.truncate(MAX_TRACKS);
        local
            .into_iter()
            .map(|m| Track {
                at: m * scale,
                value: v(m),
                bound: f64::INFINITY,
            })
            .collect()
    };
    let mut tracks = [start(1.0), start(-1.0)];
    let bound = |tracks: &[Track]| {
        let best = tracks
            .iter()
            .map(|t| t.value)
            .fold(f64::NEG_INFINITY, f64::max);
        tracks
            .iter()
            .map(|t| t.value + t.bound)
            .fold(f64::NEG_INFINITY, f64::max)
            - best
    };
    let sampled = peak(&tracks);
    let mut levels = 0;
    let mut extra = 0;
    let mut error = f64::INFINITY;
    while levels < settings.max_levels {
        levels += 1;
        let step = scale >> levels;
        let mut need: Vec<usize> = tracks
            .iter()
            .flatten()
            .flat_map(|t| {
                [
                    (t.at + fine_total - step) % fine_total,
                    (t.at + step) % fine_total,
                ]
            })
            .filter(|i| !known.contains_key(i))
            .collect();
        need.sort_unstable();
        need.dedup();
        let values = solve(fine_positions, &need)?;
        extra += need.len();
        known.extend(need.into_iter().zip(values));
        for (k, sign) in [(0, 1.0), (1, -1.0)] {
            for t in &mut tracks[k] {
                let lo = sign * known[&((t.at + fine_total - step) % fine_total)];
                let hi = sign * known[&((t.at + step) % fine_total)];
                let (dl, dh) = (t.value - lo, t.value - hi);
                if dl >= 0.0 && dh >= 0.0 {
                    t.bound = 0.5 * (dl.max(dh) - dl.min(dh));
                } else if hi > lo {
                    t.bound = hi - t.value;
                    t.at = (t.at + step) % fine_total;
                    t.value = hi;
                } else {
                    t.bound = lo - t.value;
                    t.at = (t.at + fine_total - step) % fine_total;
                    t.value = lo;
                }
            }
        }
        error = bound(&tracks[0]) + bound(&tracks[1]);
        if error <= settings.tolerance_m {
            break;
        }
    }
    if settings.max_levels == 0 {
        error = jump;
    }
    let phase = |tracks: &[Track]| {
        tracks
            .iter()
            .max_by(|a, b| a.value.total_cmp(&b.value))
            .map_or(0.0, |t| t.at as f64 / fine_positions as f64)
    };
    Ok(ConvergedPeakToPeak {
        peak_to_peak_m: peak(&tracks),
        sampled_peak_to_peak_m: sampled,
        error_bound_m: error,
        converged: error <= settings.tolerance_m,
        levels,
        extra_solves: extra,
        max_phase: phase(&tracks[0]),
        min_phase: phase(&tracks[1]),
    })
}

/// max over the maxima's tracks + max over the minima's (each holds ±e).
fn peak(tracks: &[Vec<Track>; 2]) -> f64 {
    let best = |t: &[Track]| t.iter().map(|t| t.value).fold(f64::NEG_INFINITY, f64::max);
    best(&tracks[0]) + best(&tracks[1])
}
