//! The external spur pair of the FE validation case: pinion and gear cut by the same rack, at
//! the working centre distance of zero backlash, with their poses at each mesh position.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::error::{GeometryError, Result};
use crate::errors::ManufacturingErrors;
use crate::involute::{inv, inv_inverse};
use crate::modification::FlankModification;
use crate::params::Material;
use crate::spur::SpurGearDesign;

/// An external spur pair: pinion and gear cut by the same rack, at the working centre distance
/// of zero backlash.
///
/// # The pair's frame
///
/// The pinion's centre at the origin, the gear's at (0, a, 0); z along both axes. At φ1 = φ2 = 0
/// the pinion's reference tooth points to +y into a tooth space of the gear centred on the line
/// of centres. The pinion turns counter-clockwise by φ1, the gear clockwise by φ2
/// (φ2 = φ1·N1/N2 for conjugate action).
///
/// ```text
/// inv α_w = inv α + 2·tan α·(x1 + x2)/(N1 + N2),   a = (r1 + r2)·cos α / cos α_w
/// ε_α = (√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a·sin α_w) / (π·m·cos α)
/// ```
/// (Litvin & Fuentes 2004, §10.5 and §10.9.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpurPair {
    /// The pinion (driving).
    pub pinion: SpurGearDesign,
    /// The gear.
    pub gear: SpurGearDesign,
    /// The material of both.
    pub material: Material,
    /// The pinion's flank modification (roll t, axial z from the middle of the face); the gear's
    /// flanks are nominal.
    #[serde(default)]
    pub pinion_modification: FlankModification,
    /// The manufacturing errors of both gears (`[errors]`; default: perfect teeth).
    #[serde(default)]
    pub errors: ManufacturingErrors,
}

impl SpurPair {
    /// Builds and validates a pair.
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] if the module or pressure angle differ, the material is
    /// invalid, a tip interferes with the other gear's fillet, or the contact ratio is below 1.
    pub fn new(pinion: SpurGearDesign, gear: SpurGearDesign, material: Material) -> Result<Self> {
        pinion.validate("pinion")?;
        gear.validate("gear")?;
        material.validate()?;
        if (pinion.module_m - gear.module_m).abs() > 1e-15
            || (pinion.pressure_angle_rad - gear.pressure_angle_rad).abs() > 1e-15
        {
            return Err(GeometryError::OutOfRange {
                key: "gear.module_m".to_string(),
                value: gear.module_m,
                valid: format!(
                    "equal to the pinion's module {} m and pressure angle",
                    pinion.module_m
                ),
            });
        }
        let pair = Self {
            pinion,
            gear,
            material,
            pinion_modification: FlankModification::default(),
            errors: ManufacturingErrors::default(),
        };
        let aw = pair.working_pressure_angle_rad()?;
        let a = pair.centre_distance_m()?;
        // Tip interference: each tip's contact on the line of action must lie on the other's
        // involute (above its form point).
        let lt = a * aw.sin();
        for (this, other, key) in [
            (&pair.pinion, &pair.gear, "gear.addendum_coefficient"),
            (&pair.gear, &pair.pinion, "pinion.addendum_coefficient"),
        ] {
            let start = lt - (other.tip_radius_m().powi(2) - other.base_radius_m().powi(2)).sqrt();
            let form = this.base_radius_m() * this.form_roll_rad();
            if start < form - 1e-12 {
                return Err(GeometryError::OutOfRange {
                    key: key.to_string(),
                    value: other.addendum_coefficient,
                    valid: format!(
                        "small enough that the tip meets the mating flank above its form point (contact starts {start:e} m along the line of action, form point at {form:e} m)"
                    ),
                });
            }
        }
        let eps = pair.contact_ratio()?;
        if eps < 1.0 {
            return Err(GeometryError::OutOfRange {
                key: "pinion.addendum_coefficient".to_string(),
                value: pair.pinion.addendum_coefficient,
                valid: format!("large enough for a contact ratio >= 1 (it is {eps})"),
            });
        }
        Ok(pair)
    }

    /// Working pressure angle α_w from inv α_w = inv α + 2·tan α·(x1 + x2)/(N1 + N2), rad.
    ///
    /// # Errors
    /// From [`inv_inverse`] (only for absurd shifts).
    pub fn working_pressure_angle_rad(&self) -> Result<f64> {
        let a = self.pinion.pressure_angle_rad;
        let xs = self.pinion.profile_shift_coefficient + self.gear.profile_shift_coefficient;
        let ns = f64::from(self.pinion.teeth + self.gear.teeth);
        inv_inverse(inv(a) + 2.0 * a.tan() * xs / ns)
    }

    /// Working centre distance a = (r1 + r2)·cos α / cos α_w, metres.
    ///
    /// # Errors
    /// From [`SpurPair::working_pressure_angle_rad`].
    pub fn centre_distance_m(&self) -> Result<f64> {
        let aw = self.working_pressure_angle_rad()?;
        Ok((self.pinion.pitch_radius_m() + self.gear.pitch_radius_m())
            * self.pinion.pressure_angle_rad.cos()
            / aw.cos())
    }

    /// Transverse contact ratio ε_α (dimensionless).
    ///
    /// # Errors
    /// From [`SpurPair::working_pressure_angle_rad`].
    pub fn contact_ratio(&self) -> Result<f64> {
        let aw = self.working_pressure_angle_rad()?;
        let a = self.centre_distance_m()?;
        let p = &self.pinion;
        let g = &self.gear;
        let l1 = (p.tip_radius_m().powi(2) - p.base_radius_m().powi(2)).sqrt();
        let l2 = (g.tip_radius_m().powi(2) - g.base_radius_m().powi(2)).sqrt();
        Ok((l1 + l2 - a * aw.sin()) / p.base_pitch_m())
    }

    /// Gear ratio N2/N1 (dimensionless).
    pub fn ratio(&self) -> f64 {
        f64::from(self.gear.teeth) / f64::from(self.pinion.teeth)
    }

    /// Pose of the pinion (its frame to the pair's frame) turned counter-clockwise by `phi1_rad`.
    pub fn pinion_pose(&self, phi1_rad: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), phi1_rad),
        )
    }

    /// Pose of the gear (its frame to the pair's frame) turned clockwise by `phi2_rad`: centre
    /// at (0, a, 0), rotated by π + π/N2 − φ2 so that at φ2 = 0 a tooth space faces the pinion.
    ///
    /// # Errors
    /// From [`SpurPair::centre_distance_m`].
    pub fn gear_pose(&self, phi2_rad: f64) -> Result<Isometry3<f64>> {
        let a = self.centre_distance_m()?;
        let angle = PI + PI / f64::from(self.gear.teeth) - phi2_rad;
        Ok(Isometry3::from_parts(
            Translation3::new(0.0, a, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
        ))
    }
}
