//! The validated inputs of the 6-DOF model: the config sections the dynamics owns
//! (`[operating]`, `[dynamics]`), what it takes from the design, and R_g from the table it runs
//! on (`docs/dynamics-model.md`).
//!
//! ```text
//! [operating]  pinion_speed_rpm (> 0, required by the dynamics), pinion_torque_n_m (> 0)
//! [dynamics]   pinion_mass_kg, gear_mass_kg, pinion_inertia_kg_m2, gear_inertia_kg_m2 (> 0),
//!              half_backlash_m (≥ 0), pinion_support_stiffness_{y,z}_n_per_m,
//!              gear_support_stiffness_{y,z}_n_per_m (> 0), support_damping_ratio,
//!              mesh_damping_ratio (≥ 0), static_te_amplitude_m (finite, default 0),
//!              gear_mean_contact_radius_m (> 0, optional: R_g for a table without a load centre)
//! ```
//!
//! Nothing the design knows is typed again ([`MeshGeometry`]): N_p is the pinion's tooth count,
//! R_p = m·N_p/2 its pitch radius and γ the pressure angle, all from the validated design. R_g
//! is the face gear's radius at the load centre of the table the model runs on
//! ([`crate::gear_radius::gear_radius_from_table`]): the FE's load centre moves out with the
//! pinion float (201.9 mm standard, 206.2 mm at 0.1 mm float on the seed design, FE at 400 N·m),
//! so the float reaches the dynamics through R_g as well as through k_m. Only a table without a
//! load centre (a synthetic or a user's table) takes R_g from `[dynamics]
//! gear_mean_contact_radius_m`.
//!
//! The keys `[dynamics] pinion_pitch_radius_m` and `mesh_angle_deg` of earlier versions are
//! refused ([`DynamicsSection::RETIRED_KEYS`]) rather than read: a second value of what the
//! design already fixes could only disagree with it.
//!
//! Every key is SI with its unit in its name. A value out of its range or a non-finite number
//! is a [`DynamicsError`] naming the file, the key and the valid range.

use serde::{Deserialize, Serialize};

use crate::error::{DynamicsError, Result};

/// `[operating]`: the operating point, shared by the stiffness (the torque) and the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingSection {
    /// n_p, the pinion speed, rpm: required by the dynamics commands, > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinion_speed_rpm: Option<f64>,
    /// T_p, the pinion torque, N·m, > 0 (the drive flank carries it).
    pub pinion_torque_n_m: f64,
}

impl OperatingSection {
    /// Checks the ranges: T_p finite and > 0, n_p (when given) finite and > 0.
    ///
    /// # Errors
    /// [`DynamicsError::ConfigOutOfRange`] naming `file` and the key.
    pub fn validate(&self, file: &str) -> Result<()> {
        check(
            file,
            "operating.pinion_torque_n_m",
            self.pinion_torque_n_m,
            Range::Positive,
        )?;
        if let Some(n) = self.pinion_speed_rpm {
            check(file, "operating.pinion_speed_rpm", n, Range::Positive)?;
        }
        Ok(())
    }
}

/// `[dynamics]`: the lumped parameters of the 6-DOF model that the design does not fix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsSection {
    /// m_p, kg, > 0.
    pub pinion_mass_kg: f64,
    /// m_g, kg, > 0.
    pub gear_mass_kg: f64,
    /// I_p, kg·m², > 0.
    pub pinion_inertia_kg_m2: f64,
    /// I_g, kg·m², > 0.
    pub gear_inertia_kg_m2: f64,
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
    /// e_a, amplitude of the harmonic static transmission error added to the table's, m
    /// (finite; default 0).
    #[serde(default)]
    pub static_te_amplitude_m: f64,
    /// R_g, m, > 0, for a table that carries no load centre only (see
    /// [`crate::gear_radius::gear_radius_from_table`]); a table with one sets R_g itself.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear_mean_contact_radius_m: Option<f64>,
}

