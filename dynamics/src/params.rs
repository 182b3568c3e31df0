//! The validated inputs of the 6-DOF model, read from the `[pinion]`, `[operating]` and
//! `[dynamics]` sections of a facegear TOML configuration (`docs/dynamics-model.md`).
//!
//! Every key is SI with its unit in its name; the one angle a user types, `mesh_angle_deg`, is
//! converted to radians at once. A missing key, a value that is not a number, a non-positive
//! mass, inertia, radius, stiffness or speed, a negative backlash or damping ratio, or a
//! non-finite number is a [`DynamicsError`] naming the file and the key and the valid range.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{DynamicsError, Result};

/// The parameters of the face-gear dynamics model, SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicsParams {
    /// N_p, the pinion's number of teeth (`pinion.teeth`).
    pub pinion_teeth: u32,
    /// n_p, the pinion speed, rpm (`operating.pinion_speed_rpm`), > 0.
    pub pinion_speed_rpm: f64,
    /// T_p, the pinion torque, N·m (`operating.pinion_torque_n_m`), finite (sign = drive side).
    pub pinion_torque_n_m: f64,
    /// m_p, kg, > 0.
    pub pinion_mass_kg: f64,
    /// m_g, kg, > 0.
    pub gear_mass_kg: f64,
    /// I_p, kg·m², > 0.
    pub pinion_inertia_kg_m2: f64,
    /// I_g, kg·m², > 0.
    pub gear_inertia_kg_m2: f64,
    /// R_p, the pinion's pitch radius, m, > 0.
    pub pinion_pitch_radius_m: f64,
    /// R_g, the face gear's radius at the mean contact point, m, > 0.
    pub gear_mean_contact_radius_m: f64,
    /// γ, the angle of the contact normal from y, rad, in [0, π/2).
    pub mesh_angle_rad: f64,
    /// b, half the total backlash, m, ≥ 0.
    pub half_backlash_m: f64,
    /// k_py, N/m, > 0.
    pub pinion_support_stiffness_y_n_per_m: f64,
    /// k_pz, N/m, > 0.
    pub pinion_support_stiffness_z_n_per_m: f64,
    /// k_gy, N/m, > 0.
    pub gear_support_stiffness_y_n_per_m: f64,
    /// k_gz, N/m, > 0.
    pub gear_support_stiffness_z_n_per_m: f64,
    /// ζ_s, dimensionless damping ratio of every support direction, ≥ 0.
    pub support_damping_ratio: f64,
    /// ζ_m, dimensionless damping ratio of the mesh, ≥ 0.
    pub mesh_damping_ratio: f64,
    /// e_a, amplitude of the harmonic static transmission error added to the table's, m (finite).
    pub static_te_amplitude_m: f64,
}

/// The range a key must lie in.
#[derive(Debug, Clone, Copy)]
enum Range {
    Positive,
    NonNegative,
    Finite,
    AngleDeg,
}

impl Range {
    fn ok(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Range::Positive => v > 0.0,
                Range::NonNegative => v >= 0.0,
                Range::Finite => true,
                Range::AngleDeg => (0.0..90.0).contains(&v),
            }
    }
    fn text(self) -> &'static str {
        match self {
            Range::Positive => "a finite number > 0",
            Range::NonNegative => "a finite number ≥ 0",
            Range::Finite => "a finite number",
            Range::AngleDeg => "degrees in [0, 90)",
        }
    }
}

struct Reader<'a> {
    file: &'a str,
    root: &'a toml::Table,
}

impl Reader<'_> {
    fn raw(&self, section: &str, key: &str) -> Option<&toml::Value> {
        self.root.get(section)?.as_table()?.get(key)
    }

    fn number(&self, section: &str, key: &str, range: Range) -> Result<f64> {
        let full = format!("{section}.{key}");
        let value = match self.raw(section, key) {
            None => {
                return Err(DynamicsError::ConfigMissing {
                    file: self.file.into(),
                    key: full,
                    valid: range.text().into(),
                })
            }
            Some(toml::Value::Float(f)) => *f,
            Some(toml::Value::Integer(i)) => *i as f64,
            Some(other) => {
                return Err(DynamicsError::ConfigNotANumber {
                    file: self.file.into(),
                    key: full,
                    found: other.to_string(),
                    valid: range.text().into(),
                })
            }
        };
        check(self.file, &full, value, range)?;
        Ok(value)
    }

    fn optional_number(&self, section: &str, key: &str, range: Range) -> Result<Option<f64>> {
        match self.raw(section, key) {
            None => Ok(None),
            Some(_) => self.number(section, key, range).map(Some),
        }
    }
}

