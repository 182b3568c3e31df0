//! # facegear-table: the stiffness table, the one contract between `fem` and `dynamics`
//!
//! The FE and analytic methods of `fem` write a mesh-stiffness table; the dynamics reads it. This
//! crate sits below both, so neither reaches into the other for the type, and holds everything
//! the file is:
//!
//! | item | what it is |
//! |---|---|
//! | [`StiffnessTable`] | k_m(φ), e(φ) and any further columns over the mesh cycle(s): the one reader and writer |
//! | [`TableMeta`] | its typed metadata: schema version, [`TableMethod`], [`DesignSummary`], float, torque, body model, [`MeshSize`]s, cycles, [`ColumnUnit`]s, the rest kept as extras |
//! | [`columns`] | column names as constants with their units |
//! | [`PeriodicLinear`] | the periodic piecewise-linear interpolant the dynamics runs on |
//! | [`ReferenceCurve`] | a published k_m curve (`facegear validate --reference`), read onto mesh phase |
//! | [`TableError`] | every way a file can be wrong, naming the file, the row or key, the value |
//!
//! The format is `docs/dynamics-model.md` of the repository ("The stiffness table"). A table
//! written before the typed metadata (no `schema_version` line) still reads; see [`meta`].
#![warn(missing_docs)]

pub mod columns;
pub mod error;
pub mod meta;
pub mod meta_lines;
pub mod periodic_linear;
pub mod reference_curve;
pub mod stiffness_table;

pub use error::{Result, RowLocation, TableError};
pub use meta::{
    ColumnUnit, DesignSummary, MeshSize, TableMeta, TableMethod, MAX_CYCLES, SCHEMA_VERSION,
};
pub use periodic_linear::{PeriodicLinear, Segment};
pub use reference_curve::{ReferenceAxis, ReferenceCurve};
pub use stiffness_table::{StiffnessTable, IN_MEMORY};
