//! `facegear.dynamics(…)` (one labelled run: time series, Poincaré points, spectrum and the
//! summary of `summary.json`) and `facegear.sweep(…)` (a speed or support-stiffness sweep, as
//! arrays), through the library calls `facegear dynamics` and `facegear bifurcation` make.

use std::collections::BTreeMap;
use std::sync::Mutex;

use ::dynamics::{
    amplitude_spectrum, run_checked_regime, run_sweep_cancellable, DynamicsParams, Integrator,
    IntegratorSettings, Model, ModelParam, RegimeSettings, RunLabel, SweepPoint, SweepSpec, NSTATE,
    STATE_NAMES,
};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::design::Design;
use crate::error::{design_error, from_config, from_dynamics, from_table, FacegearError};
use crate::table::Table;
use ::table::StiffnessTable;

/// RK4 steps per mesh period when `steps_per_period` is left out (the CLI's default).
const DEFAULT_STEPS_PER_PERIOD: usize = 128;

/// The integration keywords shared by `dynamics` and `sweep` (the CLI's integration flags).
pub(crate) struct Integration {
    integrator: Integrator,
    steps_per_period: Option<usize>,
    transient_periods: usize,
    max_transient_periods: usize,
    record_periods: usize,
    rtol: f64,
}

impl Integration {
    pub(crate) fn new(
        integrator: &str,
        steps_per_period: Option<usize>,
        transient_periods: usize,
        max_transient_periods: usize,
        record_periods: usize,
        rtol: f64,
    ) -> PyResult<Self> {
        let integrator = match integrator {
            "rk4" => Integrator::Rk4,
            "dopri5" => Integrator::Dopri5,
            other => {
                return Err(design_error(
                    format!("integrator = {other:?}: valid \"rk4\" or \"dopri5\""),
                    Some("integrator".into()),
                ))
            }
        };
        Ok(Self {
            integrator,
            steps_per_period,
            transient_periods,
            max_transient_periods,
            record_periods,
            rtol,
        })
    }

    pub(crate) fn settings(&self, record_timeseries: bool) -> PyResult<IntegratorSettings> {
        let s = IntegratorSettings {
            integrator: self.integrator,
            steps_per_period: self.steps_per_period.unwrap_or(DEFAULT_STEPS_PER_PERIOD),
            auto_steps: self.steps_per_period.is_none(),
            transient_periods: self.transient_periods,
            record_periods: self.record_periods,
            record_timeseries,
            rtol: self.rtol,
            ..IntegratorSettings::default()
        };
        s.validate().map_err(from_dynamics)?;
        Ok(s)
    }

    pub(crate) fn regime(&self) -> RegimeSettings {
        RegimeSettings {
            max_transient_periods: self.max_transient_periods,
            ..RegimeSettings::default()
        }
    }
}

/// A `Table` or a path to a table file, with its name for errors.
pub(crate) fn table_of(table: &Bound<'_, PyAny>) -> PyResult<(StiffnessTable, String)> {
    if let Ok(t) = table.cast::<Table>() {
        let t = t.get();
        return Ok((t.table.clone(), t.source.clone()));
    }
    let path: std::path::PathBuf = table.extract().map_err(|_| {
        design_error(
            "table: expected a facegear.Table or the path of a table file (CSV)".into(),
            Some("table".into()),
        )
    })?;
    let t = StiffnessTable::from_csv_path(&path).map_err(from_table)?;
    Ok((t, path.display().to_string()))
}

/// The model parameters of `design` on `table`, as the CLI forms them: N_p, R_p and γ from the
/// design, R_g from the table's load centre (else `[dynamics] gear_mean_contact_radius_m`).
pub(crate) fn params_of(
    design: &Design,
    table: &StiffnessTable,
    source: &str,
    speed_rpm: Option<f64>,
) -> PyResult<DynamicsParams> {
    let cfg = &design.config;
    let operating = cfg.operating().map_err(from_config)?;
    let dynamics = cfg.dynamics().map_err(from_config)?;
    let (rg, _) =
        ::dynamics::gear_radius(table, source, dynamics, &design.name).map_err(from_dynamics)?;
    let p = DynamicsParams::new(&cfg.mesh_geometry(), operating, dynamics, rg, &design.name)
        .map_err(from_dynamics)?;
    match speed_rpm {
        Some(n) => p.with_speed_rpm(n, "speed_rpm").map_err(from_dynamics),
        None => Ok(p),
    }
}

