//! The 6-DOF translational–torsional–axial face-gear model of `docs/dynamics-model.md`: pure
//! data built from [`DynamicsParams`] and a [`StiffnessTable`], and its right-hand side.
//!
//! ```text
//! q = (y_p, z_p, w_p, y_g, z_g, w_g),  v = q',  w_i = R_i θ_i
//! λ  = g·q − e(t),   g = (−cos γ, −sin γ, +cos γ, +cos γ, +sin γ, −cos γ)
//! λ' = g·v − e'(t)
//! f(λ) = λ − b (λ > b),  0 (|λ| ≤ b),  λ + b (λ < −b);   f' = λ' if |λ| > b else 0
//! F  = k_m(t)·f(λ) + c_m·f'
//! M q'' + C q' + K q = p − F·g
//! M = diag(m_p, m_p, I_p/R_p², m_g, m_g, I_g/R_g²),  K = diag(k_py, k_pz, 0, k_gy, k_gz, 0)
//! C = diag(c_py, c_pz, 0, c_gy, c_gz, 0),  c_ij = 2 ζ_s √(k_ij m_i)
//! c_m = 2 ζ_m √(k_mean m_e),  m_e = 1/(R_p²/I_p + R_g²/I_g)
//! p = (0, 0, T_p/R_p, 0, 0, −T_g/R_g),  T_g = T_p R_g/R_p
//! ```
//!
//! Each generalized mesh force is −F·∂λ/∂q_j (Kahraman & Singh 1990 for the spur-pair analogue).
//!
//! # The excitation's period
//!
//! k_m and e are periodic in the mesh phase φ = f_m·t with the table's period C (its metadata
//! `cycles`: 1, or N₁ for a table over one pinion revolution with manufacturing errors), so the
//! model is periodic in time with T = C·T_m ([`Model::period_s`]). Every "period" of a run
//! (transient and recorded periods, the Poincaré section, the Floquet and shooting maps) is
//! that T: once per mesh period for a one-cycle table, once per pinion revolution for a table
//! with errors. `steps_per_period` stays per mesh period (the step resolves the mesh).

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::params::DynamicsParams;
use table::PeriodicLinear;
use table::StiffnessTable;

/// Number of generalized coordinates.
pub const NDOF: usize = 6;
/// Number of states (q, v).
pub const NSTATE: usize = 12;

/// The state x = (q, v): positions in m (w = R θ), velocities in m/s.
pub type State = [f64; NSTATE];

/// Names of the 12 states, in order, as they appear in output files.
pub const STATE_NAMES: [&str; NSTATE] = [
    "y_p_m",
    "z_p_m",
    "w_p_m",
    "y_g_m",
    "z_g_m",
    "w_g_m",
    "v_y_p_m_per_s",
    "v_z_p_m_per_s",
    "v_w_p_m_per_s",
    "v_y_g_m_per_s",
    "v_z_g_m_per_s",
    "v_w_g_m_per_s",
];

/// Which branch of the backlash function the mesh is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactMode {
    /// λ > b: drive-side contact, F = k_m (λ − b) + c_m λ'.
    Drive,
    /// |λ| ≤ b: the teeth are apart, F = 0.
    Free,
    /// λ < −b: back-side contact, F = k_m (λ + b) + c_m λ'.
    Back,
}

/// The mesh excitation at one instant: stiffness, transmission error and its rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excitation {
    /// k_m(t), N/m.
    pub k_mesh_n_per_m: f64,
    /// e(t), m.
    pub te_m: f64,
    /// e'(t), m/s.
    pub te_rate_m_per_s: f64,
}

