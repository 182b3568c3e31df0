//! The bifurcation curves of a regime map's plane: the codimension-1 points that
//! one-parameter continuations locate on the map's rows ([`crate::bifurcation_curves()`]) seed
//! two-parameter continuations of the same points ([`crate::continue_curve`]), and the rows'
//! points stay on as markers.
//!
//! ```text
//! for each located row point (rows in order, then x):
//!     if a curve already continued passes through it: mark it as on that curve
//!     else: continue its curve in (x, y) over the map's box; mark every row point of the
//!           same condition and period that lies on the new curve
//! "lies on":  the curve's point at the row's y (corrected, not interpolated) is within
//!             ON_CURVE_FRACTION · box width + the row point's bracket of it in x
//! ```
//!
//! A seed whose continuation fails is kept in [`TracedCurves::failures`] with its error (the
//! row point stays a marker); a curve that is lost on the way says where in its
//! [`CurveEnd`](crate::CurveEnd).

use serde::Serialize;

use crate::bifurcation_curves::BifurcationCurves;
use crate::curve_conditions::CurveCondition;
use crate::curve_continuation::{
    continue_curve, curve_points_at_y, ContinuedCurve, CurvePlane, CurveSeed, CurveSettings,
};
use crate::error::Result;

/// The tolerance of "lies on" (module doc), as a fraction of the box width in x.
pub const ON_CURVE_FRACTION: f64 = 1e-6;

/// A row point whose two-parameter continuation failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedFailure {
    /// The index of the row point in [`BifurcationCurves::points`].
    pub point: usize,
    /// Why.
    pub error: String,
}

/// The continued curves of a plane and how the row points relate to them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TracedCurves {
    /// The continued curves, in the order their seeds were taken.
    pub curves: Vec<ContinuedCurve>,
    /// For each row point (as in [`BifurcationCurves::points`]), the continued curve through
    /// it, if any.
    pub on_curve: Vec<Option<usize>>,
    /// For each curve, the row point it was seeded from.
    pub seeds: Vec<usize>,
    /// The seeds whose continuation failed.
    pub failures: Vec<SeedFailure>,
}

/// Continues the curves of the row points of `rows` over `plane` (module doc).
///
/// # Errors
/// [`crate::DynamicsError::Setting`] for a bad plane or settings; a failed seed or a crossing
/// that does not correct is not an error of the whole (it is recorded).
pub fn trace_row_curves(
    plane: &CurvePlane<'_>,
    rows: &BifurcationCurves,
    settings: &CurveSettings,
) -> Result<TracedCurves> {
    let mut order: Vec<usize> = (0..rows.points.len()).collect();
    order.sort_by(|&a, &b| {
        let (p, q) = (&rows.points[a], &rows.points[b]);
        p.y.total_cmp(&q.y).then(p.x.total_cmp(&q.x))
    });
    let mut out = TracedCurves {
        curves: Vec::new(),
        on_curve: vec![None; rows.points.len()],
        seeds: Vec::new(),
        failures: Vec::new(),
    };
    let width = plane.x_range.1 - plane.x_range.0;
    for &i in &order {
        let p = &rows.points[i];
        let Some(condition) = CurveCondition::of_located(p.kind, p.detail) else {
            continue;
        };
        if out.on_curve[i].is_some() {
            continue;
        }
        let seed = CurveSeed {
            condition,
            period_mesh_cycles: p.period_mesh_cycles,
            state: p.state,
            x: p.x,
            y: p.y,
        };
        let curve = match continue_curve(plane, &seed, settings) {
            Ok(c) => c,
            Err(e @ crate::DynamicsError::Setting { .. }) => return Err(e),
            Err(e) => {
                out.failures.push(SeedFailure {
                    point: i,
                    error: e.to_string(),
                });
                continue;
            }
        };
        let id = out.curves.len();
        out.on_curve[i] = Some(id);
        for (j, q) in rows.points.iter().enumerate() {
            let same = CurveCondition::of_located(q.kind, q.detail) == Some(condition)
                && q.period_mesh_cycles == p.period_mesh_cycles;
            if !same || out.on_curve[j].is_some() {
                continue;
            }
            // Only crossings the chord puts near the point are corrected (cost).
            let near = curve.points.windows(2).any(|w| {
                let (a, b) = (&w[0], &w[1]);
                if (a.y - q.y) * (b.y - q.y) > 0.0 || a.y == b.y {
                    return false;
                }
                let x = a.x + (b.x - a.x) * (q.y - a.y) / (b.y - a.y);
                (x - q.x).abs() <= 0.02 * width
            });
            if !near {
                continue;
            }
            let Ok(crossings) = curve_points_at_y(plane, &curve, q.y, settings) else {
                continue;
            };
            if crossings
                .iter()
                .any(|c| (c.x - q.x).abs() <= ON_CURVE_FRACTION * width + q.bracket_x)
            {
                out.on_curve[j] = Some(id);
            }
        }
        out.seeds.push(i);
        out.curves.push(curve);
    }
    Ok(out)
}