/// A `DesignError` with `key` (the keyword) unless `value` lies in `param`'s range.
pub(crate) fn check_in_range(
    param: ModelParam,
    params: &DynamicsParams,
    value: f64,
    key: &str,
) -> PyResult<()> {
    param.apply(params, value, key).map(|_| ()).map_err(|e| {
        design_error(
            format!("{key} = {value} for {}: {e}", param.name()),
            Some(key.into()),
        )
    })
}

/// The model parameter of a name (`"speed-rpm"` or `"speed_rpm"`, …), `key` naming the keyword.
pub(crate) fn model_param(name: &str, key: &str) -> PyResult<ModelParam> {
    ModelParam::from_name(&name.replace('_', "-")).ok_or_else(|| {
        let valid: Vec<&str> = ModelParam::ALL.iter().map(|p| p.name()).collect();
        design_error(
            format!("{key} = {name:?}: valid {}", valid.join(", ")),
            Some(key.into()),
        )
    })
}

/// A serde value as the Python object `json.loads` gives.
fn to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let s = serde_json::to_string(v)
        .map_err(|e| FacegearError::new_err(format!("cannot convert the result: {e}")))?;
    py.import("json")?.call_method1("loads", (s,))
}

fn states_array<'py>(
    py: Python<'py>,
    states: &[[f64; NSTATE]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = states.iter().map(|s| s.to_vec()).collect();
    if rows.is_empty() {
        return Ok(PyArray2::zeros(py, [0, NSTATE], false));
    }
    PyArray2::from_vec2(py, &rows).map_err(|e| FacegearError::new_err(e.to_string()))
}

/// One run of the 6-DOF model on `table` (a `Table` or a table file), as `facegear dynamics`.
///
/// Returns a dict: `timeseries` (t_s, states (n × 12, columns `state_names`), lambda_m,
/// lambda_rate_m_per_s, mesh_force_n), `poincare` (period_index, states, lambda_m,
/// lambda_rate_m_per_s), `spectrum` (frequency_hz, mesh_order, amplitude_m) and `summary`
/// (the keys of the CLI's summary.json).
#[pyfunction]
#[pyo3(signature = (design, table, speed_rpm = None, *, integrator = "rk4", steps_per_period = None,
    transient_periods = 300, max_transient_periods = 10_000, record_periods = 100, rtol = 1e-9))]
