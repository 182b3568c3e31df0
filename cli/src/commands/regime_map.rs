//! `facegear regime-map`: a two-parameter grid of labelled runs, written cell by cell as it
//! finishes, with shards, resume and merge, and the heat map of the classes.
//!
//! Files in `--out`: `map.json` (what was mapped: axes, tables, shard, integration and label
//! settings), `regime_map.csv` (one row per cell: its index c = i_y·n_x + i_x, the x and y values
//! in columns named with their units, the label and the numbers behind it), and
//! `regime_map.png`/`.svg`. Rows are appended as cells finish and rewritten sorted by the cell
//! index at the end, so a killed run keeps every finished cell and `--resume` runs the rest.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{bail, Context, Result};
use clap::Args;
use dynamics::{run_map, MapAxis, MapCell, MapSpec, MapTable, MapY, ModelParam, Shard};
use serde::{Deserialize, Serialize};
use table::StiffnessTable;

use super::dynamics::IntegrationArgs;
pub use super::regime_map_tables::MapInputs;
use crate::param_arg::ParamArg;
use crate::regime_map_store::{read_cells, write_cells, MAP, MAP_CSV};
pub use dynamics::map_store::{column, MapColouring, MapRecord, MapTableFile};

/// Arguments of `facegear regime-map`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root):\n  facegear regime-map --config examples/seed-helicopter.toml \\\n    --table examples/seed-helicopter-stiffness-synthetic.csv \\\n    --x speed-rpm --x-from 6000 --x-to 8000 --x-steps 8 \\\n    --y mesh-damping-ratio --y-from 0.02 --y-to 0.1 --y-steps 4 \\\n    --transient-periods 100 --record-periods 50 --out out/map"
)]
pub struct RegimeMapArgs {
    /// Configuration file.
    #[arg(long)]
    pub config: PathBuf,
    /// Mesh-stiffness table of every cell (with --y).
    #[arg(long, required_unless_present = "tables", conflicts_with = "tables")]
    pub table: Option<PathBuf>,
    /// Tables, comma-separated: the y axis is their float offsets (`float_offset_m` in each
    /// table's metadata), one row of the map per table.
    #[arg(long, conflicts_with_all = ["y", "y_from", "y_to", "y_steps"])]
    pub tables: Option<String>,
    /// The x parameter.
    #[arg(long, value_enum)]
    pub x: ParamArg,
    /// First x value.
    #[arg(allow_hyphen_values = true, long)]
    pub x_from: f64,
    /// Last x value.
    #[arg(allow_hyphen_values = true, long)]
    pub x_to: f64,
    /// Number of x values, both ends included.
    #[arg(allow_hyphen_values = true, long)]
    pub x_steps: usize,
    /// The y parameter (with --table).
    #[arg(long, value_enum, requires_all = ["y_from", "y_to", "y_steps", "table"])]
    pub y: Option<ParamArg>,
    /// First y value.
    #[arg(allow_hyphen_values = true, long)]
    pub y_from: Option<f64>,
    /// Last y value.
    #[arg(allow_hyphen_values = true, long)]
    pub y_to: Option<f64>,
    /// Number of y values, both ends included.
    #[arg(allow_hyphen_values = true, long)]
    pub y_steps: Option<usize>,
    /// Run only shard I/N (0-based I): the cells c with c mod N = I.
    #[arg(long)]
    pub shard: Option<String>,
    /// Go on with the map that --out holds: every kept row is checked first and the cells it
    /// cannot trust are run again.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Replace what --out holds (without it, a folder holding another map or a sweep is
    /// refused).
    #[arg(long)]
    pub force: bool,
    /// After the cells, locate the bifurcation points (fold, period doubling, Neimark–Sacker,
    /// grazing) by continuing the periodic branch in x at every y of the map, continue each
    /// point's curve in the two parameters (x, y) over the map (a map of one table), write
    /// `bifurcation_curves.csv` and draw them over the maps (a whole map only, not a shard).
    #[arg(long, conflicts_with = "shard")]
    pub curves: bool,
    /// The pictures of the map besides the classes and the dynamic factor (which are always
    /// drawn): `dynamic-root-stress` adds the largest dynamic root stress of the pinion and of
    /// the gear, `dynamic-contact-pressure` the largest dynamic contact pressure (both need a
    /// table with the FE stress columns).
    #[arg(long, value_enum, default_value_t = ColourBy::Class)]
    pub colour_by: ColourBy,
    #[command(flatten)]
    pub integration: IntegrationArgs,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// What the map's pictures are coloured by (`--colour-by`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ColourBy {
    /// The class of each cell (`regime_map.png`), always drawn.
    Class,
    /// The dynamic factor K_v (`regime_map_dynamic_factor.png`), always drawn.
    DynamicFactor,
    /// The largest dynamic root stress of the pinion and of the gear
    /// (`regime_map_dynamic_root_stress_pinion.png`, `…_gear.png`).
    DynamicRootStress,
    /// The largest dynamic contact pressure (`regime_map_dynamic_contact_pressure.png`).
    DynamicContactPressure,
}

