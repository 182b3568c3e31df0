//! The mesh-stiffness table: the file that hands the FE (or a paper's digitized curve) to the
//! dynamics, in the format of `docs/dynamics-model.md`; this is its one reader and writer.
//!
//! ```text
//! # schema_version: 2                            ← metadata lines `# key: value`: [`TableMeta`]
//! # method: fe
//! # units: mesh_phase 1, k_mesh_n_per_m N/m, static_te_m m
//! mesh_phase,k_mesh_n_per_m,static_te_m,…        ← header; other columns are kept, not used
//! 0,3.1e8,1.2e-6
//! 0.02,3.05e8,1.1e-6
//! …
//! ```
//!
//! `mesh_phase` lies in [0, C) and increases strictly, C the metadata [`TableMeta::cycles`] (a
//! table of a design with manufacturing errors spans one pinion revolution, C = N₁ mesh
//! cycles); `k_mesh_n_per_m` is finite and > 0; `static_te_m` is optional. k_m(φ) and e(φ) are
//! the periodic piecewise-linear interpolants of the columns (period C: the last row's segment
//! wraps to the first row at φ + C), see [`PeriodicLinear`]; the mean stiffness is the mean of
//! that interpolant over one period.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::columns::{K_MESH, MESH_PHASE, STATIC_TE};
use crate::error::{Result, RowLocation, TableError};
use crate::meta::{TableMeta, MAX_CYCLES};
use crate::periodic_linear::PeriodicLinear;

/// Column name of the mesh phase (dimensionless, [0, cycles)).
pub const COL_MESH_PHASE: &str = MESH_PHASE.name;
/// Column name of the mesh stiffness, N/m.
pub const COL_K_MESH: &str = K_MESH.name;
/// Column name of the static transmission error, m.
pub const COL_STATIC_TE: &str = STATIC_TE.name;

/// Source name used in errors for tables built in memory.
pub const IN_MEMORY: &str = "(in-memory stiffness table)";

/// A mesh-stiffness table: k_m and optionally the static transmission error over one mesh
/// period, with its typed metadata. Plain data; [`StiffnessTable::new`] validates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffnessTable {
    /// The metadata: method, design, float, torque, mesh, units per column, and any other
    /// `# key: value` line of the file in [`TableMeta::extras`].
    pub meta: TableMeta,
    /// Mesh phase φ of each row, dimensionless, in [0, 1), strictly increasing.
    pub mesh_phase: Vec<f64>,
    /// Mesh stiffness k_m of each row (normal force over normal approach), N/m, > 0.
    pub k_mesh_n_per_m: Vec<f64>,
    /// Static (unloaded-geometry or loaded) transmission error e of each row along the contact
    /// normal, m; `None` means e = 0 from the table.
    pub static_te_m: Option<Vec<f64>>,
    /// Any other columns, `(name, values)`, kept in file order and ignored by the dynamics.
    pub extra_columns: Vec<(String, Vec<f64>)>,
}

impl StiffnessTable {
    /// Builds and validates a table in memory.
    ///
    /// # Errors
    /// The same checks as for a file ([`StiffnessTable::validate`]), naming the data row.
    pub fn new(
        meta: TableMeta,
        mesh_phase: Vec<f64>,
        k_mesh_n_per_m: Vec<f64>,
        static_te_m: Option<Vec<f64>>,
        extra_columns: Vec<(String, Vec<f64>)>,
    ) -> Result<Self> {
        let table = Self {
            meta,
            mesh_phase,
            k_mesh_n_per_m,
            static_te_m,
            extra_columns,
        };
        table.validate(IN_MEMORY)?;
        Ok(table)
    }

    /// Checks the table's invariants; `source` names the table in errors.
    ///
    /// # Errors
    /// Fewer than 2 rows, columns of different lengths, a non-finite value, a phase outside
    /// [0, 1) or not strictly increasing, a stiffness ≤ 0; each error names the data row.
    pub fn validate(&self, source: &str) -> Result<()> {
        self.validate_with_lines(source, None)
    }

