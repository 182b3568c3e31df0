//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong in `geometry`: bad inputs (with the key, the value and the valid
/// range), designs that break a limit (with the limit's value), and numerical failures (with the
/// residual).
#[derive(Debug, Error)]
pub enum GeometryError {
    /// A file could not be read.
    #[error("cannot read {file}: {source}")]
    Io {
        /// The file.
        file: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("cannot write {file}: {source}")]
    Write {
        /// The file.
        file: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML text is not well formed, or a key has the wrong type or is unknown.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's message (it names the key and the line).
        message: String,
    },
    /// A required section is missing for the kind of pair the file describes.
    #[error("{file}: missing section [{section}] (needed for a {kind} pair)")]
    MissingSection {
        /// The file.
        file: String,
        /// The section name.
        section: String,
        /// The pair kind.
        kind: String,
    },
    /// A value is outside its valid range.
    #[error("key `{key}` = {value:?} is out of range: valid {valid}")]
    OutOfRange {
        /// The key, as `section.key`.
        key: String,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// A key that another key's value requires is missing.
    #[error("missing key `{key}`: it is required by {needed_for}")]
    MissingKey {
        /// The missing key, as `section.key`.
        key: String,
        /// What requires it, in words.
        needed_for: String,
    },
    /// Two keys that say the same thing two ways were both given.
    #[error("keys `{first}` and `{second}` both given: give one of them")]
    ConflictingKeys {
        /// One key, as `section.key`.
        first: String,
        /// The other.
        second: String,
    },
    /// A section or key that this kind of design does not have.
    #[error("`{key}` is not supported here: {reason}")]
    Unsupported {
        /// The key or section.
        key: String,
        /// Why, and what is valid.
        reason: String,
    },
    /// An error found while validating a file: wraps the error with the file name.
    #[error("{file}: {source}")]
    InFile {
        /// The file.
        file: String,
        /// The error.
        #[source]
        source: Box<GeometryError>,
    },
    /// A design breaks a geometric limit (undercut, pointed tooth, interference, contact ratio).
    #[error("{key} = {value_m} m breaks the {limit} limit {limit_value_m} m: valid {valid}")]
    DesignLimit {
        /// The key whose value breaks the limit (e.g. `face_gear.inner_radius_m`).
        key: String,
        /// The value given, in metres.
        value_m: f64,
        /// The limit's name (e.g. `undercut`, `pointed tooth`).
        limit: String,
        /// The limit's value, in metres.
        limit_value_m: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// A Newton or bracketing solve did not converge.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:e})")]
    NotConverged {
        /// What was being solved.
        what: String,
        /// The iterations spent.
        iterations: usize,
        /// The last residual.
        residual: f64,
    },
    /// A computation produced a non-finite number.
    #[error("{what} is not finite ({value})")]
    NonFinite {
        /// What was computed.
        what: String,
        /// The value.
        value: f64,
    },
    /// A 1-D minimisation was asked on a bracket that brackets nothing ([`crate::minimum`]).
    #[error("{0}")]
    Minimum(#[from] crate::minimum::MinimumError),
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, GeometryError>;
