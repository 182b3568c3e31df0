//! What a sweep folder's rows can be trusted with: the check `bifurcation --resume` and `merge`
//! run on every kept row before they keep it.
//!
//! A value is kept only when
//! - its one `regimes.csv` row parses (every field, the header's field count, a known motion);
//! - its parameter is on the sweep's grid (v_i = from + i·(to − from)/(steps − 1)) and in the
//!   folder's shard;
//! - `bifurcation.csv` holds exactly `record_periods` Poincaré points for it (none for a failed
//!   value), every one parsed and finite;
//! - `final_states.csv` holds exactly one parsed state for it (none for a failed value).
//!
//! Anything else (a line cut by a kill, a corrupted row, rows written twice, a value of another
//! shard) makes the value untrusted: `--resume` re-runs it and says why, `merge` refuses the
//! shard. A line that names no value of the grid (`12x4.5,zz`) cannot be assigned; it is dropped
//! with its line number, and the point count of the value it belonged to shows which one to
//! re-run.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use anyhow::Result;
use dynamics::output::RegimeRow;
use dynamics::NSTATE;

use crate::commands::bifurcation::{
    index_of, state_header, SweepData, BIFURCATION, FINAL_STATES, REGIMES,
};

/// The verdict on a sweep folder's rows.
#[derive(Debug, Default)]
pub struct Checked {
    /// The rows of the trusted values only.
    pub kept: SweepData,
    /// The trusted values: index → final state (`None` for a failed value).
    pub done: BTreeMap<usize, Option<[f64; NSTATE]>>,
    /// Values with a regimes row that cannot be trusted: index → why.
    pub untrusted: BTreeMap<usize, String>,
    /// Lines that belong to no value of this folder's grid and shard (file, line, why).
    pub stray_lines: Vec<String>,
}

/// The text of a file without a UTF-8 BOM, or empty if the file does not exist.
fn text_of(path: &Path) -> Result<String> {
    if !path.exists() {
        return Ok(String::new());
    }
    let text = crate::io::read_text(path)?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(&text).to_string())
}

/// The numbered data lines of a file (1-based line numbers, header excluded); `None` as the
/// header when the file is empty. A last line without its newline (cut by a kill) is left out.
fn data_lines(text: &str) -> (Option<&str>, Vec<(usize, &str)>) {
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    let mut lines = complete.lines().map(|l| l.strip_suffix('\r').unwrap_or(l));
    let header = lines.next();
    let rows = lines
        .enumerate()
        .filter(|(_, l)| !l.is_empty())
        .map(|(i, l)| (i + 2, l))
        .collect();
    (header, rows)
}

/// Where a row's parameter falls: its index on the grid and in the shard, or why not.
fn locate(values: &[f64], shard: &BTreeSet<usize>, field: &str) -> Result<usize, String> {
    let v: f64 = field
        .trim()
        .parse()
        .map_err(|_| format!("parameter `{field}` is not a number"))?;
    let i =
        index_of(values, v).ok_or_else(|| format!("parameter {v} is not on the sweep's grid"))?;
    if !shard.contains(&i) {
        return Err(format!("parameter {v} belongs to another shard"));
    }
    Ok(i)
}

