//! A regime-map folder on disk: who may write into it, its rows read back and checked, written
//! sorted with the heat map, and the shards of one map merged.
//!
//! Every kept row is checked before it is trusted (`--resume`, `merge`): it parses, its cell is
//! in the shard, its x and y are the grid's values at that cell (written with a round-trip
//! format, so they compare exactly), its label is a known class, and no other row has its cell.
//! A row that fails is reported and its cell runs again (resume) or the shard is refused
//! (merge). The rows' text, its reading and those checks are [`dynamics::map_store`]'s; this
//! file places the folder's files, draws the heat maps and merges shards.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context, Result};
use dynamics::map_store::merge::untrusted_list;
use dynamics::map_store::{
    map_file_text, map_header, map_row_line, merge_shards, read_map_rows, MapGrid, ShardRows,
};
use dynamics::MapCell;

use crate::commands::regime_map::{axis_label, MapColouring, MapRecord};
use crate::plot_regime_map::{
    bin_label, binned_legend, class_legend, save_heat_map, stress_edges_mpa, CurveOverlay, HeatCell,
};

/// The record of a map folder.
pub const MAP: &str = dynamics::map_store::MAP_JSON;
pub use dynamics::map_store::MAP_CSV;
/// The rows of a map folder that check, by cell, and those that do not (line number, why).
pub type ReadCells = dynamics::map_store::MapRows;

/// The CSV line of a cell (newline-terminated; [`dynamics::map_store::map_row_line`]).
pub fn row_line(c: &MapCell) -> String {
    map_row_line(c)
}

fn header(record: &MapRecord) -> String {
    let (x, y) = record.columns();
    map_header(&x, &y)
}

/// Reads `regime_map.csv` of a folder ([`dynamics::map_store::read_map_rows`]): the rows that
/// check, by cell, and the rows that do not (their line number and why). A last line not ended
/// by a newline (cut by a kill) is left out.
///
/// # Errors
/// The file cannot be read, or its header is not this map's.
pub fn read_cells(dir: &Path, record: &MapRecord) -> Result<ReadCells> {
    let path = dir.join(MAP_CSV);
    if !path.exists() {
        return Ok((BTreeMap::new(), Vec::new()));
    }
    let text = crate::io::read_text(&path)?;
    let (xs, ys) = record.grid()?;
    let cells = record.shard_cells()?;
    let grid = MapGrid {
        xs: &xs,
        ys: &ys,
        cells: &cells,
    };
    Ok(read_map_rows(
        &path.display().to_string(),
        text,
        &header(record),
        grid,
    )?)
}

