//! A regime-map folder on disk: who may write into it, its rows read back and checked, written
//! sorted with the heat map, and the shards of one map merged.
//!
//! Every kept row is checked before it is trusted (`--resume`, `merge`): it parses, its cell is
//! in the shard, its x and y are the grid's values at that cell (written with a round-trip
//! format, so they compare exactly), its label is a known class, and no other row has its cell.
//! A row that fails is reported and its cell runs again (resume) or the shard is refused
//! (merge).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use anyhow::{bail, Context, Result};
use dynamics::{MapCell, Motion};

use crate::commands::regime_map::{axis_label, ColourBy, MapRecord};
use crate::plot_regime_map::{
    bin_label, binned_legend, class_legend, save_heat_map, stress_edges_mpa, CurveOverlay, HeatCell,
};

/// The record of a map folder.
pub const MAP: &str = "map.json";
/// The rows of a map folder.
pub const MAP_CSV: &str = "regime_map.csv";
/// The files a map folder holds (what `--force` removes).
const MAP_FILES: [&str; 4] = [MAP, MAP_CSV, "regime_map.png", "regime_map.svg"];
/// The columns after the cell and its x and y.
const TAIL: &str = "motion,period,lyapunov_per_s,contact_loss_fraction,dynamic_factor,lambda_rms_m,accuracy_passed,max_abs_multiplier,error,dynamic_root_stress_pinion_pa,dynamic_root_stress_gear_pa,dynamic_contact_pressure_pa";
/// The fields of a row.
const FIELDS: usize = 15;
/// The rows of a map folder that check, by cell, and those that do not (line number, why).
pub type ReadCells = (BTreeMap<usize, MapCell>, Vec<(usize, String)>);

/// How many untrusted rows a message lists.
const SHOWN: usize = 10;

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:?}"))
}

/// The CSV line of a cell (newline-terminated).
pub fn row_line(c: &MapCell) -> String {
    let period = match c.motion {
        Motion::Periodic(n) => n.to_string(),
        _ => String::new(),
    };
    let error = c.error.as_deref().unwrap_or("");
    // The error text is the only free text: quote it as CSV does.
    let error = if error.contains([',', '"', '\n', '\r']) {
        format!(
            "\"{}\"",
            error.replace('"', "\"\"").replace(['\n', '\r'], " ")
        )
    } else {
        error.to_string()
    };
    let d = c.dynamic_stress;
    format!(
        "{},{:?},{:?},{},{period},{},{},{},{},{},{},{error},{},{},{}\n",
        c.index,
        c.x,
        c.y,
        c.motion,
        opt(c.lyapunov_per_s),
        opt(c.contact_loss_fraction),
        opt(c.dynamic_factor),
        opt(c.lambda_rms_m),
        c.accuracy_passed.map_or(String::new(), |b| b.to_string()),
        opt(c.max_abs_multiplier),
        opt(d.and_then(|d| d.root_stress_pinion_pa)),
        opt(d.and_then(|d| d.root_stress_gear_pa)),
        opt(d.and_then(|d| d.contact_pressure_pa)),
    )
}

fn header(record: &MapRecord) -> String {
    let (x, y) = record.columns();
    format!("cell,{x},{y},{TAIL}\n")
}

/// Reads `regime_map.csv` of a folder: the rows that check, by cell, and the rows that do not
/// (their line number and why). A last line not ended by a newline (cut by a kill) is left out.
///
/// # Errors
/// The file cannot be read, or its header is not this map's.
pub fn read_cells(dir: &Path, record: &MapRecord) -> Result<ReadCells> {
    let path = dir.join(MAP_CSV);
    let mut kept = BTreeMap::new();
    let mut untrusted = Vec::new();
    if !path.exists() {
        return Ok((kept, untrusted));
    }
    let mut text = crate::io::read_text(&path)?;
    match text.rfind('\n') {
        Some(i) if i + 1 < text.len() => {
            untrusted.push((text.lines().count(), "a line cut by a kill".to_string()));
            text.truncate(i + 1);
        }
        Some(_) => {}
        None => text.clear(),
    }
    let mut lines = text.lines();
    let expected = header(record);
    match lines.next() {
        None => return Ok((kept, untrusted)),
        Some(h) if h == expected.trim_end() => {}
        Some(h) => bail!(
            "{}: header `{h}` is not this map's (`{}`); replace it with --force",
            path.display(),
            expected.trim_end()
        ),
    }
    let (xs, ys) = record.grid()?;
    let cells = record.shard_cells()?;
    let mut seen: BTreeSet<usize> = BTreeSet::new();
    let mut twice: BTreeSet<usize> = BTreeSet::new();
    for (n, line) in lines.enumerate() {
        let line_no = n + 2;
        match parse_row(line, &xs, &ys, &cells) {
            Ok(cell) => {
                if !seen.insert(cell.index) {
                    twice.insert(cell.index);
                    untrusted.push((
                        line_no,
                        format!("cell {} is on another row too", cell.index),
                    ));
                } else {
                    kept.insert(cell.index, cell);
                }
            }
            Err(e) => untrusted.push((line_no, e)),
        }
    }
    for c in twice {
        kept.remove(&c);
    }
    Ok((kept, untrusted))
}