fn parse_numbers(fields: &[&str]) -> Option<Vec<f64>> {
    fields
        .iter()
        .map(|f| f.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect()
}

/// Checks the rows of the sweep folder `dir` against its grid `values`, the indices of its shard
/// and the Poincaré points per successful value (`record_periods`).
///
/// # Errors
/// A file exists but cannot be read.
pub fn check_folder(
    dir: &Path,
    values: &[f64],
    shard_indices: &[usize],
    record_periods: usize,
) -> Result<Checked> {
    let shard: BTreeSet<usize> = shard_indices.iter().copied().collect();
    let mut out = Checked::default();
    let mut untrusted: BTreeMap<usize, String> = BTreeMap::new();
    let mut distrust = |i: usize, why: String| {
        untrusted.entry(i).or_insert(why);
    };

    // regimes.csv: one row per finished value.
    let path = dir.join(REGIMES);
    let text = text_of(&path)?;
    let mut regimes: BTreeMap<usize, Vec<RegimeRow>> = BTreeMap::new();
    // Values with a regimes row, parsed or not: the values a run had finished.
    let mut finished: BTreeSet<usize> = BTreeSet::new();
    let (header, rows) = data_lines(&text);
    if let Some(header) = header {
        let headers = one_record(header).unwrap_or_default();
        for (line, row) in rows {
            let Some(rec) = one_record(row) else {
                out.stray_lines.push(format!(
                    "{}: line {line} (`{row}`): not a CSV row",
                    path.display()
                ));
                continue;
            };
            let i = match locate(values, &shard, rec.get(0).unwrap_or_default()) {
                Ok(i) => i,
                Err(why) => {
                    out.stray_lines
                        .push(format!("{}: line {line} (`{row}`): {why}", path.display()));
                    continue;
                }
            };
            finished.insert(i);
            if rec.len() != headers.len() {
                distrust(
                    i,
                    format!(
                        "{REGIMES} line {line} has {} fields, the header {}",
                        rec.len(),
                        headers.len()
                    ),
                );
                continue;
            }
            match rec.deserialize::<RegimeRow>(Some(&headers)) {
                Ok(r) if r.motion().is_some() => regimes.entry(i).or_default().push(r),
                Ok(r) => distrust(
                    i,
                    format!("{REGIMES} line {line}: unknown motion `{}`", r.motion),
                ),
                Err(e) => distrust(i, format!("{REGIMES} line {line} does not parse: {e}")),
            }
        }
    }

    // bifurcation.csv: `param,lambda_m` per Poincaré point.
    let mut points: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
    let path = dir.join(BIFURCATION);
    let text = text_of(&path)?;
    let (header, rows) = data_lines(&text);
    let header_ok = header.is_none_or(|h| h == "param,lambda_m");
    if !header_ok {
        out.stray_lines.push(format!(
            "{}: the header is not `param,lambda_m`; none of its rows is kept",
            path.display()
        ));
    }
    for (line, row) in rows.into_iter().filter(|_| header_ok) {
        let fields: Vec<&str> = row.split(',').collect();
        let i = match locate(values, &shard, fields[0]) {
            Ok(i) => i,
            Err(why) => {
                out.stray_lines
                    .push(format!("{}: line {line} (`{row}`): {why}", path.display()));
                continue;
            }
        };
        match parse_numbers(&fields).filter(|v| v.len() == 2) {
            Some(v) => points.entry(i).or_default().push(v[1]),
            None => distrust(
                i,
                format!("{BIFURCATION} line {line} (`{row}`) does not parse"),
            ),
        }
    }

    // final_states.csv: one state per successful value.
    let mut finals: BTreeMap<usize, Vec<[f64; NSTATE]>> = BTreeMap::new();
    let path = dir.join(FINAL_STATES);
    let text = text_of(&path)?;
    let (header, rows) = data_lines(&text);
    let expected_header = state_header();
    let header_ok = header.is_none_or(|h| h == expected_header);
    if !header_ok {
        out.stray_lines.push(format!(
            "{}: the header is not `{expected_header}`; none of its rows is kept",
            path.display()
        ));
    }
    for (line, row) in rows.into_iter().filter(|_| header_ok) {
        let fields: Vec<&str> = row.split(',').collect();
        let i = match locate(values, &shard, fields[0]) {
            Ok(i) => i,
            Err(why) => {
                out.stray_lines
                    .push(format!("{}: line {line} (`{row}`): {why}", path.display()));
                continue;
            }
        };
        match parse_numbers(&fields).filter(|v| v.len() == NSTATE + 1) {
            Some(v) => {
                let mut s = [0.0; NSTATE];
                s.copy_from_slice(&v[1..]);
                finals.entry(i).or_default().push(s);
            }
            None => distrust(i, format!("{FINAL_STATES} line {line} does not parse")),
        }
    }

    // The verdict per value with a regimes row.
    for (&i, rows) in &regimes {
        if rows.len() != 1 {
            distrust(i, format!("{} regimes rows, 1 expected", rows.len()));
            continue;
        }
        let failed = !rows[0].error.is_empty();
        let (want_points, want_finals) = if failed { (0, 0) } else { (record_periods, 1) };
        let have_points = points.get(&i).map_or(0, Vec::len);
        let have_finals = finals.get(&i).map_or(0, Vec::len);
        if have_points != want_points {
            distrust(
                i,
                format!(
                    "{BIFURCATION} holds {have_points} Poincaré points, {want_points} expected"
                ),
            );
        } else if have_finals != want_finals {
            distrust(
                i,
                format!("{FINAL_STATES} holds {have_finals} states, {want_finals} expected"),
            );
        }
    }
    for (i, mut rows) in regimes {
        if untrusted.contains_key(&i) {
            continue;
        }
        let row = rows.remove(0);
        let state = finals.get(&i).and_then(|f| f.first().copied());
        if let Some(s) = state {
            out.kept.final_states.push((row.param, s));
        }
        out.kept.bifurcation.extend(
            points
                .get(&i)
                .into_iter()
                .flatten()
                .map(|&l| (row.param, l)),
        );
        out.kept.regimes.push(row);
        out.done.insert(i, state);
    }
    // Only values that have a regimes row were ever finished; the others are simply not done.
    out.untrusted = untrusted
        .into_iter()
        .filter(|(i, _)| finished.contains(i) && !out.done.contains_key(i))
        .collect();
    Ok(out)
}

/// One CSV line parsed as a record (quoted fields unquoted), or `None` if it is not one.
fn one_record(line: &str) -> Option<csv::StringRecord> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(line.as_bytes());
    let mut rec = csv::StringRecord::new();
    match r.read_record(&mut rec) {
        Ok(true) => Some(rec),
        _ => None,
    }
}
