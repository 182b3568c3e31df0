//! `facegear.Design`: a validated design file (TOML text), read from a path or built from a
//! Python dict, with the library's validation and errors (the same as the CLI's).

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::error::{design_error, from_config};

/// A validated facegear config: a face-gear drive or a spur pair with every other section of
/// the file (`[operating]`, `[fem]`, `[dynamics]`, …), read once and strictly by the CLI's reader
/// ([`config::ConfigFile`]): an unknown section or key is refused with the nearest valid name,
/// and every section is validated by its owner before any call uses it.
#[pyclass(module = "facegear", frozen)]
pub struct Design {
    /// Where it came from (the path, or `<dict>`), named in every error.
    pub name: String,
    /// Every section, typed and validated: the design, its text and the other sections.
    pub config: config::ConfigFile,
}

impl Design {
    fn parse(text: String, name: String) -> PyResult<Self> {
        let config = config::ConfigFile::from_text(&text, std::path::Path::new(&name))
            .map_err(from_config)?;
        Ok(Self { name, config })
    }

    /// The validated design.
    pub fn design(&self) -> &geometry::Design {
        self.config.design()
    }
}

/// A Python value as TOML; `path` names it in errors (`pinion.teeth`).
fn to_toml(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract().map_err(|_| {
            design_error(
                format!("{path} = {v}: an integer outside the 64-bit range"),
                Some(path.to_string()),
            )
        })?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() || v.hasattr("__float__")? && !v.is_instance_of::<PyString>() {
        // NumPy scalars (np.float64, np.int64) arrive here through __float__ / __index__.
        if let Ok(i) = v.call_method0("__index__").and_then(|i| i.extract::<i64>()) {
            return Ok(toml::Value::Integer(i));
        }
        let x: f64 = v.call_method0("__float__")?.extract()?;
        return Ok(toml::Value::Float(x));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract::<String>()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, val) in d.iter() {
            let k: String = k.extract().map_err(|_| {
                design_error(
                    format!("{path}: a key that is not a string ({k})"),
                    Some(path.to_string()),
                )
            })?;
            let sub = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            if val.is_none() {
                return Err(design_error(
                    format!("{sub} = None: TOML has no null; leave the key out"),
                    Some(sub),
                ));
            }
            t.insert(k, to_toml(&val, &sub)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            a.push(to_toml(&item?, &format!("{path}[{i}]"))?);
        }
        return Ok(toml::Value::Array(a));
    }
    Err(design_error(
        format!(
            "{path} = {v}: a {} is not a TOML value (numbers, strings, booleans, lists, dicts)",
            v.get_type().name()?
        ),
        Some(path.to_string()),
    ))
}

#[pymethods]
impl Design {
    /// Reads and validates a design file (TOML), as `facegear --config PATH` does.
    ///
    /// Raises `DesignError` (with `.key`) for an invalid design, `FacegearError` when the file
    /// cannot be read.
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Self> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            crate::error::FacegearError::new_err(format!("cannot read {name}: {e}"))
        })?;
        Self::parse(text, name)
    }

    /// Validates a design given as TOML text; `name` labels it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>".to_string()))]
    fn from_toml_str(text: String, name: String) -> PyResult<Self> {
        Self::parse(text, name)
    }

    /// Validates a design given as a dict of sections (`{"pair": {"kind": "face_gear"},
    /// "pinion": {...}, ...}`), the same keys and checks as the TOML file.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let value = to_toml(d.as_any(), "")?;
        let text = toml::to_string(&value)
            .map_err(|e| design_error(format!("<dict>: cannot be written as TOML: {e}"), None))?;
        Self::parse(text, "<dict>".to_string())
    }

    /// `"face_gear"` or `"spur"`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.design() {
            geometry::Design::FaceGear(_) => "face_gear",
            geometry::Design::Spur(_) => "spur",
        }
    }

    /// Where the design came from (a path, `<dict>` or `<string>`).
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The config as TOML text.
    fn to_toml_str(&self) -> &str {
        self.config.text()
    }

    fn __repr__(&self) -> String {
        format!("facegear.Design({}, {})", self.kind(), self.name)
    }
}
