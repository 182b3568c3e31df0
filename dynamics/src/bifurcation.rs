//! Parameter sweeps: the values, shards, resume and the parallel (rayon) or continuation runs.
//!
//! - Values: `steps` values from `from` to `to` inclusive, v_i = from + i·(to − from)/(steps − 1).
//! - Shard `I/N` (0 ≤ I < N): the values with i ≡ I (mod N), so N machines split one sweep and
//!   `facegear merge` joins them; the union of the N shards is the whole sweep.
//! - Resume: values whose index is in `done` are skipped.
//! - Independent runs (default) start from q = v = 0 and run in parallel; `continuation`
//!   starts each value from the previous value's final state (of the same shard), in order,
//!   sequentially.
//! - Each finished value is handed to a callback at once (the CLI writes it immediately); a
//!   value whose run fails (non-finite state) is handed over as failed and the sweep goes on.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cancel::Cancel;
use crate::classify::Motion;
use crate::error::{DynamicsError, Result};
use crate::model::{Model, State, NSTATE};
use crate::params::DynamicsParams;
use crate::regime::{run_regime, Regime, RegimeSettings};
use crate::simulation::{IntegratorSettings, LyapunovEstimate, RunLabel, RunStatistics};
use crate::stiffness_table::StiffnessTable;

/// The swept parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SweepParam {
    /// n_p, rpm.
    SpeedRpm,
    /// k_py = k_pz, N/m.
    PinionSupportStiffness,
}

impl SweepParam {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SweepParam::SpeedRpm => "speed-rpm",
            SweepParam::PinionSupportStiffness => "pinion-support-stiffness",
        }
    }

    /// The axis label with unit.
    pub fn label(self) -> &'static str {
        match self {
            SweepParam::SpeedRpm => "pinion speed (rpm)",
            SweepParam::PinionSupportStiffness => "pinion support stiffness k_py = k_pz (N/m)",
        }
    }

    /// The parameters with this parameter set to `value`.
    ///
    /// # Errors
    /// [`DynamicsError::ConfigOutOfRange`] if the value is not finite and > 0.
    pub fn apply(self, params: &DynamicsParams, value: f64) -> Result<DynamicsParams> {
        match self {
            SweepParam::SpeedRpm => params.with_speed_rpm(value, "sweep"),
            SweepParam::PinionSupportStiffness => {
                params.with_pinion_support_stiffness(value, "sweep")
            }
        }
    }
}

/// A shard `index/count` of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// I, 0-based.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = DynamicsError;
    fn from_str(s: &str) -> Result<Self> {
        let bad = |reason: &str| DynamicsError::Shard {
            spec: s.into(),
            reason: reason.into(),
        };
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected I/N, e.g. 0/4"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a non-negative integer"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a positive integer"))?;
        if count == 0 {
            return Err(bad("N must be ≥ 1"));
        }
        if index >= count {
            return Err(bad("I must be in 0..N (0-based)"));
        }
        Ok(Self { index, count })
    }
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The parameter.
    pub param: SweepParam,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    pub steps: usize,
    /// Start each value from the previous one's final state.
    pub continuation: bool,
    /// Run only this shard.
    pub shard: Option<Shard>,
}

impl SweepSpec {
    /// All values of the sweep (before sharding).
    ///
    /// # Errors
    /// [`DynamicsError::Setting`] if `steps` is 0 or an end is not finite and > 0.
    pub fn values(&self) -> Result<Vec<f64>> {
        if self.steps == 0 {
            return Err(DynamicsError::Setting {
                name: "steps",
                value: "0".into(),
                valid: "an integer ≥ 1".into(),
            });
        }
        for (name, v) in [("from", self.from), ("to", self.to)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(DynamicsError::Setting {
                    name,
                    value: v.to_string(),
                    valid: "a finite number > 0".into(),
                });
            }
        }
        if self.steps == 1 {
            return Ok(vec![self.from]);
        }
        let d = (self.to - self.from) / (self.steps - 1) as f64;
        Ok((0..self.steps)
            .map(|i| {
                if i + 1 == self.steps {
                    self.to
                } else {
                    self.from + i as f64 * d
                }
            })
            .collect())
    }

    /// The indices of the values this shard runs, in sweep order.
    pub fn shard_indices(&self) -> Vec<usize> {
        let (i0, n) = self.shard.map_or((0, 1), |s| (s.index, s.count));
        (i0..self.steps).step_by(n).collect()
    }
}

/// The result of one value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The value's index in the whole sweep.
    pub index: usize,
    /// The parameter value.
    pub value: f64,
    /// The motion (or `Failed`).
    pub motion: Motion,
    /// The largest Lyapunov exponent.
    pub lyapunov: Option<LyapunovEstimate>,
    /// Statistics of the recorded periods (None if failed).
    pub statistics: Option<RunStatistics>,
    /// λ at each Poincaré point, m.
    pub poincare_lambda_m: Vec<f64>,
    /// The final state (for continuation), if the run succeeded.
    pub final_state: Option<State>,
    /// The error message of a failed run.
    pub error: Option<String>,
    /// The label's numbers (None if failed).
    pub regime: Option<Regime>,
}

