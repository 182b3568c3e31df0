//! The config file, read once and strictly into the typed sections of the crates that own them.
//!
//! ```text
//! section                     owner      struct
//! [pair] [tooth] [pinion]     geometry   geometry::DesignFile (validated into geometry::Design)
//! [gear] [shaper] [face_gear]
//! [misalignment] [material]
//! [modification.pinion|shaper]
//! [operating]                 dynamics   dynamics::OperatingSection
//! [dynamics]                  dynamics   dynamics::DynamicsSection
//! [fem]                       fem        fem::params::FemSection
//! [face_gear_blank]           fem        fem::mesh::blank::FaceGearBlank (into fem.mesh)
//! [torque_split]              fem        fem::params::TorqueSplitSection
//! [run]                       config     RunSection (the sweeps of `facegear run`)
//! ```
//!
//! [`ConfigFile::read`] parses the file, refuses an unknown section or key with the nearest
//! valid name ([`schema`]), deserializes every section into its struct and validates each with
//! its owner's checks, the design included: a command that has its `ConfigFile` has a whole
//! valid file, before it does any work. Errors ([`ConfigError`]) name the file, and the key
//! they are about ([`ConfigError::key`]). The defaults live in the section structs' `Default`
//! impls and `#[serde(default)]`s; `facegear config --defaults` prints them ([`defaults`]).
//!
//! The `facegear` CLI and the Python package (`facegear.Design`) read a file through this one
//! reader, so both refuse and accept the same files with the same messages.

pub mod defaults;
pub mod edit;
pub mod error;
pub mod run_section;
pub mod schema;

use anyhow::{anyhow, Context};
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

use dynamics::{DynamicsSection, MeshGeometry, OperatingSection};
pub use error::{ConfigError, SchemaError};
use fem::params::{FemSection, TorqueSplitSection};
use geometry::{Design, DesignFile};
pub use run_section::RunSection;

/// The result of the config crate's calls.
pub type Result<T, E = ConfigError> = std::result::Result<T, E>;

/// A config file, every section typed and validated.
#[derive(Debug, Clone)]
pub struct ConfigFile {
    /// Where it was read from.
    pub path: PathBuf,
    text: String,
    /// The design sections as written.
    pub design_file: DesignFile,
    design: Design,
    /// `[operating]`, if present.
    pub operating: Option<OperatingSection>,
    /// `[dynamics]`, if present.
    pub dynamics: Option<DynamicsSection>,
    /// `[fem]` (defaults where absent).
    pub fem: FemSection,
    /// `[torque_split]`, if present.
    pub torque_split: Option<TorqueSplitSection>,
    /// `[run]` (defaults where absent).
    pub run: RunSection,
}

