//! Two-parameter regime maps: a grid of labelled runs over (x, y), in parallel (each cell on an
//! item thread of [`crate::lane_pool`], its plain RK4 runs in SIMD lanes), each cell from rest,
//! each label backed by its numbers ([`crate::regime::run_regime`]).
//!
//! - Axes: `steps` values from `from` to `to` inclusive, v_i = from + i·(to − from)/(steps − 1)
//!   (as [`crate::bifurcation::SweepSpec`]); the y axis is a model parameter or a list of
//!   stiffness tables (each table one y value, e.g. its float offset).
//! - Cell c = i_y·n_x + i_x. Shard `I/N` runs the cells with c ≡ I (mod N), so the shards of a
//!   map interleave over both axes and take about equal time; their union is the map.
//! - Resume: cells whose index is in `done` are skipped.
//! - Every cell starts from q = v = 0: a map shows the attractor reached from rest at every
//!   (x, y). Coexisting attractors are the business of `bifurcation --starts`.
//! - A P-n label is checked as in the sweeps ([`crate::floquet_check::checked_regime`]): it
//!   stands only with its shot, Floquet-stable orbit, whose max |μ| the cell carries. It is
//!   backed by those multipliers and not by λ₁: the cells are run with
//!   [`LabelEvidence::NonPeriodic`], so a P-n cell has no λ₁ (and costs no tangent
//!   integration), a chaotic, quasi-periodic, unresolved or unconverged-at-the-limit cell has
//!   its λ₁. The labels are the same as with λ₁ everywhere ([`crate::regime::run_regime_with`]).

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::bifurcation::dynamic_stress_of;
use crate::bifurcation::Shard;
use crate::cancel::Cancel;
use crate::classify::Motion;
use crate::cycle_stresses::{CycleStresses, DynamicStressMax};
use crate::error::{DynamicsError, Result};
use crate::floquet_check::checked_regime;
use crate::model::{Model, NSTATE};
use crate::model_param::ModelParam;
use crate::params::DynamicsParams;
use crate::regime::{run_regime_with, LabelEvidence, RegimeSettings};
use crate::simulation::{IntegratorSettings, RunLabel};
use table::StiffnessTable;

/// One axis of a map: `steps` values from `from` to `to`, both included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapAxis {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    pub steps: usize,
}

impl MapAxis {
    /// The axis values.
    ///
    /// # Errors
    /// [`DynamicsError::Setting`] if `steps` is 0 or an end is not finite (`name` names the
    /// axis in the message).
    pub fn values(&self, name: &'static str) -> Result<Vec<f64>> {
        if self.steps == 0 {
            return Err(DynamicsError::Setting {
                name,
                value: "0 steps".into(),
                valid: "an integer ≥ 1".into(),
            });
        }
        for v in [self.from, self.to] {
            if !v.is_finite() {
                return Err(DynamicsError::Setting {
                    name,
                    value: v.to_string(),
                    valid: "finite ends".into(),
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
}

/// One table of a float axis: its y value (e.g. its float offset), the table, its source, and the
/// face-gear radius R_g the model takes from it (its load centre), m.
#[derive(Debug, Clone, Copy)]
pub struct MapTable<'a> {
    /// The y value.
    pub y: f64,
    /// The table.
    pub table: &'a StiffnessTable,
    /// Where it was read from (for errors).
    pub source: &'a str,
    /// R_g on this table, m.
    pub gear_mean_contact_radius_m: f64,
}

/// The y axis: a model parameter, or one stiffness table per y value.
#[derive(Debug, Clone, Copy)]
pub enum MapY<'a> {
    /// A parameter over an axis; every cell runs on `table`.
    Param {
        /// The parameter.
        param: ModelParam,
        /// Its values.
        axis: MapAxis,
        /// The table of every cell.
        table: (&'a StiffnessTable, &'a str),
    },
    /// One table per y value.
    Tables(&'a [MapTable<'a>]),
}

/// A regime map to run.
#[derive(Debug, Clone, Copy)]
pub struct MapSpec<'a> {
    /// The x parameter.
    pub x_param: ModelParam,
    /// Its values.
    pub x: MapAxis,
    /// The y axis.
    pub y: MapY<'a>,
    /// Run only this shard of the cells.
    pub shard: Option<Shard>,
}

impl MapSpec<'_> {
    /// (x values, y values).
    ///
    /// # Errors
    /// As [`MapAxis::values`]; an empty table list.
    pub fn grid(&self) -> Result<(Vec<f64>, Vec<f64>)> {
        let xs = self.x.values("x axis")?;
        let ys = match self.y {
            MapY::Param { axis, .. } => axis.values("y axis")?,
            MapY::Tables([]) => {
                return Err(DynamicsError::Setting {
                    name: "tables",
                    value: "none".into(),
                    valid: "at least one table".into(),
                })
            }
            MapY::Tables(t) => t.iter().map(|e| e.y).collect(),
        };
        Ok((xs, ys))
    }