impl DynamicsSection {
    /// Keys of earlier versions that the design now fixes, with what replaces them: a config
    /// reader refuses them with this text rather than read a second value.
    pub const RETIRED_KEYS: &'static [(&'static str, &'static str)] = &[
        (
            "pinion_pitch_radius_m",
            "the pinion pitch radius comes from the design now (R_p = m·N_p/2 of [tooth] module_m and [pinion] teeth); remove the key",
        ),
        (
            "mesh_angle_deg",
            "the mesh angle is the design's pressure angle now ([tooth] pressure_angle_deg); remove the key",
        ),
    ];

    /// Checks every range (masses, inertias, stiffnesses > 0; backlash, damping ratios ≥ 0;
    /// the TE amplitude finite; R_g > 0 when given).
    ///
    /// # Errors
    /// [`DynamicsError::ConfigOutOfRange`] naming `file` and the key.
    pub fn validate(&self, file: &str) -> Result<()> {
        use Range::*;
        let c = |key: &str, v: f64, r: Range| check(file, &format!("dynamics.{key}"), v, r);
        c("pinion_mass_kg", self.pinion_mass_kg, Positive)?;
        c("gear_mass_kg", self.gear_mass_kg, Positive)?;
        c("pinion_inertia_kg_m2", self.pinion_inertia_kg_m2, Positive)?;
        c("gear_inertia_kg_m2", self.gear_inertia_kg_m2, Positive)?;
        c("half_backlash_m", self.half_backlash_m, NonNegative)?;
        c(
            "pinion_support_stiffness_y_n_per_m",
            self.pinion_support_stiffness_y_n_per_m,
            Positive,
        )?;
        c(
            "pinion_support_stiffness_z_n_per_m",
            self.pinion_support_stiffness_z_n_per_m,
            Positive,
        )?;
        c(
            "gear_support_stiffness_y_n_per_m",
            self.gear_support_stiffness_y_n_per_m,
            Positive,
        )?;
        c(
            "gear_support_stiffness_z_n_per_m",
            self.gear_support_stiffness_z_n_per_m,
            Positive,
        )?;
        c(
            "support_damping_ratio",
            self.support_damping_ratio,
            NonNegative,
        )?;
        c("mesh_damping_ratio", self.mesh_damping_ratio, NonNegative)?;
        c("static_te_amplitude_m", self.static_te_amplitude_m, Finite)?;
        if let Some(r) = self.gear_mean_contact_radius_m {
            c("gear_mean_contact_radius_m", r, Positive)?;
        }
        Ok(())
    }
}

/// What the dynamics takes from the validated design (never typed into `[dynamics]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshGeometry {
    /// N_p, the pinion's number of teeth.
    pub pinion_teeth: u32,
    /// R_p = m·N_p/2, the pinion's pitch radius, m.
    pub pinion_pitch_radius_m: f64,
    /// γ, the angle of the contact normal from y: the design's pressure angle, rad.
    pub mesh_angle_rad: f64,
}

/// `[operating]` and `[dynamics]` read from a whole config's text, other sections left to
/// their owners (for library users and tests; the `facegear` CLI reads the whole file once,
/// strictly, into its `ConfigFile` of every crate's sections).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicsSections {
    /// `[operating]`.
    pub operating: OperatingSection,
    /// `[dynamics]`.
    pub dynamics: DynamicsSection,
}

impl DynamicsSections {
    /// Parses and validates the two sections; `file` names the text in errors.
    ///
    /// # Errors
    /// [`DynamicsError::ConfigSyntax`] (not TOML, a missing section or key, an unknown key, a
    /// wrong type), else the sections' range errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let s: Self = toml::from_str(text).map_err(|e| DynamicsError::ConfigSyntax {
            file: file.into(),
            message: e.to_string(),
        })?;
        s.operating.validate(file)?;
        s.dynamics.validate(file)?;
        Ok(s)
    }
}

/// The parameters of the face-gear dynamics model, SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicsParams {
    /// N_p, the pinion's number of teeth (from the design).
    pub pinion_teeth: u32,
    /// n_p, the pinion speed, rpm (`operating.pinion_speed_rpm`), > 0.
    pub pinion_speed_rpm: f64,
    /// T_p, the pinion torque, N·m (`operating.pinion_torque_n_m`), > 0.
    pub pinion_torque_n_m: f64,
    /// m_p, kg, > 0.
    pub pinion_mass_kg: f64,
    /// m_g, kg, > 0.
    pub gear_mass_kg: f64,
    /// I_p, kg·m², > 0.
    pub pinion_inertia_kg_m2: f64,
    /// I_g, kg·m², > 0.
    pub gear_inertia_kg_m2: f64,
    /// R_p, the pinion's pitch radius, m, > 0 (from the design).
    pub pinion_pitch_radius_m: f64,
    /// R_g, the face gear's radius at the load centre, m, > 0 (from the table, see
    /// [`crate::gear_radius::gear_radius`]).
    pub gear_mean_contact_radius_m: f64,
    /// γ, the angle of the contact normal from y, rad, in [0, π/2) (the design's pressure
    /// angle).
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
pub(crate) enum Range {
    Positive,
    NonNegative,
    Finite,
    AngleRad,
}

