//! The float of the pinion in a concentric torque split: where it settles so that the upper and
//! the lower face-gear meshes carry equal load.
//!
//! One spur pinion meshes between an upper and a lower face gear whose output paths (face gear →
//! output shaft) have torsional stiffnesses K_u and K_l. The pinion is free along the face-gear
//! axis z (positive toward the lower face gear, which is the sign of `float_offset_m` for the lower
//! mesh; the upper mesh then sees a float of −z). Each mesh pushes the pinion away along z with the
//! axial part F_i·sin α of its normal force, so the floating pinion is in equilibrium only when
//! F_u = F_l = F. With the output held, the normal approach of each mesh is
//!
//! ```text
//!   δ_l = cos α (R_p θ − R_g φ_l) + z sin α,     δ_u = cos α (R_p θ − R_g φ_u) − z sin α
//!   φ_i = T_i / K_i,   T_i = F cos α · R_g,      F = k_i δ_i,   F = T_p / (2 R_p cos α)
//! ```
//!
//! and eliminating the common pinion rotation θ gives the float
//!
//! ```text
//!   z = F · [ (1/k_l(z) − 1/k_u(−z)) + R_g² cos²α (1/K_l − 1/K_u) ] / (2 sin α)
//! ```
//!
//! where k_l(z) and k_u(−z) are the mean mesh stiffnesses (normal force over normal approach) of
//! the two meshes at their floats. A softer lower path (K_l < K_u) moves the pinion toward the lower
//! face gear (z > 0). Because k depends on the float, the equation is solved as a root of
//! h(z) = z − g(z) by bisection on a bracket. Sources: the split-torque face-gear drive of
//! Litvin, Wang & Bossler, ASME J. Mech. Des. 116 (1994) 672–676; the load-sharing balance is
//! the elementary statics above (our derivation).

use serde::{Deserialize, Serialize};

/// The inputs of the float equilibrium, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TorqueSplit {
    /// Pinion torque T_p, N·m (shared by the two meshes).
    pub pinion_torque_n_m: f64,
    /// Pinion pitch radius R_p, m.
    pub pinion_pitch_radius_m: f64,
    /// Face-gear radius at the mean contact point R_g, m (the same for both face gears).
    pub gear_mean_contact_radius_m: f64,
    /// Pressure angle of the mesh α, rad.
    pub pressure_angle_rad: f64,
    /// Torsional stiffness of the upper face gear's output path K_u, N·m/rad.
    pub upper_path_torsional_stiffness_n_m_per_rad: f64,
    /// Torsional stiffness of the lower face gear's output path K_l, N·m/rad.
    pub lower_path_torsional_stiffness_n_m_per_rad: f64,
}

/// The solved float and the state of the two meshes there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FloatEquilibrium {
    /// The pinion's float toward the lower face gear, m (the lower mesh's `float_offset_m`).
    pub float_offset_m: f64,
    /// Normal force carried by each mesh at equilibrium, N.
    pub mesh_normal_force_n: f64,
    /// Mean stiffness of the lower mesh at float +z, N/m.
    pub lower_mesh_stiffness_n_per_m: f64,
    /// Mean stiffness of the upper mesh at float −z, N/m.
    pub upper_mesh_stiffness_n_per_m: f64,
    /// |h(z)| at the returned float, m: how well the balance is met.
    pub residual_m: f64,
    /// Bisection steps used.
    pub iterations: usize,
}

/// Why no float equilibrium was returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TorqueSplitError {
    /// An input is not a positive finite number.
    #[error("torque split: {key} = {value:?} is not valid ({valid})")]
    InvalidInput {
        /// The input's name (its config key).
        key: &'static str,
        /// The value given.
        value: f64,
        /// What would be valid.
        valid: &'static str,
    },
    /// The mesh-stiffness function returned a non-positive or non-finite value.
    #[error("torque split: mesh stiffness at float {float_offset_m:e} m is {value} N/m (must be > 0 and finite)")]
    BadStiffness {
        /// The float at which the stiffness was asked, m.
        float_offset_m: f64,
        /// The value returned, N/m.
        value: f64,
    },
    /// The balance has no root inside ±max_float_m.
    #[error("torque split: no float within ±{max_float_m:e} m balances the meshes (h = {h_low:e} m at −max, {h_high:e} m at +max)")]
    NotBracketed {
        /// The search bound, m.
        max_float_m: f64,
        /// h(−max), m.
        h_low: f64,
        /// h(+max), m.
        h_high: f64,
    },
}