    /// The cell indices this shard runs, in order.
    ///
    /// # Errors
    /// As [`MapSpec::grid`].
    pub fn shard_cells(&self) -> Result<Vec<usize>> {
        let (xs, ys) = self.grid()?;
        let (i0, n) = self.shard.map_or((0, 1), |s| (s.index, s.count));
        Ok((i0..xs.len() * ys.len()).step_by(n).collect())
    }
}

/// The result of one cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapCell {
    /// c = i_y·n_x + i_x.
    pub index: usize,
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// The label (or `Failed`).
    pub motion: Motion,
    /// λ₁, 1/s, where computed: the labels that rest on it (not a P-n: see the module doc).
    pub lyapunov_per_s: Option<f64>,
    /// Share of time with the teeth apart.
    pub contact_loss_fraction: Option<f64>,
    /// Largest mesh force over the static one.
    pub dynamic_factor: Option<f64>,
    /// RMS of λ, m.
    pub lambda_rms_m: Option<f64>,
    /// Whether the label survived the accuracy check.
    pub accuracy_passed: Option<bool>,
    /// max |μ| of a P-n cell's shot orbit (its Floquet multipliers), where computed.
    pub max_abs_multiplier: Option<f64>,
    /// The error of a failed run.
    pub error: Option<String>,
    /// The largest dynamic root stresses and contact pressure over the recorded window, where
    /// the cell's table has the stress columns ([`crate::cycle_stresses`]).
    #[serde(default)]
    pub dynamic_stress: Option<DynamicStressMax>,
}

/// Runs the cells of a map (or its shard) not in `done`, in parallel, handing each to `on_cell`
/// as soon as it is finished (from worker threads). Returns the number of cells run.
///
/// # Errors
/// Invalid axes or settings, or a table that does not validate (before anything runs). A cell
/// whose run fails is not an error: it is handed over with [`Motion::Failed`].
pub fn run_map<F>(
    params: &DynamicsParams,
    spec: &MapSpec<'_>,
    settings: &IntegratorSettings,
    regime: &RegimeSettings,
    done: &BTreeSet<usize>,
    on_cell: F,
) -> Result<usize>
where
    F: Fn(MapCell) + Sync,
{
    let never = Cancel::new();
    run_map_cancellable(params, spec, settings, regime, done, &never, on_cell)
}