impl Range {
    fn ok(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Range::Positive => v > 0.0,
                Range::NonNegative => v >= 0.0,
                Range::Finite => true,
                Range::AngleRad => (0.0..std::f64::consts::FRAC_PI_2).contains(&v),
            }
    }
    fn text(self) -> &'static str {
        match self {
            Range::Positive => "a finite number > 0",
            Range::NonNegative => "a finite number ≥ 0",
            Range::Finite => "a finite number",
            Range::AngleRad => "radians in [0, π/2)",
        }
    }
}

pub(crate) fn check(file: &str, key: &str, value: f64, range: Range) -> Result<()> {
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
    /// The model's parameters from the design's [`MeshGeometry`], the validated sections and
    /// R_g (from [`crate::gear_radius::gear_radius`]); `file` names the config in errors.
    ///
    /// # Errors
    /// [`DynamicsError::ConfigMissing`] without `[operating] pinion_speed_rpm`;
    /// [`DynamicsError::ConfigOutOfRange`] for a value out of its range (the sections are
    /// validated again here, so a hand-built section cannot slip through).
    pub fn new(
        mesh: &MeshGeometry,
        operating: &OperatingSection,
        section: &DynamicsSection,
        gear_mean_contact_radius_m: f64,
        file: &str,
    ) -> Result<Self> {
        operating.validate(file)?;
        section.validate(file)?;
        let speed = operating
            .pinion_speed_rpm
            .ok_or_else(|| DynamicsError::ConfigMissing {
                file: file.into(),
                key: "operating.pinion_speed_rpm".into(),
                valid: Range::Positive.text().into(),
            })?;
        if mesh.pinion_teeth == 0 {
            return Err(DynamicsError::ConfigOutOfRange {
                file: file.into(),
                key: "pinion.teeth".into(),
                value: 0.0,
                valid: "an integer ≥ 1".into(),
            });
        }
        check(
            file,
            "design pinion pitch radius",
            mesh.pinion_pitch_radius_m,
            Range::Positive,
        )?;
        check(
            file,
            "design pressure angle",
            mesh.mesh_angle_rad,
            Range::AngleRad,
        )?;
        check(
            file,
            "R_g (gear_mean_contact_radius_m)",
            gear_mean_contact_radius_m,
            Range::Positive,
        )?;
        let s = section;
        Ok(Self {
            pinion_teeth: mesh.pinion_teeth,
            pinion_speed_rpm: speed,
            pinion_torque_n_m: operating.pinion_torque_n_m,
            pinion_mass_kg: s.pinion_mass_kg,
            gear_mass_kg: s.gear_mass_kg,
            pinion_inertia_kg_m2: s.pinion_inertia_kg_m2,
            gear_inertia_kg_m2: s.gear_inertia_kg_m2,
            pinion_pitch_radius_m: mesh.pinion_pitch_radius_m,
            gear_mean_contact_radius_m,
            mesh_angle_rad: mesh.mesh_angle_rad,
            half_backlash_m: s.half_backlash_m,
            pinion_support_stiffness_y_n_per_m: s.pinion_support_stiffness_y_n_per_m,
            pinion_support_stiffness_z_n_per_m: s.pinion_support_stiffness_z_n_per_m,
            gear_support_stiffness_y_n_per_m: s.gear_support_stiffness_y_n_per_m,
            gear_support_stiffness_z_n_per_m: s.gear_support_stiffness_z_n_per_m,
            support_damping_ratio: s.support_damping_ratio,
            mesh_damping_ratio: s.mesh_damping_ratio,
            static_te_amplitude_m: s.static_te_amplitude_m,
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
