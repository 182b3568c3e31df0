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

/// The message with its sources (`a: b: c`), as the CLI prints an error chain.
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(inner) = src {
        let t = inner.to_string();
        if !s.contains(&t) {
            s.push_str(": ");
            s.push_str(&t);
        }
        src = inner.source();
    }
    s
}

/// The table a TOML parser message quotes as its source line (`1 | [dynamics]`), if it does.
fn section_in_parse_message(message: &str) -> Option<String> {
    let start = message.find("| [")? + 3;
    let rest = &message[start..];
    let name = &rest[..rest.find(']')?];
    (!name.is_empty() && !name.contains(['[', '\n'])).then(|| name.to_string())
}

/// The key a TOML parser message names (`unknown field `modul``, `missing field `teeth``).
fn key_in_parse_message(message: &str) -> Option<String> {
    ["unknown field `", "missing field `", "invalid type"]
        .iter()
        .find_map(|lead| {
            let start = message.find(lead)? + lead.len();
            let rest = &message[start..];
            rest.find('`').map(|end| rest[..end].to_string())
        })
        .filter(|k| !k.is_empty())
}

/// The key of a geometry error, looking through `InFile`.
pub fn geometry_key(e: &geometry::GeometryError) -> Option<String> {
    use geometry::GeometryError as G;
    match e {
        G::OutOfRange { key, .. }
        | G::MissingKey { key, .. }
        | G::Unsupported { key, .. }
        | G::DesignLimit { key, .. } => Some(key.clone()),
        G::MissingSection { section, .. } => Some(section.clone()),
        G::InFile { source, .. } => geometry_key(source),
        G::Parse { message, .. } => key_in_parse_message(message),
        _ => None,
    }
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
    use dynamics::DynamicsError as D;
    let message = chain(&e);
    match &e {
        D::ConfigMissing { key, .. }
        | D::ConfigNotANumber { key, .. }
        | D::ConfigOutOfRange { key, .. } => design_error(message, Some(key.clone())),
        // The TOML parser names the field and quotes the table's header line (`1 | [dynamics]`):
        // the key is `section.field`, as for the other config errors.
        D::ConfigSyntax { message: m, .. } => {
            let key = key_in_parse_message(m).map(|field| match section_in_parse_message(m) {
                Some(section) => format!("{section}.{field}"),
                None => field,
            });
            design_error(message, key)
        }
        D::Setting { name, .. } => design_error(message, Some((*name).to_string())),
        _ => FacegearError::new_err(message),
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
