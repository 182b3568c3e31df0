//! What a periodic orbit does to the mesh: the range and rms of λ, the share of time with the
//! teeth apart or in back-side contact, and the dynamic factor, from uniform samples of one
//! period of the orbit ([`PoincareMap::sample`](crate::PoincareMap::sample)).
//!
//! ```text
//! contact-loss fraction = #{|λ| ≤ b} / N,   back-contact fraction = #{λ < −b} / N
//! dynamic factor        = max F / F_s,      F_s = T_p/(R_p cos γ)
//! ```
//!
//! With N uniform samples the fractions are exact to 1/N for an orbit with finitely many
//! crossings, and λ_min, λ_max to O((2π/N)²) of the amplitude (the extremum between samples).

use serde::{Deserialize, Serialize};

use crate::model::Model;
use crate::variational::OrbitSample;

/// Statistics of one period of an orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitStatistics {
    /// Smallest λ over the samples, m.
    pub lambda_min_m: f64,
    /// Largest λ over the samples, m.
    pub lambda_max_m: f64,
    /// Root mean square of λ, m.
    pub lambda_rms_m: f64,
    /// Share of samples with |λ| ≤ b (teeth apart).
    pub contact_loss_fraction: f64,
    /// Share of samples with λ < −b (back-side contact).
    pub back_contact_fraction: f64,
    /// Largest mesh force, N.
    pub max_mesh_force_n: f64,
    /// Largest mesh force over the static mesh force; `None` if T_p = 0.
    pub dynamic_factor: Option<f64>,
}

/// The statistics of `samples` (uniform in time over whole periods). `None` for no samples.
pub fn orbit_statistics(model: &Model, samples: &[OrbitSample]) -> Option<OrbitStatistics> {
    if samples.is_empty() {
        return None;
    }
    let b = model.half_backlash_m;
    let n = samples.len() as f64;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut sum2 = 0.0;
    let mut loss = 0usize;
    let mut back = 0usize;
    let mut max_f = f64::NEG_INFINITY;
    for s in samples {
        lo = lo.min(s.lambda_m);
        hi = hi.max(s.lambda_m);
        sum2 += s.lambda_m * s.lambda_m;
        if s.lambda_m.abs() <= b {
            loss += 1;
        }
        if s.lambda_m < -b {
            back += 1;
        }
        max_f = max_f.max(s.mesh_force_n);
    }
    let fs = model.static_mesh_force_n();
    Some(OrbitStatistics {
        lambda_min_m: lo,
        lambda_max_m: hi,
        lambda_rms_m: (sum2 / n).sqrt(),
        contact_loss_fraction: loss as f64 / n,
        back_contact_fraction: back as f64 / n,
        max_mesh_force_n: max_f,
        dynamic_factor: (fs != 0.0).then(|| max_f / fs),
    })
}
