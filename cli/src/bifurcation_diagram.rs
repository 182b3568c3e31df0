//! The bifurcation diagram of a sweep folder: λ at the Poincaré points over the parameter, one
//! colour per attractor, the regimes shaded (`+` joins the motions of coexisting attractors).

use std::path::Path;

use anyhow::Result;
use dynamics::{ModelParam, Motion};

use crate::commands::bifurcation::SweepData;
use crate::plot::{Band, Figure, Mark, Series};

fn motion_color(m: &str) -> usize {
    if m.contains('+') {
        // Coexisting attractors.
        return 6;
    }
    match m.parse::<Motion>() {
        Ok(Motion::Periodic(1)) => 2,
        Ok(Motion::Periodic(2)) => 0,
        Ok(Motion::Periodic(_)) => 4,
        Ok(Motion::QuasiPeriodic) => 1,
        Ok(Motion::Chaotic) => 3,
        Ok(Motion::Unresolved) => 7,
        _ => 5,
    }
}

/// The swept parameter in words for a title: its axis label without the unit.
fn param_words(param: ModelParam) -> &'static str {
    let label = param.label();
    label.split(" (").next().unwrap_or(label)
}

/// A stiffness table in words for a title: its file name, its method and its float, from the
/// table's typed metadata (`k_mesh_float0.1mm.csv, FE, float 0.1 mm`): its method (left out
/// for a user's table that states none) and its float in mm (left out when the table has none).
pub fn table_subject(path: &Path, table: &table::StiffnessTable) -> String {
    use table::TableMethod;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    let method = match table.meta.method {
        TableMethod::Fe => Some("FE".to_string()),
        TableMethod::User => None,
        m => Some(m.name().to_string()),
    };
    let float_mm = table
        .meta
        .float_offset_m
        .map(|f| format!("float {} mm", f * 1e3));
    let mut parts = vec![name];
    parts.extend(method);
    parts.extend(float_mm);
    parts.join(", ")
}

/// Palette of the attractors' points: attractor 0 grey, then one colour each.
const ATTRACTOR_COLORS: [usize; 6] = [7, 0, 3, 2, 1, 4];

/// Draws `bifurcation.png`/`.svg`: λ at the Poincaré points over the parameter, one colour (and
/// a larger dot) per attractor number, regimes as shaded bands labelled with the motion (`+`
/// joins coexisting attractors; labels on bands wider than 2 % of the axis).
///
/// The title names the sweep's table with its method and float (`table`, from
/// [`table_subject`]), so the four diagrams of a `run` (speed and support, floated and
/// standard) say which is which.
pub fn plot_diagram(
    dir: &Path,
    data: &SweepData,
    param: ModelParam,
    table: Option<&str>,
) -> Result<()> {
    let regimes = dynamics::value_regimes(&data.regimes);
    if regimes.is_empty() {
        return Ok(());
    }
    let lo = regimes[0].0;
    let hi = regimes[regimes.len() - 1].0;
    let span = (hi - lo).abs().max(f64::MIN_POSITIVE);
    let title = match table {
        Some(t) => format!("Bifurcation diagram over the {}: {t}", param_words(param)),
        None => format!(
            "Bifurcation diagram over the {}: λ at t = k·T_m",
            param_words(param)
        ),
    };
    let mut fig = Figure::new(&title, param.label(), "λ at the Poincaré points (µm)");
    let mut i = 0;
    while i < regimes.len() {
        let mut j = i;
        while j + 1 < regimes.len() && regimes[j + 1].1 == regimes[i].1 {
            j += 1;
        }
        let left = if i == 0 {
            lo
        } else {
            0.5 * (regimes[i - 1].0 + regimes[i].0)
        };
        let right = if j + 1 == regimes.len() {
            hi
        } else {
            0.5 * (regimes[j].0 + regimes[j + 1].0)
        };
        let label = if (right - left) / span >= 0.02 {
            regimes[i].1.clone()
        } else {
            String::new()
        };
        fig = fig.band(Band {
            x_from: left,
            x_to: right,
            label,
            color: motion_color(&regimes[i].1),
        });
        i = j + 1;
    }
    let most = data.bifurcation.iter().map(|b| b.1).max().unwrap_or(0);
    // A sparse sweep's dots are drawn larger, so a 10-value sweep is not a few specks.
    let dot_px = sparse_dot_px(data.bifurcation.iter().map(|b| b.0));
    for a in 0..=most {
        let points: Vec<(f64, f64)> = data
            .bifurcation
            .iter()
            .filter(|b| b.1 == a)
            .map(|(p, _, l)| (*p, l * 1e6))
            .collect();
        if points.is_empty() {
            continue;
        }
        fig = fig.series(Series {
            label: (most > 0).then(|| format!("attractor {a}")),
            points,
            mark: Mark::Dots(if a == 0 { dot_px } else { dot_px + 1 }),
            color: ATTRACTOR_COLORS[a % ATTRACTOR_COLORS.len()],
        });
    }
    if lo < hi {
        fig = fig.x_range(lo, hi);
    }
    fig.save(&dir.join("bifurcation"))?;
    plot_dynamic_stress(dir, data, param, table, (lo, hi))
}

