//! The sweep store: the files of a `bifurcation` folder as data. A sweep's rows in memory
//! ([`SweepData`]), their lines as written (appended one attractor at a time while the sweep
//! runs, rewritten sorted at the end), their text read back, and the folder's record
//! ([`SweepRecord`]). The CLI places the files and writes them atomically; the text, the order
//! and the parsing are here, so `merge`, `--resume`, `run` and the end-to-end tests share them.
//!
//! Files: `sweep.json` (the record), `bifurcation.csv` (`param,attractor,lambda_m`, one row per
//! Poincaré point), `regimes.csv` (one [`RegimeRow`] per value and attractor),
//! `final_states.csv` (`param,attractor,` the 12 states). Numbers are written with Rust's
//! round-trip format (`{:?}`), so a value read back is the value written, to the bit.

pub mod check;
pub mod record;
pub mod rows;

pub use record::SweepRecord;
pub use rows::{
    bifurcation_lines, regime_line, regime_row, state_header, state_line, REGIMES_HEADER,
};

use crate::error::{DynamicsError, Result};
use crate::model::NSTATE;
use crate::output::RegimeRow;

/// `regimes.csv`.
pub const REGIMES: &str = "regimes.csv";
/// `bifurcation.csv`.
pub const BIFURCATION: &str = "bifurcation.csv";
/// `final_states.csv`.
pub const FINAL_STATES: &str = "final_states.csv";
/// `sweep.json`.
pub const SWEEP: &str = "sweep.json";
/// `regime_intervals.csv` (a whole sweep's intervals of equal regime).
pub const REGIME_INTERVALS: &str = "regime_intervals.csv";
/// The header of `bifurcation.csv`.
pub const BIFURCATION_HEADER: &str = "param,attractor,lambda_m";

/// A sweep's data in memory.
#[derive(Debug, Default)]
pub struct SweepData {
    /// `param,attractor,lambda_m` rows.
    pub bifurcation: Vec<(f64, usize, f64)>,
    /// One row per value and attractor.
    pub regimes: Vec<RegimeRow>,
    /// param, attractor and final state per successful attractor.
    pub final_states: Vec<(f64, usize, [f64; NSTATE])>,
}

/// A `regimes.csv` row that was left out when read back (a line cut by a kill): its 1-based
/// row number and why.
#[derive(Debug, Clone, PartialEq)]
pub struct IgnoredRow {
    /// The row's number (1-based, header excluded).
    pub row: usize,
    /// Why it was left out.
    pub reason: String,
}

/// The text of a sweep file without a last line cut by a kill (one not ended by a newline).
pub fn complete_lines(mut text: String) -> String {
    match text.rfind('\n') {
        Some(i) => text.truncate(i + 1),
        None => text.clear(),
    }
    text
}

impl SweepData {
    /// The data of a folder's three files, given their text (`None` for a missing file; a last
    /// line cut by a kill is left out). Numeric rows of the wrong length or that do not parse
    /// are skipped (their values run again); `regimes.csv` rows that do not parse are returned
    /// as [`IgnoredRow`]s.
    ///
    /// # Errors
    /// [`DynamicsError::SweepFile`] for a file that is not CSV (`file` names it in the message).
    pub fn from_texts(
        regimes: Option<(&str, String)>,
        bifurcation: Option<(&str, String)>,
        final_states: Option<(&str, String)>,
    ) -> Result<(Self, Vec<IgnoredRow>)> {
        let mut data = SweepData::default();
        let mut ignored = Vec::new();
        if let Some((file, text)) = regimes {
            let text = complete_lines(text);
            let mut r = csv::ReaderBuilder::new()
                .flexible(true)
                .from_reader(text.as_bytes());
            let headers = r
                .headers()
                .map_err(|e| sweep_file(file, 0, e.to_string()))?
                .clone();
            for (i, rec) in r.records().enumerate() {
                let row = rec.map_err(|e| e.to_string()).and_then(|rec| {
                    if rec.len() != headers.len() {
                        return Err(format!(
                            "{} fields, the header has {}",
                            rec.len(),
                            headers.len()
                        ));
                    }
                    rec.deserialize::<RegimeRow>(Some(&headers))
                        .map_err(|e| e.to_string())
                });
                match row {
                    Ok(row) => data.regimes.push(row),
                    // Only a line cut by a kill can be malformed; its value is re-run.
                    Err(reason) => ignored.push(IgnoredRow { row: i + 1, reason }),
                }
            }
        }
        if let Some((file, text)) = bifurcation {
            data.bifurcation = numeric_rows(file, text, 3)?
                .into_iter()
                .map(|r| (r[0], r[1] as usize, r[2]))
                .collect();
        }
        if let Some((file, text)) = final_states {
            data.final_states = numeric_rows(file, text, NSTATE + 2)?
                .into_iter()
                .map(|r| {
                    let mut s = [0.0; NSTATE];
                    s.copy_from_slice(&r[2..]);
                    (r[0], r[1] as usize, s)
                })
                .collect();
        }
        Ok((data, ignored))
    }