/// The face-gear dynamics model (pure data; integrator settings live apart).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Model {
    /// The parameters it was built from.
    pub params: DynamicsParams,
    /// Generalized masses diag(M), kg.
    pub mass_kg: [f64; NDOF],
    /// 1 / diag(M), 1/kg.
    pub inv_mass_per_kg: [f64; NDOF],
    /// Support stiffnesses diag(K), N/m (0 for the rotations).
    pub support_stiffness_n_per_m: [f64; NDOF],
    /// Support damping diag(C), N·s/m (0 for the rotations).
    pub support_damping_n_s_per_m: [f64; NDOF],
    /// g = ∂λ/∂q, dimensionless.
    pub mesh_direction: [f64; NDOF],
    /// Applied generalized forces p, N.
    pub applied_force_n: [f64; NDOF],
    /// b, m.
    pub half_backlash_m: f64,
    /// c_m, N·s/m.
    pub mesh_damping_n_s_per_m: f64,
    /// k_mean, the mean of the k_m interpolant over one period, N/m.
    pub k_mean_n_per_m: f64,
    /// m_e, the equivalent torsional mass of the mesh, kg.
    pub equivalent_mass_kg: f64,
    /// f_m, Hz.
    pub mesh_frequency_hz: f64,
    /// k_m(φ), N/m.
    pub k_mesh: PeriodicLinear,
    /// e(φ) from the table, m (None: zero).
    pub static_te: Option<PeriodicLinear>,
    /// e_a, m.
    pub static_te_amplitude_m: f64,
    /// The mesh cycles C of the table's period (1: one mesh cycle).
    #[serde(default = "one_cycle")]
    pub cycles: usize,
}

fn one_cycle() -> usize {
    1
}

impl Model {
    /// Builds the model; the table is validated again (its fields are public).
    ///
    /// # Errors
    /// The table's validation errors, named by `table_source`.
    pub fn new(
        params: &DynamicsParams,
        table: &StiffnessTable,
        table_source: &str,
    ) -> Result<Self> {
        table.validate(table_source)?;
        let cycles = table.cycles()?;
        let p = params;
        let (s, c) = p.mesh_angle_rad.sin_cos();
        let mass_kg = [
            p.pinion_mass_kg,
            p.pinion_mass_kg,
            p.pinion_inertia_kg_m2 / p.pinion_pitch_radius_m.powi(2),
            p.gear_mass_kg,
            p.gear_mass_kg,
            p.gear_inertia_kg_m2 / p.gear_mean_contact_radius_m.powi(2),
        ];
        let support_stiffness_n_per_m = [
            p.pinion_support_stiffness_y_n_per_m,
            p.pinion_support_stiffness_z_n_per_m,
            0.0,
            p.gear_support_stiffness_y_n_per_m,
            p.gear_support_stiffness_z_n_per_m,
            0.0,
        ];
        let mut support_damping_n_s_per_m = [0.0; NDOF];
        for j in 0..NDOF {
            support_damping_n_s_per_m[j] =
                2.0 * p.support_damping_ratio * (support_stiffness_n_per_m[j] * mass_kg[j]).sqrt();
        }
        let k_mesh = table.k_mesh_interpolant();
        let k_mean = k_mesh.mean();
        let m_e = 1.0
            / (p.pinion_pitch_radius_m.powi(2) / p.pinion_inertia_kg_m2
                + p.gear_mean_contact_radius_m.powi(2) / p.gear_inertia_kg_m2);
        let force = p.pinion_torque_n_m / p.pinion_pitch_radius_m;
        Ok(Self {
            params: p.clone(),
            mass_kg,
            inv_mass_per_kg: mass_kg.map(|m| 1.0 / m),
            support_stiffness_n_per_m,
            support_damping_n_s_per_m,
            mesh_direction: [-c, -s, c, c, s, -c],
            applied_force_n: [0.0, 0.0, force, 0.0, 0.0, -force],
            half_backlash_m: p.half_backlash_m,
            mesh_damping_n_s_per_m: 2.0 * p.mesh_damping_ratio * (k_mean * m_e).sqrt(),
            k_mean_n_per_m: k_mean,
            equivalent_mass_kg: m_e,
            mesh_frequency_hz: p.mesh_frequency_hz(),
            k_mesh,
            static_te: table.static_te_interpolant(),
            static_te_amplitude_m: p.static_te_amplitude_m,
            cycles,
        })
    }

    /// The mesh period T_m = 1/f_m, s.
    pub fn mesh_period_s(&self) -> f64 {
        1.0 / self.mesh_frequency_hz
    }

