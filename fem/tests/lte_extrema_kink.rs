//! The refined loaded-TE extremes ([`fem::lte_extrema`]): a kink between positions is found
//! within the stated bound.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::lte_extrema::*;

/// A cycle with a kink peak between positions: e(φ) = 1 − 3|φ − 0.3137| (a tent, slopes ±3)
/// plus a smooth dip; 16 samples miss the peak, the refinement finds it within the bound
/// it states, and the bound holds against the exact peak-to-peak.
#[test]
fn a_kink_between_positions_is_found_within_the_stated_bound() {
    let e = |phi: f64| {
        let d = (phi - 0.3137).abs().min(1.0 - (phi - 0.3137).abs());
        1.0 - 3.0 * d - 0.2 * (2.0 * std::f64::consts::PI * (phi - 0.8)).cos()
    };
    // Exact extremes from a 1e6-point scan.
    let scan: Vec<f64> = (0..1_000_000).map(|i| e(i as f64 / 1e6)).collect();
    let exact = scan.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - scan.iter().copied().fold(f64::INFINITY, f64::min);
    let n = 16;
    let samples: Vec<f64> = (0..n).map(|m| e(m as f64 / n as f64)).collect();
    let settings = ExtremaSettings {
        tolerance_m: 1e-4,
        max_levels: 12,
    };
    let r = refine_peak_to_peak(&samples, n, &settings, &|p, idx| {
        Ok(idx.iter().map(|&i| e(i as f64 / p as f64)).collect())
    })
    .unwrap();
    eprintln!("{r:?}, exact {exact}");
    // The samples miss the tent's peak (0.0012 of a cycle from the nearest, slope 3) and the
    // V's trough: 6.9e-3 in all.
    assert!(
        exact - r.sampled_peak_to_peak_m > 5e-3,
        "16 samples miss the kink"
    );
    assert!(r.converged);
    assert!(r.peak_to_peak_m <= exact + 1e-12);
    assert!(exact - r.peak_to_peak_m <= settings.tolerance_m);
    assert!((r.max_phase - 0.3137).abs() < 1e-3);
    // A step: its plateaus are the extremes, found exactly.
    let step = |phi: f64| if phi < 0.4 { 0.0 } else { 1.0 };
    let s: Vec<f64> = (0..n).map(|m| step(m as f64 / n as f64)).collect();
    let r = refine_peak_to_peak(&s, n, &settings, &|p, idx| {
        Ok(idx.iter().map(|&i| step(i as f64 / p as f64)).collect())
    })
    .unwrap();
    assert_eq!(r.peak_to_peak_m, 1.0);
}
