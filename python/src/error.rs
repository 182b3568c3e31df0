//! The Python exceptions: every library error becomes a `facegear.FacegearError`; an invalid
//! design or config becomes its subclass `facegear.DesignError`, whose `key` attribute names
//! the offending key (`"pinion.teeth"`, `"operating.pinion_speed_rpm"`) where the library
//! error carries one, and whose message is the library's (file, key, value, valid range).

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::{create_exception, PyErr};

create_exception!(
    facegear,
    FacegearError,
    PyException,
    "A facegear library error (the message names the file, key or setting)."
);
create_exception!(
    facegear,
    DesignError,
    FacegearError,
    "An invalid design or configuration; `key` names the key where the error has one."
);

/// A `DesignError` with `message` and the `key` attribute (None when unknown).
pub fn design_error(message: String, key: Option<String>) -> PyErr {
    Python::attach(|py| {
        let err = DesignError::new_err(message);
        // Setting an attribute on a fresh exception instance cannot fail in practice; if it
        // did, the message still names the key.
        let _ = err.value(py).setattr("key", key);
        err
    })
}

/// The message with its sources (`a: b: c`), as the CLI prints an error chain
/// ([`config::error::chain_message`]).
pub fn chain(e: &(dyn std::error::Error + 'static)) -> String {
    config::error::chain_message(e)
}

pub use config::error::geometry_key;

/// A config error (the file, a section or a key refused) as a `DesignError` with its key.
pub fn from_config(e: config::ConfigError) -> PyErr {
    design_error(chain(&e), e.key())
}

/// A geometry error as a Python exception (`DesignError` for the design's inputs).
pub fn from_geometry(e: geometry::GeometryError) -> PyErr {
    use geometry::GeometryError as G;
    let message = chain(&e);
    match &e {
        G::NotConverged { .. } | G::NonFinite { .. } | G::Write { .. } | G::Io { .. } => {
            FacegearError::new_err(message)
        }
        _ => design_error(message, geometry_key(&e)),
    }
}

/// A dynamics error as a Python exception (`DesignError` for the config's keys).
pub fn from_dynamics(e: dynamics::DynamicsError) -> PyErr {
    let message = chain(&e);
    match config::error::dynamics_key(&e) {
        Some(key) => design_error(message, Some(key)),
        None => FacegearError::new_err(message),
    }
}

/// A table error (reading, validating or writing a stiffness table) as a Python exception.
pub fn from_table(e: table::TableError) -> PyErr {
    FacegearError::new_err(chain(&e))
}

/// A fem error as a Python exception.
pub fn from_fem(e: fem::error::FemError) -> PyErr {
    let message = chain(&e);
    match &e {
        fem::error::FemError::InvalidConfig { .. } => design_error(message, None),
        fem::error::FemError::InvalidSetting { key, .. } => {
            design_error(message, Some((*key).to_string()))
        }
        _ => FacegearError::new_err(message),
    }
}