    /// The excitation's period T = C·T_m, s (module doc): the period of every run, section and
    /// map; T_m for a one-cycle table, one pinion revolution for a table over N₁ cycles.
    pub fn period_s(&self) -> f64 {
        self.cycles as f64 / self.mesh_frequency_hz
    }

    /// The excitation at mesh phase φ (k_m, e, e' with e' = f_m·de/dφ).
    #[inline]
    pub fn excitation_at_phase(&self, phase: f64) -> Excitation {
        // The table's columns share their phases: one segment search serves both.
        let seg = self.k_mesh.segment(phase);
        let k = self.k_mesh.value_in(&seg);
        let (mut e, mut de_dphi) = match &self.static_te {
            Some(te) => te.value_and_slope_near(&seg, phase),
            None => (0.0, 0.0),
        };
        if self.static_te_amplitude_m != 0.0 {
            let (s, c) = (std::f64::consts::TAU * phase).sin_cos();
            e += self.static_te_amplitude_m * s;
            de_dphi += self.static_te_amplitude_m * std::f64::consts::TAU * c;
        }
        Excitation {
            k_mesh_n_per_m: k,
            te_m: e,
            te_rate_m_per_s: de_dphi * self.mesh_frequency_hz,
        }
    }

    /// The excitation at time t (φ = frac(f_m t)).
    #[inline]
    pub fn excitation_at(&self, t_s: f64) -> Excitation {
        self.excitation_at_phase(t_s * self.mesh_frequency_hz)
    }

    /// λ and λ' of a state under excitation `ex`.
    #[inline(always)]
    pub fn mesh_deflection(&self, x: &State, ex: &Excitation) -> (f64, f64) {
        let g = &self.mesh_direction;
        let mut lam = -ex.te_m;
        let mut dlam = -ex.te_rate_m_per_s;
        for j in 0..NDOF {
            lam += g[j] * x[j];
            dlam += g[j] * x[NDOF + j];
        }
        (lam, dlam)
    }

    /// The contact mode of deflection λ.
    #[inline(always)]
    pub fn mode_of(&self, lambda_m: f64) -> ContactMode {
        if lambda_m > self.half_backlash_m {
            ContactMode::Drive
        } else if lambda_m < -self.half_backlash_m {
            ContactMode::Back
        } else {
            ContactMode::Free
        }
    }

    /// The mesh force F on a given branch, N.
    #[inline(always)]
    pub fn mesh_force_in_mode(&self, mode: ContactMode, lam: f64, dlam: f64, k: f64) -> f64 {
        match mode {
            ContactMode::Drive => {
                k * (lam - self.half_backlash_m) + self.mesh_damping_n_s_per_m * dlam
            }
            ContactMode::Back => {
                k * (lam + self.half_backlash_m) + self.mesh_damping_n_s_per_m * dlam
            }
            ContactMode::Free => 0.0,
        }
    }

    /// The mesh force F = k_m f(λ) + c_m f', N, of state `x` at time t.
    pub fn mesh_force(&self, t_s: f64, x: &State) -> f64 {
        let ex = self.excitation_at(t_s);
        let (lam, dlam) = self.mesh_deflection(x, &ex);
        self.mesh_force_in_mode(self.mode_of(lam), lam, dlam, ex.k_mesh_n_per_m)
    }

    /// The right-hand side x' = (v, M⁻¹(p − C v − K q − F g)) on a given branch.
    #[inline(always)]
    pub fn rhs_in_mode(&self, x: &State, ex: &Excitation, mode: ContactMode, dx: &mut State) {
        let (lam, dlam) = self.mesh_deflection(x, ex);
        let f = self.mesh_force_in_mode(mode, lam, dlam, ex.k_mesh_n_per_m);
        self.accelerations(x, f, dx);
    }

    /// The right-hand side with the branch chosen from the state (the default).
    #[inline(always)]
    pub fn rhs_with(&self, x: &State, ex: &Excitation, dx: &mut State) -> f64 {
        let (lam, dlam) = self.mesh_deflection(x, ex);
        let f = self.mesh_force_in_mode(self.mode_of(lam), lam, dlam, ex.k_mesh_n_per_m);
        self.accelerations(x, f, dx);
        f
    }