    fn validate_with_lines(&self, source: &str, lines: Option<&[usize]>) -> Result<()> {
        let file = || source.to_string();
        let loc = |i: usize| RowLocation {
            row: i + 1,
            line: lines.and_then(|l| l.get(i).copied()),
        };
        let cycles = self.cycles_in(source)?;
        let n = self.mesh_phase.len();
        if n < 2 {
            return Err(TableError::TooFewRows {
                file: file(),
                rows: n,
            });
        }
        let mut columns: Vec<(&str, &[f64])> = vec![(COL_K_MESH, &self.k_mesh_n_per_m)];
        if let Some(te) = &self.static_te_m {
            columns.push((COL_STATIC_TE, te));
        }
        for (name, values) in &self.extra_columns {
            columns.push((name, values));
        }
        for (name, values) in &columns {
            if values.len() != n {
                return Err(TableError::ColumnLength {
                    file: file(),
                    column: name.to_string(),
                    found: values.len(),
                    expected: n,
                });
            }
        }
        for i in 0..n {
            let phase = self.mesh_phase[i];
            if !phase.is_finite() {
                return Err(TableError::NonFinite {
                    file: file(),
                    location: loc(i),
                    column: COL_MESH_PHASE.into(),
                    value: phase,
                });
            }
            if !(0.0..cycles as f64).contains(&phase) {
                return Err(TableError::PhaseOutOfRange {
                    file: file(),
                    location: loc(i),
                    value: phase,
                    cycles,
                });
            }
            if i > 0 && phase <= self.mesh_phase[i - 1] {
                return Err(TableError::PhaseNotIncreasing {
                    file: file(),
                    location: loc(i),
                    value: phase,
                    previous: self.mesh_phase[i - 1],
                });
            }
            for (name, values) in &columns {
                let v = values[i];
                if !v.is_finite() {
                    return Err(TableError::NonFinite {
                        file: file(),
                        location: loc(i),
                        column: name.to_string(),
                        value: v,
                    });
                }
            }
            let k = self.k_mesh_n_per_m[i];
            if k <= 0.0 {
                return Err(TableError::NonPositiveStiffness {
                    file: file(),
                    location: loc(i),
                    value: k,
                });
            }
        }
        Ok(())
    }

