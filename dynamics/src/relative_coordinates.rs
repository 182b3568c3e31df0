//! The relative (vibration) coordinates of the model: the 12 states with the rigid rotation of
//! both gears together removed, the space in which periodic orbits and their Floquet
//! multipliers are computed.
//!
//! The rigid rotation r = (0, 0, 1, 0, 0, 1) (both gears turning by the same arc) is a null
//! direction of the flow: g·r = 0, K r = C r = 0 and pᵀr = T_p/R_p − T_g/R_g = 0, so
//!
//! ```text
//! ρ = rᵀM q / rᵀM r  obeys  ρ'' = 0,
//! ```
//!
//! and the rest of the motion does not depend on ρ. A 12-state monodromy matrix therefore has
//! a double multiplier 1 on a Jordan block (ρ drifts with ρ'), whose eigenvalues are
//! ill-conditioned (errors ~ √ε) and which no Newton step may correct. This module drops it:
//!
//! ```text
//! u = (y_p, z_p, y_g, z_g, δ, y_p', z_p', y_g', z_g', δ'),   δ = w_p − w_g      (reduce)
//! w_p = δ·m_g/(m_p + m_g),  w_g = −δ·m_p/(m_p + m_g)   (m_p, m_g the rotational masses;
//!                                                       the M-weighted rotation ρ = 0)  (embed)
//! ```
//!
//! so reduce ∘ embed = I₁₀, and the Poincaré map and its Jacobian are taken in u. A run from
//! rest has ρ = ρ' = 0 for all time, so an embedded orbit is exactly the orbit of such a run.
//!
//! Norms in u weigh velocities by 1/ω_m (ω_m = 2π f_m), as the Lyapunov estimate does:
//! ‖u‖² = Σ positions² + Σ (velocities/ω_m)², in m.

use nalgebra::{SMatrix, SVector};

use crate::model::{Model, State, NDOF, NSTATE};

/// Number of relative coordinates (5 positions and 5 velocities).
pub const NREL: usize = 10;

/// A state in relative coordinates: (y_p, z_p, y_g, z_g, δ) in m, then their rates in m/s.
pub type RelState = SVector<f64, NREL>;

/// A 10×10 matrix on relative coordinates (a monodromy matrix).
pub type RelMatrix = SMatrix<f64, NREL, NREL>;

/// Names of the 10 relative coordinates, in order.
pub const REL_NAMES: [&str; NREL] = [
    "y_p_m",
    "z_p_m",
    "y_g_m",
    "z_g_m",
    "w_p_minus_w_g_m",
    "v_y_p_m_per_s",
    "v_z_p_m_per_s",
    "v_y_g_m_per_s",
    "v_z_g_m_per_s",
    "v_w_p_minus_w_g_m_per_s",
];

/// The reduction to relative coordinates of one model (its rotational masses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeCoordinates {
    /// m_g/(m_p + m_g): w_p = share_pinion·δ.
    share_pinion: f64,
    /// m_p/(m_p + m_g): w_g = −share_gear·δ.
    share_gear: f64,
    /// 1/ω_m, s: the velocity weight of the norm.
    inv_omega_s: f64,
}

/// The translational coordinates kept as they are: (index in u, index in the 12-state x).
const KEPT: [(usize, usize); 4] = [(0, 0), (1, 1), (2, 3), (3, 4)];

impl RelativeCoordinates {
    /// The reduction of `model`.
    pub fn new(model: &Model) -> Self {
        let (m3, m6) = (model.mass_kg[2], model.mass_kg[5]);
        Self {
            share_pinion: m6 / (m3 + m6),
            share_gear: m3 / (m3 + m6),
            inv_omega_s: 1.0 / (std::f64::consts::TAU * model.mesh_frequency_hz),
        }
    }

    /// u from x (the rigid rotation is dropped).
    pub fn reduce(&self, x: &State) -> RelState {
        let mut u = RelState::zeros();
        for off in [0, 1] {
            let (ou, ox) = (off * 5, off * NDOF);
            for (iu, ix) in KEPT {
                u[ou + iu] = x[ox + ix];
            }
            u[ou + 4] = x[ox + 2] - x[ox + 5];
        }
        u
    }

    /// x from u, with the rigid rotation ρ = ρ' = 0.
    pub fn embed(&self, u: &RelState) -> State {
        let mut x = [0.0; NSTATE];
        for off in [0, 1] {
            let (ou, ox) = (off * 5, off * NDOF);
            for (iu, ix) in KEPT {
                x[ox + ix] = u[ou + iu];
            }
            x[ox + 2] = self.share_pinion * u[ou + 4];
            x[ox + 5] = -self.share_gear * u[ou + 4];
        }
        x
    }

    /// The weight of coordinate i in the norm: 1 for positions, 1/ω_m for velocities.
    pub fn weight(&self, i: usize) -> f64 {
        if i < 5 {
            1.0
        } else {
            self.inv_omega_s
        }
    }

    /// ‖u‖ with velocities weighted by 1/ω_m, m.
    pub fn norm_m(&self, u: &RelState) -> f64 {
        (0..NREL)
            .map(|i| (u[i] * self.weight(i)).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// D A D⁻¹ with D = diag(weights): a matrix on u in the weighted coordinates, whose
    /// entries are comparable (its eigenvalues are A's).
    pub fn weighted(&self, a: &RelMatrix) -> RelMatrix {
        RelMatrix::from_fn(|i, j| a[(i, j)] * self.weight(i) / self.weight(j))
    }
}
