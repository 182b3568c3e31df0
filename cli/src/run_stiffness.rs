//! The stiffness stage of `facegear run`: the tables of the standard and the floated mesh,
//! handed over in memory with the paths they were written to, and the unmodified copy of a
//! modified design's config.

use std::path::Path;

use anyhow::{Context, Result};

use crate::commands::stiffness::{StiffnessArgs, StiffnessMethod, WrittenTable};
use crate::config::ConfigFile;

/// Stage 2 of `run`: the stiffness tables of the standard mesh (float 0) and of the floated
/// mesh (`float_mm`) into `dir`, the compliance computed once for both; returns them with their
/// paths as `stiffness` wrote them (the same table twice for an unfloated design, which has
/// one). The tables are handed over in memory and named by the paths written, never by a name
/// rebuilt from the float, so any float, 3 µm as well as 0.1 mm, gets its own table beside the
/// standard one.
///
/// # Errors
/// As `facegear stiffness`; a stage that did not write the tables it was asked for.
pub fn stiffness_stage(
    config: &ConfigFile,
    float_mm: f64,
    positions: Option<usize>,
    method: StiffnessMethod,
    dir: &Path,
) -> Result<(WrittenTable, WrittenTable)> {
    let floats = if float_mm == 0.0 {
        vec![0.0]
    } else {
        vec![0.0, float_mm]
    };
    let written = crate::commands::stiffness::run_with(
        config,
        StiffnessArgs {
            config: config.path.clone(),
            float_mm: floats.clone(),
            torque_n_m: Vec::new(),
            // One torque: no loaded TE over load, so no peak-to-peak refinement.
            pp_tolerance_m: fem::lte_extrema::ExtremaSettings::default().tolerance_m,
            pp_max_levels: fem::lte_extrema::ExtremaSettings::default().max_levels,
            positions,
            method,
            vtk: None,
            out: dir.to_path_buf(),
        },
    )
    .context("stage stiffness")?;
    let of = |f: f64| {
        written
            .iter()
            .find(|w| w.float_mm == f)
            .cloned()
            .with_context(|| format!("stage stiffness wrote no table for float {f} mm"))
    };
    Ok((of(0.0)?, of(float_mm)?))
}

/// The config text without its `[modification]` section (and its subtables), everything else
/// kept (`toml_edit`).
///
/// # Errors
/// The text is not TOML.
pub fn without_modification(text: &str, file: &str) -> Result<String> {
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .with_context(|| format!("parsing {file} as TOML"))?;
    doc.remove("modification");
    Ok(doc.to_string())
}
