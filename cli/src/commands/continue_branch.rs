//! `facegear continue`: pseudo-arclength continuation of a periodic orbit in a model
//! parameter, with its stability and located bifurcation points, files and plot.
//!
//! Files in `--out`: `branches.csv` (one row per branch point: `param`, `branch`, `period`,
//! `stable`, `max_abs_multiplier`, `lambda_min_m`, `lambda_max_m`, `lambda_rms_m`,
//! `dynamic_factor`; the parameter in its command-line unit, rpm or N/m),
//! `bifurcation_points.csv` (`type`, `param`, `branch`, `period`, `detail`, `bracket`,
//! `max_abs_multiplier`, `lambda_min_m`, `lambda_max_m`), `branches.png`/`.svg` (λ_max and
//! λ_min over the parameter: stable solid, unstable dotted, points marked).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use dynamics::{continue_branches, Branch, ContinuationSettings, ContinuationSpec, MapSettings};

use super::dynamics::load_inputs;
use crate::param_arg::ParamArg;
use crate::plot::{Figure, Mark, Series};

/// Arguments of `facegear continue`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root):\n  facegear continue --config examples/seed-helicopter.toml \\\n    --table examples/seed-helicopter-stiffness-synthetic.csv \\\n    --param speed-rpm --from 5050 --to 5150 --period 1 --out out/continue-5050-5150"
)]
pub struct ContinueArgs {
    /// Configuration file (TOML with `[pinion]`, `[operating]`, `[dynamics]`).
    #[arg(long)]
    pub config: PathBuf,
    /// Mesh-stiffness table (CSV: mesh_phase, k_mesh_n_per_m[, static_te_m]).
    #[arg(long)]
    pub table: PathBuf,
    /// The continued parameter.
    #[arg(long, value_enum)]
    pub param: ParamArg,
    /// Start value (the orbit is shot there), in the parameter's unit (rpm, N/m, N·m, 1 or m).
    #[arg(long)]
    pub from: f64,
    /// End value, in the parameter's unit.
    #[arg(long)]
    pub to: f64,
    /// Period of the orbit in mesh cycles (default: read from the simulated Poincaré points).
    #[arg(long)]
    pub period: Option<usize>,
    /// Mesh periods simulated from rest before the first orbit is shot.
    #[arg(long, default_value_t = 300)]
    pub transient_periods: usize,
    /// Largest arclength step (normalized: 0.01 moves the parameter by at most 1 %).
    #[arg(long, default_value_t = 0.02)]
    pub max_step: f64,
    /// Branch points allowed per branch.
    #[arg(long, default_value_t = 2000)]
    pub max_points: usize,
    /// Branches traced in all: at each located period doubling the 2n-branch born there is
    /// traced too, while fewer branches exist (1: no branch switching).
    #[arg(long, default_value_t = 4)]
    pub max_branches: usize,
    /// The largest period (mesh cycles) switched onto.
    #[arg(long, default_value_t = 8)]
    pub max_period: usize,
    /// Pinion speed when another parameter is continued, rpm (overrides the config's
    /// `[operating]` pinion_speed_rpm; not allowed with `--param speed-rpm`).
    #[arg(long)]
    pub speed_rpm: Option<f64>,
    /// A `bifurcation` folder of the same parameter (and speed) whose Poincaré points are
    /// drawn under the branches (the brute-force diagram).
    #[arg(long)]
    pub over_sweep: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `facegear continue`.
pub fn run(args: ContinueArgs) -> Result<()> {
    let (params, table) = load_inputs(&args.config, &args.table)?;
    run_with(&args, params, &table, None).map(|_| ())
}

/// As [`run`], on the model parameters and the table in memory
/// ([`super::dynamics::inputs_from`]; `args.table` names the table), and with the brute-force
/// diagram's Poincaré points (parameter, λ in m) in memory when `over_sweep` is given
/// (`args.over_sweep` then only names that sweep in the picture; else the points are read from
/// it): `run` hands over what its stages computed without reading it back.
/// Returns the branches.
///
/// # Errors
/// Invalid flags, a failed continuation, unwritable outputs.
pub fn run_with(
    args: &ContinueArgs,
    mut params: dynamics::DynamicsParams,
    table: &dynamics::StiffnessTable,
    over_sweep: Option<Vec<(f64, f64)>>,
) -> Result<Vec<Branch>> {
    let param = args.param.param();
    if let Some(n) = args.speed_rpm {
        if param == dynamics::ModelParam::SpeedRpm {
            anyhow::bail!("--speed-rpm sets the speed when another parameter is continued; a speed continuation runs from --from to --to");
        }
        params = params.with_speed_rpm(n, "--speed-rpm")?;
    }
    for (flag, v) in [("--from", args.from), ("--to", args.to)] {
        param.apply(&params, v, flag)?;
    }
    if args.from == args.to {
        anyhow::bail!(
            "--from = --to = {}: the interval is empty; give two different values",
            args.to
        );
    }
    if args.period == Some(0) {
        anyhow::bail!("--period = 0 is out of range: an integer ≥ 1");
    }
    let defaults = ContinuationSettings::default();
    if !(args.max_step.is_finite() && args.max_step >= defaults.initial_step) {
        anyhow::bail!(
            "--max-step = {} is out of range: a number ≥ {}",
            args.max_step,
            defaults.initial_step
        );
    }
    if args.max_points < 2 {
        anyhow::bail!(
            "--max-points = {} is out of range: an integer ≥ 2",
            args.max_points
        );
    }
    if args.max_branches == 0 {
        anyhow::bail!("--max-branches = 0 is out of range: an integer ≥ 1");
    }
    let settings = ContinuationSettings {
        map: MapSettings::default(),
        transient_periods: args.transient_periods,
        max_step: args.max_step,
        max_points: args.max_points,
        max_branches: args.max_branches,
        max_period: args.max_period,
        ..defaults
    };
    let brute = match over_sweep {
        Some(points) => Some(points),
        None => args
            .over_sweep
            .as_deref()
            .map(|dir| brute_force_points(dir, param, args.speed_rpm))
            .transpose()?,
    };
    let source = args.table.display().to_string();
    let started = Instant::now();
    let branches = continue_branches(
        &params,
        table,
        &source,
        &ContinuationSpec {
            param,
            from: args.from,
            to: args.to,
            period: args.period,
        },
        &settings,
    )
    .with_context(|| {
        format!(
            "continuing the orbit in {} from {} to {}",
            param.name(),
            args.from,
            args.to
        )
    })?;
    let wall = started.elapsed().as_secs_f64();
    // The folder is this run's while it writes (a second run into it is refused).
    let _lock = crate::out_dir::OutDirLock::acquire(&args.out)?;
    write_files(args, &branches)?;
    let b_um = params.half_backlash_m * 1e6;
    plot(args, &branches, b_um, brute.as_deref())?;
    println!(
        "{} branch(es) in {} ({:.1} s):",
        branches.len(),
        param.name(),
        wall
    );
    for branch in &branches {
        let origin = match branch.parent {
            Some((pid, at)) => format!(", switched from branch {pid} at {}", sig(at)),
            None => String::new(),
        };
        let end = if let Some(r) = branch.rejoined_at {
            format!(
                " (rejoined a P{} orbit at {})",
                branch.period_mesh_cycles / 2,
                sig(r)
            )
        } else if let Some(l) = branch.lost_at {
            format!(
                " (lost at {}: the arclength step fell below its minimum)",
                sig(l)
            )
        } else if branch.complete {
            String::new()
        } else {
            " (stopped at --max-points)".into()
        };
        println!(
            "  branch {}: P{}{origin}, {} points from {} to {}{end}; {} bifurcation point(s):",
            branch.id,
            branch.period_mesh_cycles,
            branch.points.len(),
            sig(branch.points.first().map_or(args.from, |p| p.param_value)),
            sig(branch.points.last().map_or(args.from, |p| p.param_value)),
            branch.bifurcations.len()
        );
        for b in &branch.bifurcations {
            println!(
                "    {} at {} = {} ({}; max |μ| = {:.6}, λ {:.4}…{:.4} µm)",
                b.kind.name(),
                param.name(),
                sig(b.param_value),
                b.detail,
                b.point.max_abs_multiplier,
                b.point.statistics.lambda_min_m * 1e6,
                b.point.statistics.lambda_max_m * 1e6
            );
        }
    }
    println!("wrote {}", args.out.display());
    Ok(branches)
}

/// The Poincaré points (parameter, λ in m) of a `bifurcation` folder, refused unless it swept
/// the same parameter at the same speed.
fn brute_force_points(
    dir: &std::path::Path,
    param: dynamics::ModelParam,
    speed_rpm: Option<f64>,
) -> Result<Vec<(f64, f64)>> {
    let record = super::bifurcation::read_record(dir)
        .with_context(|| format!("--over-sweep {}", dir.display()))?;
    if record.param != param.name() {
        anyhow::bail!(
            "--over-sweep {}: that sweep varies {}, this continuation {}",
            dir.display(),
            record.param,
            param.name()
        );
    }
    if record.speed_rpm != speed_rpm {
        anyhow::bail!(
            "--over-sweep {}: that sweep ran at --speed-rpm {:?}, this continuation at {:?}",
            dir.display(),
            record.speed_rpm,
            speed_rpm
        );
    }
    let data = super::bifurcation::read_sweep(dir)?;
    Ok(data.bifurcation.iter().map(|&(p, _, l)| (p, l)).collect())
}

/// A parameter value at 9 significant digits (located to 1e-7 relative).
fn sig(v: f64) -> String {
    crate::html_report::significant(v, 9)
}

fn write_files(args: &ContinueArgs, branches: &[Branch]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "param",
        "branch",
        "period",
        "stable",
        "max_abs_multiplier",
        "lambda_min_m",
        "lambda_max_m",
        "lambda_rms_m",
        "dynamic_factor",
    ])?;
    for (branch, p) in branches
        .iter()
        .flat_map(|b| b.points.iter().map(move |p| (b, p)))
    {
        let s = &p.statistics;
        w.write_record([
            p.param_value.to_string(),
            branch.id.to_string(),
            branch.period_mesh_cycles.to_string(),
            p.stable.to_string(),
            p.max_abs_multiplier.to_string(),
            s.lambda_min_m.to_string(),
            s.lambda_max_m.to_string(),
            s.lambda_rms_m.to_string(),
            s.dynamic_factor.map_or(String::new(), |v| v.to_string()),
        ])?;
    }
    let path = args.out.join("branches.csv");
    crate::io::write_atomic(&path, &w.into_inner().context("CSV")?)?;

    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "type",
        "param",
        "branch",
        "period",
        "detail",
        "bracket",
        "max_abs_multiplier",
        "lambda_min_m",
        "lambda_max_m",
    ])?;
    for (branch, b) in branches
        .iter()
        .flat_map(|br| br.bifurcations.iter().map(move |b| (br, b)))
    {
        w.write_record([
            b.kind.name().to_string(),
            b.param_value.to_string(),
            branch.id.to_string(),
            branch.period_mesh_cycles.to_string(),
            b.detail.to_string(),
            b.bracket.to_string(),
            b.point.max_abs_multiplier.to_string(),
            b.point.statistics.lambda_min_m.to_string(),
            b.point.statistics.lambda_max_m.to_string(),
        ])?;
    }
    let path = args.out.join("bifurcation_points.csv");
    crate::io::write_atomic(&path, &w.into_inner().context("CSV")?)?;

    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "branch",
        "period",
        "parent_branch",
        "switched_at",
        "points",
        "param_first",
        "param_last",
        "complete",
        "rejoined_at",
        "lost_at",
    ])?;
    for b in branches {
        w.write_record([
            b.id.to_string(),
            b.period_mesh_cycles.to_string(),
            b.parent.map_or(String::new(), |(id, _)| id.to_string()),
            opt(b.parent.map(|(_, at)| at)),
            b.points.len().to_string(),
            opt(b.points.first().map(|p| p.param_value)),
            opt(b.points.last().map(|p| p.param_value)),
            b.complete.to_string(),
            opt(b.rejoined_at),
            opt(b.lost_at),
        ])?;
    }
    let path = args.out.join("branch_summary.csv");
    crate::io::write_atomic(&path, &w.into_inner().context("CSV")?)?;
    Ok(())
}

