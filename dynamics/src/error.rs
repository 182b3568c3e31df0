//! The dynamics crate's error type: every variant carries the file, the key or row, and the
//! offending number, so that a message alone tells the user what to fix.

/// Errors of the dynamics crate.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    /// A file could not be read or written.
    #[error("{file}: {action}: {source}")]
    Io {
        /// The file concerned.
        file: String,
        /// What was being done ("cannot read", "cannot write").
        action: &'static str,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },

    /// The stiffness table is invalid (the `table` crate's reader or validation).
    #[error("{0}")]
    Table(#[from] table::TableError),

    /// A required column is missing from the header.
    #[error("{file}: the stiffness table has no column `{column}` (header: `{header}`)")]
    TableMissingColumn {
        /// The table's file (or source name).
        file: String,
        /// The missing column's name.
        column: String,
        /// The header row as found.
        header: String,
    },

    /// The configuration file is not valid TOML.
    #[error("{file}: not valid TOML: {message}")]
    ConfigSyntax {
        /// The configuration file.
        file: String,
        /// The parser's message.
        message: String,
    },

    /// A required configuration key is missing.
    #[error("{file}: missing key `{key}` ({valid})")]
    ConfigMissing {
        /// The configuration file.
        file: String,
        /// The key, as `section.key`.
        key: String,
        /// What the key should hold.
        valid: String,
    },

    /// A configuration key holds something that is not a number.
    #[error("{file}: key `{key}` must be a number ({valid}), found `{found}`")]
    ConfigNotANumber {
        /// The configuration file.
        file: String,
        /// The key, as `section.key`.
        key: String,
        /// What was found instead.
        found: String,
        /// What the key should hold.
        valid: String,
    },

    /// A configuration value lies outside its valid range (or is not finite).
    #[error("{file}: key `{key}` = {value:?} is out of range: {valid}")]
    ConfigOutOfRange {
        /// The configuration file (or "command line").
        file: String,
        /// The key, as `section.key`.
        key: String,
        /// The value found.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },

    /// An integrator or sweep setting is invalid.
    #[error("invalid setting `{name}` = {value}: {valid}")]
    Setting {
        /// The setting's name.
        name: &'static str,
        /// The value given.
        value: String,
        /// The valid range, in words.
        valid: String,
    },

    /// The state became NaN or infinite during a run.
    #[error("the state became non-finite at t = {time_s:.9e} s (mesh period {period}) with {param} = {param_value}; the motion diverges or the step is too large")]
    NonFiniteState {
        /// The time at which it was detected, s.
        time_s: f64,
        /// The mesh period index at which it was detected.
        period: usize,
        /// The name of the operating parameter identifying the run.
        param: String,
        /// That parameter's value.
        param_value: f64,
    },

    /// The adaptive integrator could not meet its tolerance with a step above its minimum.
    #[error("dopri5: step size {step_s:.3e} s fell below the minimum at t = {time_s:.9e} s with {param} = {param_value}")]
    StepSizeTooSmall {
        /// The time, s.
        time_s: f64,
        /// The rejected step, s.
        step_s: f64,
        /// The name of the operating parameter identifying the run.
        param: String,
        /// That parameter's value.
        param_value: f64,
    },

    /// Newton's method on Pⁿ(u) − u = 0 did not reach its tolerance.
    #[error("periodic orbit of period {period} mesh cycle(s) with {param} = {param_value}: Newton did not converge in {iterations} iteration(s) (relative residual {residual:.3e}, tolerance {tolerance:.1e}); the motion may not be periodic there: give another --period or a start nearer the orbit")]
    ShootingNotConverged {
        /// The period n tried, mesh cycles.
        period: usize,
        /// Iterations made.
        iterations: usize,
        /// The last relative residual ‖Pⁿ(u) − u‖/‖u‖.
        residual: f64,
        /// The tolerance it had to reach.
        tolerance: f64,
        /// The name of the operating parameter identifying the run.
        param: String,
        /// That parameter's value.
        param_value: f64,
    },

    /// The Newton matrix Φ − I is singular (a multiplier at exactly +1) or Φ has no
    /// eigenvalues (the Schur iteration failed).
    #[error(
        "periodic orbit of period {period} mesh cycle(s) with {param} = {param_value}: {what}"
    )]
    MonodromyDegenerate {
        /// The period n, mesh cycles.
        period: usize,
        /// What failed.
        what: String,
        /// The name of the operating parameter identifying the run.
        param: String,
        /// That parameter's value.
        param_value: f64,
    },

    /// The two-parameter continuation of a codimension-1 point did not converge.
    #[error("{condition} curve of the period-{period} orbit at {x_param} = {x}, {y_param} = {y}: {what}")]
    CurveNotConverged {
        /// The defining condition.
        condition: &'static str,
        /// The orbit's period, mesh cycles.
        period: usize,
        /// The x parameter.
        x_param: &'static str,
        /// x where it failed.
        x: f64,
        /// The y parameter.
        y_param: &'static str,
        /// y where it failed.
        y: f64,
        /// What failed.
        what: String,
    },

    /// RK4 was asked for fewer steps per mesh period than its stability needs.
    #[error("rk4: {steps} steps per mesh period at {param} = {param_value} is beyond RK4's stability limit: the highest natural frequency ω_max = {omega_max_rad_per_s:.1} rad/s needs h ≤ {step_limit_s:.3e} s, i.e. at least {needed} steps per period (pass --steps-per-period {needed} or more, or leave it out to choose automatically)")]
    StepsTooFew {
        /// The steps per period asked for.
        steps: usize,
        /// The steps per period needed.
        needed: usize,
        /// ω_max, rad/s.
        omega_max_rad_per_s: f64,
        /// The largest step allowed, s.
        step_limit_s: f64,
        /// The name of the operating parameter identifying the run.
        param: String,
        /// That parameter's value.
        param_value: f64,
    },

    /// A file of a sweep folder cannot be read as CSV, or a row cannot be written.
    #[error("{file}: row {row}: {reason}")]
    SweepFile {
        /// The file.
        file: String,
        /// The row (1-based, header excluded; 0 for the file as a whole).
        row: usize,
        /// What is wrong.
        reason: String,
    },

    /// A regime-map file's header is another map's (other axes): its rows cannot be trusted.
    #[error("{file}: header `{found}` is not this map's (`{expected}`); replace it with --force")]
    MapHeader {
        /// The file.
        file: String,
        /// Its header.
        found: String,
        /// This map's header.
        expected: String,
    },

    /// The shards of a regime map cannot be merged.
    #[error("{shard}: {reason}")]
    MapMerge {
        /// The shard folder (or `merge` for the shards as a whole).
        shard: String,
        /// Why not.
        reason: String,
    },

    /// A sweep shard specification is invalid.
    #[error("invalid shard `{spec}`: {reason}")]
    Shard {
        /// The text given.
        spec: String,
        /// Why it is invalid.
        reason: String,
    },
}

/// Result alias of the dynamics crate.
pub type Result<T, E = DynamicsError> = std::result::Result<T, E>;
