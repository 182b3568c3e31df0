//! Parameter sweeps: the values, shards, resume and the parallel ([`crate::lane_pool`]) or
//! continuation runs.
//!
//! - Values: `steps` values from `from` to `to` inclusive, v_i = from + i·(to − from)/(steps − 1).
//! - Shard `I/N` (0 ≤ I < N): the values with i ≡ I (mod N), so N machines split one sweep and
//!   `facegear merge` joins them; the union of the N shards is the whole sweep.
//! - Resume: values whose index is in `done` are skipped.
//! - Independent runs (default) start from q = v = 0 and run in parallel; `continuation`
//!   starts each value from the previous value's final state (of the same shard), in order,
//!   sequentially.
//! - Starts (`starts` = K ≥ 2, independent runs only): each value is run from K initial states
//!   (zero, the slow up- and down-sweep states, random states; [`crate::attractors`]) and each
//!   distinct attractor is handed over with its basin share. The up and down chains are computed
//!   on the whole grid, so shards and resumed runs give the same starts as one run.
//! - Every P-n label is backed by its periodic orbit: shot from the run's last Poincaré point,
//!   with its Floquet multipliers; a label whose orbit is not found, not stable or elsewhere is
//!   `unconverged` ([`crate::floquet_check`]).
//! - Each finished attractor is handed to a callback at once (the CLI writes it immediately); a
//!   value whose run fails (non-finite state) is handed over as failed and the sweep goes on.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

use crate::attractors::{group_attractors, random_start, start_kind, StartKind};
use crate::cancel::Cancel;
use crate::classify::Motion;
use crate::cycle_stresses::{CycleStresses, DynamicStressMax};
use crate::error::{DynamicsError, Result};
use crate::floquet_check::{checked_regime, FloquetCheck};
use crate::model::{Model, State, NSTATE};
use crate::model_param::ModelParam;
use crate::params::DynamicsParams;
use crate::regime::{run_regime, with_enough_steps, Regime, RegimeRun, RegimeSettings};
use crate::simulation::{simulate, IntegratorSettings, LyapunovEstimate, RunLabel, RunStatistics};
use table::StiffnessTable;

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
    pub param: ModelParam,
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
    /// K: initial states per value (1: from rest, or the continuation state).
    #[serde(default = "one_start")]
    pub starts: usize,
}

fn one_start() -> usize {
    1
}

impl SweepSpec {
    /// All values of the sweep (before sharding).
    ///
    /// # Errors
    /// [`DynamicsError::Setting`] if `steps` is 0 or an end is not finite.
    pub fn values(&self) -> Result<Vec<f64>> {
        if self.steps == 0 {
            return Err(DynamicsError::Setting {
                name: "steps",
                value: "0".into(),
                valid: "an integer ≥ 1".into(),
            });
        }
        for (name, v) in [("from", self.from), ("to", self.to)] {
            if !v.is_finite() {
                return Err(DynamicsError::Setting {
                    name,
                    value: v.to_string(),
                    valid: "a finite number (the parameter's range is checked by the sweep)".into(),
                });
            }
        }
        if self.starts == 0 || (self.starts > 1 && self.continuation) {
            return Err(DynamicsError::Setting {
                name: "starts",
                value: self.starts.to_string(),
                valid: if self.starts == 0 {
                    "an integer ≥ 1".into()
                } else {
                    "1 with continuation (the starts include the up- and down-sweep states)".into()
                },
            });
        }
        // The grid itself is a map axis's (the same values, bit for bit).
        crate::regime_map::MapAxis {
            from: self.from,
            to: self.to,
            steps: self.steps,
        }
        .values("steps")
    }

    /// The indices of the values this shard runs, in sweep order.
    pub fn shard_indices(&self) -> Vec<usize> {
        let (i0, n) = self.shard.map_or((0, 1), |s| (s.index, s.count));
        (i0..self.steps).step_by(n).collect()
    }
}

/// The result of one attractor of one value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The value's index in the whole sweep.
    pub index: usize,
    /// The parameter value.
    pub value: f64,
    /// The attractor's number at this value (0-based, in the order of the starts).
    pub attractor: usize,
    /// The number of distinct attractors found at this value.
    pub attractors: usize,
    /// The share of the starts that reached this attractor.
    pub basin_share: f64,
    /// The starts that reached it.
    pub found_from: Vec<StartKind>,
    /// The Floquet check of a P-n label (None for other labels and failed runs).
    pub floquet: Option<FloquetCheck>,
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
    /// The largest dynamic root stresses and contact pressure over the recorded window, where
    /// the table carries the stress columns ([`crate::cycle_stresses`]); None otherwise and for
    /// a failed run.
    pub dynamic_stress: Option<DynamicStressMax>,
}