    /// Reads and validates a table from a CSV file.
    ///
    /// # Errors
    /// [`TableError::Io`] if the file cannot be read, else those of
    /// [`StiffnessTable::from_csv_str`] with the path as the source name.
    pub fn from_csv_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| TableError::Io {
            file: path.display().to_string(),
            action: "cannot read the stiffness table",
            source,
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Parses and validates a table from CSV text; `source_name` names it in errors.
    ///
    /// # Errors
    /// An empty table (no header), a missing `mesh_phase` or `k_mesh_n_per_m` column, a
    /// duplicated column, a row whose field count differs from the header's, a field that is
    /// not a number, fewer than 2 rows, and every check of [`StiffnessTable::validate`]; each
    /// names `source_name` and the line and data row.
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self> {
        // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first line.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let file = || source_name.to_string();
        let mut lines_meta = Vec::new();
        for line in text.lines() {
            let trimmed = line.trim_start();
            if let Some(rest) = trimmed.strip_prefix('#') {
                let rest = rest.trim();
                match rest.split_once(':') {
                    Some((k, v)) => lines_meta.push((k.trim().to_string(), v.trim().to_string())),
                    None => lines_meta.push((String::new(), rest.to_string())),
                }
            }
        }
        let meta = TableMeta::from_lines(&lines_meta, source_name)?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .comment(Some(b'#'))
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let mut records = reader.records();
        let header = loop {
            match records.next() {
                None => return Err(TableError::Empty { file: file() }),
                Some(Err(e)) => {
                    return Err(TableError::Csv {
                        file: file(),
                        message: e.to_string(),
                    })
                }
                Some(Ok(rec)) if rec.iter().all(|f| f.is_empty()) => continue,
                Some(Ok(rec)) => break rec,
            }
        };
        let names: Vec<String> = header.iter().map(str::to_string).collect();
        let header_text = names.join(",");
        for (i, name) in names.iter().enumerate() {
            if names[..i].contains(name) {
                return Err(TableError::DuplicateColumn {
                    file: file(),
                    column: name.clone(),
                });
            }
        }
        let find = |col: &str| names.iter().position(|n| n == col);
        let missing = |col: &str| TableError::MissingColumn {
            file: file(),
            column: col.to_string(),
            header: header_text.clone(),
        };
        let i_phase = find(COL_MESH_PHASE).ok_or_else(|| missing(COL_MESH_PHASE))?;
        let i_k = find(COL_K_MESH).ok_or_else(|| missing(COL_K_MESH))?;
        let i_te = find(COL_STATIC_TE);

        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        let mut lines = Vec::new();
        for rec in records {
            let rec = rec.map_err(|e| TableError::Csv {
                file: file(),
                message: e.to_string(),
            })?;
            if rec.iter().all(|f| f.is_empty()) {
                continue;
            }
            let line = rec.position().map(|p| p.line() as usize);
            let location = RowLocation {
                row: lines.len() + 1,
                line,
            };
            if rec.len() != names.len() {
                return Err(TableError::RowLength {
                    file: file(),
                    location,
                    found: rec.len(),
                    expected: names.len(),
                });
            }
            for (j, field) in rec.iter().enumerate() {
                let value: f64 = field.parse().map_err(|_| TableError::NotANumber {
                    file: file(),
                    location,
                    column: names[j].clone(),
                    text: field.to_string(),
                })?;
                columns[j].push(value);
            }
            lines.push(line.unwrap_or(0));
        }
        let mut extra_columns = Vec::new();
        let mut mesh_phase = Vec::new();
        let mut k_mesh = Vec::new();
        let mut static_te = None;
        for (j, values) in columns.into_iter().enumerate() {
            if j == i_phase {
                mesh_phase = values;
            } else if j == i_k {
                k_mesh = values;
            } else if Some(j) == i_te {
                static_te = Some(values);
            } else {
                extra_columns.push((names[j].clone(), values));
            }
        }
        let table = Self {
            meta,
            mesh_phase,
            k_mesh_n_per_m: k_mesh,
            static_te_m: static_te,
            extra_columns,
        };
        table.validate_with_lines(source_name, Some(&lines))?;
        Ok(table)
    }

    /// The table as CSV text: metadata lines, header, rows (shortest round-trip decimals, so
    /// `from_csv_str(to_csv_string())` returns the same numbers).
    pub fn to_csv_string(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        for (k, v) in &self.meta.to_lines() {
            if k.is_empty() {
                let _ = writeln!(out, "# {v}");
            } else {
                let _ = writeln!(out, "# {k}: {v}");
            }
        }
        let mut header = vec![COL_MESH_PHASE.to_string(), COL_K_MESH.to_string()];
        if self.static_te_m.is_some() {
            header.push(COL_STATIC_TE.to_string());
        }
        header.extend(self.extra_columns.iter().map(|(n, _)| n.clone()));
        let _ = writeln!(out, "{}", header.join(","));
        for i in 0..self.mesh_phase.len() {
            let _ = write!(out, "{:?},{:?}", self.mesh_phase[i], self.k_mesh_n_per_m[i]);
            if let Some(te) = &self.static_te_m {
                let _ = write!(out, ",{:?}", te.get(i).copied().unwrap_or(f64::NAN));
            }
            for (_, values) in &self.extra_columns {
                let _ = write!(out, ",{:?}", values.get(i).copied().unwrap_or(f64::NAN));
            }
            out.push('\n');
        }
        out
    }

    /// Writes the table atomically (`geometry::write_atomic`: a temporary in the same folder,
    /// then renamed; the folder is created as needed).
    ///
    /// # Errors
    /// [`TableError::Write`] naming the path.
    pub fn write_csv_atomic(&self, path: impl AsRef<Path>) -> Result<()> {
        Ok(geometry::write_atomic(
            path.as_ref(),
            self.to_csv_string().as_bytes(),
        )?)
    }

    /// The mesh cycles C the table spans ([`TableMeta::cycles`]).
    ///
    /// # Errors
    /// [`TableError::BadCycles`] if it is not in 1..=[`MAX_CYCLES`].
    pub fn cycles(&self) -> Result<usize> {
        self.cycles_in(IN_MEMORY)
    }

    fn cycles_in(&self, source: &str) -> Result<usize> {
        let c = self.meta.cycles;
        if (1..=MAX_CYCLES).contains(&c) {
            Ok(c)
        } else {
            Err(TableError::BadCycles {
                file: source.to_string(),
                value: c.to_string(),
            })
        }
    }

    /// [`StiffnessTable::cycles`] of a validated table.
    fn period(&self) -> f64 {
        self.cycles().unwrap_or(1) as f64
    }

    /// The periodic piecewise-linear interpolant of k_m(φ), N/m (period: the table's cycles).
    ///
    /// # Panics
    /// If the table violates its invariants (build it with [`StiffnessTable::new`] or a reader).
    pub fn k_mesh_interpolant(&self) -> PeriodicLinear {
        PeriodicLinear::with_period(&self.mesh_phase, &self.k_mesh_n_per_m, self.period())
    }

    /// The periodic piecewise-linear interpolant of e(φ), m, if the table has `static_te_m`.
    ///
    /// # Panics
    /// As [`StiffnessTable::k_mesh_interpolant`].
    pub fn static_te_interpolant(&self) -> Option<PeriodicLinear> {
        self.static_te_m
            .as_ref()
            .map(|te| PeriodicLinear::with_period(&self.mesh_phase, te, self.period()))
    }

    /// k_m(φ), N/m, the periodic piecewise-linear interpolant at phase `phase` (wrapped).
    ///
    /// # Panics
    /// As [`StiffnessTable::k_mesh_interpolant`].
    pub fn k_mesh_at(&self, phase: f64) -> f64 {
        self.k_mesh_interpolant().value(phase)
    }

    /// The mean stiffness over the table's period, k_mean = (1/C)·∫₀ᶜ k_m(φ) dφ, N/m (the
    /// average of the interpolant, including the wrap segment).
    ///
    /// # Panics
    /// As [`StiffnessTable::k_mesh_interpolant`].
    pub fn mean_k_mesh_n_per_m(&self) -> f64 {
        self.k_mesh_interpolant().mean()
    }
}
