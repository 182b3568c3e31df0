//! The error type of the `fem` crate.

use thiserror::Error;

/// Everything that can go wrong in meshing, assembly, factorization, contact, export, the analytic
/// methods (ISO 6336, potential energy, slices) and reading or comparing a reference curve.
#[derive(Debug, Error)]
pub enum FemError {
    /// A material constant outside its physical range.
    #[error("material: {key} = {value:?} is outside {valid}")]
    InvalidMaterial {
        /// the offending key, e.g. `poisson_ratio`
        key: &'static str,
        /// its value
        value: f64,
        /// the admissible range in words
        valid: &'static str,
    },
    /// A mesh or solver setting outside its range.
    #[error("setting {key} = {value:?} is outside {valid}")]
    InvalidSetting {
        /// the offending key, e.g. `fem.tooth_layers`
        key: &'static str,
        /// its value
        value: f64,
        /// the admissible range in words
        valid: &'static str,
    },
    /// An element whose Jacobian determinant is not positive at a Gauss point (inverted or
    /// degenerate element).
    #[error("element {element}: Jacobian determinant {det_j:.3e} at Gauss point {gauss_point} is not positive")]
    NonPositiveJacobian {
        /// element index
        element: usize,
        /// Gauss point index (0..8, or 8 for the centre)
        gauss_point: usize,
        /// det J there [m³ per unit reference volume]
        det_j: f64,
    },
    /// A node index that is not in the mesh.
    #[error("node {node} is not in the mesh ({nodes} nodes)")]
    NodeOutOfRange {
        /// the index asked for
        node: usize,
        /// number of nodes in the mesh
        nodes: usize,
    },
    /// A named node or facet set that the mesh does not have.
    #[error("the mesh has no set named {name:?}")]
    MissingSet {
        /// the set name asked for
        name: String,
    },
    /// The stiffness matrix was not positive definite: the body is not held (a rigid-body mode
    /// is free) or an element is broken.
    #[error(
        "stiffness matrix is not positive definite ({free_dofs} free dofs): is the body held?"
    )]
    NotPositiveDefinite {
        /// number of free degrees of freedom
        free_dofs: usize,
    },
    /// A load applied at a degree of freedom that is held.
    #[error("load point {point}: all its weights sit on held nodes, it carries no load")]
    LoadOnHeldNodes {
        /// index of the load point
        point: usize,
    },
    /// The config text could not be parsed.
    #[error("config: {message}")]
    InvalidConfig {
        /// the parser's message (with line and column)
        message: String,
    },
    /// A number that should be finite is not.
    #[error("{what} is not finite ({value})")]
    NonFinite {
        /// what was computed
        what: &'static str,
        /// its value
        value: f64,
    },
    /// The sparse linear algebra failed (out of memory, or an index overflow).
    #[error("sparse linear algebra: {0}")]
    Sparse(String),
    /// The geometry crate refused the design.
    #[error("geometry: {0}")]
    Geometry(String),
    /// Writing a file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// the file
        path: String,
        /// the cause
        source: std::io::Error,
    },
    /// CalculiX did not run, failed, or wrote output that cannot be read.
    #[error("CalculiX (ccx) on {file}: {reason}")]
    Calculix {
        /// the `.inp` or `.dat` file concerned
        file: String,
        /// what went wrong, with ccx's own message where it gave one
        reason: String,
    },
    /// The contact solver did not meet its residual tolerance (or ran out of iterations).
    #[error("contact at mesh position {position}: not converged after {iterations} iterations (residual {residual:.3e})")]
    ContactNotConverged {
        /// mesh-position index
        position: usize,
        /// active-set changes made
        iterations: usize,
        /// largest relative residual of the contact conditions
        residual: f64,
    },
    /// An active block of the contact compliance was not positive definite.
    #[error("contact at mesh position {position}: compliance of {active_points} active points is not positive definite")]
    ContactNotPositiveDefinite {
        /// mesh-position index
        position: usize,
        /// size of the active block
        active_points: usize,
    },
    /// A contact problem that cannot be solved as posed.
    #[error("contact at mesh position {position}: {reason}")]
    InvalidContactProblem {
        /// mesh-position index
        position: usize,
        /// what is wrong, with the numbers
        reason: String,
    },
    /// An axis of a relief map ([`crate::relief_map`]) that is not a grid: a value out of range,
    /// too few values, or values not increasing.
    #[error("relief map: {axis} = {value:?} is invalid (valid: {valid})")]
    InvalidGrid {
        /// The axis, e.g. `amount_m`, `start_diameter_m`, `crowning_m`, `torque_n_m`.
        axis: &'static str,
        /// The offending value (or the number of values).
        value: f64,
        /// What is valid, with the numbers.
        valid: String,
    },
    /// An input of an analytic method or of a comparison outside its valid range.
    #[error("`{key}` = {value:?} is invalid (valid: {valid})")]
    InvalidInput {
        /// The input's name.
        key: &'static str,
        /// The value given.
        value: f64,
        /// The valid range.
        valid: &'static str,
    },
    /// The geometry does not allow an analytic computation (e.g. a tip circle inside the base
    /// circle).
    #[error("{what} (value {value})")]
    Degenerate {
        /// What is wrong.
        what: String,
        /// The number concerned.
        value: f64,
    },
    /// The geometry crate refused a quantity.
    #[error("geometry: {0}")]
    Design(#[from] geometry::GeometryError),
    /// The caller's [`crate::progress::Observer::stop_requested`] asked the job to stop; it
    /// stopped before the case named, with nothing of that case computed.
    #[error("stopped on request before {before}")]
    Stopped {
        /// The unit of work that was not started (`float 1e-4 m, torque 400 N·m`).
        before: String,
    },
    /// A stiffness table could not be built.
    #[error("stiffness table: {0}")]
    Table(#[from] table::TableError),
    /// A 1-D minimisation was asked on a bracket that brackets nothing or with a setting out of
    /// range ([`geometry::minimum`]).
    #[error("{0}")]
    Minimum(#[from] geometry::minimum::MinimumError),
}