/// λ_max and λ_min over the parameter for every branch; each stable run of points a solid
/// line in its branch's colour, each unstable run dots; the bifurcation points as large dots;
/// ±b as grey lines.
fn plot(
    args: &ContinueArgs,
    branches: &[Branch],
    b_um: f64,
    brute: Option<&[(f64, f64)]>,
) -> Result<()> {
    let um = 1e6;
    let periods: Vec<String> = branches
        .iter()
        .map(|b| format!("P{}", b.period_mesh_cycles))
        .collect();
    let mut fig = Figure::new(
        &format!("Continued branches ({})", periods.join(", ")),
        branches[0].param.label(),
        "λ min and max over the orbit (µm)",
    );
    let (x0, x1) = branches
        .iter()
        .flat_map(|b| b.points.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.param_value), b.max(p.param_value))
        });
    for branch in branches {
        let colour = [0, 1, 2, 4, 5, 6][branch.id % 6];
        let mut runs: Vec<(bool, Vec<usize>)> = Vec::new();
        for (i, p) in branch.points.iter().enumerate() {
            match runs.last_mut() {
                Some((s, idx)) if *s == p.stable => idx.push(i),
                _ => runs.push((p.stable, vec![i])),
            }
        }
        // plot.rs draws every other line series dashed; each stable λ_max and λ_min line is
        // followed by a ±b segment over its range, so the stable lines are the solid ones.
        let (mut stable_seen, mut unstable_seen) = (false, false);
        for (stable, idx) in &runs {
            let xs = idx.iter().map(|&i| branch.points[i].param_value);
            let (r0, r1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
            for (pick_max, sign) in [(true, 1.0), (false, -1.0)] {
                let pts: Vec<(f64, f64)> = idx
                    .iter()
                    .map(|&i| {
                        let s = &branch.points[i].statistics;
                        let lam = if pick_max {
                            s.lambda_max_m
                        } else {
                            s.lambda_min_m
                        };
                        (branch.points[i].param_value, um * lam)
                    })
                    .collect();
                let first = pick_max
                    && if *stable {
                        !stable_seen
                    } else {
                        !unstable_seen
                    };
                let label = first.then(|| {
                    format!(
                        "branch {} P{} {}",
                        branch.id,
                        branch.period_mesh_cycles,
                        if *stable { "stable" } else { "unstable" }
                    )
                });
                fig = fig.series(Series {
                    label,
                    points: pts,
                    mark: if *stable { Mark::Line } else { Mark::Dots(2) },
                    color: colour,
                });
                if *stable {
                    fig = fig.series(Series {
                        label: None,
                        points: vec![(r0, sign * b_um), (r1, sign * b_um)],
                        mark: Mark::Line,
                        color: 7,
                    });
                }
            }
            if *stable {
                stable_seen = true;
            } else {
                unstable_seen = true;
            }
        }
    }
    for (sign, label) in [(1.0, "±b"), (-1.0, "")] {
        fig = fig.series(Series {
            label: (!label.is_empty()).then(|| label.into()),
            points: vec![(x0, sign * b_um), (x1, sign * b_um)],
            mark: Mark::Line,
            color: 7,
        });
    }
    for (k, kind) in ["fold", "period-doubling", "neimark-sacker", "grazing"]
        .iter()
        .enumerate()
    {
        let pts: Vec<(f64, f64)> = branches
            .iter()
            .flat_map(|br| br.bifurcations.iter())
            .filter(|b| b.kind.name() == *kind)
            .flat_map(|b| {
                let s = &b.point.statistics;
                [
                    (b.param_value, um * s.lambda_max_m),
                    (b.param_value, um * s.lambda_min_m),
                ]
            })
            .collect();
        if !pts.is_empty() {
            fig = fig.series(Series {
                label: Some((*kind).to_string()),
                points: pts,
                mark: Mark::Dots(6),
                color: [1, 2, 4, 5][k],
            });
        }
    }
    fig.save(&args.out.join("branches"))?;
    if let Some(pts) = brute {
        plot_poincare(args, branches, pts)?;
    }
    Ok(())
}

