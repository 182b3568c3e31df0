//! The config sections `fem` owns: `[fem]` (the mesh cycle's positions and the FE mesh) and
//! `[torque_split]` (the concentric split of [`crate::reference::torque_split`]).
//!
//! ```text
//! [fem]           positions (≥ 2, default 20) and the keys of [`MeshSettings`]
//! [torque_split]  upper_path_torsional_stiffness_n_m_per_rad, lower_path_torsional_stiffness_n_m_per_rad
//!                 (> 0, required), max_float_m (> 0, default 3e-4: the float search runs over ±max_float_m)
//! ```
//!
//! Every key not listed is refused (a misspelled `position` must not run the default 20
//! positions); the defaults live here, in the [`Default`] impls.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};

use crate::error::FemError;
use crate::mesh::settings::MeshSettings;

/// Mesh positions per mesh cycle when `[fem] positions` is left out.
pub const DEFAULT_POSITIONS: usize = 20;

/// `[fem]`: the positions of the mesh cycle and the FE mesh.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FemSection {
    /// Mesh positions over one mesh cycle (the stiffness table's rows), ≥ 2.
    pub positions: usize,
    /// The mesh density and body-model keys.
    #[serde(flatten)]
    pub mesh: MeshSettings,
}

impl Default for FemSection {
    fn default() -> Self {
        Self {
            positions: DEFAULT_POSITIONS,
            mesh: MeshSettings::default(),
        }
    }
}

impl FemSection {
    /// Every key of the section: `positions` and [`MeshSettings::KEYS`].
    pub fn keys() -> Vec<&'static str> {
        let mut k = vec!["positions"];
        k.extend_from_slice(&MeshSettings::KEYS);
        k
    }

    /// Checks every range.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] naming the key.
    pub fn validate(&self) -> Result<(), FemError> {
        if self.positions < 2 || self.positions > 100_000 {
            return Err(FemError::InvalidSetting {
                key: "fem.positions",
                value: self.positions as f64,
                valid: "a whole number of mesh positions in [2, 100000]",
            });
        }
        self.mesh.validate()
    }
}

/// `[fem]` is one flat table: `positions` is taken out and the rest must be the mesh keys
/// (`MeshSettings` refuses any other key), so serde's `flatten`, which cannot refuse unknown
/// keys, is not used to read it.
impl<'de> Deserialize<'de> for FemSection {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut table = toml::Table::deserialize(d)?;
        let positions = match table.remove("positions") {
            None => DEFAULT_POSITIONS,
            Some(v) => usize::deserialize(v)
                .map_err(|e| D::Error::custom(format!("positions: {e} (a whole number ≥ 2)")))?,
        };
        let mesh =
            MeshSettings::deserialize(toml::Value::Table(table)).map_err(D::Error::custom)?;
        Ok(Self { positions, mesh })
    }
}

/// `max_float_m` when left out, m.
pub const DEFAULT_MAX_FLOAT_M: f64 = 3e-4;

fn default_max_float_m() -> f64 {
    DEFAULT_MAX_FLOAT_M
}

/// `[torque_split]`: the output paths of the concentric split and the float search's bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueSplitSection {
    /// K_u, the torsional stiffness of the upper face gear's output path, N·m/rad, > 0.
    pub upper_path_torsional_stiffness_n_m_per_rad: f64,
    /// K_l, the torsional stiffness of the lower face gear's output path, N·m/rad, > 0.
    pub lower_path_torsional_stiffness_n_m_per_rad: f64,
    /// The float search runs over ±max_float_m, m, > 0.
    #[serde(default = "default_max_float_m")]
    pub max_float_m: f64,
}

impl TorqueSplitSection {
    /// Checks the ranges: every value finite and > 0.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] naming the key.
    pub fn validate(&self) -> Result<(), FemError> {
        for (key, value) in [
            (
                "torque_split.upper_path_torsional_stiffness_n_m_per_rad",
                self.upper_path_torsional_stiffness_n_m_per_rad,
            ),
            (
                "torque_split.lower_path_torsional_stiffness_n_m_per_rad",
                self.lower_path_torsional_stiffness_n_m_per_rad,
            ),
            ("torque_split.max_float_m", self.max_float_m),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(FemError::InvalidSetting {
                    key,
                    value,
                    valid: "a finite number > 0",
                });
            }
        }
        Ok(())
    }
}

/// The two sections of a config file that `fem` reads.
#[derive(serde::Deserialize)]
struct FemOfFile {
    #[serde(default)]
    fem: Option<FemSection>,
    #[serde(default)]
    face_gear_blank: Option<crate::mesh::blank::FaceGearBlank>,
}

impl FemSection {
    /// Reads the `[fem]` section of a config (TOML text), with its `[face_gear_blank]` in
    /// [`MeshSettings::face_gear_blank`]; defaults where absent, unknown keys of the two
    /// refused, other sections left to their owners (the blank is checked against the drive
    /// where the whole face gear is meshed). For library users: the `facegear` CLI reads the
    /// whole file once, strictly, into its config of every crate's sections.
    ///
    /// # Errors
    /// [`FemError::InvalidConfig`] for a syntax error or an unknown key,
    /// [`FemError::InvalidSetting`] for a value out of range.
    pub fn from_toml_str(text: &str) -> Result<Self, FemError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let s: FemOfFile = toml::from_str(text).map_err(|e| FemError::InvalidConfig {
            message: e.to_string(),
        })?;
        let blank = s.face_gear_blank.unwrap_or_default();
        let mut s = s.fem.unwrap_or_default();
        s.validate()?;
        s.mesh.face_gear_blank = blank;
        Ok(s)
    }
}

/// Reading the mesh settings from a config file lives beside the `[fem]` section it goes
/// through, so that `mesh` does not depend on the config reader.
impl MeshSettings {
    /// The mesh settings of [`FemSection::from_toml_str`].
    ///
    /// # Errors
    /// As [`FemSection::from_toml_str`].
    pub fn from_toml_str(text: &str) -> Result<Self, FemError> {
        Ok(FemSection::from_toml_str(text)?.mesh)
    }
}
