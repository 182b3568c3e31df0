//! ISO 6336-1:2019 Method B: single stiffness c′ and mesh stiffness c_γα of spur and helical
//! gear pairs.
//!
//! ```text
//! q′   = C1 + C2/zn1 + C3/zn2 + C4·x1 + C5·x1/zn1 + C6·x2 + C7·x2/zn2 + C8·x1² + C9·x2²   [mm·µm/N]
//!        C1..C9 = 0.04723, 0.15551, 0.25791, −0.00635, −0.11654, −0.00193, −0.24188, 0.00529, 0.00182
//! c′th = 1/q′                                                              [N/(mm·µm)]
//! c′   = c′th · C_M · C_R · C_B · cos β · (E/E_st) · [min(1, (F_t K_A/b)/(100 N/mm))]^0.25
//!        C_M = 0.8 (solid gears), C_R = 1 (solid disc)
//!        C_B = ½(C_B1 + C_B2),  C_Bi = [1 + 0.5 (1.2 − h_fPi/m_n)] · [1 − 0.02 (20° − α_Pn)]
//! c_γα = c′ · (0.75 ε_α + 0.25)
//! zn   = z / (cos² β_b · cos β)        (virtual number of teeth)
//! ε_α  = [½(√(d_a1² − d_b1²) + √(d_a2² − d_b2²)) − a_w sin α_wt] / (π m_t cos α_t)
//! ```
//!
//! Source: ISO 6336-1:2019, clause 9 (tooth stiffness parameters, Method B) and ISO 21771 for
//! ε_α; checked against ISO/TR 6336-30:2017 Example 1 (see the tests).
//!
//! The virtual number of teeth: the reference notes of this project write zn = z/cos³β_b; ISO
//! 6336-1 uses z/(cos²β_b·cos β). The two differ by cos β_b/cos β (0.9 % for β = 15.8°), and only
//! the ISO form reproduces ISO/TR 6336-30 Example 1 (c′th = 17.856; the cos³β_b form gives
//! 17.842). This module uses the ISO form; for spur gears the two are the same.

use crate::error::FemError;
use serde::{Deserialize, Serialize};

/// The coefficients C1..C9 of ISO 6336-1:2019, Method B, for q′ in mm·µm/N.
pub const Q_PRIME_COEFFICIENTS: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];

/// The reference modulus of ISO's stiffness formula (steel), in Pa.
pub const ISO_REFERENCE_MODULUS_PA: f64 = 206.0e9;

/// Theoretical single stiffness correction for solid gears, C_M (ISO 6336-1, Method B).
pub const C_M_SOLID: f64 = 0.8;

/// A gear pair as ISO 6336-1 Method B needs it. Lengths in m, angles in rad.
///
/// Both gears external. For a spur pair the helix angle is 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Iso6336Pair {
    /// Normal module m_n, m.
    pub normal_module_m: f64,
    /// Teeth of pinion (1) and wheel (2).
    pub teeth: [u32; 2],
    /// Profile shift coefficients x1, x2 (dimensionless).
    pub profile_shift: [f64; 2],
    /// Normal pressure angle α_n (= α_Pn of the basic rack), rad.
    pub normal_pressure_angle_rad: f64,
    /// Helix angle β at the reference circle, rad.
    pub helix_angle_rad: f64,
    /// Face width b (common), m.
    pub face_width_m: f64,
    /// Working centre distance a_w, m.
    pub centre_distance_m: f64,
    /// Tip diameters d_a1, d_a2, m.
    pub tip_diameter_m: [f64; 2],
    /// Dedendum of the basic rack of each gear over the module, h_fP/m_n (dimensionless).
    pub rack_dedendum_coefficient: [f64; 2],
    /// Young's modulus of the pair, Pa (ISO: E = 2E1E2/(E1+E2) for unlike materials).
    pub youngs_modulus_pa: f64,
    /// Gear blank factor C_R (1 for solid discs).
    pub blank_factor: f64,
    /// The line load F_t·K_A/b in N/m, if known: below 100 N/mm ISO scales c′ by
    /// (F_t K_A/b / 100 N/mm)^0.25. `None`: no load correction.
    pub line_load_n_per_m: Option<f64>,
}

