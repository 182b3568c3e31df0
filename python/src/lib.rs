//! facegear for Python: the `geometry`, `fem` and `dynamics` libraries as the extension module
//! `facegear._native` (PyO3, abi3), re-exported by the `facegear` package.
//!
//! | Python | library calls |
//! |---|---|
//! | `Design.from_toml`, `Design.from_dict` | `config::ConfigFile::from_text` (the CLI's reader: every section, strictly) |
//! | `geometry(design)` | limits, TCA, unloaded TE, tooth surfaces |
//! | `stiffness(design, …)` → `[Table]` | `fem::job::stiffness::run_stiffness` (the job `facegear stiffness` runs) |
//! | `Table` | `table::StiffnessTable` (the table file, NumPy columns, typed metadata) |
//! | `dynamics(design, table, …)` | `dynamics::run_checked_regime`, `amplitude_spectrum` |
//! | `sweep(design, table, …)` | `dynamics::run_sweep_cancellable` |
//! | `regime_map(design, table, …)` | `dynamics::run_map_cancellable` |
//!
//! Conventions: SI units in and out (the names say which); long calls release the GIL and
//! answer Ctrl-C ([`interrupt`]); errors are `facegear.FacegearError`, design and config
//! errors its subclass `facegear.DesignError` with the key ([`error`]).

mod design;
mod error;
mod geometry_report;
mod interrupt;
mod regime_map;
mod runs;
mod stiffness;
mod table;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("FacegearError", py.get_type::<error::FacegearError>())?;
    m.add("DesignError", py.get_type::<error::DesignError>())?;
    m.add_class::<design::Design>()?;
    m.add_class::<table::Table>()?;
    m.add_function(wrap_pyfunction!(geometry_report::geometry, m)?)?;
    m.add_function(wrap_pyfunction!(stiffness::stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(runs::dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(runs::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(regime_map::regime_map, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