impl TorqueSplit {
    fn validate(&self) -> Result<(), TorqueSplitError> {
        let checks = [
            ("pinion_torque_n_m", self.pinion_torque_n_m),
            ("pinion_pitch_radius_m", self.pinion_pitch_radius_m),
            (
                "gear_mean_contact_radius_m",
                self.gear_mean_contact_radius_m,
            ),
            ("pressure_angle", self.pressure_angle_rad),
            (
                "upper_path_torsional_stiffness_n_m_per_rad",
                self.upper_path_torsional_stiffness_n_m_per_rad,
            ),
            (
                "lower_path_torsional_stiffness_n_m_per_rad",
                self.lower_path_torsional_stiffness_n_m_per_rad,
            ),
        ];
        for (key, value) in checks {
            if !(value.is_finite() && value > 0.0) {
                return Err(TorqueSplitError::InvalidInput {
                    key,
                    value,
                    valid: "a positive finite number",
                });
            }
        }
        if self.pressure_angle_rad >= std::f64::consts::FRAC_PI_2 {
            return Err(TorqueSplitError::InvalidInput {
                key: "pressure_angle",
                value: self.pressure_angle_rad,
                valid: "an angle below 90° (in rad)",
            });
        }
        Ok(())
    }

    /// Normal force of each mesh when the torque divides evenly, F = T_p / (2 R_p cos α), N.
    pub fn mesh_normal_force_n(&self) -> f64 {
        self.pinion_torque_n_m / (2.0 * self.pinion_pitch_radius_m * self.pressure_angle_rad.cos())
    }

    /// The float g(z) that balances the meshes if their stiffnesses were those at `z` (m):
    ///
    /// ```text
    /// g = F_n·[(1/k_l − 1/k_u) + r_g²·cos²α·(1/K_l − 1/K_u)] / (2 sin α)
    /// ```
    ///
    /// with F_n = [`Self::mesh_normal_force_n`] (N), k_l = `k_lower`, k_u = `k_upper` the two
    /// meshes' stiffnesses (N/m), r_g the gear's mean contact radius (m), α the pressure angle
    /// and K_l, K_u the lower and upper paths' torsional stiffnesses (N·m/rad).
    pub fn balancing_float_m(&self, k_lower: f64, k_upper: f64) -> f64 {
        let (s, c) = self.pressure_angle_rad.sin_cos();
        let rg = self.gear_mean_contact_radius_m;
        let path = 1.0 / self.lower_path_torsional_stiffness_n_m_per_rad
            - 1.0 / self.upper_path_torsional_stiffness_n_m_per_rad;
        self.mesh_normal_force_n() * ((1.0 / k_lower - 1.0 / k_upper) + rg * rg * c * c * path)
            / (2.0 * s)
    }

    /// Solves z = g(z) for the float, with `mesh_stiffness_n_per_m(float_m)` the mean stiffness
    /// of one mesh at a float (the lower mesh is asked at +z, the upper at −z), searching
    /// |z| ≤ `max_float_m` to an absolute tolerance of 1e-12 m.
    ///
    /// # Errors
    /// Invalid inputs, a non-positive stiffness, or no root within the bound.
    pub fn solve<F>(
        &self,
        mesh_stiffness_n_per_m: F,
        max_float_m: f64,
    ) -> Result<FloatEquilibrium, TorqueSplitError>
    where
        F: Fn(f64) -> f64,
    {
        self.validate()?;
        if !(max_float_m.is_finite() && max_float_m > 0.0) {
            return Err(TorqueSplitError::InvalidInput {
                key: "max_float_m",
                value: max_float_m,
                valid: "a positive finite number",
            });
        }
        let k = |z: f64| -> Result<f64, TorqueSplitError> {
            let v = mesh_stiffness_n_per_m(z);
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(TorqueSplitError::BadStiffness {
                    float_offset_m: z,
                    value: v,
                })
            }
        };
        let h = |z: f64| -> Result<(f64, f64, f64), TorqueSplitError> {
            let (kl, ku) = (k(z)?, k(-z)?);
            Ok((z - self.balancing_float_m(kl, ku), kl, ku))
        };
        let (mut lo, mut hi) = (-max_float_m, max_float_m);
        let (h_lo, _, _) = h(lo)?;
        let (h_hi, _, _) = h(hi)?;
        if h_lo.signum() == h_hi.signum() && h_lo != 0.0 && h_hi != 0.0 {
            return Err(TorqueSplitError::NotBracketed {
                max_float_m,
                h_low: h_lo,
                h_high: h_hi,
            });
        }
        let mut iterations = 0;
        let mut f_lo = h_lo;
        while hi - lo > 1e-12 && iterations < 200 {
            iterations += 1;
            let mid = 0.5 * (lo + hi);
            let (f_mid, _, _) = h(mid)?;
            if f_mid == 0.0 {
                lo = mid;
                hi = mid;
                break;
            }
            if f_mid.signum() == f_lo.signum() {
                lo = mid;
                f_lo = f_mid;
            } else {
                hi = mid;
            }
        }
        let z = 0.5 * (lo + hi);
        let (res, kl, ku) = h(z)?;
        Ok(FloatEquilibrium {
            float_offset_m: z,
            mesh_normal_force_n: self.mesh_normal_force_n(),
            lower_mesh_stiffness_n_per_m: kl,
            upper_mesh_stiffness_n_per_m: ku,
            residual_m: res.abs(),
            iterations,
        })
    }
}
