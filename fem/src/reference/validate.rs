//! Comparing a computed mesh stiffness k_m(φ) with a published reference curve (a spur pair's
//! stiffness against ISO 6336-1 Method B is [`crate::reference::iso_comparison`]).
//!
//! # The reference file
//!
//! Read by `table::ReferenceCurve` (its module doc gives the format): a `# source:` line, a
//! `k_mesh_n_per_m` column over `mesh_phase`, `pinion_angle_rad` or `time_s`, one mesh cycle.
//!
//! # Alignment
//!
//! Phase origins differ between codes and papers, so the computed curve is shifted by the δ
//! that minimizes the RMS difference
//!
//! ```text
//! RMS(δ) = √( ∫₀¹ (k_c(φ + δ) − k_r(φ))² dφ )
//! ```
//!
//! searched over [`ALIGN_SAMPLES`] uniform shifts, then refined by Brent's method
//! ([`crate::minimum`]) on the bracketing interval. For a scaled copy k_c = s·k_r(φ − δ₀) the minimizer is δ₀ whatever
//! s is (the cross term is the only one that depends on δ), so the shift is found and the scale
//! reported as s = mean k_c / mean k_r.
//!
//! # Metrics
//!
//! For each curve, on [`ALIGN_SAMPLES`] uniform phases: mean, minimum, maximum, peak-to-peak,
//! and the double-contact duration, defined here as the share of the cycle where k exceeds the
//! midpoint between the single-contact level (the 10th percentile of k over the cycle) and the
//! double-contact level (the 90th percentile). Percentiles rather than min and max keep a
//! spike at a contact transition from moving the threshold; the definition assumes each zone
//! lasts more than 10 % of the cycle (true for 1.1 < ε_α < 1.9). Relative errors are
//! (computed − reference)/reference; the RMS difference is relative to the reference mean.

use crate::error::FemError;
use crate::minimum::brent_minimum;
use serde::{Deserialize, Serialize};
use table::PeriodicLinear;
pub use table::{ReferenceAxis, ReferenceCurve};

/// Samples per cycle for resampling, metrics and the shift search.
pub const ALIGN_SAMPLES: usize = 2048;

/// Summary values of one curve over a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveMetrics {
    /// Mean over the cycle, N/m.
    pub mean_n_per_m: f64,
    /// Minimum, N/m.
    pub min_n_per_m: f64,
    /// Maximum, N/m.
    pub max_n_per_m: f64,
    /// Maximum − minimum, N/m.
    pub peak_to_peak_n_per_m: f64,
    /// Share of the cycle above the midpoint of the 10th and 90th percentiles (module doc).
    pub double_contact_share: f64,
}

impl CurveMetrics {
    /// Metrics of uniformly sampled values over one cycle.
    pub fn of_samples(k: &[f64]) -> Self {
        let n = k.len() as f64;
        let mean = k.iter().sum::<f64>() / n;
        let mut sorted = k.to_vec();
        sorted.sort_by(f64::total_cmp);
        let pct = |q: f64| sorted[((q * (n - 1.0)).round() as usize).min(sorted.len() - 1)];
        let threshold = 0.5 * (pct(0.1) + pct(0.9));
        let above = k.iter().filter(|&&v| v > threshold).count() as f64 / n;
        let min = sorted[0];
        let max = sorted[sorted.len() - 1];
        Self {
            mean_n_per_m: mean,
            min_n_per_m: min,
            max_n_per_m: max,
            peak_to_peak_n_per_m: max - min,
            double_contact_share: above,
        }
    }
}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricComparison {
    /// Name (`mean_n_per_m`, …).
    pub name: String,
    /// Computed value.
    pub computed: f64,
    /// Reference value.
    pub reference: f64,
    /// (computed − reference)/reference.
    pub relative_error: f64,
    /// |relative error| ≤ tolerance.
    pub pass: bool,
}