    /// The right-hand side at time t.
    pub fn rhs(&self, t_s: f64, x: &State, dx: &mut State) {
        let ex = self.excitation_at(t_s);
        self.rhs_with(x, &ex, dx);
    }

    #[inline(always)]
    fn accelerations(&self, x: &State, f: f64, dx: &mut State) {
        for j in 0..NDOF {
            dx[j] = x[NDOF + j];
            dx[NDOF + j] = self.inv_mass_per_kg[j]
                * (self.applied_force_n[j]
                    - self.support_damping_n_s_per_m[j] * x[NDOF + j]
                    - self.support_stiffness_n_per_m[j] * x[j]
                    - f * self.mesh_direction[j]);
        }
    }

    /// The tangent (variational) right-hand side δx' = J δx on branch `mode`:
    ///
    /// ```text
    /// δF = (k_m g·δq + c_m g·δv)  in contact,  0 when free
    /// δq' = δv,   δv' = M⁻¹(−C δv − K δq − δF g)
    /// ```
    #[inline(always)]
    pub fn tangent_rhs(&self, d: &State, k: f64, mode: ContactMode, dd: &mut State) {
        let g = &self.mesh_direction;
        let df = if mode == ContactMode::Free {
            0.0
        } else {
            let mut dl = 0.0;
            let mut ddl = 0.0;
            for j in 0..NDOF {
                dl += g[j] * d[j];
                ddl += g[j] * d[NDOF + j];
            }
            k * dl + self.mesh_damping_n_s_per_m * ddl
        };
        for j in 0..NDOF {
            dd[j] = d[NDOF + j];
            dd[NDOF + j] = self.inv_mass_per_kg[j]
                * (-self.support_damping_n_s_per_m[j] * d[NDOF + j]
                    - self.support_stiffness_n_per_m[j] * d[j]
                    - df * g[j]);
        }
    }

    /// Applies the saltation matrix of a crossing of a switching surface |λ| = b to a tangent
    /// vector. The vector field jumps there by the damping force c_m λ' (the spring force is
    /// continuous), so (Filippov 1988; Müller 1995, for transversal crossings)
    ///
    /// ```text
    /// S = I + (x'⁺ − x'⁻)·∇h / (∇h·x'⁻ + ∂h/∂t),   h = λ ∓ b
    ///   = I − s·c_m·(0; M⁻¹g)·(gᵀ, 0),    s = +1 entering contact, −1 leaving it
    /// ```
    pub fn apply_saltation(&self, entering_contact: bool, d: &mut State) {
        if self.mesh_damping_n_s_per_m == 0.0 {
            return;
        }
        let g = &self.mesh_direction;
        let mut gdq = 0.0;
        for j in 0..NDOF {
            gdq += g[j] * d[j];
        }
        let s = if entering_contact { 1.0 } else { -1.0 };
        for j in 0..NDOF {
            d[NDOF + j] -= s * self.mesh_damping_n_s_per_m * self.inv_mass_per_kg[j] * g[j] * gdq;
        }
    }

    /// The fractions in (0, 1) of the period T ([`Model::period_s`]) at which the excitation is
    /// not smooth in time: the table's nodes, where k_m and e' change slope or jump. They are
    /// time events (the surface t = const has ∇ₓh = 0, so their saltation matrix is the
    /// identity); an accurate integrator stops there.
    pub fn kink_phases(&self) -> Vec<f64> {
        let c = self.cycles as f64;
        let mut p: Vec<f64> = self
            .k_mesh
            .nodes()
            .iter()
            .map(|v| v / c)
            .map(|v| v - v.floor())
            .filter(|v| *v > 0.0)
            .collect();
        p.sort_by(f64::total_cmp);
        p.dedup();
        p
    }