impl ColourBy {
    /// Whether the colouring needs a table's stress columns.
    pub fn needs_stress(self) -> bool {
        MapColouring::from(self).needs_stress()
    }
}

/// The flag's value as the map's record keeps it.
impl From<ColourBy> for MapColouring {
    fn from(c: ColourBy) -> Self {
        match c {
            ColourBy::Class => MapColouring::Class,
            ColourBy::DynamicFactor => MapColouring::DynamicFactor,
            ColourBy::DynamicRootStress => MapColouring::DynamicRootStress,
            ColourBy::DynamicContactPressure => MapColouring::DynamicContactPressure,
        }
    }
}

/// The file of the located bifurcation curves (`--curves`).
pub const CURVES_CSV: &str = "bifurcation_curves.csv";

/// The axis label of a parameter name.
pub fn axis_label(name: &str) -> &'static str {
    match ModelParam::from_name(name) {
        Some(p) => p.label(),
        None => "float offset of the table (m)",
    }
}

/// Refuses `--colour-by` a stress on a table without the columns it needs.
fn check_stress_columns(colour_by: ColourBy, table: &StiffnessTable, source: &str) -> Result<()> {
    let stresses = dynamics::CycleStresses::from_table(table, source)?;
    let (has, columns) = match colour_by {
        ColourBy::DynamicRootStress => (
            stresses.as_ref().is_some_and(|s| s.has_root_stress()),
            "root_stress_pinion_pa, root_stress_gear_pa and normal_force_n",
        ),
        ColourBy::DynamicContactPressure => (
            stresses.as_ref().is_some_and(|s| s.has_contact_pressure()),
            "max_contact_pressure_pa and normal_force_n",
        ),
        ColourBy::Class | ColourBy::DynamicFactor => (true, ""),
    };
    if !has {
        let name = clap::ValueEnum::to_possible_value(&colour_by)
            .map(|v| v.get_name().to_string())
            .unwrap_or_default();
        bail!(
            "--colour-by {name}: {source} has no {columns} columns (a synthetic or analytic table); colour by a stress on a table from `facegear stiffness --method fe`, or use --colour-by class|dynamic-factor"
        );
    }
    Ok(())
}

/// Runs `facegear regime-map`.
pub fn run(args: RegimeMapArgs) -> Result<()> {
    let inputs = MapInputs::read(&args)?;
    run_with(args, inputs).map(|_| ())
}