/// The branches' Poincaré λ (the n section values of each orbit; stable large dots, unstable
/// small) over a brute-force diagram's Poincaré points: the same quantity on both.
fn plot_poincare(args: &ContinueArgs, branches: &[Branch], brute: &[(f64, f64)]) -> Result<()> {
    let um = 1e6;
    let mut fig = Figure::new(
        "Continued branches over the brute-force diagram (Poincaré sections)",
        branches[0].param.label(),
        "λ at the Poincaré sections t = k·T_m (µm)",
    );
    for branch in branches {
        let colour = [0, 1, 2, 4, 5, 6][branch.id % 6];
        for stable in [true, false] {
            let pts: Vec<(f64, f64)> = branch
                .points
                .iter()
                .filter(|p| p.stable == stable)
                .flat_map(|p| p.poincare_lambda_m.iter().map(|l| (p.param_value, um * l)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            fig = fig.series(Series {
                label: Some(format!(
                    "branch {} P{} {}",
                    branch.id,
                    branch.period_mesh_cycles,
                    if stable { "stable" } else { "unstable" }
                )),
                points: pts,
                mark: Mark::Dots(if stable { 4 } else { 2 }),
                color: colour,
            });
        }
    }
    // Drawn last, small and grey, so the sweep's points stay visible where they lie on a
    // branch (they should: the same orbits).
    fig = fig.series(Series {
        label: Some(format!(
            "brute force ({})",
            args.over_sweep
                .as_deref()
                .map_or(String::new(), |d| d.display().to_string())
        )),
        points: brute.iter().map(|&(p, l)| (p, um * l)).collect(),
        mark: Mark::Dots(1),
        color: 7,
    });
    fig.save(&args.out.join("branches_poincare"))?;
    Ok(())
}
