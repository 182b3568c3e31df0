//! What a command writes into its output folder.
//!
//! [`SWEEP_OUTPUTS`] and [`REGIME_MAP_OUTPUTS`] are the one list of every file `bifurcation` and
//! `regime-map` write into their folder, data files and pictures (a picture stem is drawn as
//! `.png` and `.svg`). `--force` removes the whole list, so no picture of an earlier run (a
//! dynamic-stress or dynamic-factor picture of a run coloured otherwise, two-parameter curves of a
//! run with `--curves`) is left beside the new data; a test runs both commands in every colouring
//! and checks that they write nothing outside their list.

use std::fs;
use std::path::Path;

use anyhow::{Context, Result};

/// Every file one command writes into its output folder (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FolderOutputs {
    /// The data files; the first ones (`record`) say that the folder holds the command's run.
    pub data: &'static [&'static str],
    /// How many of `data`, from the first, mark the folder as holding a run of the command.
    pub record: usize,
    /// The pictures, by stem: each is `stem.png` and `stem.svg`.
    pub pictures: &'static [&'static str],
}

/// What `bifurcation` writes (`sweep_folder`, `bifurcation_diagram`).
pub const SWEEP_OUTPUTS: FolderOutputs = FolderOutputs {
    data: &[
        dynamics::sweep_store::SWEEP,
        dynamics::sweep_store::BIFURCATION,
        dynamics::sweep_store::REGIMES,
        dynamics::sweep_store::FINAL_STATES,
        dynamics::sweep_store::REGIME_INTERVALS,
    ],
    record: 4,
    pictures: &[
        "bifurcation",
        crate::bifurcation_diagram::DYNAMIC_STRESS_STEM,
    ],
};

/// What `regime-map` writes (`regime_map_store`, `commands::regime_map`): the regimes, the
/// dynamic factor (always), the stresses (per `--colour-by`) and the curves (`--curves`).
pub const REGIME_MAP_OUTPUTS: FolderOutputs = FolderOutputs {
    data: &[
        crate::regime_map_store::MAP,
        crate::regime_map_store::MAP_CSV,
        crate::commands::regime_map::CURVES_CSV,
    ],
    record: 1,
    pictures: &[
        "regime_map",
        "regime_map_dynamic_factor",
        "regime_map_dynamic_root_stress_pinion",
        "regime_map_dynamic_root_stress_gear",
        "regime_map_dynamic_contact_pressure",
    ],
};

impl FolderOutputs {
    /// Every file name of the list.
    pub fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = self.data.iter().map(|f| f.to_string()).collect();
        for stem in self.pictures {
            v.push(format!("{stem}.png"));
            v.push(format!("{stem}.svg"));
        }
        v
    }

    /// Whether `dir` holds a run of the command (one of its record files).
    pub fn holds_run(&self, dir: &Path) -> bool {
        self.data[..self.record]
            .iter()
            .any(|f| dir.join(f).exists())
    }

    /// Removes every file of the list from `dir` (`--force`), returning how many there were.
    ///
    /// # Errors
    /// A file exists and cannot be removed (the error names it).
    pub fn remove(&self, dir: &Path) -> Result<usize> {
        let mut removed = 0;
        for f in self.files() {
            let p = dir.join(&f);
            if p.exists() {
                fs::remove_file(&p)
                    .with_context(|| format!("removing {} (--force)", p.display()))?;
                removed += 1;
            }
        }
        Ok(removed)
    }
}