    /// Sorts the rows by the parameter and the attractor (stable: the Poincaré order of an
    /// attractor's points is kept).
    pub fn sort(&mut self) {
        self.regimes.sort_by(|a, b| {
            a.param
                .total_cmp(&b.param)
                .then(a.attractor.cmp(&b.attractor))
        });
        self.bifurcation
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        self.final_states
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    }

    /// The three files' text, sorted ([`SweepData::sort`]): (file name, text) of
    /// `bifurcation.csv`, `regimes.csv` and `final_states.csv`, in that order.
    ///
    /// # Errors
    /// A row that cannot be written as CSV ([`DynamicsError::SweepFile`]).
    pub fn sorted_files(&mut self) -> Result<[(&'static str, String); 3]> {
        self.sort();
        let mut bif = format!("{BIFURCATION_HEADER}\n");
        for (p, a, l) in &self.bifurcation {
            bif.push_str(&format!("{p:?},{a},{l:?}\n"));
        }
        let mut reg = format!("{REGIMES_HEADER}\n");
        for r in &self.regimes {
            reg.push_str(&regime_line(r)?);
        }
        let mut fin = format!("{}\n", state_header());
        for (p, a, s) in &self.final_states {
            fin.push_str(&state_line(*p, *a, s));
        }
        Ok([(BIFURCATION, bif), (REGIMES, reg), (FINAL_STATES, fin)])
    }
}

/// The rows of a numeric file with `ncols` fields; a short or unparsable row (a line cut by a
/// kill) is skipped.
fn numeric_rows(file: &str, text: String, ncols: usize) -> Result<Vec<Vec<f64>>> {
    let text = complete_lines(text);
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| sweep_file(file, i + 1, e.to_string()))?;
        if rec.len() != ncols {
            continue;
        }
        if let Ok(v) = rec
            .iter()
            .map(str::parse::<f64>)
            .collect::<std::result::Result<Vec<f64>, _>>()
        {
            out.push(v);
        }
    }
    Ok(out)
}

fn sweep_file(file: &str, row: usize, reason: String) -> DynamicsError {
    DynamicsError::SweepFile {
        file: file.to_string(),
        row,
        reason,
    }
}

/// A sweep's values, sorted for lookup: finding the value of a row is a binary search, not a
/// scan of the grid (a 20 000-value sweep's merge checks 2 million Poincaré rows, 2·10¹⁰
/// comparisons as a scan).
#[derive(Debug, Clone)]
pub struct GridIndex {
    /// (value, index on the grid), by value and then index.
    sorted: Vec<(f64, usize)>,
}

impl GridIndex {
    /// The index of the grid `values` (in sweep order, up or down).
    pub fn new(values: &[f64]) -> Self {
        let mut sorted: Vec<(f64, usize)> = values.iter().copied().zip(0..).collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Self { sorted }
    }

    /// The index of `v` on the grid: the first value equal to it, else the first within 1e-12
    /// relative (a value written by another build's rounding of the grid); `None` off the grid
    /// and for a non-finite `v` (an `inf` parameter is within 1e-12·∞ of every value).
    pub fn find(&self, v: f64) -> Option<usize> {
        if !v.is_finite() {
            return None;
        }
        let p = self.sorted.partition_point(|&(x, _)| x < v);
        if let Some(&(x, i)) = self.sorted.get(p) {
            if x == v {
                return Some(i);
            }
        }
        // Off by rounding: the nearest value below or above, whichever comes first on the grid.
        let near = |k: usize| {
            self.sorted
                .get(k)
                .filter(|&&(x, _)| (x - v).abs() <= 1e-12 * x.abs().max(v.abs()))
                .map(|&(_, i)| i)
        };
        match (p.checked_sub(1).and_then(near), near(p)) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}
