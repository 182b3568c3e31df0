//! The amplitude spectrum of a uniformly sampled signal (λ(t) of a run), by FFT (rustfft).
//!
//! Window: Hann, w_i = ½(1 − cos(2π i/N)), applied after removing the mean. Amplitudes are
//! corrected for the window's coherent gain ½, so a sinusoid A sin(2π f t) on a bin shows
//! amplitude A:
//!
//! ```text
//! X_k = Σ_i w_i (s_i − s̄) e^{−2πi ik/N},   A_k = 2|X_k| / (N · ½),   f_k = k/(N Δt),  k = 0..N/2
//! ```
//!
//! The frequency resolution is Δf = 1/(N Δt); the mesh order of bin k is f_k / f_m.

use rustfft::{num_complex::Complex, FftPlanner};
use serde::{Deserialize, Serialize};

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Frequency of each bin, Hz.
    pub frequency_hz: Vec<f64>,
    /// Frequency over the mesh frequency f_m (mesh orders).
    pub mesh_order: Vec<f64>,
    /// Amplitude in the unit of the signal (m for λ).
    pub amplitude: Vec<f64>,
    /// Δf = 1/(N Δt), Hz.
    pub resolution_hz: f64,
    /// The window used.
    pub window: String,
}

/// The Hann-windowed amplitude spectrum of `signal` sampled every `dt_s` seconds; mesh orders
/// relative to `mesh_frequency_hz`. Empty if fewer than 2 samples.
pub fn amplitude_spectrum(signal: &[f64], dt_s: f64, mesh_frequency_hz: f64) -> Spectrum {
    let n = signal.len();
    if n < 2 {
        return Spectrum {
            window: "hann".into(),
            ..Spectrum::default()
        };
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex<f64>> = signal
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let w = 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / n as f64).cos());
            Complex::new(w * (s - mean), 0.0)
        })
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let df = 1.0 / (n as f64 * dt_s);
    let half = n / 2;
    let mut out = Spectrum {
        frequency_hz: Vec::with_capacity(half + 1),
        mesh_order: Vec::with_capacity(half + 1),
        amplitude: Vec::with_capacity(half + 1),
        resolution_hz: df,
        window: "hann".into(),
    };
    for (k, c) in buf.iter().enumerate().take(half + 1) {
        let f = k as f64 * df;
        out.frequency_hz.push(f);
        out.mesh_order.push(f / mesh_frequency_hz);
        out.amplitude.push(4.0 * c.norm() / n as f64);
    }
    out
}

impl Spectrum {
    /// The frequencies of the `count` largest local maxima (bins above both neighbours), Hz,
    /// refined by fitting a parabola through the peak bin's log amplitude and its neighbours
    /// (exact for a Gaussian, within a small fraction of Δf for the Hann window's main lobe).
    pub fn peak_frequencies_hz(&self, count: usize) -> Vec<f64> {
        let a = &self.amplitude;
        let mut peaks: Vec<(f64, f64)> = (1..a.len().saturating_sub(1))
            .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] > 0.0)
            .map(|k| {
                let (l, c, r) = (
                    a[k - 1].max(1e-300).ln(),
                    a[k].ln(),
                    a[k + 1].max(1e-300).ln(),
                );
                let den = l - 2.0 * c + r;
                let delta = if den != 0.0 { 0.5 * (l - r) / den } else { 0.0 };
                (
                    a[k],
                    self.frequency_hz[k] + delta.clamp(-0.5, 0.5) * self.resolution_hz,
                )
            })
            .collect();
        peaks.sort_by(|x, y| y.0.total_cmp(&x.0));
        peaks.into_iter().take(count).map(|p| p.1).collect()
    }
}
