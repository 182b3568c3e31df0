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

    /// The float g(z) that balances the meshes if their stiffnesses were those at `z` (m).
    fn balancing_float_m(&self, k_lower: f64, k_upper: f64) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn split(k_upper: f64, k_lower: f64) -> TorqueSplit {
        TorqueSplit {
            pinion_torque_n_m: 400.0,
            pinion_pitch_radius_m: 0.03125,
            gear_mean_contact_radius_m: 0.206,
            pressure_angle_rad: 25f64.to_radians(),
            upper_path_torsional_stiffness_n_m_per_rad: k_upper,
            lower_path_torsional_stiffness_n_m_per_rad: k_lower,
        }
    }

    #[test]
    fn equally_stiff_paths_do_not_float() {
        // Any even stiffness law: symmetric paths balance at z = 0 exactly (bisection to 1e-12 m).
        let eq = split(1e7, 1e7)
            .solve(|z| 4e8 * (1.0 - 1e3 * z), 5e-4)
            .expect("solved");
        assert!(
            eq.float_offset_m.abs() < 1e-11,
            "float {}",
            eq.float_offset_m
        );
    }

    #[test]
    fn a_softer_lower_path_floats_the_pinion_toward_it_by_the_hand_calculated_amount() {
        // Hand calculation with constant mesh stiffness (the mesh term vanishes):
        // F = 400 / (2 · 0.03125 · cos 25°) = 7061.6 N; R_g² cos²α = 0.206² · 0.82139 = 0.034856 m²;
        // 1/K_l − 1/K_u = 1/5e6 − 1/1e7 = 1e-7 rad/(N·m); sin 25° = 0.42262;
        // z = 7061.6 · 0.034856 · 1e-7 / (2 · 0.42262) = 2.9121e-5 m.
        let eq = split(1e7, 5e6).solve(|_| 4e8, 5e-4).expect("solved");
        assert_relative_eq!(eq.float_offset_m, 2.9121e-5, max_relative = 1e-4);
        assert_relative_eq!(eq.mesh_normal_force_n, 7061.6, max_relative = 1e-4);
        // The opposite imbalance floats the other way by the same amount.
        let back = split(5e6, 1e7).solve(|_| 4e8, 5e-4).expect("solved");
        assert_relative_eq!(back.float_offset_m, -eq.float_offset_m, max_relative = 1e-9);
    }

    #[test]
    fn a_stiffness_that_grows_with_the_float_reduces_the_float() {
        // When the lower mesh stiffens as the pinion moves into it, 1/k_l − 1/k_u < 0 for z > 0,
        // which pulls the float back: the solution lies below the constant-stiffness value and
        // satisfies the balance to the bisection tolerance.
        let s = split(1e7, 5e6);
        let law = |z: f64| 4e8 * (1.0 + 1e3 * z);
        let eq = s.solve(law, 5e-4).expect("solved");
        assert!(eq.float_offset_m > 0.0 && eq.float_offset_m < 2.9121e-5);
        let g = s.balancing_float_m(law(eq.float_offset_m), law(-eq.float_offset_m));
        assert!((eq.float_offset_m - g).abs() < 1e-11);
    }

    #[test]
    fn bad_inputs_are_named() {
        let err = split(0.0, 5e6)
            .solve(|_| 4e8, 5e-4)
            .expect_err("zero stiffness");
        assert!(err
            .to_string()
            .contains("upper_path_torsional_stiffness_n_m_per_rad"));
        let err = split(1e7, 5e6).solve(|_| f64::NAN, 5e-4).expect_err("NaN");
        assert!(matches!(err, TorqueSplitError::BadStiffness { .. }));
        let err = split(1e7, 1e3)
            .solve(|_| 4e8, 1e-6)
            .expect_err("bound too small");
        assert!(matches!(err, TorqueSplitError::NotBracketed { .. }));
    }
}
