//! The 0–1 test for chaos of Gottwald & Melbourne, correlation form: a scalar series φ(j),
//! j = 1..N, drives a planar random walk whose mean square displacement grows linearly in n
//! for chaotic data and stays bounded for regular (periodic or quasi-periodic) data.
//!
//! ```text
//! p_c(n) = Σ_{j=1}^{n} φ(j) cos(j c),   q_c(n) = Σ_{j=1}^{n} φ(j) sin(j c)
//! M_c(n) = 1/(N − n) Σ_{j=1}^{N−n} [p_c(j+n) − p_c(j)]² + [q_c(j+n) − q_c(j)]²,   n ≤ n_cut = N/10
//! D_c(n) = M_c(n) − (Eφ)² (1 − cos n c)/(1 − cos c)        (the oscillating term removed)
//! K_c    = corr(ξ, Δ),  ξ = (1, 2, …, n_cut),  Δ = (D_c(1), …, D_c(n_cut))
//! K      = median of K_c over c ∈ (π/5, 4π/5)
//! ```
//!
//! K ≈ 0 for regular motion, K ≈ 1 for chaos. The frequencies c are 100 values of a fixed
//! low-discrepancy (golden-ratio) sequence in (π/5, 4π/5), so the test is deterministic; the
//! median discards the few c near a resonance with a frequency of the data, where a regular
//! series also gives a growing M_c.
//!
//! References: G. A. Gottwald, I. Melbourne, "A new test for chaos in deterministic systems",
//! Proc. R. Soc. Lond. A 460 (2004) 603–611; "On the implementation of the 0–1 test for chaos",
//! SIAM J. Appl. Dyn. Syst. 8 (2009) 129–145 (the modified mean square displacement D_c, the
//! correlation method and the range of c used here).

use crate::error::{DynamicsError, Result};

/// Number of frequencies c whose K_c are combined by the median (Gottwald & Melbourne 2009
/// use 100).
pub const FREQUENCIES: usize = 100;

/// Shortest series accepted: n_cut = N/10 must leave at least 10 lags for the correlation.
pub const MIN_SAMPLES: usize = 100;

/// The 0–1 test value K of the series `phi` (any unit; K is dimensionless, in about [−1, 1]).
///
/// Returns `Ok(None)` for a series without fluctuation (every sample equal to the first
/// within 1e-12 of its magnitude): such a series is trivially regular and the correlation is
/// undefined.
///
/// # Errors
/// [`DynamicsError::Setting`] if the series is shorter than [`MIN_SAMPLES`] or holds a
/// non-finite value.
pub fn zero_one_test(phi: &[f64]) -> Result<Option<f64>> {
    let n_total = phi.len();
    if n_total < MIN_SAMPLES {
        return Err(DynamicsError::Setting {
            name: "zero_one_test samples",
            value: n_total.to_string(),
            valid: format!("at least {MIN_SAMPLES} samples"),
        });
    }
    if let Some(i) = phi.iter().position(|v| !v.is_finite()) {
        return Err(DynamicsError::Setting {
            name: "zero_one_test sample",
            value: format!("{} at index {i}", phi[i]),
            valid: "finite numbers".into(),
        });
    }
    let mean = phi.iter().sum::<f64>() / n_total as f64;
    let scale = phi.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let spread = phi.iter().fold(0.0f64, |a, v| a.max((v - mean).abs()));
    if spread <= 1e-12 * scale || spread == 0.0 {
        return Ok(None);
    }
    let n_cut = n_total / 10;
    let lo = std::f64::consts::PI / 5.0;
    let hi = 4.0 * std::f64::consts::PI / 5.0;
    // Golden-ratio sequence: well spread over (lo, hi) for any count, no random generator.
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    let mut ks: Vec<f64> = (0..FREQUENCIES)
        .map(|i| {
            let u = (0.5 + i as f64 * golden).fract();
            correlation_k(phi, mean, lo + u * (hi - lo), n_cut)
        })
        .filter(|k| k.is_finite())
        .collect();
    if ks.is_empty() {
        return Ok(None);
    }
    ks.sort_by(f64::total_cmp);
    let m = ks.len();
    let median = if m % 2 == 1 {
        ks[m / 2]
    } else {
        0.5 * (ks[m / 2 - 1] + ks[m / 2])
    };
    Ok(Some(median))
}

/// K_c of one frequency c: the correlation of n with D_c(n), n = 1..n_cut.
fn correlation_k(phi: &[f64], mean: f64, c: f64, n_cut: usize) -> f64 {
    let n_total = phi.len();
    let mut p = Vec::with_capacity(n_total + 1);
    let mut q = Vec::with_capacity(n_total + 1);
    let (mut ps, mut qs) = (0.0, 0.0);
    p.push(0.0);
    q.push(0.0);
    for (j, v) in phi.iter().enumerate() {
        let a = (j + 1) as f64 * c;
        ps += v * a.cos();
        qs += v * a.sin();
        p.push(ps);
        q.push(qs);
    }
    let d: Vec<f64> = (1..=n_cut)
        .map(|n| {
            let m = (1..=n_total - n)
                .map(|j| (p[j + n] - p[j]).powi(2) + (q[j + n] - q[j]).powi(2))
                .sum::<f64>()
                / (n_total - n) as f64;
            m - mean * mean * (1.0 - (n as f64 * c).cos()) / (1.0 - c.cos())
        })
        .collect();
    let xi: Vec<f64> = (1..=n_cut).map(|n| n as f64).collect();
    pearson(&xi, &d)
}

/// Pearson's correlation coefficient (NaN if either series is constant).
fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    sxy / (sxx * syy).sqrt()
}