/// As [`run`], on the tables in memory with the model parameters on each ([`MapInputs`];
/// `args.table` / `args.tables` only name them): `run` hands over the tables it computed
/// without reading their files back. Returns the map's cells (of its shard) by index.
///
/// # Errors
/// Invalid axes or flags, a folder holding another map, a failed write.
pub fn run_with(args: RegimeMapArgs, inputs: MapInputs) -> Result<BTreeMap<usize, MapCell>> {
    let MapInputs { tables, single } = inputs;
    let params = match (&single, tables.first()) {
        (Some(s), _) => s.2.clone(),
        (None, Some(t)) => t.params.clone(),
        (None, None) => bail!("give --table T (with --y) or --tables T1,T2,…"),
    };
    let x_param = args.x.param();
    let shard: Option<Shard> = args
        .shard
        .as_deref()
        .map(str::parse)
        .transpose()
        .context("--shard")?;
    let settings = args.integration.settings(false);
    settings.validate()?;
    let regime = args.integration.regime();
    let x = MapAxis {
        from: args.x_from,
        to: args.x_to,
        steps: args.x_steps,
    };
    // Every value of both axes is checked against its parameter's range before any run.
    for v in x.values("x axis").context("--x-from/--x-to/--x-steps")? {
        x_param
            .apply(&params, v, "--x-from/--x-to")
            .with_context(|| format!("--x {}", x_param.name()))?;
    }
    let record_y: (String, Option<MapAxis>) = match (&args.tables, args.y) {
        (Some(_), _) => ("float-offset".into(), None),
        (None, Some(y)) => {
            let y_param = y.param();
            if y_param == x_param {
                bail!("--x and --y are both {}: a map needs two parameters", x_param.name());
            }
            let axis = MapAxis {
                from: args.y_from.context("--y-from is required with --y")?,
                to: args.y_to.context("--y-to is required with --y")?,
                steps: args.y_steps.context("--y-steps is required with --y")?,
            };
            for v in axis.values("y axis").context("--y-from/--y-to/--y-steps")? {
                y_param
                    .apply(&params, v, "--y-from/--y-to")
                    .with_context(|| format!("--y {}", y_param.name()))?;
            }
            (y_param.name().into(), Some(axis))
        }
        (None, None) => bail!(
            "give the y axis: --y PARAM --y-from A --y-to B --y-steps N with --table T, or --tables T1,T2,… (the y axis is their float offsets)"
        ),
    };
    let record = MapRecord {
        x_param: x_param.name().into(),
        x,
        y_param: record_y.0.clone(),
        y: record_y.1,
        tables: tables
            .iter()
            .map(|t| MapTableFile {
                path: t.path.display().to_string(),
                float_offset_m: t.float_offset_m,
            })
            .collect(),
        table: single.as_ref().map(|s| s.0.display().to_string()),
        shard: args.shard.clone(),
        settings: settings.clone(),
        regime,
        colour_by: args
            .colour_by
            .needs_stress()
            .then_some(args.colour_by.into()),
    };
    let sources: Vec<String> = tables
        .iter()
        .map(|t| t.path.display().to_string())
        .collect();
    let table_refs: Vec<MapTable<'_>> = tables
        .iter()
        .zip(&sources)
        .map(|(t, s)| MapTable {
            y: t.float_offset_m,
            table: &t.table,
            source: s.as_str(),
            gear_mean_contact_radius_m: t.params.gear_mean_contact_radius_m,
        })
        .collect();
    let single_source = single.as_ref().map(|s| s.0.display().to_string());
    let y = match (&single, &single_source) {
        (Some((_, table, _)), Some(source)) => MapY::Param {
            param: ModelParam::from_name(&record.y_param).context("y parameter")?,
            axis: record.y.context("y axis")?,
            table: (table, source.as_str()),
        },
        _ => MapY::Tables(&table_refs),
    };
    // Stress colouring needs the stress columns on every table of the map: refused before any
    // cell runs rather than drawn empty.
    if args.colour_by.needs_stress() {
        let all: Vec<(&StiffnessTable, String)> = match &single {
            Some((path, table, _)) => vec![(table, path.display().to_string())],
            None => tables
                .iter()
                .map(|t| (&t.table, t.path.display().to_string()))
                .collect(),
        };
        for (table, source) in all {
            check_stress_columns(args.colour_by, table, &source)?;
        }
    }
    let spec = MapSpec {
        x_param,
        x,
        y,
        shard,
    };
    let dir = &args.out;
    let _lock = crate::out_dir::OutDirLock::acquire(dir)?;
    let kept = crate::regime_map_store::claim(dir, &record, args.resume, args.force)?;
    crate::io::write_json_atomic(&dir.join(MAP), &record)?;
    write_cells(dir, &record, &kept, None)?;
    let done: BTreeSet<usize> = kept.keys().copied().collect();
    let file = OpenOptions::new()
        .append(true)
        .open(dir.join(MAP_CSV))
        .with_context(|| format!("opening {} for appending", dir.join(MAP_CSV).display()))?;
    let file = Mutex::new(file);
    let todo = record.shard_cells()?.len() - done.len();
    let pb = crate::progress::bar(todo as u64, "regime-map cells");
    let write_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    run_map(
        &params,
        &spec,
        &settings,
        &regime,
        &done,
        |cell: MapCell| {
            if let Some(e) = &cell.error {
                pb.println(format!(
                    "warning: cell {} ({} = {}, {} = {}): failed: {e}",
                    cell.index, record.x_param, cell.x, record.y_param, cell.y
                ));
            }
            let line = crate::regime_map_store::row_line(&cell);
            let result = file
                .lock()
                .map_err(|_| anyhow::anyhow!("writer lock poisoned"))
                .and_then(|mut f| {
                    f.write_all(line.as_bytes())?;
                    f.flush()?;
                    Ok(())
                });
            if let Err(e) = result {
                if let Ok(mut slot) = write_error.lock() {
                    slot.get_or_insert(e.context(format!("writing to {}", dir.display())));
                }
            }
            pb.inc(1);
        },
    )?;
    pb.finish_and_clear();
    if let Some(e) = write_error.into_inner().ok().flatten() {
        return Err(e);
    }
    drop(file);
    let (cells, _) = read_cells(dir, &record)?;
    let curves = if args.curves {
        let (c, traced, without_p1) = crate::regime_map_curves::map_curves(
            &record,
            &cells,
            &params,
            single.as_ref(),
            &tables,
        )?;
        let (xc, yc) = record.columns();
        let mut text = dynamics::curves_csv(&c, traced.as_ref(), &xc, &yc);
        for y in without_p1 {
            text +=
                &format!("# row {yc} = {y}: no cell labelled P1 to start the continuation from\n");
        }
        crate::io::write_atomic(&dir.join(CURVES_CSV), text.as_bytes())?;
        Some((c, traced))
    } else {
        None
    };
    write_cells(
        dir,
        &record,
        &cells,
        curves.as_ref().map(|(c, t)| (c, t.as_ref())),
    )?;
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for c in cells.values() {
        *counts.entry(c.motion.to_string()).or_default() += 1;
    }
    println!(
        "{} cells ({} run now); classes: {}; wrote {}",
        cells.len(),
        todo,
        counts
            .iter()
            .map(|(k, v)| format!("{k} ×{v}"))
            .collect::<Vec<_>>()
            .join(", "),
        dir.display()
    );
    Ok(cells)
}

/// Whether a folder holds a regime map.
pub fn holds_map(dir: &Path) -> bool {
    dir.join(MAP).exists()
}