/// What every value of a sweep shares.
struct SweepContext<'a> {
    params: &'a DynamicsParams,
    table: &'a StiffnessTable,
    table_source: &'a str,
    spec: &'a SweepSpec,
    settings: &'a IntegratorSettings,
    regime: &'a RegimeSettings,
    /// The table's stresses over the mesh cycle, if it has the columns.
    stresses: Option<&'a CycleStresses>,
}

fn failed_point(index: usize, value: f64, found_from: Vec<StartKind>, error: String) -> SweepPoint {
    SweepPoint {
        index,
        value,
        attractor: 0,
        attractors: 1,
        basin_share: 1.0,
        found_from,
        floquet: None,
        motion: Motion::Failed,
        lyapunov: None,
        statistics: None,
        poincare_lambda_m: Vec::new(),
        final_state: None,
        error: Some(error),
        regime: None,
        dynamic_stress: None,
    }
}

/// Runs one value from the given starts (and, for K > starts given, the random ones), groups the
/// outcomes into attractors and checks each P-n label by shooting. The starts run one after the
/// other on the calling thread: the parallel sweeps run the values on the lane pool's item
/// threads ([`crate::lane_pool`]), whose plain RK4 runs share the SIMD lanes.
fn run_value(
    cx: &SweepContext<'_>,
    index: usize,
    value: f64,
    given: &[(StartKind, State)],
) -> Vec<SweepPoint> {
    let kinds_given: Vec<StartKind> = given.iter().map(|g| g.0).collect();
    let model = match cx
        .spec
        .param
        .apply(cx.params, value, "sweep")
        .and_then(|p| Model::new(&p, cx.table, cx.table_source))
    {
        Ok(m) => m,
        Err(e) => return vec![failed_point(index, value, kinds_given, e.to_string())],
    };
    let label = RunLabel {
        name: cx.spec.param.name().into(),
        value,
    };
    // A table with stress columns needs the recorded window's mesh force (the time series).
    let settings = IntegratorSettings {
        record_timeseries: cx.settings.record_timeseries || cx.stresses.is_some(),
        ..cx.settings.clone()
    };
    let run_one = |x: &State| -> std::result::Result<RegimeRun, String> {
        run_regime(&model, &settings, cx.regime, x, &label).map_err(|e| e.to_string())
    };
    let mut outcomes: Vec<std::result::Result<RegimeRun, String>> =
        given.iter().map(|(_, x)| run_one(x)).collect();
    let mut kinds = kinds_given;
    let k_total = cx.spec.starts.max(given.len());
    if k_total > given.len() {
        // S = 2 max A over the given starts' runs; x_c: the first run's final Poincaré state.
        let amplitude = outcomes
            .iter()
            .filter_map(|r| r.as_ref().ok())
            .map(|r| r.regime.orbit_amplitude_m)
            .fold(0.0, f64::max);
        let scale = 2.0 * amplitude.max(model.params.half_backlash_m);
        let center = outcomes
            .first()
            .and_then(|r| r.as_ref().ok())
            .and_then(|r| r.output.poincare.states.last().copied())
            .unwrap_or([0.0; NSTATE]);
        let random: Vec<_> = (given.len()..k_total)
            .map(|k| run_one(&random_start(&model, &center, scale, index, k)))
            .collect();
        outcomes.extend(random);
        kinds.extend((given.len()..k_total).map(start_kind));
    }
    let groups = group_attractors(&model, &outcomes);
    let m = groups.len();
    groups
        .iter()
        .enumerate()
        .map(|(a, g)| {
            let found_from: Vec<StartKind> = g.starts.iter().map(|&k| kinds[k]).collect();
            let basin_share = g.starts.len() as f64 / outcomes.len() as f64;
            let mut p = match &outcomes[g.starts[0]] {
                Err(e) => failed_point(index, value, found_from, e.clone()),
                Ok(r) => {
                    let (regime, floquet) = checked_regime(&model, r);
                    SweepPoint {
                        index,
                        value,
                        attractor: a,
                        attractors: m,
                        basin_share,
                        found_from,
                        floquet,
                        motion: regime.motion,
                        lyapunov: r.output.lyapunov,
                        statistics: Some(r.output.statistics),
                        poincare_lambda_m: r.output.poincare.lambda_m.clone(),
                        final_state: Some(r.output.final_state),
                        error: None,
                        regime: Some(regime),
                        dynamic_stress: dynamic_stress_of(&model, cx.stresses, r),
                    }
                }
            };
            p.attractor = a;
            p.attractors = m;
            p.basin_share = basin_share;
            p
        })
        .collect()
}