impl ConfigFile {
    /// Reads, checks and validates the whole file.
    ///
    /// # Errors
    /// The file cannot be read or is not TOML; an unknown section or key (with the nearest
    /// valid name); a missing required section or key; a value of the wrong type or out of
    /// its owner's range; an invalid design. Every message names the file.
    pub fn read(path: &Path) -> Result<Self> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        Self::from_text(&text, path)
    }

    /// As [`ConfigFile::read`], from the file's text; `path` names it.
    ///
    /// # Errors
    /// As [`ConfigFile::read`].
    pub fn from_text(text: &str, path: &Path) -> Result<Self> {
        let file = path.display().to_string();
        // A UTF-8 byte-order mark (editors on Windows) is not part of the TOML.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text).to_string();
        let root: toml::Table =
            toml::from_str(&text).with_context(|| format!("parsing {file} as TOML"))?;
        schema::check(&root, &text, &file)?;
        let design_file: DesignFile =
            toml::Value::Table(root.clone())
                .try_into()
                .map_err(|e: toml::de::Error| {
                    anyhow!("{file}: {}", sections_message(&e.to_string()))
                })?;
        let design = design_file
            .validate(&file)
            .with_context(|| format!("the design in {file}"))?;
        let operating: Option<OperatingSection> = section(&root, "operating", &file)?;
        if let Some(o) = &operating {
            o.validate(&file)?;
        }
        let dynamics: Option<DynamicsSection> = section(&root, "dynamics", &file)?;
        if let Some(d) = &dynamics {
            d.validate(&file)?;
        }
        let mut fem: FemSection = section(&root, "fem", &file)?.unwrap_or_default();
        fem.validate().with_context(|| format!("{file}: [fem]"))?;
        // The blank travels with the mesh settings to the face gear's FE body; it is checked
        // against the drive it carries (a hub inside the annulus, a web inside the ring).
        let blank: fem::mesh::blank::FaceGearBlank =
            section(&root, "face_gear_blank", &file)?.unwrap_or_default();
        if let Design::FaceGear(d) = &design {
            blank
                .validate(d)
                .with_context(|| format!("{file}: [face_gear_blank]"))?;
        }
        fem.mesh.face_gear_blank = blank;
        let torque_split: Option<TorqueSplitSection> = section(&root, "torque_split", &file)?;
        if let Some(t) = &torque_split {
            t.validate()
                .with_context(|| format!("{file}: [torque_split]"))?;
        }
        let run: RunSection = section(&root, "run", &file)?.unwrap_or_default();
        run.validate(&file)?;
        Ok(Self {
            path: path.to_path_buf(),
            text,
            design_file,
            design,
            operating,
            dynamics,
            fem,
            torque_split,
            run,
        })
    }

    /// The file's name as the errors give it.
    pub fn file(&self) -> String {
        self.path.display().to_string()
    }

    /// The file's text (BOM removed).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The validated design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// `[operating]`, required.
    ///
    /// # Errors
    /// The file has no `[operating]`.
    pub fn operating(&self) -> Result<&OperatingSection> {
        self.operating.as_ref().ok_or_else(|| {
            self.missing(
                "operating",
                "pinion_torque_n_m (and pinion_speed_rpm for the dynamics)",
            )
        })
    }

    /// `[operating] pinion_torque_n_m`, N·m (> 0, checked on reading).
    ///
    /// # Errors
    /// The file has no `[operating]`.
    pub fn pinion_torque_n_m(&self) -> Result<f64> {
        Ok(self.operating()?.pinion_torque_n_m)
    }

    /// `[dynamics]`, required.
    ///
    /// # Errors
    /// The file has no `[dynamics]`.
    pub fn dynamics(&self) -> Result<&DynamicsSection> {
        self.dynamics.as_ref().ok_or_else(|| {
            self.missing(
                "dynamics",
                "the masses, inertias, supports, backlash and damping of docs/dynamics-model.md",
            )
        })
    }

    /// `[torque_split]`, required.
    ///
    /// # Errors
    /// The file has no `[torque_split]`.
    pub fn torque_split(&self) -> Result<&TorqueSplitSection> {
        self.torque_split.as_ref().ok_or_else(|| {
            self.missing(
                "torque_split",
                "upper_path_torsional_stiffness_n_m_per_rad and lower_path_torsional_stiffness_n_m_per_rad",
            )
        })
    }

    /// What the dynamics takes from the design: N_p, R_p = m·N_p/2 and γ = the pressure angle
    /// of the pinion.
    pub fn mesh_geometry(&self) -> MeshGeometry {
        let pinion = match &self.design {
            Design::FaceGear(d) => &d.pinion,
            Design::Spur(p) => &p.pinion,
        };
        MeshGeometry {
            pinion_teeth: pinion.teeth,
            pinion_pitch_radius_m: pinion.pitch_radius_m(),
            mesh_angle_rad: pinion.pressure_angle_rad,
        }
    }

    /// Checks that the file has what the dynamics needs (`[operating]` with the speed, and
    /// `[dynamics]`), before any work.
    ///
    /// # Errors
    /// A missing section or `pinion_speed_rpm`.
    pub fn require_dynamics(&self) -> Result<()> {
        self.dynamics()?;
        if self.operating()?.pinion_speed_rpm.is_none() {
            return Err(SchemaError {
                key: "operating.pinion_speed_rpm".into(),
                message: format!(
                    "{}: [operating] pinion_speed_rpm is missing (the dynamics needs the pinion speed, rpm, > 0)",
                    self.file()
                ),
            }
            .into());
        }
        Ok(())
    }

    /// `[modification]` as written, or `None` when the file has none.
    pub fn modification(&self) -> Option<&geometry::modification::ModificationSection> {
        self.design_file.modification.as_ref()
    }

    /// Whether the file modifies any flank (a non-zero amount in `[modification]`).
    pub fn has_modification(&self) -> bool {
        let Some(m) = self.modification() else {
            return false;
        };
        let nonzero = |c: &geometry::ModificationConfig| {
            c.tip_relief_m != 0.0
                || c.root_relief_m != 0.0
                || c.crowning_m != 0.0
                || c.lead_slope_m != 0.0
        };
        m.pinion.as_ref().is_some_and(nonzero) || m.shaper.as_ref().is_some_and(nonzero)
    }

    /// Every section as read, defaults filled in, as TOML (the file as facegear understood it).
    ///
    /// # Errors
    /// A section cannot be written as TOML (a broken invariant).
    pub fn to_table(&self) -> Result<toml::Table> {
        fn put<T: serde::Serialize>(t: &mut toml::Table, name: &str, v: &T) -> Result<()> {
            t.insert(
                name.to_string(),
                toml::Value::try_from(v).with_context(|| format!("writing [{name}]"))?,
            );
            Ok(())
        }
        let mut t = match toml::Value::try_from(&self.design_file).context("writing the design")? {
            toml::Value::Table(t) => t,
            other => return Err(anyhow!("the design wrote as {other}, not a table").into()),
        };
        if let Some(o) = &self.operating {
            put(&mut t, "operating", o)?;
        }
        if let Some(d) = &self.dynamics {
            put(&mut t, "dynamics", d)?;
        }
        put(&mut t, "fem", &self.fem)?;
        if matches!(self.design, Design::FaceGear(_)) {
            put(&mut t, "face_gear_blank", &self.fem.mesh.face_gear_blank)?;
        }
        if let Some(s) = &self.torque_split {
            put(&mut t, "torque_split", s)?;
        }
        put(&mut t, "run", &self.run)?;
        Ok(t)
    }

    fn missing(&self, section: &str, what: &str) -> ConfigError {
        SchemaError {
            key: section.to_string(),
            message: format!(
                "{}: the section [{section}] is missing (this command needs it: {what})",
                self.file()
            ),
        }
        .into()
    }
}

/// `[name]` of `root` as its owner's struct, `None` when absent.
fn section<T: DeserializeOwned>(root: &toml::Table, name: &str, file: &str) -> Result<Option<T>> {
    let Some(v) = root.get(name) else {
        return Ok(None);
    };
    v.clone()
        .try_into()
        .map(Some)
        .map_err(|e: toml::de::Error| {
            anyhow!("{file}: [{name}] {}", key_message(&e.to_string())).into()
        })
}

/// The field of serde's "missing field `k`", if the message is that.
fn missing_field(message: &str) -> Option<&str> {
    message
        .trim()
        .strip_prefix("missing field `")
        .and_then(|r| r.strip_suffix('`'))
}

/// serde's "missing field `k`" in the words of a config file.
pub(crate) fn key_message(message: &str) -> String {
    match missing_field(message) {
        Some(key) => format!("{key} is missing (a required key, no default)"),
        None => message.trim().to_string(),
    }
}

/// As [`key_message`], for a field of the whole file (a section).
fn sections_message(message: &str) -> String {
    match missing_field(message) {
        Some(sec) => format!("the section [{sec}] is missing (a required section of the design)"),
        None => message.trim().to_string(),
    }
}