impl MetricComparison {
    /// `computed` against `reference`, passing when |(computed − reference)/reference| ≤
    /// `tolerance` (a fraction).
    pub fn of(name: &str, computed: f64, reference: f64, tolerance: f64) -> Self {
        let rel = (computed - reference) / reference;
        Self {
            name: name.to_string(),
            computed,
            reference,
            relative_error: rel,
            pass: rel.abs() <= tolerance,
        }
    }
}

/// The result of comparing a computed curve with a reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// Reference file.
    pub reference_file: String,
    /// Its `# source:` citation.
    pub reference_source: String,
    /// Shift δ: the computed curve at φ + δ is compared with the reference at φ, in [0, 1).
    pub phase_shift: f64,
    /// mean computed / mean reference.
    pub scale: f64,
    /// Metrics of the computed curve.
    pub computed: CurveMetrics,
    /// Metrics of the reference curve.
    pub reference: CurveMetrics,
    /// RMS of the aligned difference, N/m.
    pub rms_difference_n_per_m: f64,
    /// Every compared quantity: mean, min, max, peak-to-peak, double-contact share, and the
    /// RMS difference (its relative error is RMS/mean reference).
    pub metrics: Vec<MetricComparison>,
    /// Tolerance on every relative error, %.
    pub tolerance_pct: f64,
    /// All metrics pass.
    pub pass: bool,
    /// The aligned curves on the uniform grid: (reference phase, reference k, computed k at
    /// phase + shift).
    pub aligned: Vec<(f64, f64, f64)>,
}

impl Comparison {
    /// The aligned curves as CSV (`mesh_phase,k_reference_n_per_m,k_computed_n_per_m`) with
    /// `# key: value` lines naming the reference, its source and the shift.
    pub fn aligned_csv(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!("# reference: {}\n", self.reference_file));
        s.push_str(&format!("# source: {}\n", self.reference_source));
        s.push_str(&format!("# phase_shift: {:.9}\n", self.phase_shift));
        s.push_str("mesh_phase,k_reference_n_per_m,k_computed_n_per_m\n");
        for (p, r, c) in &self.aligned {
            s.push_str(&format!("{p:.9},{r:.9e},{c:.9e}\n"));
        }
        s
    }
}

