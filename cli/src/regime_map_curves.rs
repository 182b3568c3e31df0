//! The bifurcation curves of `regime-map --curves`: the row continuations and the
//! two-parameter continuation of their points over the map (`dynamics::bifurcation_curves`,
//! `dynamics::trace_row_curves`).

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use dynamics::{MapCell, ModelParam};
use table::StiffnessTable;

use crate::commands::regime_map::MapRecord;
use crate::commands::regime_map_tables::FloatTable;

/// The bifurcation curves of the map's plane: at every y row with a cell labelled P1, the P1
/// orbit shot at the first such cell and continued in x both ways
/// (`dynamics::bifurcation_curves`, the continuation's default settings); on a map of one
/// table, every located row point then seeds the two-parameter continuation of its curve
/// over the map's box (`dynamics::trace_row_curves`; a map over tables has no continuous y,
/// its row points are linked from row to row). A row without a P1 cell, a row whose
/// continuation fails and a seed that does not continue are named on stderr and in the CSV.
///
/// # Errors
/// Fewer than two rows with a P1 cell; a bad plane; the y parameter's range.
pub fn map_curves(
    record: &MapRecord,
    cells: &BTreeMap<usize, MapCell>,
    params: &dynamics::DynamicsParams,
    single: Option<&(PathBuf, StiffnessTable, dynamics::DynamicsParams)>,
    tables: &[FloatTable],
) -> Result<(
    dynamics::BifurcationCurves,
    Option<dynamics::TracedCurves>,
    Vec<f64>,
)> {
    let x_param = ModelParam::from_name(&record.x_param).context("x parameter")?;
    let (xs, ys) = record.grid()?;
    let sources: Vec<String> = tables
        .iter()
        .map(|t| t.path.display().to_string())
        .collect();
    let row_params: Vec<dynamics::DynamicsParams> = match single {
        Some(_) => {
            let y_param = ModelParam::from_name(&record.y_param).context("y parameter")?;
            ys.iter()
                .map(|&y| y_param.apply(params, y, "--y-from/--y-to"))
                .collect::<std::result::Result<_, _>>()?
        }
        None => tables.iter().map(|t| t.params.clone()).collect(),
    };
    let single_source = single.map(|s| s.0.display().to_string());
    let mut without_p1 = Vec::new();
    let mut rows: Vec<dynamics::CurveRowInput<'_>> = Vec::new();
    for (j, &y) in ys.iter().enumerate() {
        let start = (0..xs.len())
            .filter_map(|i| cells.get(&(j * xs.len() + i)))
            .find(|c| c.motion.to_string() == "P1")
            .map(|c| c.x);
        let Some(start_x) = start else {
            without_p1.push(y);
            continue;
        };
        let (table, source) = match (single, &single_source) {
            (Some(s), Some(src)) => (&s.1, src.as_str()),
            _ => (&tables[j].table, sources[j].as_str()),
        };
        rows.push(dynamics::CurveRowInput {
            y,
            params: &row_params[j],
            table,
            source,
            start_x: Some(start_x),
        });
    }
    for y in &without_p1 {
        eprintln!(
            "warning: bifurcation curves: row {} = {y}: no cell labelled P1 to start the continuation from",
            record.y_param
        );
    }
    if rows.len() < 2 {
        bail!(
            "--curves: {} of the map's {} rows have a cell labelled P1 to start from; the curves need two",
            rows.len(),
            ys.len()
        );
    }
    let started = std::time::Instant::now();
    eprintln!(
        "bifurcation curves: continuing the branch in {} at {} rows …",
        record.x_param,
        rows.len()
    );
    let curves = dynamics::bifurcation_curves(
        x_param,
        record.x.from,
        record.x.to,
        Some(1),
        &rows,
        &dynamics::ContinuationSettings::default(),
    )?;
    for r in curves.rows.iter().filter(|r| r.error.is_some()) {
        eprintln!(
            "warning: bifurcation curves: row {} = {}: continuation failed: {}",
            record.y_param,
            r.y,
            r.error.as_deref().unwrap_or_default()
        );
    }
    eprintln!(
        "bifurcation curves: {} located points on {} curves in {:.1} s",
        curves.points.len(),
        curves.curve_count(),
        started.elapsed().as_secs_f64()
    );
    let traced = match (single, &single_source) {
        (Some(s), Some(src)) => {
            let y_param = ModelParam::from_name(&record.y_param).context("y parameter")?;
            let lo_hi = |v: &[f64]| {
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                (lo, hi)
            };
            let plane = dynamics::CurvePlane {
                params,
                table: &s.1,
                source: src,
                x_param,
                y_param,
                x_range: lo_hi(&[record.x.from, record.x.to]),
                y_range: lo_hi(&ys),
            };
            let started = std::time::Instant::now();
            let traced =
                dynamics::trace_row_curves(&plane, &curves, &dynamics::CurveSettings::default())?;
            for f in &traced.failures {
                let p = &curves.points[f.point];
                eprintln!(
                    "warning: bifurcation curves: the {} point at {} = {}, {} = {} did not continue in two parameters: {}",
                    p.kind.name(),
                    record.x_param,
                    p.x,
                    record.y_param,
                    p.y,
                    f.error
                );
            }
            eprintln!(
                "bifurcation curves: {} curves continued in ({}, {}) from the row points ({} points) in {:.1} s",
                traced.curves.len(),
                record.x_param,
                record.y_param,
                traced.curves.iter().map(|c| c.points.len()).sum::<usize>(),
                started.elapsed().as_secs_f64()
            );
            Some(traced)
        }
        _ => None,
    };
    Ok((curves, traced, without_p1))
}