/// What every value of a sweep shares.
struct SweepContext<'a> {
    params: &'a DynamicsParams,
    table: &'a StiffnessTable,
    table_source: &'a str,
    spec: &'a SweepSpec,
    settings: &'a IntegratorSettings,
    regime: &'a RegimeSettings,
}

fn run_value(cx: &SweepContext<'_>, index: usize, value: f64, initial: &State) -> SweepPoint {
    let (spec, settings) = (cx.spec, cx.settings);
    let run = (|| {
        let p = spec.param.apply(cx.params, value)?;
        let model = Model::new(&p, cx.table, cx.table_source)?;
        let label = RunLabel {
            name: spec.param.name().into(),
            value,
        };
        run_regime(&model, settings, cx.regime, initial, &label)
    })();
    match run {
        Ok(r) => SweepPoint {
            index,
            value,
            motion: r.regime.motion,
            lyapunov: r.output.lyapunov,
            statistics: Some(r.output.statistics),
            poincare_lambda_m: r.output.poincare.lambda_m,
            final_state: Some(r.output.final_state),
            error: None,
            regime: Some(r.regime),
        },
        Err(e) => SweepPoint {
            index,
            value,
            motion: Motion::Failed,
            lyapunov: None,
            statistics: None,
            poincare_lambda_m: Vec::new(),
            final_state: None,
            error: Some(e.to_string()),
            regime: None,
        },
    }
}

/// Runs a sweep (or its shard), skipping the indices in `done`; `done` maps an index to its
/// final state when known (continuation resumes from the last done value's state). Each result
/// goes to `on_point` as soon as it is finished (from worker threads when independent).
/// Returns the number of values run.
///
/// # Errors
/// Invalid sweep values or integrator settings (before anything runs). A failing value is not
/// an error: it is handed to `on_point` with [`Motion::Failed`].
// The inputs are the sweep's independent parts (model, table, values, integration, labels,
// what is done, where results go); bundling two of them would only rename the list.
#[allow(clippy::too_many_arguments)]
pub fn run_sweep<F>(
    params: &DynamicsParams,
    table: &StiffnessTable,
    table_source: &str,
    spec: &SweepSpec,
    settings: &IntegratorSettings,
    regime: &RegimeSettings,
    done: &BTreeMap<usize, Option<State>>,
    on_point: F,
) -> Result<usize>
where
    F: Fn(SweepPoint) + Sync,
{
    let never = Cancel::new();
    run_sweep_cancellable(
        params,
        table,
        table_source,
        spec,
        settings,
        regime,
        done,
        &never,
        on_point,
    )
}

/// [`run_sweep`] that stops early when `cancel` is requested: it is polled before each value,
/// so the values already running finish (and reach `on_point`) and no new one starts. Returns
/// the number of values run; the caller asks [`Cancel::is_requested`] whether the sweep was
/// stopped (the values not run are simply absent, as with a shard).
///
/// # Errors
/// As [`run_sweep`].
#[allow(clippy::too_many_arguments)]
pub fn run_sweep_cancellable<F>(
    params: &DynamicsParams,
    table: &StiffnessTable,
    table_source: &str,
    spec: &SweepSpec,
    settings: &IntegratorSettings,
    regime: &RegimeSettings,
    done: &BTreeMap<usize, Option<State>>,
    cancel: &Cancel,
    on_point: F,
) -> Result<usize>
where
    F: Fn(SweepPoint) + Sync,
{
    settings.validate()?;
    table.validate(table_source)?;
    let values = spec.values()?;
    let todo: Vec<usize> = spec
        .shard_indices()
        .into_iter()
        .filter(|i| !done.contains_key(i))
        .collect();
    let zero = [0.0; NSTATE];
    let cx = SweepContext {
        params,
        table,
        table_source,
        spec,
        settings,
        regime,
    };
    let ran = AtomicUsize::new(0);
    if spec.continuation {
        let order = spec.shard_indices();
        let mut state = zero;
        let mut last_done_state: Option<State> = None;
        for &i in &order {
            if let Some(s) = done.get(&i) {
                last_done_state = *s;
                continue;
            }
            if cancel.is_requested() {
                break;
            }
            if let Some(s) = last_done_state.take() {
                state = s;
            }
            let p = run_value(&cx, i, values[i], &state);
            // After a failure the next value restarts from rest.
            state = p.final_state.unwrap_or(zero);
            on_point(p);
            ran.fetch_add(1, Ordering::Relaxed);
        }
    } else {
        todo.par_iter().with_max_len(1).for_each(|&i| {
            if cancel.is_requested() {
                return;
            }
            on_point(run_value(&cx, i, values[i], &zero));
            ran.fetch_add(1, Ordering::Relaxed);
        });
    }
    Ok(ran.into_inner())
}
