//! The table crate's error type: every variant names the file (or the in-memory source), the
//! row or key, and the offending value, so a message alone tells the user what to fix.

use std::fmt;

/// Where in a stiffness table a problem sits: the 1-based data row (header and `#` lines not
/// counted) and, when the table came from text, the 1-based line of that text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowLocation {
    /// 1-based data row (the first row after the header is row 1).
    pub row: usize,
    /// 1-based line number in the source text, when the table was read from text.
    pub line: Option<usize>,
}

impl fmt::Display for RowLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line} (data row {})", self.row),
            None => write!(f, "data row {}", self.row),
        }
    }
}

/// Errors of reading, validating and writing a stiffness table or a reference curve.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A file could not be read.
    #[error("{file}: {action}: {source}")]
    Io {
        /// The file concerned.
        file: String,
        /// What was being done ("cannot read the stiffness table").
        action: &'static str,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },

    /// A file could not be written (the workspace's atomic write, `geometry::write_atomic`).
    #[error("{0}")]
    Write(#[from] geometry::GeometryError),

    /// The stiffness table has no header row (the text is empty or holds only `#` lines).
    #[error("{file}: the stiffness table is empty (no header row; expected columns `mesh_phase,k_mesh_n_per_m`)")]
    Empty {
        /// The table's file (or source name).
        file: String,
    },

    /// The stiffness table has fewer than two data rows (a piecewise-linear interpolant needs two).
    #[error("{file}: the stiffness table has {rows} data row(s); at least 2 are needed")]
    TooFewRows {
        /// The table's file (or source name).
        file: String,
        /// The number of data rows found.
        rows: usize,
    },

    /// A required column is missing from the header.
    #[error("{file}: the stiffness table has no column `{column}` (header: `{header}`)")]
    MissingColumn {
        /// The table's file (or source name).
        file: String,
        /// The missing column's name.
        column: String,
        /// The header row as found.
        header: String,
    },

    /// Two columns of the header carry the same name.
    #[error("{file}: the stiffness table's header names column `{column}` twice")]
    DuplicateColumn {
        /// The table's file (or source name).
        file: String,
        /// The repeated column name.
        column: String,
    },

    /// A row has a different number of fields than the header.
    #[error("{file}: {location}: {found} field(s), but the header has {expected}")]
    RowLength {
        /// The table's file (or source name).
        file: String,
        /// The row.
        location: RowLocation,
        /// Fields in this row.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },

    /// A field is not a number.
    #[error("{file}: {location}, column `{column}`: `{text}` is not a number")]
    NotANumber {
        /// The table's file (or source name).
        file: String,
        /// The row.
        location: RowLocation,
        /// The column.
        column: String,
        /// The text found.
        text: String,
    },

    /// A field is NaN or infinite.
    #[error("{file}: {location}, column `{column}`: {value} is not finite")]
    NonFinite {
        /// The table's file (or source name).
        file: String,
        /// The row.
        location: RowLocation,
        /// The column.
        column: String,
        /// The value found.
        value: f64,
    },

    /// A mesh phase lies outside [0, cycles).
    #[error("{file}: {location}, column `mesh_phase`: {value} is outside [0, {cycles}) (the table spans {cycles} mesh cycle(s), metadata `cycles`)")]
    PhaseOutOfRange {
        /// The table's file (or source name).
        file: String,
        /// The row.
        location: RowLocation,
        /// The phase found.
        value: f64,
        /// The mesh cycles the table spans.
        cycles: usize,
    },

    /// The metadata `cycles` is not a positive integer.
    #[error("{file}: metadata `cycles: {value}` is not valid: the mesh cycles the table spans, an integer in 1..=1000 (absent: 1)")]
    BadCycles {
        /// The table's file (or source name).
        file: String,
        /// The value found.
        value: String,
    },

    /// The mesh phases do not increase strictly.
    #[error("{file}: {location}, column `mesh_phase`: {value} does not exceed the previous row's {previous} (phases must increase strictly)")]
    PhaseNotIncreasing {
        /// The table's file (or source name).
        file: String,
        /// The row.
        location: RowLocation,
        /// This row's phase.
        value: f64,
        /// The previous row's phase.
        previous: f64,
    },

    /// A mesh stiffness is zero or negative.
    #[error("{file}: {location}, column `k_mesh_n_per_m`: {value} N/m must be > 0")]
    NonPositiveStiffness {
        /// The table's file (or source name).
        file: String,
        /// The row.
        location: RowLocation,
        /// The stiffness found, N/m.
        value: f64,
    },

    /// Columns of one table have different lengths (an in-memory table built wrongly).
    #[error("{file}: column `{column}` has {found} value(s) but `mesh_phase` has {expected}")]
    ColumnLength {
        /// The table's source name.
        file: String,
        /// The column.
        column: String,
        /// Its length.
        found: usize,
        /// The length of `mesh_phase`.
        expected: usize,
    },

    /// The CSV text could not be split into records.
    #[error("{file}: malformed CSV: {message}")]
    Csv {
        /// The table's file (or source name).
        file: String,
        /// The CSV reader's message.
        message: String,
    },

    /// A metadata value cannot be read as what its key holds.
    #[error("{file}: metadata `{key}: {value}` is not valid: {valid}")]
    MetaValue {
        /// The table's file (or source name).
        file: String,
        /// The metadata key.
        key: String,
        /// The text found.
        value: String,
        /// What is valid.
        valid: String,
    },

    /// A metadata key appears twice with different values.
    #[error("{file}: metadata `{key}` is given twice, as `{first}` and as `{second}`; a table states each once")]
    MetaConflict {
        /// The table's file (or source name).
        file: String,
        /// The metadata key.
        key: String,
        /// The first value.
        first: String,
        /// The second value.
        second: String,
    },

    /// The design summary is partly given.
    #[error("{file}: metadata `{present}` is given but `{missing}` is not; the design summary is all five of pinion_teeth, module_m, pinion_pitch_radius_m, pinion_base_radius_m, pressure_angle_rad, or none")]
    DesignIncomplete {
        /// The table's file (or source name).
        file: String,
        /// A key that is present.
        present: String,
        /// A key that is missing.
        missing: String,
    },

    /// A column's declared unit (metadata `units`) disagrees with the contract.
    #[error("{file}: metadata `units` declares column `{column}` in `{declared}`, but it is in `{expected}`")]
    UnitMismatch {
        /// The table's file (or source name).
        file: String,
        /// The column.
        column: String,
        /// The unit the file declares.
        declared: String,
        /// The unit of the contract.
        expected: String,
    },

    /// The table was written by a newer schema than this reader knows.
    #[error("{file}: metadata `schema_version: {found}`: this facegear reads schema versions 1..={supported}; update facegear to read it")]
    SchemaTooNew {
        /// The table's file (or source name).
        file: String,
        /// The version found.
        found: u32,
        /// The newest version this reader knows.
        supported: u32,
    },

    /// The tooth count that converts a reference curve's angle or time is zero.
    #[error("{file}: pinion_teeth = 0; the pinion needs at least 1 tooth to convert the curve to mesh phase")]
    ZeroTeeth {
        /// The file.
        file: String,
    },

    // Reading a reference curve ([`crate::reference_curve`]).
    /// A reference curve's file cannot be read.
    #[error("{file}: cannot read: {source}")]
    ReadReference {
        /// The file.
        file: String,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// No `# source:` metadata line.
    #[error("{file}: no `# source:` line; a reference curve must cite where it comes from")]
    MissingSource {
        /// The file.
        file: String,
    },
    /// No header row.
    #[error("{file}: no header row (expected `mesh_phase,k_mesh_n_per_m` or `pinion_angle_rad,…` or `time_s,…`)")]
    NoHeader {
        /// The file.
        file: String,
    },
    /// The header lacks a required column.
    #[error("{file}: line {line}: header `{header}` has no column {expected}")]
    ReferenceMissingColumn {
        /// The file.
        file: String,
        /// 1-based line of the header.
        line: usize,
        /// The header as found.
        header: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A field is not a finite number, or a row has too few fields.
    #[error(
        "{file}: line {line} (data row {row}): column `{column}`: `{text}` is not a finite number"
    )]
    BadValue {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based data row.
        row: usize,
        /// The column.
        column: String,
        /// The text found.
        text: String,
    },
    /// The abscissa does not increase strictly.
    #[error("{file}: line {line} (data row {row}): `{column}` = {value} does not increase (previous row {previous})")]
    NonMonotonic {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based data row.
        row: usize,
        /// The abscissa column.
        column: String,
        /// This row's value.
        value: f64,
        /// The previous row's value.
        previous: f64,
    },
    /// A stiffness is not positive.
    #[error("{file}: line {line} (data row {row}): k_mesh_n_per_m = {value} is not > 0")]
    ReferenceNonPositive {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based data row.
        row: usize,
        /// The value.
        value: f64,
    },
    /// Fewer than 2 rows.
    #[error("{file}: {rows} data row(s); a curve needs at least 2")]
    ReferenceTooFewRows {
        /// The file.
        file: String,
        /// Rows found.
        rows: usize,
    },
    /// A `time_s` curve without the speed.
    #[error("{file}: column `time_s` needs `# pinion_speed_rpm: <n>` (> 0) in the metadata to convert time to mesh phase")]
    MissingSpeed {
        /// The file.
        file: String,
    },
    /// The curve spans more than one mesh cycle.
    #[error("{file}: the curve spans {span_cycles} mesh cycles; give one cycle (at most 1)")]
    SpansMoreThanOneCycle {
        /// The file.
        file: String,
        /// The span in cycles.
        span_cycles: f64,
    },
    /// The row one cycle after the first (phase 1.0) is not the first row's value again.
    #[error("{file}: line {line}: the row one mesh cycle after the first has k_mesh_n_per_m = {value}, the first row {first}; a periodic curve's repeat must agree within 0.1 % (drop the row or correct it)")]
    RepeatMismatch {
        /// The file.
        file: String,
        /// 1-based line of the repeating row.
        line: usize,
        /// Its stiffness, N/m.
        value: f64,
        /// The first row's stiffness, N/m.
        first: f64,
    },
}

/// The table crate's result type.
pub type Result<T> = std::result::Result<T, TableError>;
