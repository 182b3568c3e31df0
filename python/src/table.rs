//! `facegear.Table`: the mesh-stiffness table of `docs/dynamics-model.md` (the file the CLI's
//! `stiffness` writes and its `dynamics` reads), with NumPy columns and its typed metadata.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::from_table;

/// A mesh-stiffness table: `mesh_phase` (1), `k_mesh_n_per_m` (N/m), optionally `static_te_m`
/// (m), any further columns, and the `# key: value` metadata (units, design, float, torque,
/// method, version).
#[pyclass(module = "facegear", frozen)]
pub struct Table {
    /// The library's table.
    pub table: table::StiffnessTable,
    /// Its name in errors (the file, or what computed it).
    pub source: String,
}

/// A metadata value as the most specific Python type: int, float, else str.
fn typed<'py>(py: Python<'py>, v: &str) -> PyResult<Bound<'py, PyAny>> {
    let t = v.trim();
    if let Ok(i) = t.parse::<i64>() {
        return Ok(i.into_pyobject(py)?.into_any());
    }
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x.into_pyobject(py)?.into_any()),
        _ => Ok(v.into_pyobject(py)?.into_any()),
    }
}

#[pymethods]
impl Table {
    /// Reads a table (CSV with `# key: value` metadata lines), validated as the CLI does.
    #[staticmethod]
    fn from_csv(path: std::path::PathBuf) -> PyResult<Self> {
        let table = table::StiffnessTable::from_csv_path(&path).map_err(from_table)?;
        Ok(Self {
            table,
            source: path.display().to_string(),
        })
    }

    /// Writes the table as the CLI writes it (shortest round-trip decimals).
    fn to_csv(&self, path: std::path::PathBuf) -> PyResult<()> {
        self.table.write_csv_atomic(&path).map_err(from_table)
    }

    /// The CSV text.
    fn to_csv_string(&self) -> String {
        self.table.to_csv_string()
    }

    /// Mesh phase φ of each row, in [0, 1).
    #[getter]
    fn mesh_phase<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.table.mesh_phase)
    }

    /// Mesh stiffness k_m of each row, N/m.
    #[getter]
    fn k_mesh_n_per_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.table.k_mesh_n_per_m)
    }

    /// Static transmission error of each row, m (None when the table has none).
    #[getter]
    fn static_te_m<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.table
            .static_te_m
            .as_ref()
            .map(|v| PyArray1::from_slice(py, v))
    }

    /// Every column by its file name, in file order, as NumPy arrays.
    #[getter]
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("mesh_phase", self.mesh_phase(py))?;
        d.set_item("k_mesh_n_per_m", self.k_mesh_n_per_m(py))?;
        if let Some(te) = self.static_te_m(py) {
            d.set_item("static_te_m", te)?;
        }
        for (name, values) in &self.table.extra_columns {
            d.set_item(name, PyArray1::from_slice(py, values))?;
        }
        Ok(d)
    }

    /// The metadata (`table::TableMeta`) as its `# key: value` lines: numbers as int or
    /// float, the rest as str (`method` is `fe`, `analytic`, `iso6336`, `synthetic` or `user`).
    #[getter]
    fn metadata<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.table.meta.to_lines() {
            if !k.is_empty() && !d.contains(k)? {
                d.set_item(k, typed(py, v)?)?;
            }
        }
        Ok(d)
    }

    /// The mean of the periodic piecewise-linear k_m(φ), N/m.
    fn mean_k_mesh_n_per_m(&self) -> f64 {
        self.table.mean_k_mesh_n_per_m()
    }

    /// A pandas DataFrame of the columns, the metadata in `DataFrame.attrs` (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pd = py.import("pandas").map_err(|e| {
            pyo3::exceptions::PyImportError::new_err(format!(
                "Table.to_pandas needs pandas (pip install pandas): {e}"
            ))
        })?;
        let df = pd.call_method1("DataFrame", (self.columns(py)?,))?;
        df.setattr("attrs", self.metadata(py)?)?;
        Ok(df)
    }

    fn __len__(&self) -> usize {
        self.table.mesh_phase.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "facegear.Table({} rows, mean k_m {:.4e} N/m, {})",
            self.table.mesh_phase.len(),
            self.table.mean_k_mesh_n_per_m(),
            self.source
        )
    }
}
