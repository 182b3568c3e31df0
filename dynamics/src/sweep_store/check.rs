//! What a sweep folder's rows can be trusted with: the check `bifurcation --resume` and `merge`
//! run on every kept row before they keep it (the CLI reads the files; the verdict is here).
//!
//! A value is kept only when
//! - its `regimes.csv` rows parse (every field, the header's field count, a known motion) and
//!   are one row for each attractor 0..m, m the `attractors` every row states;
//! - its parameter is on the sweep's grid (v_i = from + i·(to − from)/(steps − 1)) and in the
//!   folder's shard;
//! - `bifurcation.csv` holds exactly `record_periods` Poincaré points for each of its attractors
//!   (none for a failed one), every one parsed and finite;
//! - `final_states.csv` holds exactly one parsed state for each attractor (none for a failed one).
//!
//! Anything else (a line cut by a kill, a corrupted row, rows written twice, a value of another
//! shard) makes the value untrusted: `--resume` re-runs it and says why, `merge` refuses the
//! shard. A line that names no value of the grid (`12x4.5,zz`) cannot be assigned; it is dropped
//! with its line number, and the point count of the value it belonged to shows which one to
//! re-run.

use std::collections::{BTreeMap, BTreeSet};

use super::{
    state_header, GridIndex, SweepData, BIFURCATION, BIFURCATION_HEADER, FINAL_STATES, REGIMES,
};
use crate::model::NSTATE;
use crate::output::RegimeRow;

/// The verdict on a sweep folder's rows.
#[derive(Debug, Default)]
pub struct Checked {
    /// The rows of the trusted values only.
    pub kept: SweepData,
    /// The trusted values: index → final state of attractor 0 (`None` for a failed value).
    pub done: BTreeMap<usize, Option<[f64; NSTATE]>>,
    /// Values with a regimes row that cannot be trusted: index → why.
    pub untrusted: BTreeMap<usize, String>,
    /// Lines that belong to no value of this folder's grid and shard (file, line, why).
    pub stray_lines: Vec<String>,
}

/// The three files of a sweep folder as read: (name for the messages, text) each; a missing
/// file is an empty text.
#[derive(Debug, Clone, Copy)]
pub struct SweepTexts<'a> {
    /// `regimes.csv`.
    pub regimes: (&'a str, &'a str),
    /// `bifurcation.csv`.
    pub bifurcation: (&'a str, &'a str),
    /// `final_states.csv`.
    pub final_states: (&'a str, &'a str),
}

/// A text without its UTF-8 byte-order mark.
fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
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
/// The rows of a numeric file (`bifurcation.csv`, `final_states.csv`) whose first field is a
/// value of the shard, each as (line, row, fields, value index): none when the header is not
/// `expected_header`, and every row off the grid, both told in `stray`.
fn numeric_rows<'a>(
    (path, text): (&str, &'a str),
    expected_header: &str,
    grid: &GridIndex,
    shard: &BTreeSet<usize>,
    stray: &mut Vec<String>,
) -> Vec<(usize, &'a str, Vec<&'a str>, usize)> {
    let (header, rows) = data_lines(without_bom(text));
    if header.is_some_and(|h| h != expected_header) {
        stray.push(format!(
            "{path}: the header is not `{expected_header}`; none of its rows is kept"
        ));
        return Vec::new();
    }
    let mut out = Vec::with_capacity(rows.len());
    for (line, row) in rows {
        let fields: Vec<&str> = row.split(',').collect();
        match locate(grid, shard, fields[0]) {
            Ok(i) => out.push((line, row, fields, i)),
            Err(why) => stray.push(format!("{path}: line {line} (`{row}`): {why}")),
        }
    }
    out
}

