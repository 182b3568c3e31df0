//! The amplitude spectrum (dynamics::spectrum): a sinusoid on a bin has its amplitude, mesh
//! order and frequency.

use approx::assert_relative_eq;
use dynamics::amplitude_spectrum;

#[test]
fn sinusoid_on_a_bin_has_its_amplitude_and_frequency() {
    let n = 4096;
    let dt = 1e-4;
    let f = 64.0 / (n as f64 * dt); // exactly bin 64
    let s: Vec<f64> = (0..n)
        .map(|i| 3.0 + 2.5e-6 * (std::f64::consts::TAU * f * i as f64 * dt).sin())
        .collect();
    let sp = amplitude_spectrum(&s, dt, 2.0 * f);
    // Hann coherent gain corrected: the bin holds the amplitude to rounding.
    assert_relative_eq!(sp.amplitude[64], 2.5e-6, max_relative = 1e-9);
    assert_relative_eq!(sp.mesh_order[64], 0.5, max_relative = 1e-12);
    assert_relative_eq!(sp.peak_frequencies_hz(1)[0], f, max_relative = 1e-9);
}