/// Writes `regime_map.csv` sorted by cell (atomically) and the heat map of the cells.
///
/// # Errors
/// A file or drawing error.
pub fn write_cells(
    dir: &Path,
    record: &MapRecord,
    cells: &BTreeMap<usize, MapCell>,
    curves: Option<(
        &dynamics::BifurcationCurves,
        Option<&dynamics::TracedCurves>,
    )>,
) -> Result<()> {
    let text = map_file_text(&header(record), cells);
    crate::io::write_atomic(&dir.join(MAP_CSV), text.as_bytes())?;
    if cells.is_empty() {
        return Ok(());
    }
    let (xs, ys) = record.grid()?;
    let heat: Vec<HeatCell> = cells
        .values()
        .map(|c| HeatCell {
            x: c.x,
            y: c.y,
            class: c.motion.to_string(),
        })
        .collect();
    let on = match (&record.table, record.tables.len()) {
        (Some(t), _) => format!("table {}", file_name(t)),
        (None, n) => format!("{n} tables (one per float)"),
    };
    let title = format!(
        "Regimes from rest, {on}, {} ({} of {} cells)",
        integrator_words(record),
        cells.len(),
        xs.len() * ys.len()
    );
    let labels = (axis_label(&record.x_param), axis_label(&record.y_param));
    let overlay = curves
        .map(|(rows, traced)| overlay_of(rows, traced))
        .unwrap_or_default();
    save_heat_map(
        &dir.join("regime_map"),
        &title,
        labels,
        (&xs, &ys),
        &heat,
        &class_legend(&heat),
        &overlay,
    )?;
    // The dynamic factor K_v = max mesh force / static mesh force of each cell, binned.
    let edges = DYNAMIC_FACTOR_BINS;
    let kv: Vec<HeatCell> = cells
        .values()
        .map(|c| HeatCell {
            x: c.x,
            y: c.y,
            class: c
                .dynamic_factor
                .map_or("no value".into(), |k| bin_label(k, &edges, "")),
        })
        .collect();
    let mut legend = binned_legend(&edges, "");
    if kv.iter().any(|c| c.class == "no value") {
        legend.push(("no value".into(), plotters::style::RGBColor(190, 190, 190)));
    }
    save_heat_map(
        &dir.join("regime_map_dynamic_factor"),
        &title.replacen("Regimes", "Dynamic factor", 1),
        labels,
        (&xs, &ys),
        &kv,
        &legend,
        &overlay,
    )?;
    type Pick = fn(&dynamics::DynamicStressMax) -> Option<f64>;
    let stress_maps: Vec<(&str, &str, Pick)> = match record.colour_by {
        Some(MapColouring::DynamicRootStress) => vec![
            (
                "regime_map_dynamic_root_stress_pinion",
                "Dynamic root stress of the pinion",
                |d| d.root_stress_pinion_pa,
            ),
            (
                "regime_map_dynamic_root_stress_gear",
                "Dynamic root stress of the gear",
                |d| d.root_stress_gear_pa,
            ),
        ],
        Some(MapColouring::DynamicContactPressure) => vec![(
            "regime_map_dynamic_contact_pressure",
            "Dynamic contact pressure",
            |d| d.contact_pressure_pa,
        )],
        _ => Vec::new(),
    };
    for (stem, words, pick) in stress_maps {
        let value = |c: &MapCell| c.dynamic_stress.as_ref().and_then(pick).map(|v| v * 1e-6);
        let values: Vec<f64> = cells.values().filter_map(value).collect();
        // Eight bins of round size over the values (MPa).
        let edges = stress_edges_mpa(&values, 8);
        let heat: Vec<HeatCell> = cells
            .values()
            .map(|c| HeatCell {
                x: c.x,
                y: c.y,
                class: value(c).map_or("no value".into(), |v| bin_label(v, &edges, " MPa")),
            })
            .collect();
        let mut legend = binned_legend(&edges, " MPa");
        if heat.iter().any(|c| c.class == "no value") {
            legend.push(("no value".into(), plotters::style::RGBColor(190, 190, 190)));
        }
        save_heat_map(
            &dir.join(stem),
            &format!("{words}, largest over the record, {on}"),
            labels,
            (&xs, &ys),
            &heat,
            &legend,
            &overlay,
        )?;
    }
    Ok(())
}

/// The curves over the map: with `traced`, each continued curve as a line and the located
/// row points as markers of their type; without (a map over tables), the row points of
/// [`dynamics::bifurcation_curves()`] linked from row to row, a marker at each.
fn overlay_of(
    rows: &dynamics::BifurcationCurves,
    traced: Option<&dynamics::TracedCurves>,
) -> Vec<CurveOverlay> {
    let Some(traced) = traced else {
        return (0..rows.curve_count())
            .filter_map(|id| {
                let pts: Vec<_> = rows.points.iter().filter(|p| p.curve == id).collect();
                let first = pts.first()?;
                let xy: Vec<(f64, f64)> = pts.iter().map(|p| (p.x, p.y)).collect();
                Some(CurveOverlay {
                    kind: first.kind.name().to_string(),
                    line: xy.clone(),
                    markers: xy,
                })
            })
            .collect();
    };
    let mut out: Vec<CurveOverlay> = traced
        .curves
        .iter()
        .map(|c| CurveOverlay {
            kind: c.condition.kind().name().to_string(),
            line: c.points.iter().map(|p| (p.x, p.y)).collect(),
            // One marker of its type at the curve's middle point names the line's type.
            markers: c
                .points
                .get(c.points.len() / 2)
                .map(|p| vec![(p.x, p.y)])
                .unwrap_or_default(),
        })
        .collect();
    for p in &rows.points {
        out.push(CurveOverlay {
            kind: p.kind.name().to_string(),
            line: Vec::new(),
            markers: vec![(p.x, p.y)],
        });
    }
    out
}

/// The bin edges of the dynamic-factor map.
const DYNAMIC_FACTOR_BINS: [f64; 8] = [1.0, 1.05, 1.1, 1.25, 1.5, 2.0, 3.0, 5.0];

