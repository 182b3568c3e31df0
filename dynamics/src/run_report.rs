//! The numbers `facegear run` reports of its dynamics stages, assembled in memory from the
//! stages' results: the regimes of each sweep on each table (its intervals of equal motion), the
//! continued branches of each table (how many, the located points, the stable share) and the
//! cells per class of each regime map, beside the one run's [`RunSummary`].
//!
//! The CLI renders these as the report's tables (`index.html`); `tests/end_to_end` checks a run
//! through the same functions. Nothing here reads a file: each stage hands its result over.
//!
//! ```text
//! stable share  = (points of all branches with every |μ| ≤ 1) / (points of all branches)
//!                 (0 when the branches hold no point)
//! cells per class: the cells in index order c = i_y·n_x + i_x, each class counted where it
//!                 first appears
//! ```

use std::collections::BTreeMap;

use serde::Serialize;

use crate::continuation::Branch;
use crate::output::RunSummary;
use crate::regime_intervals::RegimeInterval;
use crate::regime_map::MapCell;

/// The intervals of equal regime of one sweep on one table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRegimes {
    /// The swept parameter's name ([`crate::ModelParam::name`]).
    pub param: String,
    /// The table it ran on, as the run names it (`floated`, `standard`, …).
    pub table: String,
    /// The intervals, in parameter order ([`crate::regime_intervals()`]).
    pub intervals: Vec<RegimeInterval>,
}

/// One located bifurcation point of a continued branch, as the report lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocatedPoint {
    /// Its kind ([`crate::BifurcationKind::name`]: `fold`, `period-doubling`, …).
    pub kind: String,
    /// Where, in the continued parameter's unit.
    pub param_value: f64,
    /// The branch it lies on.
    pub branch: usize,
    /// The branch's period, mesh cycles.
    pub period_mesh_cycles: usize,
    /// max |μ| of the orbit at the point.
    pub max_abs_multiplier: f64,
}

/// What the continuation of one table found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationSummary {
    /// Branches traced (the first one and those switched onto).
    pub branches: usize,
    /// The located points of every branch, branch by branch in their order along it.
    pub points: Vec<LocatedPoint>,
    /// Share of the points of all branches that are stable (module doc), 1.
    pub stable_share: f64,
}

impl ContinuationSummary {
    /// The summary of a continuation's branches.
    pub fn of(branches: &[Branch]) -> Self {
        let all = branches.iter().map(|b| b.points.len()).sum::<usize>();
        let stable = branches
            .iter()
            .flat_map(|b| &b.points)
            .filter(|p| p.stable)
            .count();
        let points = branches
            .iter()
            .flat_map(|b| {
                b.bifurcations.iter().map(move |p| LocatedPoint {
                    kind: p.kind.name().to_string(),
                    param_value: p.param_value,
                    branch: b.id,
                    period_mesh_cycles: b.period_mesh_cycles,
                    max_abs_multiplier: p.point.max_abs_multiplier,
                })
            })
            .collect();
        Self {
            branches: branches.len(),
            points,
            stable_share: stable as f64 / all.max(1) as f64,
        }
    }
}

/// How the continuation of one table ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContinuationOutcome {
    /// It traced its branches.
    Traced(ContinuationSummary),
    /// It failed (the branch was lost before it began, …); the message says why.
    Failed(String),
}

/// The continuation of one table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableContinuation {
    /// The table, as the run names it.
    pub table: String,
    /// What it found.
    pub outcome: ContinuationOutcome,
}

/// A class and how many cells of a map have it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ClassCount {
    /// The class as the map writes it (`P1`, `chaotic`, `failed`, …).
    pub class: String,
    /// Its cells.
    pub cells: usize,
}

/// The cells per class of a map's cells, each class where it first appears in index order
/// (module doc).
pub fn class_counts(cells: &BTreeMap<usize, MapCell>) -> Vec<ClassCount> {
    let mut counts: Vec<ClassCount> = Vec::new();
    for cell in cells.values() {
        let class = cell.motion.to_string();
        match counts.iter_mut().find(|c| c.class == class) {
            Some(c) => c.cells += 1,
            None => counts.push(ClassCount { class, cells: 1 }),
        }
    }
    counts
}

/// The classes of one regime map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapClasses {
    /// The map, as the run names it (`speed × support stiffness`, …).
    pub map: String,
    /// Its cells per class ([`class_counts`]).
    pub classes: Vec<ClassCount>,
}

/// What `facegear run` found in the dynamics, stage by stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// The run at the configured speed on the floated table.
    pub dynamics: RunSummary,
    /// The sweeps, in the order they ran.
    pub sweeps: Vec<SweepRegimes>,
    /// The continuations, one per table (empty when the run leaves them out).
    pub continuations: Vec<TableContinuation>,
    /// The regime maps (empty when the run draws none).
    pub maps: Vec<MapClasses>,
}
