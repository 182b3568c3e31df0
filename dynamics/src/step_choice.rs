//! How many RK4 steps per mesh period a run needs: classical RK4 is stable for a linear mode
//! of frequency ω only when |h ω| lies inside its stability region, whose boundary crosses the
//! imaginary axis at 2√2 ≈ 2.83 and the negative real axis at ≈ 2.785 (Hairer–Wanner II,
//! IV.2, Fig. 2.1). With the stiffest mesh (k_m at its maximum, drive contact) the highest
//! natural frequency ω_max of M⁻¹K bounds every mode; a step at the stability limit is
//! stable but not accurate, so the step is held to half of it:
//!
//! ```text
//! ω_max² = largest eigenvalue of M^{-1/2} (K_s + k_max g gᵀ) M^{-1/2}
//! h ≤ h_max = 0.5 · 2.78 / ω_max,   S_min = ⌈T_m / h_max⌉
//! ```
//!
//! At h ω = 1.39 RK4's amplification factor of an undamped mode is 0.961 per step (numerical
//! damping 3.9 %, phase error 1.3 %, of the highest mode only): the run is stable and its
//! accuracy is then checked by
//! step halving ([`crate::regime`]).

use nalgebra::{DMatrix, SymmetricEigen};

use crate::model::{Model, NDOF};

/// RK4's stability limit |h ω| on the imaginary/negative real axis (the smaller of 2.83, 2.785).
pub const RK4_STABILITY_LIMIT: f64 = 2.78;

/// The share of the stability limit a step may use.
pub const STABILITY_MARGIN: f64 = 0.5;

/// ω_max, rad/s: the highest natural frequency of the model with the mesh at its stiffest.
pub fn highest_natural_frequency_rad_per_s(model: &Model) -> f64 {
    let (_, k_max) = model.k_mesh.min_max();
    let g = &model.mesh_direction;
    let m = &model.mass_kg;
    let ks = DMatrix::from_fn(NDOF, NDOF, |i, j| {
        let mut k = k_max * g[i] * g[j];
        if i == j {
            k += model.support_stiffness_n_per_m[i];
        }
        k / (m[i] * m[j]).sqrt()
    });
    let eig = SymmetricEigen::new(ks);
    eig.eigenvalues
        .iter()
        .fold(0.0f64, |a, &w2| a.max(w2))
        .sqrt()
}

/// h_max = STABILITY_MARGIN · RK4_STABILITY_LIMIT / ω_max, s.
pub fn rk4_step_limit_s(model: &Model) -> f64 {
    STABILITY_MARGIN * RK4_STABILITY_LIMIT / highest_natural_frequency_rad_per_s(model)
}

/// S_min = ⌈T_m / h_max⌉: the fewest RK4 steps per mesh period this model may run with.
pub fn rk4_min_steps_per_period(model: &Model) -> usize {
    (model.mesh_period_s() / rk4_step_limit_s(model))
        .ceil()
        .max(4.0) as usize
}