fn file_name(path: &str) -> String {
    Path::new(path)
        .file_name()
        .map_or(path.to_string(), |f| f.to_string_lossy().into_owned())
}

fn integrator_words(record: &MapRecord) -> String {
    match record.settings.integrator {
        dynamics::Integrator::Rk4 => {
            format!("RK4, {} steps/period", record.settings.steps_per_period)
        }
        dynamics::Integrator::Dopri5 => format!("dopri5, rtol {:e}", record.settings.rtol),
    }
}

fn remove_map(dir: &Path) -> Result<()> {
    crate::folder_outputs::REGIME_MAP_OUTPUTS
        .remove(dir)
        .map(|_| ())
}

fn read_record(dir: &Path) -> Result<MapRecord> {
    let path = dir.join(MAP);
    let text = crate::io::read_text(&path)?;
    serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

/// Takes `dir` for `record` and returns the cells it keeps: a folder holding nothing is taken;
/// one holding this map only with `--resume` (its rows checked, the untrusted ones named and
/// run again); one holding another map or a sweep only with `--force` (which removes it).
///
/// # Errors
/// The folder holds something else and neither flag allows it; a file cannot be read.
pub fn claim(
    dir: &Path,
    record: &MapRecord,
    resume: bool,
    force: bool,
) -> Result<BTreeMap<usize, MapCell>> {
    crate::io::ensure_dir(dir)?;
    if crate::sweep_folder::holds_sweep(dir) {
        if !force {
            bail!(
                "{} holds a bifurcation sweep; write the map into another folder, or pass --force to replace it",
                dir.display()
            );
        }
        crate::sweep_folder::remove_sweep(dir)?;
    }
    if !dir.join(MAP).exists() {
        return Ok(BTreeMap::new());
    }
    if force {
        remove_map(dir)?;
        return Ok(BTreeMap::new());
    }
    let old = read_record(dir)?;
    if !old.same_map(record) || old.shard != record.shard {
        bail!(
            "{} holds another regime map ({} × {}, shard {}); write into another folder, or pass --force to replace it",
            dir.display(),
            old.x_param,
            old.y_param,
            old.shard.as_deref().unwrap_or("none")
        );
    }
    let (kept, untrusted) = read_cells(dir, record)?;
    if !resume {
        bail!(
            "{} holds this regime map ({} of {} cells done); pass --resume to go on, or --force to start again",
            dir.display(),
            kept.len(),
            record.shard_cells()?.len()
        );
    }
    if !untrusted.is_empty() {
        eprintln!(
            "warning: {}: {} row(s) cannot be trusted and their cells run again: {}",
            dir.join(MAP_CSV).display(),
            untrusted.len(),
            untrusted_list(&untrusted)
        );
    }
    Ok(kept)
}

/// Merges the shard folders `dirs` of one map into `out` (see `facegear merge`).
///
/// # Errors
/// Shards of different maps, a shard with a row that cannot be trusted, a cell in two shards,
/// cells in none (unless `allow_partial`), or `out` holding something else (unless `force`).
pub fn merge(
    dirs: &[std::path::PathBuf],
    out: &Path,
    allow_partial: bool,
    force: bool,
) -> Result<()> {
    let mut shards = Vec::with_capacity(dirs.len());
    for dir in dirs {
        let record = read_record(dir)?;
        let rows = read_cells(dir, &record)?;
        shards.push(ShardRows {
            name: dir.display().to_string(),
            record,
            rows,
        });
    }
    let dynamics::map_store::MergedMap {
        record: rec,
        cells: all,
        missing,
        grid_cells,
    } = merge_shards(shards, allow_partial)?;
    let _lock = crate::out_dir::OutDirLock::acquire(out)?;
    claim(out, &rec, false, force)?;
    crate::io::write_json_atomic(&out.join(MAP), &rec)?;
    write_cells(out, &rec, &all, None)?;
    if !missing.is_empty() {
        eprintln!(
            "warning: --allow-partial: {} of {} cells are in none of the shards",
            missing.len(),
            grid_cells
        );
    }
    println!(
        "merged {} shard(s): {} cells; wrote {}",
        dirs.len(),
        all.len(),
        out.display()
    );
    Ok(())
}