fn parse_row(
    line: &str,
    xs: &[f64],
    ys: &[f64],
    cells: &BTreeSet<usize>,
) -> std::result::Result<MapCell, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes());
    let rec = reader
        .records()
        .next()
        .ok_or("an empty line")?
        .map_err(|e| format!("not CSV: {e}"))?;
    if rec.len() != FIELDS {
        return Err(format!("{} fields, the header has {FIELDS}", rec.len()));
    }
    let num = |i: usize, what: &str| -> std::result::Result<Option<f64>, String> {
        let s = &rec[i];
        if s.is_empty() {
            return Ok(None);
        }
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .map(Some)
            .ok_or_else(|| format!("{what} `{s}` is not a finite number"))
    };
    let index: usize = rec[0]
        .parse()
        .map_err(|_| format!("cell `{}` is not an index", &rec[0]))?;
    if !cells.contains(&index) {
        return Err(format!("cell {index} is not a cell of this map's shard"));
    }
    let (ix, iy) = (index % xs.len(), index / xs.len());
    let x = num(1, "x")?.ok_or("no x")?;
    let y = num(2, "y")?.ok_or("no y")?;
    if x != xs[ix] || y != ys[iy] {
        return Err(format!(
            "cell {index} is at ({:?}, {:?}) on the grid, the row says ({x:?}, {y:?})",
            xs[ix], ys[iy]
        ));
    }
    let motion: Motion = rec[3]
        .parse()
        .map_err(|_| format!("label `{}` is not a class", &rec[3]))?;
    let accuracy_passed = match &rec[9] {
        "" => None,
        "true" => Some(true),
        "false" => Some(false),
        other => return Err(format!("accuracy_passed `{other}` is not true or false")),
    };
    Ok(MapCell {
        index,
        x,
        y,
        motion,
        lyapunov_per_s: num(5, "lyapunov_per_s")?,
        contact_loss_fraction: num(6, "contact_loss_fraction")?,
        dynamic_factor: num(7, "dynamic_factor")?,
        lambda_rms_m: num(8, "lambda_rms_m")?,
        accuracy_passed,
        max_abs_multiplier: num(10, "max_abs_multiplier")?,
        error: (!rec[11].is_empty()).then(|| rec[11].to_string()),
        dynamic_stress: dynamic_stress(
            num(12, "dynamic_root_stress_pinion_pa")?,
            num(13, "dynamic_root_stress_gear_pa")?,
            num(14, "dynamic_contact_pressure_pa")?,
        ),
    })
}

/// The stresses of a row back as the cell had them (none when all three are empty).
fn dynamic_stress(
    pinion: Option<f64>,
    gear: Option<f64>,
    pressure: Option<f64>,
) -> Option<dynamics::DynamicStressMax> {
    (pinion.is_some() || gear.is_some() || pressure.is_some()).then_some(
        dynamics::DynamicStressMax {
            root_stress_pinion_pa: pinion,
            root_stress_gear_pa: gear,
            contact_pressure_pa: pressure,
        },
    )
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
    let mut text = header(record);
    for c in cells.values() {
        text.push_str(&row_line(c));
    }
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
        Some(ColourBy::DynamicRootStress) => vec![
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
        Some(ColourBy::DynamicContactPressure) => vec![(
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
    for f in MAP_FILES {
        let p = dir.join(f);
        if p.exists() {
            std::fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
        }
    }
    Ok(())
}

fn read_record(dir: &Path) -> Result<MapRecord> {
    let path = dir.join(MAP);
    let text = crate::io::read_text(&path)?;
    serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

fn list(untrusted: &[(usize, String)]) -> String {
    let mut s: Vec<String> = untrusted
        .iter()
        .take(SHOWN)
        .map(|(line, why)| format!("line {line}: {why}"))
        .collect();
    if untrusted.len() > SHOWN {
        s.push(format!("… and {} more", untrusted.len() - SHOWN));
    }
    s.join("; ")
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
            list(&untrusted)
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
    let first = read_record(&dirs[0])?;
    let mut all: BTreeMap<usize, MapCell> = BTreeMap::new();
    for dir in dirs {
        let rec = read_record(dir)?;
        if !rec.same_map(&first) {
            bail!(
                "{}: a different regime map than {} (axes, tables or settings differ)",
                dir.display(),
                dirs[0].display()
            );
        }
        let (kept, untrusted) = read_cells(dir, &rec)?;
        if !untrusted.is_empty() {
            bail!(
                "{}: {} row(s) cannot be trusted ({}); run `facegear regime-map … --resume` on that shard first",
                dir.display(),
                untrusted.len(),
                list(&untrusted)
            );
        }
        for (c, cell) in kept {
            if all.insert(c, cell).is_some() {
                bail!("{}: cell {c} is also in another shard", dir.display());
            }
        }
    }
    let (xs, ys) = first.grid()?;
    let missing: Vec<usize> = (0..xs.len() * ys.len())
        .filter(|c| !all.contains_key(c))
        .collect();
    if !missing.is_empty() && !allow_partial {
        let shown: Vec<String> = missing.iter().take(SHOWN).map(usize::to_string).collect();
        bail!(
            "{} of {} cells are in none of the shards (cells {}{}); run or resume the missing shards, or pass --allow-partial",
            missing.len(),
            xs.len() * ys.len(),
            shown.join(", "),
            if missing.len() > SHOWN { ", …" } else { "" }
        );
    }
    let _lock = crate::out_dir::OutDirLock::acquire(out)?;
    let mut rec = first.clone();
    rec.shard = None;
    claim(out, &rec, false, force)?;
    crate::io::write_json_atomic(&out.join(MAP), &rec)?;
    write_cells(out, &rec, &all, None)?;
    if !missing.is_empty() {
        eprintln!(
            "warning: --allow-partial: {} of {} cells are in none of the shards",
            missing.len(),
            xs.len() * ys.len()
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
