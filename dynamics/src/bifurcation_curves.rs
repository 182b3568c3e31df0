//! Bifurcation curves over a two-parameter plane (x, y): at every y of a set, the periodic
//! branch is continued in x ([`continue_branches`]) and its bifurcation points are located; the
//! located points of one type are then linked from row to row into curves.
//!
//! ```text
//! row j:    y_j fixed,  branch(es) of Pⁿ(u; x, y_j) − u = 0 continued over x ∈ [x_from, x_to]
//!           → points (x_i, y_j) where a test function of [`crate::continuation_events`]
//!             vanishes: fold (t_s = 0), period doubling (μ = −1), Neimark–Sacker (|μ| = 1,
//!             complex pair), grazing (λ_min or λ_max = ±b)
//! linking:  a point of row j and one of row j+1 join one curve when they have the same type,
//!           test function and period, and are nearest each other in x among such pairs
//!           (greedy, closest first) with |Δx| ≤ link_fraction · |x_to − x_from|
//! ```
//!
//! Every point is a located codimension-1 point of its row (to the continuation's location
//! tolerance, `bracket` in x). The linking is what a map over a set of tables (y: the tables'
//! float offsets, not a continuous parameter) draws, straight segments between rows; on a
//! plane of two model parameters the located points instead seed the two-parameter
//! continuation of their curves ([`crate::curve_tracing`], [`crate::continue_curve`]), which
//! follows a curve between and beyond the rows, through its turns in y. A row whose
//! continuation fails (no orbit at x_from, the branch lost) keeps its error and joins no curve.
//!
//! Reference: Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer
//! 2004, ch. 8 (two-parameter bifurcation diagrams) and §10.3 (continuation of codim-1 points).

use rayon::prelude::*;
use serde::Serialize;

use crate::continuation::{continue_branches, ContinuationSettings, ContinuationSpec};
use crate::continuation_events::BifurcationKind;
use crate::error::{DynamicsError, Result};
use crate::model::State;
use crate::model_param::ModelParam;
use crate::params::DynamicsParams;
use table::StiffnessTable;

/// One row of the plane: the y value, the model's parameters there and the table it runs on.
#[derive(Debug, Clone, Copy)]
pub struct CurveRowInput<'a> {
    /// The y value (in the y parameter's unit, or the table's float offset, m).
    pub y: f64,
    /// The parameters with y applied.
    pub params: &'a DynamicsParams,
    /// The stiffness table of the row.
    pub table: &'a StiffnessTable,
    /// The table's name, for errors.
    pub source: &'a str,
    /// Where the row's orbit is shot: `None` at x_from (continued to x_to); `Some(x*)` inside
    /// the interval (e.g. a cell the map labels P1), continued from x* down to x_from and up to
    /// x_to.
    pub start_x: Option<f64>,
}

/// A located bifurcation point of one row, on a curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvePoint {
    /// The curve it belongs to (0, 1, …; curves are numbered by their first row, then x).
    pub curve: usize,
    /// The type.
    pub kind: BifurcationKind,
    /// The test function that vanished.
    pub detail: &'static str,
    /// The period (mesh cycles) of the branch it lies on.
    pub period_mesh_cycles: usize,
    /// x at the point.
    pub x: f64,
    /// y of its row.
    pub y: f64,
    /// The final bracket in x of its location.
    pub bracket_x: f64,
    /// max |μ| of the branch point returned there.
    pub max_abs_multiplier: f64,
    /// The orbit's Poincaré point there (12 states), m and m/s: the seed of its two-parameter
    /// continuation ([`crate::curve_tracing`]).
    #[serde(skip)]
    pub state: State,
}

/// What one row gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveRow {
    /// y of the row.
    pub y: f64,
    /// Branch points continued (all branches of the row).
    pub branch_points: usize,
    /// Why the row has no points, if its continuation failed.
    pub error: Option<String>,
}

/// The curves of a plane: every located point with its curve id, and the rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BifurcationCurves {
    /// The x parameter.
    pub x_param: ModelParam,
    /// The located points, by curve then row.
    pub points: Vec<CurvePoint>,
    /// One entry per row, in row order.
    pub rows: Vec<CurveRow>,
}

impl BifurcationCurves {
    /// Number of curves.
    pub fn curve_count(&self) -> usize {
        self.points.iter().map(|p| p.curve + 1).max().unwrap_or(0)
    }
}

/// The largest |Δx| between linked points of consecutive rows, as a fraction of the x range.
pub const LINK_FRACTION: f64 = 0.1;