/// The file stem of the dynamic-stress diagram.
pub const DYNAMIC_STRESS_STEM: &str = "dynamic_stress";

/// Draws `dynamic_stress.png`/`.svg` when the sweep's rows carry dynamic stresses (a table with
/// the FE stress columns): the largest dynamic root stress of the pinion and of the gear and the
/// largest dynamic contact pressure of each attractor over the parameter, MPa. A sweep on a
/// table without the columns draws nothing.
fn plot_dynamic_stress(
    dir: &Path,
    data: &SweepData,
    param: ModelParam,
    table: Option<&str>,
    (lo, hi): (f64, f64),
) -> Result<()> {
    type Pick = fn(&dynamics::output::RegimeRow) -> Option<f64>;
    let quantities: [(&str, Pick, usize); 3] = [
        (
            "root stress, pinion",
            |r| r.dynamic_root_stress_pinion_pa,
            0,
        ),
        ("root stress, gear", |r| r.dynamic_root_stress_gear_pa, 3),
        ("contact pressure", |r| r.dynamic_contact_pressure_pa, 2),
    ];
    let mut series = Vec::new();
    for (label, pick, color) in quantities {
        let points: Vec<(f64, f64)> = data
            .regimes
            .iter()
            .filter_map(|r| pick(r).map(|v| (r.param, v * 1e-6)))
            .collect();
        if !points.is_empty() {
            series.push(Series {
                label: Some(label.to_string()),
                points,
                mark: Mark::Dots(2),
                color,
            });
        }
    }
    if series.is_empty() {
        return Ok(());
    }
    let title = format!(
        "Largest dynamic stresses over the record, {}{}",
        param_words(param),
        table.map(|t| format!(": {t}")).unwrap_or_default()
    );
    let mut fig = Figure::new(&title, param.label(), "stress (MPa)");
    for s in series {
        fig = fig.series(s);
    }
    if lo < hi {
        fig = fig.x_range(lo, hi);
    }
    fig.save(&dir.join(DYNAMIC_STRESS_STEM))?;
    Ok(())
}

/// The dot radius (px) of the first attractor for a sweep over the parameter values
/// `params` (one dot per Poincaré point): 3 px up to 60 distinct values, 2 px up to 250, then
/// 1 px, so a dense sweep's cloud stays sharp and a sparse one stays visible.
pub fn sparse_dot_px(params: impl Iterator<Item = f64>) -> u32 {
    let mut values: Vec<f64> = params.collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    match values.len() {
        0..=60 => 3,
        61..=250 => 2,
        _ => 1,
    }
}