/// The CSV of a plane's curves: units in the header; one row per located row point
/// (`source` = row; `curve` = the continued curve through it, or the row-linking id of
/// [`crate::bifurcation_curves()`] when `traced` is `None`), then one per continued curve
/// point (`source` = continued, with its defining condition's residual `test_residual`); the
/// curves' ends and the failed rows and seeds as comment lines.
pub fn curves_csv(
    rows: &BifurcationCurves,
    traced: Option<&TracedCurves>,
    x_column: &str,
    y_column: &str,
) -> String {
    let how = match traced {
        Some(_) => "each seeding the two-parameter continuation of its curve in (x, y) (dynamics::continue_curve; source = continued)",
        None => "points of one type, test and period linked between consecutive y (no two-parameter continuation: the y axis is a set of tables)",
    };
    let mut s = format!(
        "# facegear bifurcation curves: at each y, the periodic branch continued in {x_column} and its bifurcation points located (dynamics::bifurcation_curves; source = row), {how}\n# units: {x_column} and {y_column} in the units their names state; bracket_x in the unit of {x_column}; test_residual dimensionless (the defining condition: bordered g of Φ ∓ I, or (λ_ext ∓ b)/b)\ncurve,kind,test,period_mesh_cycles,{x_column},{y_column},bracket_x,max_abs_multiplier,test_residual,source\n"
    );
    for (i, p) in rows.points.iter().enumerate() {
        let curve = match traced {
            Some(t) => t.on_curve[i].map(|c| c.to_string()).unwrap_or_default(),
            None => p.curve.to_string(),
        };
        s += &format!(
            "{curve},{},{},{},{},{},{:e},{},,row\n",
            p.kind.name(),
            p.detail,
            p.period_mesh_cycles,
            p.x,
            p.y,
            p.bracket_x,
            p.max_abs_multiplier
        );
    }
    if let Some(t) = traced {
        for (id, c) in t.curves.iter().enumerate() {
            for p in &c.points {
                s += &format!(
                    "{id},{},{},{},{},{},,{},{:e},continued\n",
                    c.condition.kind().name(),
                    c.condition.detail(),
                    c.period_mesh_cycles,
                    p.x,
                    p.y,
                    p.max_abs_multiplier,
                    p.test_residual
                );
            }
        }
        for (id, c) in t.curves.iter().enumerate() {
            let seed = &rows.points[t.seeds[id]];
            s += &format!(
                "# continued curve {id} ({}, P{}): seeded at {x_column} = {}, {y_column} = {}; {} points; ends: {:?} / {:?}\n",
                c.condition.kind().name(),
                c.period_mesh_cycles,
                seed.x,
                seed.y,
                c.points.len(),
                c.start,
                c.finish
            );
        }
        for f in &t.failures {
            let p = &rows.points[f.point];
            s += &format!(
                "# the {} point at {x_column} = {}, {y_column} = {} did not continue: {}\n",
                p.kind.name(),
                p.x,
                p.y,
                f.error.replace('\n', " ")
            );
        }
    }
    for r in rows.rows.iter().filter(|r| r.error.is_some()) {
        s += &format!(
            "# row {y_column} = {}: continuation failed: {}\n",
            r.y,
            r.error.as_deref().unwrap_or_default().replace('\n', " ")
        );
    }
    s
}