#[allow(clippy::too_many_arguments)]
pub fn dynamics<'py>(
    py: Python<'py>,
    design: &Design,
    table: &Bound<'py, PyAny>,
    speed_rpm: Option<f64>,
    integrator: &str,
    steps_per_period: Option<usize>,
    transient_periods: usize,
    max_transient_periods: usize,
    record_periods: usize,
    rtol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let int = Integration::new(
        integrator,
        steps_per_period,
        transient_periods,
        max_transient_periods,
        record_periods,
        rtol,
    )?;
    let (table, source) = table_of(table)?;
    let params = params_of(design, &table, &source, speed_rpm)?;
    let model = Model::new(&params, &table, &source).map_err(from_dynamics)?;
    let settings = int.settings(true)?;
    let regime_settings = int.regime();
    let started = std::time::Instant::now();
    let run = crate::interrupt::run(py, |_cancel| {
        let label = RunLabel {
            name: "speed-rpm".into(),
            value: params.pinion_speed_rpm,
        };
        run_checked_regime(&model, &settings, &regime_settings, &[0.0; NSTATE], &label)
            .map_err(from_dynamics)
    })?;
    let wall = started.elapsed().as_secs_f64();
    let (run, floquet) = run;
    let (out, regime) = (&run.output, &run.regime);
    let ts = out
        .timeseries
        .as_ref()
        .ok_or_else(|| FacegearError::new_err("the run kept no time series (internal error)"))?;
    let dt = model.mesh_period_s() / regime.steps_per_period as f64;
    let sp = amplitude_spectrum(&ts.lambda_m, dt, model.mesh_frequency_hz);
    // The summary.json of `facegear dynamics`, field for field.
    let summary = ::dynamics::output::RunSummary::of_run(
        &model,
        &settings,
        int.max_transient_periods,
        &run,
        floquet.as_ref(),
        &sp,
        wall,
    );
    let d = PyDict::new(py);
    let names: Vec<&str> = STATE_NAMES.to_vec();
    let t = PyDict::new(py);
    t.set_item("t_s", PyArray1::from_slice(py, &ts.t_s))?;
    t.set_item("states", states_array(py, &ts.states)?)?;
    t.set_item("lambda_m", PyArray1::from_slice(py, &ts.lambda_m))?;
    t.set_item(
        "lambda_rate_m_per_s",
        PyArray1::from_slice(py, &ts.lambda_rate_m_per_s),
    )?;
    t.set_item("mesh_force_n", PyArray1::from_slice(py, &ts.mesh_force_n))?;
    d.set_item("timeseries", t)?;
    let p = &out.poincare;
    let pc = PyDict::new(py);
    let idx: Vec<i64> = p.period_index.iter().map(|&k| k as i64).collect();
    pc.set_item("period_index", PyArray1::from_vec(py, idx))?;
    pc.set_item("states", states_array(py, &p.states)?)?;
    pc.set_item("lambda_m", PyArray1::from_slice(py, &p.lambda_m))?;
    pc.set_item(
        "lambda_rate_m_per_s",
        PyArray1::from_slice(py, &p.lambda_rate_m_per_s),
    )?;
    d.set_item("poincare", pc)?;
    let s = PyDict::new(py);
    s.set_item("frequency_hz", PyArray1::from_slice(py, &sp.frequency_hz))?;
    s.set_item("mesh_order", PyArray1::from_slice(py, &sp.mesh_order))?;
    s.set_item("amplitude_m", PyArray1::from_slice(py, &sp.amplitude))?;
    d.set_item("spectrum", s)?;
    d.set_item("summary", to_py(py, &summary)?)?;
    d.set_item("state_names", names)?;
    Ok(d)
}