/// Compares a computed curve (phases in [0, 1), increasing; k > 0) with a reference.
///
/// # Errors
/// [`FemError::InvalidInput`] for a computed curve with fewer than 2 points, non-finite
/// or non-positive values, phases not increasing in [0, 1), or a negative tolerance.
pub fn compare(
    computed_phase: &[f64],
    computed_k_n_per_m: &[f64],
    reference: &ReferenceCurve,
    tolerance_pct: f64,
) -> Result<Comparison, FemError> {
    if !(tolerance_pct.is_finite() && tolerance_pct >= 0.0) {
        return Err(FemError::InvalidInput {
            key: "tolerance_pct",
            value: tolerance_pct,
            valid: ">= 0",
        });
    }
    let n = computed_phase.len();
    if n < 2 || computed_k_n_per_m.len() != n {
        return Err(FemError::InvalidInput {
            key: "computed curve points",
            value: n as f64,
            valid: ">= 2, as many stiffness values as phases",
        });
    }
    for i in 0..n {
        let (p, k) = (computed_phase[i], computed_k_n_per_m[i]);
        if !(p.is_finite() && (0.0..1.0).contains(&p) && (i == 0 || p > computed_phase[i - 1])) {
            return Err(FemError::InvalidInput {
                key: "computed mesh_phase",
                value: p,
                valid: "in [0, 1), strictly increasing",
            });
        }
        if !(k.is_finite() && k > 0.0) {
            return Err(FemError::InvalidInput {
                key: "computed k_mesh_n_per_m",
                value: k,
                valid: "finite, > 0",
            });
        }
    }
    let rp = &reference.mesh_phase;
    let nr = rp.len();
    let reference_ok = nr >= 2
        && reference.k_mesh_n_per_m.len() == nr
        && (0..nr).all(|i| {
            rp[i].is_finite() && (0.0..1.0).contains(&rp[i]) && (i == 0 || rp[i] > rp[i - 1])
        });
    if !reference_ok {
        return Err(FemError::InvalidInput {
            key: "reference mesh_phase",
            value: nr as f64,
            valid: ">= 2 phases in [0, 1), strictly increasing, one stiffness each",
        });
    }
    // Both curves as the dynamics reads a table: periodic piecewise-linear in the phase.
    let reference_k = PeriodicLinear::new(rp, &reference.k_mesh_n_per_m);
    let computed_k = PeriodicLinear::new(computed_phase, computed_k_n_per_m);
    let m = ALIGN_SAMPLES;
    let grid: Vec<f64> = (0..m).map(|i| i as f64 / m as f64).collect();
    let r: Vec<f64> = grid.iter().map(|&p| reference_k.value(p)).collect();
    let c: Vec<f64> = grid.iter().map(|&p| computed_k.value(p)).collect();
    // Discrete search: shift by j samples.
    let sq = |j: usize| -> f64 { (0..m).map(|i| (c[(i + j) % m] - r[i]).powi(2)).sum::<f64>() };
    let mut best = (0usize, f64::INFINITY);
    for j in 0..m {
        let e = sq(j);
        if e < best.1 {
            best = (j, e);
        }
    }
    // Continuous refinement by Brent's method (crate::minimum) on [j−1, j+1] samples, with the
    // interpolant, to 1e-8 of that bracket.
    let mut cost = |delta: f64| -> Result<f64, FemError> {
        Ok(grid
            .iter()
            .zip(&r)
            .map(|(&p, &rv)| (computed_k.value(p + delta) - rv).powi(2))
            .sum::<f64>())
    };
    let h = 1.0 / m as f64;
    let x0 = best.0 as f64 * h;
    let (a, b) = (x0 - h, x0 + h);
    let start = (x0, cost(x0)?);
    let refined = brent_minimum(&mut cost, a, b, start, 1e-8 * (b - a))?;
    let mut shift = refined.x;
    if refined.value > best.1 {
        shift = best.0 as f64 * h;
    }
    let shift = shift.rem_euclid(1.0);
    let aligned_c: Vec<f64> = grid.iter().map(|&p| computed_k.value(p + shift)).collect();
    let rms = (aligned_c
        .iter()
        .zip(&r)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        / m as f64)
        .sqrt();
    let cm = CurveMetrics::of_samples(&aligned_c);
    let rm = CurveMetrics::of_samples(&r);
    let tol = tolerance_pct / 100.0;
    let item = |name: &str, computed: f64, reference: f64| {
        MetricComparison::of(name, computed, reference, tol)
    };
    let mut metrics = vec![
        item("mean_n_per_m", cm.mean_n_per_m, rm.mean_n_per_m),
        item("min_n_per_m", cm.min_n_per_m, rm.min_n_per_m),
        item("max_n_per_m", cm.max_n_per_m, rm.max_n_per_m),
        item(
            "peak_to_peak_n_per_m",
            cm.peak_to_peak_n_per_m,
            rm.peak_to_peak_n_per_m,
        ),
        item(
            "double_contact_share",
            cm.double_contact_share,
            rm.double_contact_share,
        ),
    ];
    let rms_rel = rms / rm.mean_n_per_m;
    metrics.push(MetricComparison {
        name: "rms_difference_n_per_m".into(),
        computed: rms,
        reference: 0.0,
        relative_error: rms_rel,
        pass: rms_rel <= tol,
    });
    let pass = metrics.iter().all(|x| x.pass);
    Ok(Comparison {
        reference_file: reference.file.clone(),
        reference_source: reference.source.clone(),
        phase_shift: shift,
        scale: cm.mean_n_per_m / rm.mean_n_per_m,
        computed: cm,
        reference: rm,
        rms_difference_n_per_m: rms,
        metrics,
        tolerance_pct,
        pass,
        aligned: grid
            .iter()
            .zip(r.iter().zip(&aligned_c))
            .map(|(&p, (&rv, &cv))| (p, rv, cv))
            .collect(),
    })
}