fn locate(grid: &GridIndex, shard: &BTreeSet<usize>, field: &str) -> Result<usize, String> {
    let v: f64 = field
        .trim()
        .parse()
        .map_err(|_| format!("parameter `{field}` is not a number"))?;
    let i = grid
        .find(v)
        .ok_or_else(|| format!("parameter {v} is not on the sweep's grid"))?;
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

/// Checks the rows of a sweep folder's files against its grid `values`, the indices of its
/// shard and the Poincaré points per successful value (`record_periods`). Nothing here fails:
/// a row that cannot be trusted is named in the verdict.
pub fn check_sweep(
    files: SweepTexts<'_>,
    values: &[f64],
    shard_indices: &[usize],
    record_periods: usize,
) -> Checked {
    let shard: BTreeSet<usize> = shard_indices.iter().copied().collect();
    let grid = GridIndex::new(values);
    let mut out = Checked::default();
    let mut untrusted: BTreeMap<usize, String> = BTreeMap::new();
    let mut distrust = |i: usize, why: String| {
        untrusted.entry(i).or_insert(why);
    };

    // regimes.csv: one row per finished value.
    let (path, text) = (files.regimes.0, without_bom(files.regimes.1));
    let mut regimes: BTreeMap<usize, Vec<RegimeRow>> = BTreeMap::new();
    // Values with a regimes row, parsed or not: the values a run had finished.
    let mut finished: BTreeSet<usize> = BTreeSet::new();
    let (header, rows) = data_lines(text);
    if let Some(header) = header {
        let headers = one_record(header).unwrap_or_default();
        for (line, row) in rows {
            let Some(rec) = one_record(row) else {
                out.stray_lines
                    .push(format!("{}: line {line} (`{row}`): not a CSV row", path));
                continue;
            };
            let i = match locate(&grid, &shard, rec.get(0).unwrap_or_default()) {
                Ok(i) => i,
                Err(why) => {
                    out.stray_lines
                        .push(format!("{}: line {line} (`{row}`): {why}", path));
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

    // bifurcation.csv: `param,attractor,lambda_m` per Poincaré point.
    let mut points: BTreeMap<(usize, usize), Vec<f64>> = BTreeMap::new();
    let rows = numeric_rows(
        files.bifurcation,
        BIFURCATION_HEADER,
        &grid,
        &shard,
        &mut out.stray_lines,
    );
    for (line, row, fields, i) in rows {
        match parse_numbers(&fields).filter(|v| v.len() == 3 && is_index(v[1])) {
            Some(v) => points.entry((i, v[1] as usize)).or_default().push(v[2]),
            None => distrust(
                i,
                format!("{BIFURCATION} line {line} (`{row}`) does not parse"),
            ),
        }
    }

    // final_states.csv: one state per successful value.
    let mut finals: BTreeMap<(usize, usize), Vec<[f64; NSTATE]>> = BTreeMap::new();
    let header = state_header();
    let rows = numeric_rows(
        files.final_states,
        &header,
        &grid,
        &shard,
        &mut out.stray_lines,
    );
    for (line, _, fields, i) in rows {
        match parse_numbers(&fields).filter(|v| v.len() == NSTATE + 2 && is_index(v[1])) {
            Some(v) => {
                let mut s = [0.0; NSTATE];
                s.copy_from_slice(&v[2..]);
                finals.entry((i, v[1] as usize)).or_default().push(s);
            }
            None => distrust(i, format!("{FINAL_STATES} line {line} does not parse")),
        }
    }

    // The verdict per value with regimes rows: attractors 0..m, each with its points and state.
    for (&i, rows) in &mut regimes {
        rows.sort_by_key(|r| r.attractor);
        let m = rows[0].attractors;
        let numbered = rows.len() == m
            && rows
                .iter()
                .enumerate()
                .all(|(a, r)| r.attractor == a && r.attractors == m);
        if !numbered {
            distrust(
                i,
                format!(
                    "{} regimes rows, {m} expected (one per attractor; attractors {})",
                    rows.len(),
                    rows.iter()
                        .map(|r| r.attractor.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
            continue;
        }
        for r in rows.iter() {
            let a = r.attractor;
            let failed = !r.error.is_empty();
            let (want_points, want_finals) = if failed { (0, 0) } else { (record_periods, 1) };
            let have_points = points.get(&(i, a)).map_or(0, Vec::len);
            let have_finals = finals.get(&(i, a)).map_or(0, Vec::len);
            if have_points != want_points {
                distrust(
                    i,
                    format!(
                        "{BIFURCATION} holds {have_points} Poincaré points{}, {want_points} expected",
                        of_attractor(a, m)
                    ),
                );
            } else if have_finals != want_finals {
                distrust(
                    i,
                    format!(
                        "{FINAL_STATES} holds {have_finals} states{}, {want_finals} expected",
                        of_attractor(a, m)
                    ),
                );
            }
        }
        // Points or states of an attractor the value has no row for.
        let extra = points
            .range((i, m)..(i + 1, 0))
            .map(|(k, _)| k.1)
            .chain(finals.range((i, m)..(i + 1, 0)).map(|(k, _)| k.1))
            .next();
        if let Some(a) = extra {
            distrust(
                i,
                format!("rows of attractor {a}, which has no {REGIMES} row"),
            );
        }
    }
    for (i, rows) in regimes {
        if untrusted.contains_key(&i) {
            continue;
        }
        let state0 = finals.get(&(i, 0)).and_then(|f| f.first().copied());
        for row in rows {
            let a = row.attractor;
            if let Some(s) = finals.get(&(i, a)).and_then(|f| f.first().copied()) {
                out.kept.final_states.push((row.param, a, s));
            }
            out.kept.bifurcation.extend(
                points
                    .get(&(i, a))
                    .into_iter()
                    .flatten()
                    .map(|&l| (row.param, a, l)),
            );
            out.kept.regimes.push(row);
        }
        out.done.insert(i, state0);
    }
    // Only values that have a regimes row were ever finished; the others are simply not done.
    out.untrusted = untrusted
        .into_iter()
        .filter(|(i, _)| finished.contains(i) && !out.done.contains_key(i))
        .collect();
    out
}

/// " of attractor a" when the value has more than one attractor.
fn of_attractor(a: usize, m: usize) -> String {
    if m > 1 {
        format!(" of attractor {a}")
    } else {
        String::new()
    }
}

/// Whether a parsed number is an attractor number (a small non-negative integer).
fn is_index(v: f64) -> bool {
    v >= 0.0 && v.fract() == 0.0 && v < 1e6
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