/// A sweep of `param` (any model parameter: `"speed-rpm"`, rpm, `"pinion-support-stiffness"`,
/// N/m, `"pinion-torque-n-m"`, `"mesh-damping-ratio"`, `"static-te-amplitude-m"`,
/// `"half-backlash-m"`) over `steps` values from `start` to `stop` inclusive (as
/// numpy.linspace), as `facegear bifurcation`; `starts` = K ≥ 2 runs each value from K initial
/// states (`bifurcation --starts`) and gives one row per value and attractor.
///
/// Returns a dict of arrays in sweep order (rows by value, then attractor): `value`,
/// `attractor`, `basin_share`, `motion` (list of labels), `lyapunov_per_s`
/// (NaN where none), `lambda_mean_m`, `lambda_rms_m`, `contact_loss_fraction`,
/// `max_mesh_force_n`, `dynamic_factor`, `dynamic_root_stress_pinion_pa`,
/// `dynamic_root_stress_gear_pa`, `dynamic_contact_pressure_pa` (NaN where none: the stresses
/// need a table with the stress columns), `error` (list, None where the value
/// ran), and the bifurcation diagram's points flattened: `poincare_value`,
/// `poincare_lambda_m`. Runs without the GIL, values in parallel (or in order with
/// `continuation=True`); Ctrl-C stops it between values and raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (design, table, param = "speed-rpm", *, start, stop, steps, continuation = false,
    starts = 1, integrator = "rk4", steps_per_period = None, transient_periods = 300,
    max_transient_periods = 10_000, record_periods = 100, rtol = 1e-9))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    design: &Design,
    table: &Bound<'py, PyAny>,
    param: &str,
    start: f64,
    stop: f64,
    steps: usize,
    continuation: bool,
    starts: usize,
    integrator: &str,
    steps_per_period: Option<usize>,
    transient_periods: usize,
    max_transient_periods: usize,
    record_periods: usize,
    rtol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let param = model_param(param, "param")?;
    let int = Integration::new(
        integrator,
        steps_per_period,
        transient_periods,
        max_transient_periods,
        record_periods,
        rtol,
    )?;
    let (table, source) = table_of(table)?;
    let params = params_of(design, &table, &source, None)?;
    let spec = SweepSpec {
        param,
        from: start,
        to: stop,
        steps,
        continuation,
        shard: None,
        starts,
    };
    spec.values().map_err(from_dynamics)?;
    for (key, v) in [("start", start), ("stop", stop)] {
        check_in_range(param, &params, v, key)?;
    }
    let settings = int.settings(false)?;
    let regime = int.regime();
    let points = crate::interrupt::run(py, |cancel| {
        let out = Mutex::new(Vec::with_capacity(steps));
        run_sweep_cancellable(
            &params,
            &table,
            &source,
            &spec,
            &settings,
            &regime,
            &BTreeMap::new(),
            cancel,
            |p| out.lock().unwrap_or_else(|e| e.into_inner()).push(p),
        )
        .map_err(from_dynamics)?;
        let mut v: Vec<SweepPoint> = out.into_inner().unwrap_or_else(|e| e.into_inner());
        v.sort_by_key(|p| (p.index, p.attractor));
        Ok(v)
    })?;
    let col = |f: &dyn Fn(&SweepPoint) -> Option<f64>| -> Vec<f64> {
        points.iter().map(|p| f(p).unwrap_or(f64::NAN)).collect()
    };
    let d = PyDict::new(py);
    d.set_item("param", param.name())?;
    d.set_item("value", PyArray1::from_vec(py, col(&|p| Some(p.value))))?;
    let attractor: Vec<i64> = points.iter().map(|p| p.attractor as i64).collect();
    d.set_item("attractor", PyArray1::from_vec(py, attractor))?;
    d.set_item(
        "basin_share",
        PyArray1::from_vec(py, col(&|p| Some(p.basin_share))),
    )?;
    let motion: Vec<String> = points.iter().map(|p| p.motion.to_string()).collect();
    d.set_item("motion", motion)?;
    d.set_item(
        "lyapunov_per_s",
        PyArray1::from_vec(py, col(&|p| p.lyapunov.map(|l| l.per_s))),
    )?;
    let stat = |f: fn(&::dynamics::RunStatistics) -> Option<f64>| {
        col(&|p: &SweepPoint| p.statistics.as_ref().and_then(f))
    };
    d.set_item(
        "lambda_mean_m",
        PyArray1::from_vec(py, stat(|s| Some(s.lambda_mean_m))),
    )?;
    d.set_item(
        "lambda_rms_m",
        PyArray1::from_vec(py, stat(|s| Some(s.lambda_rms_m))),
    )?;
    d.set_item(
        "contact_loss_fraction",
        PyArray1::from_vec(py, stat(|s| Some(s.contact_loss_fraction))),
    )?;
    d.set_item(
        "max_mesh_force_n",
        PyArray1::from_vec(py, stat(|s| Some(s.max_mesh_force_n))),
    )?;
    d.set_item(
        "dynamic_factor",
        PyArray1::from_vec(py, stat(|s| s.dynamic_factor)),
    )?;
    // The dynamic stresses (NaN on a table without the stress columns).
    let stress = |f: fn(&::dynamics::DynamicStressMax) -> Option<f64>| {
        col(&|p: &SweepPoint| p.dynamic_stress.as_ref().and_then(f))
    };
    d.set_item(
        "dynamic_root_stress_pinion_pa",
        PyArray1::from_vec(py, stress(|s| s.root_stress_pinion_pa)),
    )?;
    d.set_item(
        "dynamic_root_stress_gear_pa",
        PyArray1::from_vec(py, stress(|s| s.root_stress_gear_pa)),
    )?;
    d.set_item(
        "dynamic_contact_pressure_pa",
        PyArray1::from_vec(py, stress(|s| s.contact_pressure_pa)),
    )?;
    let errors: Vec<Option<String>> = points.iter().map(|p| p.error.clone()).collect();
    d.set_item("error", errors)?;
    let (mut pv, mut pl) = (Vec::new(), Vec::new());
    for p in &points {
        for &l in &p.poincare_lambda_m {
            pv.push(p.value);
            pl.push(l);
        }
    }
    d.set_item("poincare_value", PyArray1::from_vec(py, pv))?;
    d.set_item("poincare_lambda_m", PyArray1::from_vec(py, pl))?;
    Ok(d)
}