/// Continues the branch in `x_param` over [x_from, x_to] at every row (rows in parallel; the
/// orbit of `period` mesh cycles shot at the row's start, x_from unless it says otherwise, the
/// period read from the motion when `None`) and
/// links the located points into curves (module doc). `settings` are those of
/// [`continue_branches`] (`max_branches` > 1 also traces the 2n-branches born at period
/// doublings, whose points carry their period).
///
/// # Errors
/// [`DynamicsError::Setting`] for fewer than two rows, rows out of order or an empty x
/// interval. A row whose continuation fails is reported in its [`CurveRow::error`], not as an
/// error of the whole.
pub fn bifurcation_curves(
    x_param: ModelParam,
    x_from: f64,
    x_to: f64,
    period: Option<usize>,
    rows: &[CurveRowInput<'_>],
    settings: &ContinuationSettings,
) -> Result<BifurcationCurves> {
    let bad = |name: &'static str, value: String, valid: &str| DynamicsError::Setting {
        name,
        value,
        valid: valid.into(),
    };
    if rows.len() < 2 {
        return Err(bad(
            "bifurcation curve rows",
            rows.len().to_string(),
            "at least two y values",
        ));
    }
    if !rows.windows(2).all(|w| w[0].y < w[1].y) {
        let ys: Vec<String> = rows.iter().map(|r| r.y.to_string()).collect();
        return Err(bad(
            "bifurcation curve rows",
            ys.join(", "),
            "strictly increasing y values",
        ));
    }
    if !(x_from.is_finite() && x_to.is_finite() && x_from != x_to) {
        return Err(bad(
            "bifurcation curve x interval",
            format!("[{x_from}, {x_to}]"),
            "two different finite values",
        ));
    }
    type RowPoints = Vec<(BifurcationKind, &'static str, usize, f64, f64, f64, State)>;
    let solve_row = |r: &CurveRowInput<'_>| -> Result<(usize, RowPoints)> {
        let legs: Vec<(f64, f64)> = match r.start_x {
            None => vec![(x_from, x_to)],
            Some(x) if x == x_from || x == x_to => {
                vec![(x, if x == x_from { x_to } else { x_from })]
            }
            Some(x) => vec![(x, x_from), (x, x_to)],
        };
        let mut pts: RowPoints = Vec::new();
        let mut n = 0;
        for (from, to) in legs {
            let spec = ContinuationSpec {
                param: x_param,
                from,
                to,
                period,
            };
            let branches = continue_branches(r.params, r.table, r.source, &spec, settings)?;
            n += branches.iter().map(|b| b.points.len()).sum::<usize>();
            pts.extend(branches.iter().flat_map(|b| {
                b.bifurcations.iter().map(move |e| {
                    (
                        e.kind,
                        e.detail,
                        b.period_mesh_cycles,
                        e.param_value,
                        e.bracket,
                        e.point.max_abs_multiplier,
                        e.point.state,
                    )
                })
            }));
        }
        pts.sort_by(|a, b| a.3.total_cmp(&b.3));
        Ok((n, pts))
    };
    let solved: Vec<(CurveRow, RowPoints)> = rows
        .par_iter()
        .map(|r| match solve_row(r) {
            Ok((n, pts)) => (
                CurveRow {
                    y: r.y,
                    branch_points: n,
                    error: None,
                },
                pts,
            ),
            Err(e) => (
                CurveRow {
                    y: r.y,
                    branch_points: 0,
                    error: Some(e.to_string()),
                },
                Vec::new(),
            ),
        })
        .collect();
    let link = LINK_FRACTION * (x_to - x_from).abs();
    // curve id of every point of the previous row
    let mut prev: Vec<usize> = Vec::new();
    let mut next_curve = 0;
    let mut points: Vec<CurvePoint> = Vec::new();
    for (j, (row, pts)) in solved.iter().enumerate() {
        let mut ids: Vec<Option<usize>> = vec![None; pts.len()];
        if j > 0 {
            let before = &solved[j - 1].1;
            let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
            for (a, pa) in before.iter().enumerate() {
                for (b, pb) in pts.iter().enumerate() {
                    let same = pa.0 == pb.0 && pa.1 == pb.1 && pa.2 == pb.2;
                    let dx = (pa.3 - pb.3).abs();
                    if same && dx <= link {
                        pairs.push((dx, a, b));
                    }
                }
            }
            pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
            let mut used_a = vec![false; before.len()];
            for (_, a, b) in pairs {
                if !used_a[a] && ids[b].is_none() {
                    used_a[a] = true;
                    ids[b] = Some(prev[a]);
                }
            }
        }
        let ids: Vec<usize> = ids
            .into_iter()
            .map(|id| {
                id.unwrap_or_else(|| {
                    next_curve += 1;
                    next_curve - 1
                })
            })
            .collect();
        for (p, &curve) in pts.iter().zip(&ids) {
            points.push(CurvePoint {
                curve,
                kind: p.0,
                detail: p.1,
                period_mesh_cycles: p.2,
                x: p.3,
                y: row.y,
                bracket_x: p.4,
                max_abs_multiplier: p.5,
                state: p.6,
            });
        }
        prev = ids;
    }
    points.sort_by(|a, b| a.curve.cmp(&b.curve).then(a.y.total_cmp(&b.y)));
    Ok(BifurcationCurves {
        x_param,
        points,
        rows: solved.into_iter().map(|(r, _)| r).collect(),
    })
}