    /// Removes from a tangent vector its components along the rigid-body rotation
    /// r = (0, 0, 1, 0, 0, 1) (both gears turning together by the same arc), in position and
    /// velocity, with the M-orthogonal projector P = I − r rᵀM/(rᵀM r). The flow is invariant
    /// under that rotation, so the component is neutral (exponent 0) and would mask a negative
    /// largest exponent of the vibration.
    pub fn remove_rigid_rotation(&self, d: &mut State) {
        let (m3, m6) = (self.mass_kg[2], self.mass_kg[5]);
        let den = m3 + m6;
        for off in [0, NDOF] {
            let a = (m3 * d[off + 2] + m6 * d[off + 5]) / den;
            d[off + 2] -= a;
            d[off + 5] -= a;
        }
    }

    /// Total energy with all damping zero and constant k_m, e = 0 (the conserved quantity):
    ///
    /// ```text
    /// E = ½ vᵀ M v + ½ qᵀ K q + ½ k_m f(λ)² − pᵀ q
    /// ```
    pub fn conservative_energy_j(&self, t_s: f64, x: &State) -> f64 {
        let ex = self.excitation_at(t_s);
        let (lam, _) = self.mesh_deflection(x, &ex);
        let f = match self.mode_of(lam) {
            ContactMode::Drive => lam - self.half_backlash_m,
            ContactMode::Back => lam + self.half_backlash_m,
            ContactMode::Free => 0.0,
        };
        let mut e = 0.5 * ex.k_mesh_n_per_m * f * f;
        for j in 0..NDOF {
            e += 0.5 * self.mass_kg[j] * x[NDOF + j].powi(2)
                + 0.5 * self.support_stiffness_n_per_m[j] * x[j].powi(2)
                - self.applied_force_n[j] * x[j];
        }
        e
    }

    /// The static mesh force F_s = T_p/(R_p cos γ), N: the normal force that carries the torque.
    pub fn static_mesh_force_n(&self) -> f64 {
        self.params.pinion_torque_n_m
            / (self.params.pinion_pitch_radius_m * self.params.mesh_angle_rad.cos())
    }

    /// The linearized matrices in drive contact with k_m = k_mean (for modal checks):
    /// M, K + k_mean g gᵀ, C + c_m g gᵀ, as row-major 6×6 arrays.
    pub fn linear_matrices(&self) -> ([f64; NDOF], [[f64; NDOF]; NDOF], [[f64; NDOF]; NDOF]) {
        let g = &self.mesh_direction;
        let mut k = [[0.0; NDOF]; NDOF];
        let mut c = [[0.0; NDOF]; NDOF];
        for i in 0..NDOF {
            for j in 0..NDOF {
                k[i][j] = self.k_mean_n_per_m * g[i] * g[j];
                c[i][j] = self.mesh_damping_n_s_per_m * g[i] * g[j];
            }
            k[i][i] += self.support_stiffness_n_per_m[i];
            c[i][i] += self.support_damping_n_s_per_m[i];
        }
        (self.mass_kg, k, c)
    }

    /// The static equilibrium in drive contact under the mean stiffness (e = 0): the state
    /// about which the loaded pair vibrates. Solves K_lin q = p + k_mean b g with the rigid
    /// rotation fixed by momentum balance (M-weighted mean of w_p, w_g = 0). `None` if the
    /// load does not close the backlash (T_p ≤ 0).
    pub fn static_equilibrium(&self) -> Option<State> {
        if self.params.pinion_torque_n_m <= 0.0 {
            return None;
        }
        // Normal force F_s: support deflections q_j = −F_s g_j / k_j (j supported); the
        // rotations take up the rest of λ − b = F_s/k_mean.
        let fs = self.static_mesh_force_n();
        let g = &self.mesh_direction;
        let mut x = [0.0; NSTATE];
        let mut lam_support = 0.0;
        for j in [0, 1, 3, 4] {
            x[j] = -fs * g[j] / self.support_stiffness_n_per_m[j];
            lam_support += g[j] * x[j];
        }
        let lam = self.half_backlash_m + fs / self.k_mean_n_per_m;
        // λ_rot = cos γ (w_p − w_g); choose m3 w_p + m6 w_g = 0.
        let dw = (lam - lam_support) / g[2];
        let (m3, m6) = (self.mass_kg[2], self.mass_kg[5]);
        x[2] = dw * m6 / (m3 + m6);
        x[5] = x[2] - dw;
        Some(x)
    }
}