/// The Method B stiffness values and the quantities they come from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Iso6336Stiffness {
    /// Virtual numbers of teeth zn1, zn2.
    pub virtual_teeth: [f64; 2],
    /// Minimum flexibility of a tooth pair q′, mm·µm/N.
    pub q_prime_mm_um_per_n: f64,
    /// Theoretical single stiffness c′th = 1/q′, N/(mm·µm).
    pub c_prime_th_n_per_mm_um: f64,
    /// Basic rack factor C_B.
    pub basic_rack_factor: f64,
    /// Single stiffness c′, N/(mm·µm).
    pub c_prime_n_per_mm_um: f64,
    /// Transverse contact ratio ε_α.
    pub transverse_contact_ratio: f64,
    /// Mesh stiffness c_γα, N/(mm·µm).
    pub c_gamma_alpha_n_per_mm_um: f64,
    /// c′·b: the single-pair stiffness of the whole face width, N/m.
    pub single_stiffness_n_per_m: f64,
    /// c_γα·b: the mean mesh stiffness of the whole face width, N/m.
    pub mesh_stiffness_n_per_m: f64,
}

fn involute(angle_rad: f64) -> f64 {
    angle_rad.tan() - angle_rad
}

/// Inverse of the involute function by Newton's method (inv α = tan α − α), for 0 ≤ inv < 1.
fn inverse_involute(value: f64) -> f64 {
    // Start from the series inverse α ≈ (3 inv)^(1/3), good to a few % for α < 60°.
    let mut a = (3.0 * value).cbrt().min(1.4);
    for _ in 0..50 {
        let f = involute(a) - value;
        let df = a.tan().powi(2); // d(tan a − a)/da = tan² a
        if df <= 0.0 {
            break;
        }
        let step = f / df;
        a -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

impl Iso6336Pair {
    /// A pair on its working centre distance from the profile shifts (no tip shortening):
    /// d_a = d + 2 m_n (h_aP* + x), inv α_wt = inv α_t + 2 tan α_n (x1 + x2)/(z1 + z2).
    ///
    /// # Errors
    /// [`FemError::InvalidInput`] for a non-positive module, face width or modulus, fewer
    /// than 5 teeth, or a pressure or helix angle out of range.
    #[allow(clippy::too_many_arguments)]
    pub fn from_shifts(
        normal_module_m: f64,
        teeth: [u32; 2],
        profile_shift: [f64; 2],
        normal_pressure_angle_rad: f64,
        helix_angle_rad: f64,
        face_width_m: f64,
        addendum_coefficient: [f64; 2],
        rack_dedendum_coefficient: [f64; 2],
        youngs_modulus_pa: f64,
    ) -> Result<Self, FemError> {
        let alpha_t = (normal_pressure_angle_rad.tan() / helix_angle_rad.cos()).atan();
        let inv_wt = involute(alpha_t)
            + 2.0 * normal_pressure_angle_rad.tan() * (profile_shift[0] + profile_shift[1])
                / f64::from(teeth[0] + teeth[1]);
        let alpha_wt = inverse_involute(inv_wt);
        let m_t = normal_module_m / helix_angle_rad.cos();
        let d = [f64::from(teeth[0]) * m_t, f64::from(teeth[1]) * m_t];
        let a_w = 0.5 * (d[0] + d[1]) * alpha_t.cos() / alpha_wt.cos();
        let pair = Self {
            normal_module_m,
            teeth,
            profile_shift,
            normal_pressure_angle_rad,
            helix_angle_rad,
            face_width_m,
            centre_distance_m: a_w,
            tip_diameter_m: [
                d[0] + 2.0 * normal_module_m * (addendum_coefficient[0] + profile_shift[0]),
                d[1] + 2.0 * normal_module_m * (addendum_coefficient[1] + profile_shift[1]),
            ],
            rack_dedendum_coefficient,
            youngs_modulus_pa,
            blank_factor: 1.0,
            line_load_n_per_m: None,
        };
        pair.check()?;
        Ok(pair)
    }

    /// The Method B input of a geometry spur pair (spur: β = 0), its working centre distance
    /// and tip diameters, the rack dedendum h_fP/m = the gears' dedendum coefficients, E of its
    /// material.
    ///
    /// # Errors
    /// [`FemError::Design`] if the centre distance cannot be computed, else as
    /// [`Iso6336Pair::stiffness`]'s input checks.
    pub fn from_spur_pair(pair: &geometry::SpurPair) -> Result<Self, FemError> {
        let p = Self {
            normal_module_m: pair.pinion.module_m,
            teeth: [pair.pinion.teeth, pair.gear.teeth],
            profile_shift: [
                pair.pinion.profile_shift_coefficient,
                pair.gear.profile_shift_coefficient,
            ],
            normal_pressure_angle_rad: pair.pinion.pressure_angle_rad,
            helix_angle_rad: 0.0,
            face_width_m: pair.pinion.face_width_m.min(pair.gear.face_width_m),
            centre_distance_m: pair.centre_distance_m()?,
            tip_diameter_m: [
                2.0 * pair.pinion.tip_radius_m(),
                2.0 * pair.gear.tip_radius_m(),
            ],
            rack_dedendum_coefficient: [
                pair.pinion.dedendum_coefficient,
                pair.gear.dedendum_coefficient,
            ],
            youngs_modulus_pa: pair.material.youngs_modulus_pa,
            blank_factor: 1.0,
            line_load_n_per_m: None,
        };
        p.check()?;
        Ok(p)
    }

    fn check(&self) -> Result<(), FemError> {
        let bad = |key: &'static str, value: f64, valid: &'static str| {
            Err(FemError::InvalidInput { key, value, valid })
        };
        let finite_pos = |v: f64| v.is_finite() && v > 0.0;
        if !finite_pos(self.normal_module_m) {
            return bad("normal_module_m", self.normal_module_m, "> 0");
        }
        if !finite_pos(self.face_width_m) {
            return bad("face_width_m", self.face_width_m, "> 0");
        }
        if !finite_pos(self.youngs_modulus_pa) {
            return bad("youngs_modulus_pa", self.youngs_modulus_pa, "> 0");
        }
        if !finite_pos(self.centre_distance_m) {
            return bad("centre_distance_m", self.centre_distance_m, "> 0");
        }
        if !finite_pos(self.blank_factor) || self.blank_factor > 1.0 {
            return bad("blank_factor", self.blank_factor, "in (0, 1]");
        }
        for (i, &z) in self.teeth.iter().enumerate() {
            if z < 5 {
                return bad(
                    if i == 0 {
                        "pinion teeth"
                    } else {
                        "wheel teeth"
                    },
                    f64::from(z),
                    ">= 5",
                );
            }
        }
        let a = self.normal_pressure_angle_rad;
        if !(a.is_finite() && a > 0.1 && a < 0.8) {
            return bad("normal_pressure_angle_rad", a, "in (0.1, 0.8) rad");
        }
        let b = self.helix_angle_rad;
        if !(b.is_finite() && b.abs() < 0.8) {
            return bad("helix_angle_rad", b, "|β| < 0.8 rad");
        }
        for x in self.profile_shift {
            if !x.is_finite() {
                return bad("profile_shift", x, "finite");
            }
        }
        for h in self.rack_dedendum_coefficient {
            if !finite_pos(h) {
                return bad("rack_dedendum_coefficient", h, "> 0");
            }
        }
        if let Some(w) = self.line_load_n_per_m {
            if !finite_pos(w) {
                return bad("line_load_n_per_m", w, "> 0");
            }
        }
        Ok(())
    }

    /// Evaluates Method B.
    ///
    /// # Errors
    /// [`FemError::InvalidInput`] for invalid fields, [`FemError::Degenerate`] when the
    /// tip circles do not reach the base circles or the contact ratio is not positive.
    pub fn stiffness(&self) -> Result<Iso6336Stiffness, FemError> {
        self.check()?;
        let beta = self.helix_angle_rad.abs();
        let alpha_n = self.normal_pressure_angle_rad;
        let alpha_t = (alpha_n.tan() / beta.cos()).atan();
        let beta_b = (beta.tan() * alpha_t.cos()).atan();
        let zn_factor = beta_b.cos().powi(2) * beta.cos();
        let zn = [
            f64::from(self.teeth[0]) / zn_factor,
            f64::from(self.teeth[1]) / zn_factor,
        ];
        let [x1, x2] = self.profile_shift;
        let c = Q_PRIME_COEFFICIENTS;
        let q_prime = c[0]
            + c[1] / zn[0]
            + c[2] / zn[1]
            + c[3] * x1
            + c[4] * x1 / zn[0]
            + c[5] * x2
            + c[6] * x2 / zn[1]
            + c[7] * x1 * x1
            + c[8] * x2 * x2;
        if !(q_prime.is_finite() && q_prime > 0.0) {
            return Err(FemError::Degenerate {
                what: "q' (Method B flexibility) not positive".into(),
                value: q_prime,
            });
        }
        let c_th = 1.0 / q_prime;
        let alpha_pn_deg = alpha_n.to_degrees();
        let cb = |h: f64| (1.0 + 0.5 * (1.2 - h)) * (1.0 - 0.02 * (20.0 - alpha_pn_deg));
        let c_b =
            0.5 * (cb(self.rack_dedendum_coefficient[0]) + cb(self.rack_dedendum_coefficient[1]));
        let load_factor = match self.line_load_n_per_m {
            Some(w) if w < 1.0e5 => (w / 1.0e5).powf(0.25),
            _ => 1.0,
        };
        let c_prime = c_th
            * C_M_SOLID
            * self.blank_factor
            * c_b
            * beta.cos()
            * (self.youngs_modulus_pa / ISO_REFERENCE_MODULUS_PA)
            * load_factor;

        let m_t = self.normal_module_m / beta.cos();
        let d = [
            f64::from(self.teeth[0]) * m_t,
            f64::from(self.teeth[1]) * m_t,
        ];
        let db = [d[0] * alpha_t.cos(), d[1] * alpha_t.cos()];
        let cos_wt = 0.5 * (db[0] + db[1]) / self.centre_distance_m;
        if !(cos_wt > 0.0 && cos_wt < 1.0) {
            return Err(FemError::Degenerate {
                what: "cos of the working pressure angle out of (0, 1)".into(),
                value: cos_wt,
            });
        }
        let alpha_wt = cos_wt.acos();
        let mut g = -self.centre_distance_m * alpha_wt.sin();
        for (i, (&da, &dbi)) in self.tip_diameter_m.iter().zip(&db).enumerate() {
            let s = da * da - dbi * dbi;
            if s.is_nan() || s <= 0.0 {
                return Err(FemError::Degenerate {
                    what: format!("tip diameter of gear {} not above its base diameter", i + 1),
                    value: da,
                });
            }
            g += 0.5 * s.sqrt();
        }
        let eps_alpha = g / (std::f64::consts::PI * m_t * alpha_t.cos());
        if !(eps_alpha.is_finite() && eps_alpha > 0.0) {
            return Err(FemError::Degenerate {
                what: "transverse contact ratio not positive".into(),
                value: eps_alpha,
            });
        }
        let c_ga = c_prime * (0.75 * eps_alpha + 0.25);
        // N/(mm·µm) · b[mm] = N/µm = 1e6 N/m; b in mm = 1e3 b_m.
        let per_width = 1.0e6 * 1.0e3 * self.face_width_m;
        Ok(Iso6336Stiffness {
            virtual_teeth: zn,
            q_prime_mm_um_per_n: q_prime,
            c_prime_th_n_per_mm_um: c_th,
            basic_rack_factor: c_b,
            c_prime_n_per_mm_um: c_prime,
            transverse_contact_ratio: eps_alpha,
            c_gamma_alpha_n_per_mm_um: c_ga,
            single_stiffness_n_per_m: c_prime * per_width,
            mesh_stiffness_n_per_m: c_ga * per_width,
        })
    }
}
