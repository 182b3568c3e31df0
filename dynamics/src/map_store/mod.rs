//! The map store: the rows of a regime-map folder's `regime_map.csv` as data, beside the sweep
//! store ([`crate::sweep_store`]). A cell's line as written (appended as cells finish, rewritten
//! sorted by the cell index at the end), the file's text, and its text read back with every
//! row checked before it is trusted (`--resume`, `merge`); the folder's record ([`record`],
//! `map.json`) and the merge of a map's shards ([`merge`]). The CLI places the files, writes
//! them atomically and draws the heat maps.
//!
//! A row is trusted when it parses, its cell is in the shard, its x and y are the grid's values
//! at that cell (written with Rust's round-trip format `{:?}`, so they compare exactly), its
//! label is a known class, and no other row has its cell:
//!
//! ```text
//! cell,<x column>,<y column>,motion,period,lyapunov_per_s,contact_loss_fraction,
//!   dynamic_factor,lambda_rms_m,accuracy_passed,max_abs_multiplier,error,
//!   dynamic_root_stress_pinion_pa,dynamic_root_stress_gear_pa,dynamic_contact_pressure_pa
//! cell c = i_y·n_x + i_x;   x = xs[c mod n_x],   y = ys[c div n_x]
//! ```

use std::collections::{BTreeMap, BTreeSet};

use crate::classify::Motion;
use crate::cycle_stresses::DynamicStressMax;
use crate::error::{DynamicsError, Result};
use crate::regime_map::MapCell;

pub mod merge;
pub mod record;

pub use merge::{merge_shards, MergedMap, ShardRows};
pub use record::{column, MapColouring, MapRecord, MapTableFile};

/// The record of a map folder ([`MapRecord`]).
pub const MAP_JSON: &str = "map.json";
/// The rows of a map folder.
pub const MAP_CSV: &str = "regime_map.csv";
/// The columns after the cell and its x and y.
pub const MAP_COLUMNS_TAIL: &str = "motion,period,lyapunov_per_s,contact_loss_fraction,dynamic_factor,lambda_rms_m,accuracy_passed,max_abs_multiplier,error,dynamic_root_stress_pinion_pa,dynamic_root_stress_gear_pa,dynamic_contact_pressure_pa";
/// The fields of a row.
pub const MAP_FIELDS: usize = 15;

/// The rows of a map file that check, by cell, and those that do not (line number, why).
pub type MapRows = (BTreeMap<usize, MapCell>, Vec<(usize, String)>);

/// The grid a map file's rows must lie on: its x and y values and the cells of its shard.
#[derive(Debug, Clone, Copy)]
pub struct MapGrid<'a> {
    /// The x values.
    pub xs: &'a [f64],
    /// The y values.
    pub ys: &'a [f64],
    /// The cells of the shard.
    pub cells: &'a BTreeSet<usize>,
}

/// The header line of a map file whose x and y columns are named `x_column`, `y_column`
/// (newline-terminated).
pub fn map_header(x_column: &str, y_column: &str) -> String {
    format!("cell,{x_column},{y_column},{MAP_COLUMNS_TAIL}\n")
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:?}"))
}

/// The CSV line of a cell (newline-terminated); the error text, the only free text, quoted as
/// CSV does, its line breaks made spaces.
pub fn map_row_line(c: &MapCell) -> String {
    let period = match c.motion {
        Motion::Periodic(n) => n.to_string(),
        _ => String::new(),
    };
    let error = c.error.as_deref().unwrap_or("");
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

/// The text of a map file: `header`, then the cells sorted by index.
pub fn map_file_text(header: &str, cells: &BTreeMap<usize, MapCell>) -> String {
    let mut text = header.to_string();
    for c in cells.values() {
        text.push_str(&map_row_line(c));
    }
    text
}

/// Reads the text of a map file (`file` names it): the rows that check, by cell, and the rows
/// that do not (their line number and why). A last line not ended by a newline (cut by a kill)
/// is left out; an empty text has no rows. A cell on two rows is trusted on neither.
///
/// # Errors
/// [`DynamicsError::MapHeader`]: the header is not `header` (another map's file).
pub fn read_map_rows(
    file: &str,
    mut text: String,
    header: &str,
    grid: MapGrid<'_>,
) -> Result<MapRows> {
    let mut kept = BTreeMap::new();
    let mut untrusted = Vec::new();
    match text.rfind('\n') {
        Some(i) if i + 1 < text.len() => {
            untrusted.push((text.lines().count(), "a line cut by a kill".to_string()));
            text.truncate(i + 1);
        }
        Some(_) => {}
        None => text.clear(),
    }
    let mut lines = text.lines();
    match lines.next() {
        None => return Ok((kept, untrusted)),
        Some(h) if h == header.trim_end() => {}
        Some(h) => {
            return Err(DynamicsError::MapHeader {
                file: file.to_string(),
                found: h.to_string(),
                expected: header.trim_end().to_string(),
            })
        }
    }
    let mut seen: BTreeSet<usize> = BTreeSet::new();
    let mut twice: BTreeSet<usize> = BTreeSet::new();
    for (n, line) in lines.enumerate() {
        let line_no = n + 2;
        match parse_row(line, grid) {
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

/// One row checked against the grid, or why it cannot be trusted.
fn parse_row(line: &str, grid: MapGrid<'_>) -> std::result::Result<MapCell, String> {
    let MapGrid { xs, ys, cells } = grid;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes());
    let rec = reader
        .records()
        .next()
        .ok_or("an empty line")?
        .map_err(|e| format!("not CSV: {e}"))?;
    if rec.len() != MAP_FIELDS {
        return Err(format!("{} fields, the header has {MAP_FIELDS}", rec.len()));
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
) -> Option<DynamicStressMax> {
    (pinion.is_some() || gear.is_some() || pressure.is_some()).then_some(DynamicStressMax {
        root_stress_pinion_pa: pinion,
        root_stress_gear_pa: gear,
        contact_pressure_pa: pressure,
    })
}