/// The largest dynamic stresses of a run's recorded window on a table with stress columns.
pub(crate) fn dynamic_stress_of(
    model: &Model,
    stresses: Option<&CycleStresses>,
    run: &RegimeRun,
) -> Option<DynamicStressMax> {
    let ts = run.output.timeseries.as_ref()?;
    Some(stresses?.dynamic_max(&ts.t_s, &ts.mesh_force_n, model.mesh_frequency_hz))
}

/// The states of a slow sweep over the whole grid in the given order: entry j is the state
/// arriving at `order[j]` (zero for the first), each value run for T = transient periods
/// (at least 1) from the state arriving at it. A failed value passes on x = 0.
fn sweep_chain(cx: &SweepContext<'_>, values: &[f64], order: &[usize]) -> Vec<State> {
    let mut arriving = Vec::with_capacity(order.len());
    let mut x = [0.0; NSTATE];
    for &i in order {
        arriving.push(x);
        let v = values[i];
        let label = RunLabel {
            name: cx.spec.param.name().into(),
            value: v,
        };
        let next = cx
            .spec
            .param
            .apply(cx.params, v, "sweep")
            .and_then(|p| Model::new(&p, cx.table, cx.table_source))
            .and_then(|model| {
                let s = with_enough_steps(&model, cx.settings, &label)?;
                let s = IntegratorSettings {
                    transient_periods: cx.settings.transient_periods.max(1) - 1,
                    record_periods: 1,
                    lyapunov: false,
                    record_timeseries: false,
                    ..s
                };
                Ok(simulate(&model, &s, &x, &label)?.final_state)
            });
        x = next.unwrap_or([0.0; NSTATE]);
    }
    arriving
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
    // Every value inside the parameter's range before any runs (the ends suffice: the range
    // is an interval).
    for v in [spec.from, spec.to] {
        spec.param.apply(params, v, "sweep")?;
    }
    let todo: Vec<usize> = spec
        .shard_indices()
        .into_iter()
        .filter(|i| !done.contains_key(i))
        .collect();
    let zero = [0.0; NSTATE];
    let stresses = CycleStresses::from_table(table, table_source)?;
    let cx = SweepContext {
        params,
        table,
        table_source,
        spec,
        settings,
        regime,
        stresses: stresses.as_ref(),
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
            let kind = if i == order[0] {
                StartKind::Zero
            } else {
                StartKind::Continuation
            };
            let points = run_value(&cx, i, values[i], &[(kind, state)]);
            // After a failure the next value restarts from rest.
            state = points[0].final_state.unwrap_or(zero);
            points.into_iter().for_each(&on_point);
            ran.fetch_add(1, Ordering::Relaxed);
        }
    } else if spec.starts == 1 {
        crate::lane_pool::for_each(&todo, |&i| {
            if cancel.is_requested() {
                return;
            }
            run_value(&cx, i, values[i], &[(StartKind::Zero, zero)])
                .into_iter()
                .for_each(&on_point);
            ran.fetch_add(1, Ordering::Relaxed);
        });
    } else {
        // The slow up- and down-sweeps over the whole grid (every shard computes the same).
        let all: Vec<usize> = (0..values.len()).collect();
        let down_order: Vec<usize> = all.iter().rev().copied().collect();
        let (up, down_rev) = rayon::join(
            || sweep_chain(&cx, &values, &all),
            || {
                if spec.starts >= 3 {
                    sweep_chain(&cx, &values, &down_order)
                } else {
                    Vec::new()
                }
            },
        );
        crate::lane_pool::for_each(&todo, |&i| {
            if cancel.is_requested() {
                return;
            }
            let mut given = vec![(StartKind::Zero, zero), (StartKind::Up, up[i])];
            if spec.starts >= 3 {
                given.push((StartKind::Down, down_rev[values.len() - 1 - i]));
            }
            run_value(&cx, i, values[i], &given)
                .into_iter()
                .for_each(&on_point);
            ran.fetch_add(1, Ordering::Relaxed);
        });
    }
    Ok(ran.into_inner())
}