fn check(file: &str, key: &str, value: f64, range: Range) -> Result<()> {
    if range.ok(value) {
        Ok(())
    } else {
        Err(DynamicsError::ConfigOutOfRange {
            file: file.into(),
            key: key.into(),
            value,
            valid: range.text().into(),
        })
    }
}

impl DynamicsParams {
    /// Reads the parameters from a TOML file.
    ///
    /// # Errors
    /// [`DynamicsError::Io`] if unreadable, else those of [`DynamicsParams::from_toml_str`].
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| DynamicsError::Io {
            file: path.display().to_string(),
            action: "cannot read the configuration",
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses the parameters from TOML text; `file` names it in errors.
    ///
    /// # Errors
    /// Invalid TOML; a missing key; a key that is not a number; a value out of its range
    /// (non-positive mass, inertia, radius, stiffness, speed or tooth count; negative backlash
    /// or damping ratio; mesh angle outside [0°, 90°); any non-finite number).
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        // A UTF-8 byte-order mark (editors on Windows) is not part of the TOML.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let root: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| DynamicsError::ConfigSyntax {
                    file: file.into(),
                    message: e.to_string(),
                })?;
        let r = Reader { file, root: &root };
        let teeth = match r.raw("pinion", "teeth") {
            None => {
                return Err(DynamicsError::ConfigMissing {
                    file: file.into(),
                    key: "pinion.teeth".into(),
                    valid: "an integer ≥ 1".into(),
                })
            }
            Some(toml::Value::Integer(i)) if *i >= 1 && *i <= u32::MAX as i64 => *i as u32,
            Some(toml::Value::Integer(i)) => {
                return Err(DynamicsError::ConfigOutOfRange {
                    file: file.into(),
                    key: "pinion.teeth".into(),
                    value: *i as f64,
                    valid: "an integer ≥ 1".into(),
                })
            }
            Some(other) => {
                return Err(DynamicsError::ConfigNotANumber {
                    file: file.into(),
                    key: "pinion.teeth".into(),
                    found: other.to_string(),
                    valid: "an integer ≥ 1".into(),
                })
            }
        };
        use Range::*;
        let d = "dynamics";
        Ok(Self {
            pinion_teeth: teeth,
            pinion_speed_rpm: r.number("operating", "pinion_speed_rpm", Positive)?,
            pinion_torque_n_m: r.number("operating", "pinion_torque_n_m", Finite)?,
            pinion_mass_kg: r.number(d, "pinion_mass_kg", Positive)?,
            gear_mass_kg: r.number(d, "gear_mass_kg", Positive)?,
            pinion_inertia_kg_m2: r.number(d, "pinion_inertia_kg_m2", Positive)?,
            gear_inertia_kg_m2: r.number(d, "gear_inertia_kg_m2", Positive)?,
            pinion_pitch_radius_m: r.number(d, "pinion_pitch_radius_m", Positive)?,
            gear_mean_contact_radius_m: r.number(d, "gear_mean_contact_radius_m", Positive)?,
            mesh_angle_rad: r.number(d, "mesh_angle_deg", AngleDeg)?.to_radians(),
            half_backlash_m: r.number(d, "half_backlash_m", NonNegative)?,
            pinion_support_stiffness_y_n_per_m: r.number(
                d,
                "pinion_support_stiffness_y_n_per_m",
                Positive,
            )?,
            pinion_support_stiffness_z_n_per_m: r.number(
                d,
                "pinion_support_stiffness_z_n_per_m",
                Positive,
            )?,
            gear_support_stiffness_y_n_per_m: r.number(
                d,
                "gear_support_stiffness_y_n_per_m",
                Positive,
            )?,
            gear_support_stiffness_z_n_per_m: r.number(
                d,
                "gear_support_stiffness_z_n_per_m",
                Positive,
            )?,
            support_damping_ratio: r.number(d, "support_damping_ratio", NonNegative)?,
            mesh_damping_ratio: r.number(d, "mesh_damping_ratio", NonNegative)?,
            static_te_amplitude_m: r
                .optional_number(d, "static_te_amplitude_m", Finite)?
                .unwrap_or(0.0),
        })
    }

    /// Returns a copy with the pinion speed replaced (e.g. by `--speed-rpm`).
    ///
    /// # Errors
    /// [`DynamicsError::ConfigOutOfRange`] naming `source` (e.g. "command line") unless the
    /// speed is finite and > 0.
    pub fn with_speed_rpm(&self, speed_rpm: f64, source: &str) -> Result<Self> {
        check(
            source,
            "operating.pinion_speed_rpm",
            speed_rpm,
            Range::Positive,
        )?;
        Ok(Self {
            pinion_speed_rpm: speed_rpm,
            ..self.clone()
        })
    }

    /// Returns a copy with k_py = k_pz = `stiffness_n_per_m` (the `pinion-support-stiffness`
    /// sweep parameter).
    ///
    /// # Errors
    /// [`DynamicsError::ConfigOutOfRange`] naming `source` unless finite and > 0.
    pub fn with_pinion_support_stiffness(
        &self,
        stiffness_n_per_m: f64,
        source: &str,
    ) -> Result<Self> {
        check(
            source,
            "dynamics.pinion_support_stiffness_y_n_per_m",
            stiffness_n_per_m,
            Range::Positive,
        )?;
        Ok(Self {
            pinion_support_stiffness_y_n_per_m: stiffness_n_per_m,
            pinion_support_stiffness_z_n_per_m: stiffness_n_per_m,
            ..self.clone()
        })
    }

    /// The mesh frequency f_m = N_p·n_p/60, Hz.
    pub fn mesh_frequency_hz(&self) -> f64 {
        self.pinion_teeth as f64 * self.pinion_speed_rpm / 60.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    pub(crate) const SEED: &str = include_str!("../../examples/seed-helicopter.toml");

    #[test]
    fn reads_the_seed_example() {
        let p = DynamicsParams::from_toml_str(SEED, "seed.toml").expect("valid seed config");
        assert_eq!(p.pinion_teeth, 25);
        assert_relative_eq!(p.mesh_angle_rad, 25f64.to_radians(), max_relative = 1e-15);
        // f_m = 25 teeth · n_p / 60.
        assert_relative_eq!(p.mesh_frequency_hz(), 25.0 * p.pinion_speed_rpm / 60.0);
    }

    fn replace(key: &str, value: &str) -> String {
        SEED.lines()
            .map(|l| {
                if l.trim_start().starts_with(&format!("{key} "))
                    || l.trim_start().starts_with(&format!("{key}="))
                {
                    format!("{key} = {value}")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn remove(key: &str) -> String {
        SEED.lines()
            .filter(|l| !l.trim_start().starts_with(&format!("{key} ")))
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn err(text: &str) -> String {
        DynamicsParams::from_toml_str(text, "cfg.toml")
            .expect_err("expected an error")
            .to_string()
    }

    #[test]
    fn every_bad_key_names_file_key_and_range() {
        for key in [
            "pinion_mass_kg",
            "gear_mass_kg",
            "pinion_inertia_kg_m2",
            "gear_inertia_kg_m2",
            "pinion_pitch_radius_m",
            "gear_mean_contact_radius_m",
            "pinion_support_stiffness_y_n_per_m",
            "pinion_support_stiffness_z_n_per_m",
            "gear_support_stiffness_y_n_per_m",
            "gear_support_stiffness_z_n_per_m",
            "pinion_speed_rpm",
        ] {
            for bad in ["0.0", "-1.0", "nan", "inf"] {
                let e = err(&replace(key, bad));
                assert!(
                    e.contains("cfg.toml") && e.contains(key) && e.contains("> 0"),
                    "{e}"
                );
            }
            let e = err(&remove(key));
            assert!(
                e.contains("cfg.toml") && e.contains("missing key") && e.contains(key),
                "{e}"
            );
            let e = err(&replace(key, "\"fast\""));
            assert!(e.contains(key) && e.contains("must be a number"), "{e}");
        }
        for key in [
            "half_backlash_m",
            "support_damping_ratio",
            "mesh_damping_ratio",
        ] {
            let e = err(&replace(key, "-1e-6"));
            assert!(
                e.contains("cfg.toml") && e.contains(key) && e.contains("≥ 0"),
                "{e}"
            );
            // Zero is allowed for these.
            DynamicsParams::from_toml_str(&replace(key, "0.0"), "cfg.toml").expect("zero is valid");
        }
        let e = err(&replace("mesh_angle_deg", "95.0"));
        assert!(e.contains("mesh_angle_deg") && e.contains("[0, 90)"), "{e}");
        let e = err(&replace("teeth", "0"));
        assert!(e.contains("pinion.teeth"), "{e}");
        let e = err("this is = = not toml");
        assert!(e.contains("cfg.toml") && e.contains("TOML"), "{e}");
        let p = DynamicsParams::from_toml_str(SEED, "seed").expect("valid");
        let e = p
            .with_speed_rpm(-5.0, "command line")
            .expect_err("negative speed")
            .to_string();
        assert!(
            e.contains("command line") && e.contains("pinion_speed_rpm"),
            "{e}"
        );
        // The optional key defaults to zero.
        let q =
            DynamicsParams::from_toml_str(&remove("static_te_amplitude_m"), "c").expect("valid");
        assert_eq!(q.static_te_amplitude_m, 0.0);
    }
}
