//! The loaded-TE summary's measures ([`fem::loaded_te`]): the harmonic amplitude and the
//! peak-to-peak of a sampled cosine.

use std::f64::consts::PI;

use fem::loaded_te::*;

/// The DFT amplitude of a sampled cosine of harmonic 2 and amplitude 3 is 3 at h = 2 and 0 at
/// h = 1, 3, and its samples' peak-to-peak is 6·cos 0.3 (exact for equally spaced samples of whole periods, to rounding).
#[test]
fn harmonic_amplitude_of_a_sampled_cosine() {
    let n = 16;
    let e: Vec<f64> = (0..n)
        .map(|m| 5.0 + 3.0 * (2.0 * PI * 2.0 * m as f64 / n as f64 + 0.3).cos())
        .collect();
    assert!((harmonic_amplitude(&e, 2) - 3.0).abs() < 1e-13);
    assert!(harmonic_amplitude(&e, 1).abs() < 1e-13);
    assert!(harmonic_amplitude(&e, 3).abs() < 1e-13);
    // The samples' extremes are at phases 0.3 and π + 0.3 (m = 0 and m = 8).
    assert!((peak_to_peak(&e) - 6.0 * 0.3f64.cos()).abs() < 1e-13);
}