/// [`run_map`] that stops early when `cancel` is requested: polled before each cell, so the
/// cells already running finish (and reach `on_cell`) and no new one starts. Returns the
/// number of cells run.
///
/// # Errors
/// As [`run_map`].
pub fn run_map_cancellable<F>(
    params: &DynamicsParams,
    spec: &MapSpec<'_>,
    settings: &IntegratorSettings,
    regime: &RegimeSettings,
    done: &BTreeSet<usize>,
    cancel: &Cancel,
    on_cell: F,
) -> Result<usize>
where
    F: Fn(MapCell) + Sync,
{
    settings.validate()?;
    let (xs, ys) = spec.grid()?;
    match spec.y {
        MapY::Param { table, .. } => table.0.validate(table.1)?,
        MapY::Tables(t) => {
            for e in t {
                e.table.validate(e.source)?;
            }
        }
    }
    // The stresses over the mesh cycle of each y row's table (one table for a parameter axis).
    let stresses: Vec<Option<CycleStresses>> = match spec.y {
        MapY::Param { table, .. } => vec![CycleStresses::from_table(table.0, table.1)?],
        MapY::Tables(t) => t
            .iter()
            .map(|e| CycleStresses::from_table(e.table, e.source))
            .collect::<Result<_>>()?,
    };
    let todo: Vec<usize> = spec
        .shard_cells()?
        .into_iter()
        .filter(|c| !done.contains(c))
        .collect();
    let zero = [0.0; NSTATE];
    let ran = std::sync::atomic::AtomicUsize::new(0);
    // Each cell on an item thread of the lane pool: its plain RK4 runs share SIMD lanes.
    crate::lane_pool::for_each(&todo, |&c| {
        if cancel.is_requested() {
            return;
        }
        ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let (ix, iy) = (c % xs.len(), c / xs.len());
        let (x, y) = (xs[ix], ys[iy]);
        let run = (|| {
            let p = spec.x_param.apply(params, x, "regime-map x axis")?;
            let (p, table, source) = match spec.y {
                MapY::Param { param, table, .. } => {
                    (param.apply(&p, y, "regime-map y axis")?, table.0, table.1)
                }
                MapY::Tables(t) => (
                    DynamicsParams {
                        gear_mean_contact_radius_m: t[iy].gear_mean_contact_radius_m,
                        ..p
                    },
                    t[iy].table,
                    t[iy].source,
                ),
            };
            let model = Model::new(&p, table, source)?;
            let label = RunLabel {
                name: format!("{} × y", spec.x_param.name()),
                value: x,
            };
            let cycle = match spec.y {
                MapY::Param { .. } => stresses[0].as_ref(),
                MapY::Tables(_) => stresses[iy].as_ref(),
            };
            // A table with stress columns needs the recorded window's mesh force.
            let settings = IntegratorSettings {
                record_timeseries: settings.record_timeseries || cycle.is_some(),
                ..settings.clone()
            };
            // A P-n cell is backed by its multipliers (below), not by λ₁.
            let run = run_regime_with(
                &model,
                &settings,
                regime,
                &zero,
                &label,
                LabelEvidence::NonPeriodic,
            )?;
            let dynamic_stress = dynamic_stress_of(&model, cycle, &run);
            // The label check of the sweeps: a P-n stands only with its shot, stable orbit.
            let (checked, floquet) = checked_regime(&model, &run);
            Ok::<_, DynamicsError>((run, checked, floquet, dynamic_stress))
        })();
        on_cell(match run {
            Ok((r, checked, floquet, dynamic_stress)) => MapCell {
                index: c,
                x,
                y,
                motion: checked.motion,
                lyapunov_per_s: r.output.lyapunov.map(|l| l.per_s),
                contact_loss_fraction: Some(r.output.statistics.contact_loss_fraction),
                dynamic_factor: r.output.statistics.dynamic_factor,
                lambda_rms_m: Some(r.output.statistics.lambda_rms_m),
                accuracy_passed: Some(r.regime.accuracy.passed),
                max_abs_multiplier: floquet.and_then(|f| f.max_abs_multiplier),
                error: None,
                dynamic_stress,
            },
            Err(e) => MapCell {
                index: c,
                x,
                y,
                motion: Motion::Failed,
                lyapunov_per_s: None,
                contact_loss_fraction: None,
                dynamic_factor: None,
                lambda_rms_m: None,
                accuracy_passed: None,
                max_abs_multiplier: None,
                error: Some(e.to_string()),
                dynamic_stress: None,
            },
        });
    });
    Ok(ran.into_inner())
}
