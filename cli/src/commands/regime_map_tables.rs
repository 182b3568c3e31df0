//! The tables of `facegear regime-map` with the model parameters on each: read from the files
//! its flags name (`--table`, `--tables`), or handed over in memory by `facegear run`.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use table::StiffnessTable;

use super::regime_map::RegimeMapArgs;
use crate::config::ConfigFile;

/// A table of a float axis with the model parameters on it (R_g from its load centre).
pub struct FloatTable {
    pub path: PathBuf,
    pub table: StiffnessTable,
    pub float_offset_m: f64,
    pub params: dynamics::DynamicsParams,
}

/// The tables of a map with the model parameters on each: one table for a parameter y axis, or
/// the tables of a float axis sorted by their float.
pub struct MapInputs {
    pub(super) tables: Vec<FloatTable>,
    pub(super) single: Option<(PathBuf, StiffnessTable, dynamics::DynamicsParams)>,
}

impl MapInputs {
    /// Reads the tables `args` names (`--tables` wins over `--table`), each with the config
    /// (refused: a table of `--tables` without `float_offset_m`, or two with the same float).
    ///
    /// # Errors
    /// An unreadable config or table, a refused table.
    pub fn read(args: &RegimeMapArgs) -> Result<Self> {
        let mut tables: Vec<FloatTable> = Vec::new();
        if let Some(list) = &args.tables {
            for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
                let path = PathBuf::from(item);
                let (params, table) =
                    super::dynamics::load_inputs(&args.config, &path).context("--tables")?;
                push_float_table(&mut tables, path, table, params)?;
            }
            finish_float_tables(&mut tables)?;
        }
        let single = match &args.table {
            Some(path) if args.tables.is_none() => {
                let (params, table) = super::dynamics::load_inputs(&args.config, path)?;
                Some((path.clone(), table, params))
            }
            _ => None,
        };
        Ok(Self { tables, single })
    }

    /// The tables of a float axis in memory, named by their paths, with `cfg`'s parameters on
    /// each (as [`MapInputs::read`] checks them).
    ///
    /// # Errors
    /// `cfg` lacks `[dynamics]` keys; a refused table.
    pub fn float_axis(cfg: &ConfigFile, given: Vec<(PathBuf, StiffnessTable)>) -> Result<Self> {
        let mut tables = Vec::new();
        for (path, table) in given {
            let (params, table) =
                super::dynamics::inputs_from(cfg, table, &path.display().to_string())
                    .context("--tables")?;
            push_float_table(&mut tables, path, table, params)?;
        }
        finish_float_tables(&mut tables)?;
        Ok(Self {
            tables,
            single: None,
        })
    }

    /// One table in memory for a parameter y axis, named by its path, with `cfg`'s parameters.
    ///
    /// # Errors
    /// `cfg` lacks `[dynamics]` keys or its values are out of range.
    pub fn one_table(cfg: &ConfigFile, path: PathBuf, table: StiffnessTable) -> Result<Self> {
        let (params, table) =
            super::dynamics::inputs_from(cfg, table, &path.display().to_string())?;
        Ok(Self {
            tables: Vec::new(),
            single: Some((path, table, params)),
        })
    }
}

/// Adds a table of a float axis (refused: no `float_offset_m`, or the float of another table).
fn push_float_table(
    out: &mut Vec<FloatTable>,
    path: PathBuf,
    table: StiffnessTable,
    params: dynamics::DynamicsParams,
) -> Result<()> {
    let float = table.meta.float_offset_m.with_context(|| {
        format!(
            "--tables: {} has no `# float_offset_m:` line; the y axis of a table map is the tables' float offsets (write tables with `facegear stiffness`)",
            path.display()
        )
    })?;
    if let Some(other) = out.iter().find(|t| t.float_offset_m == float) {
        bail!(
            "--tables: {} and {} have the same float_offset_m = {float:e} m; each table must be another float",
            other.path.display(),
            path.display()
        );
    }
    out.push(FloatTable {
        path,
        table,
        float_offset_m: float,
        params,
    });
    Ok(())
}

/// Refuses an empty float axis and sorts it by the float.
fn finish_float_tables(out: &mut [FloatTable]) -> Result<()> {
    if out.is_empty() {
        bail!("--tables: no table given (a comma-separated list of stiffness tables)");
    }
    out.sort_by(|a, b| a.float_offset_m.total_cmp(&b.float_offset_m));
    Ok(())
}
