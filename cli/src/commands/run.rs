//! `facegear run`: the whole chain on one design, into one folder with an `index.html`.
//!
//! 1. `geometry/`: tooth surfaces, design limits, unloaded TCA (`facegear geometry`);
//! 2. `stiffness/`: k_m(t) of the standard mesh (float 0) and of the floated mesh (the config's
//!    `[misalignment] float_offset_m`), the compliance computed once for both (`facegear stiffness`);
//!    A design with a `[modification]` is also run without it (`config-unmodified.toml`,
//!    `stiffness-unmodified/`, the floated mesh) and its speed sweep goes beside the modified
//!    one's (`bifurcation-speed-floated-unmodified/`), so the report shows both regimes;
//! 3. `dynamics/`: one run at the configured speed on the floated table (`facegear dynamics`);
//! 4. `bifurcation-speed-{floated,standard}/` and `bifurcation-support-{floated,standard}/`: the
//!    speed sweep and the pinion-support-stiffness sweep (at `[run] support_sweep_speed_rpm`) on
//!    both tables, with the regime intervals of each in `regime_intervals.csv`;
//! 5. `index.html` showing every plot and table.
//!
//! The sweep ranges come from the optional `[run]` section (defaults: the seed study, speed
//! 1000–12000 rpm, support stiffness 5e8–2e9 N/m at 3000 rpm, 300 values each).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;

use crate::commands::bifurcation::{BifurcationArgs, ParamArg};
use crate::commands::dynamics::{inputs_from, DynamicsArgs, IntegrationArgs};
use crate::commands::geometry::GeometryArgs;
use crate::commands::stiffness::{StiffnessArgs, StiffnessMethod};
use crate::config::ConfigFile;
use crate::html_report::{quantity_rows, render, Section};
use crate::report_captions::{file_description, plot_caption};
use crate::run_stiffness::{stiffness_stage, without_modification};

/// Arguments of `facegear run`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root; about 2 minutes on two cores):\n  facegear run --config examples/seed-helicopter.toml --out out/seed"
)]
pub struct RunArgs {
    /// Configuration file of a face-gear drive with `[operating]` and `[dynamics]` sections.
    #[arg(long)]
    pub config: PathBuf,
    /// Stiffness method.
    #[arg(long, value_enum, default_value = "fe")]
    pub method: StiffnessMethod,
    /// Mesh positions of the stiffness tables (default: the config's [fem] positions).
    #[arg(allow_hyphen_values = true, long)]
    pub positions: Option<usize>,
    /// Values per bifurcation sweep, both ends included, as `bifurcation --steps` (default:
    /// [run] sweep_steps, else 300; `--sweep-steps` is the spelling of earlier versions).
    #[arg(
        allow_hyphen_values = true,
        long = "steps",
        visible_alias = "sweep-steps"
    )]
    pub sweep_steps: Option<usize>,
    /// Initial states per value of the bifurcation sweeps (`bifurcation --starts`): rest, the
    /// slow up- and down-sweep states and one random state, so coexisting attractors of a
    /// hysteresis loop are found (about 4.2× the single-start sweep's time, see the README).
    #[arg(long, default_value_t = 4)]
    pub starts: usize,
    /// Pinion torque, N·m, instead of the config's `[operating]` pinion_torque_n_m (a part-load
    /// study); the run then uses a copy of the config, `config-run.toml`, in the output folder.
    #[arg(allow_hyphen_values = true, long)]
    pub pinion_torque_n_m: Option<f64>,
    /// Speeds of the regime maps (default: [run] map_speed_steps, else 24; 0: no maps).
    #[arg(long)]
    pub map_speed_steps: Option<usize>,
    /// Support stiffnesses of the speed × support map (default: [run] map_support_steps, else 8).
    #[arg(long)]
    pub map_support_steps: Option<usize>,
    /// Leave out the continuation of the P1 branch (default: [run] continuation, else on).
    #[arg(long)]
    pub no_continuation: bool,
    #[command(flatten)]
    pub integration: IntegrationArgs,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

fn interval_rows(
    intervals: &[dynamics::RegimeInterval],
    scale: f64,
    digits: usize,
) -> Vec<Vec<String>> {
    intervals
        .iter()
        .map(|r| {
            vec![
                format!("{:.*}", digits, r.from * scale),
                format!("{:.*}", digits, r.to * scale),
                r.motion.clone(),
                r.values.to_string(),
            ]
        })
        .collect()
}

/// A page link: (relative path, caption or description).
type Link = (String, String);

/// Runs the command.
///
/// # Errors
/// Any stage's error, with the stage named.
pub fn run(mut args: RunArgs) -> Result<()> {
    // The whole file is read and validated, and what every stage needs is checked, before any
    // work: a missing [dynamics] key fails here, not after minutes of FE.
    let mut config = ConfigFile::read(&args.config)?;
    config.require_dynamics()?;
    if let Some(torque) = args.pinion_torque_n_m {
        if !(torque.is_finite() && torque > 0.0) {
            bail!("--pinion-torque-n-m {torque} must be a positive number");
        }
        let text = config.with_number("operating", "pinion_torque_n_m", torque)?;
        let copy = args.out.join("config-run.toml");
        let text = format!(
            "# {} with [operating] pinion_torque_n_m = {torque} (facegear run --pinion-torque-n-m)\n{text}",
            args.config.display()
        );
        crate::io::write_atomic(&copy, text.as_bytes())?;
        // The copy as written, without reading it back.
        config = ConfigFile::from_text(&text, &copy)?;
        args.config = copy;
    }
    let geometry::Design::FaceGear(drive) = config.design() else {
        bail!(
            "{}: `facegear run` runs the face-gear chain; for a spur pair use `facegear stiffness` and `facegear validate`",
            args.config.display()
        );
    };
    let float_mm = drive.misalignment.float_offset_m * 1e3;
    let mut r = config.run;
    if let Some(n) = args.map_speed_steps {
        r.map_speed_steps = n;
    }
    if let Some(n) = args.map_support_steps {
        r.map_support_steps = n;
    }
    if args.no_continuation {
        r.continuation = false;
    }
    r.validate(&format!(
        "{} (with the command-line flags)",
        args.config.display()
    ))?;
    let steps = args.sweep_steps.unwrap_or(r.sweep_steps);
    let (speed_from, speed_to) = (r.speed_from_rpm, r.speed_to_rpm);
    let (support_from, support_to) = (
        r.support_stiffness_from_n_per_m,
        r.support_stiffness_to_n_per_m,
    );
    let support_speed = r.support_sweep_speed_rpm;
    let out = &args.out;
    let _lock = crate::out_dir::OutDirLock::acquire(out)?;
    let t0 = std::time::Instant::now();

    eprintln!("[1/5] geometry");
    crate::commands::geometry::run_with(
        &config,
        GeometryArgs {
            config: args.config.clone(),
            out: out.join("geometry"),
            rows: 21,
            points_per_segment: 16,
            positions: None,
            cycles: 2,
        },
    )
    .context("stage geometry")?;

    eprintln!("[2/5] stiffness: standard mesh and float {float_mm} mm");
    let (standard, floated) = stiffness_stage(
        &config,
        float_mm,
        args.positions,
        args.method,
        &out.join("stiffness"),
    )?;
    let unfloated = standard.path == floated.path;

    // A design with a tooth modification is also run without it, on the same sweep, so the
    // report shows the regimes with and without the modification side by side.
    let unmodified = if config.has_modification() {
        let copy = out.join("config-unmodified.toml");
        let text = without_modification(config.text(), &config.file())?;
        let text = format!(
            "# {} without its [modification] (facegear run: the regimes with and without it)\n{text}",
            args.config.display()
        );
        crate::io::write_atomic(&copy, text.as_bytes())?;
        // The copy as written, without reading it back.
        let unmodified_config = ConfigFile::from_text(&text, &copy)?;
        eprintln!("[2/5] stiffness of the unmodified design: float {float_mm:.3} mm");
        let dir = out.join("stiffness-unmodified");
        let written = crate::commands::stiffness::run_with(
            &unmodified_config,
            StiffnessArgs {
                config: copy.clone(),
                float_mm: vec![float_mm],
                torque_n_m: Vec::new(),
                // One torque: no loaded TE over load, so no peak-to-peak refinement.
                pp_tolerance_m: fem::lte_extrema::ExtremaSettings::default().tolerance_m,
                pp_max_levels: fem::lte_extrema::ExtremaSettings::default().max_levels,
                positions: args.positions,
                method: args.method,
                vtk: None,
                out: dir.clone(),
            },
        )
        .context("stage stiffness (unmodified design)")?;
        let table = written
            .into_iter()
            .find(|w| w.float_mm == float_mm)
            .with_context(|| {
                format!(
                    "stage stiffness (unmodified design) wrote no table for float {float_mm} mm"
                )
            })?;
        Some((unmodified_config, table))
    } else {
        None
    };

    eprintln!("[3/5] dynamics at the configured speed on the floated table");
    // The run's summary in memory (what the stage wrote to dynamics/summary.json).
    let (params, table) = inputs_from(
        &config,
        floated.table.clone(),
        &floated.path.display().to_string(),
    )?;
    let run_summary = crate::commands::dynamics::run_job_with(
        DynamicsArgs {
            config: args.config.clone(),
            table: floated.path.clone(),
            speed_rpm: None,
            integration: args.integration.clone(),
            out: out.join("dynamics"),
        },
        params,
        table,
    )
    .context("stage dynamics")?;

    eprintln!("[4/5] bifurcation sweeps on the floated and the standard table");
    let mut sections = Vec::new();
    let mut sweep_tables = Vec::new();
    let mut sweeps = Vec::new();
    // The speed sweeps' Poincaré points by table, drawn under that table's continued branches.
    let mut speed_points: Vec<(&'static str, Vec<(f64, f64)>)> = Vec::new();
    for (param, speed_rpm, from, to, name, unit, scale, digits) in [
        (
            ParamArg::SpeedRpm,
            None,
            speed_from,
            speed_to,
            "speed",
            "pinion speed (rpm)",
            1.0,
            0,
        ),
        (
            ParamArg::PinionSupportStiffness,
            Some(support_speed),
            support_from,
            support_to,
            "support",
            "pinion support stiffness (1e9 N/m)",
            1e-9,
            3,
        ),
    ] {
        let mut cases = vec![("floated", &floated, &config)];
        if let (Some((copy, table)), "speed") = (&unmodified, name) {
            cases.push(("floated-unmodified", table, copy));
        }
        cases.push(("standard", &standard, &config));
        for (label, table, case_config) in cases {
            let dir = out.join(format!("bifurcation-{name}-{label}"));
            let (params, table_in) = inputs_from(
                case_config,
                table.table.clone(),
                &table.path.display().to_string(),
            )?;
            let sweep_args = BifurcationArgs {
                config: case_config.path.clone(),
                table: table.path.clone(),
                param,
                from,
                to,
                steps,
                continuation: false,
                starts: args.starts,
                shard: None,
                resume: false,
                // `run` owns its output folder (locked above) and replaces its own stages.
                force: true,
                speed_rpm,
                integration: args.integration.clone(),
                out: dir.clone(),
            };
            let sweep = crate::commands::bifurcation::run_with(sweep_args, params, &table_in)
                .with_context(|| format!("stage bifurcation ({name}, {label} table)"))?;
            if name == "speed" {
                let points = sweep.data.bifurcation.iter().map(|&(p, _, l)| (p, l));
                speed_points.push((label, points.collect()));
            }
            let intervals = sweep.intervals;
            let title = match label {
                "floated-unmodified" => "floated mesh without the tooth modification".to_string(),
                l => format!("{l} mesh"),
            };
            sweep_tables.push((
                format!("{name} sweep, {title}: regime intervals"),
                vec![
                    format!("from, {unit}"),
                    format!("to, {unit}"),
                    "motion".into(),
                    "values".into(),
                ],
                (scale, digits),
                format!("bifurcation-{name}-{label}/bifurcation.png"),
            ));
            sweeps.push(dynamics::SweepRegimes {
                param: param.param().name().to_string(),
                table: label.to_string(),
                intervals,
            });
        }
    }

    eprintln!("[5/5] continuation and regime maps");
    let mut stage_tables = vec![("floated", floated.clone(), float_mm)];
    if !unfloated {
        stage_tables.push(("standard", standard.clone(), 0.0));
    }
    let regimes = crate::run_regimes::run_regime_stage(&crate::run_regimes::RegimeStage {
        config: &config,
        out,
        run: r,
        integration: &args.integration,
        tables: stage_tables,
        speed_points: &speed_points,
    })?;
    // What the run found, from the stages' results in memory; the page below shows it.
    let report = dynamics::RunReport {
        dynamics: run_summary,
        sweeps,
        continuations: regimes.continuations,
        maps: regimes.maps,
    };

    let rel = |p: &Path| -> String {
        p.strip_prefix(out)
            .map(|r| r.display().to_string())
            .unwrap_or_else(|_| p.display().to_string())
    };
    let method = match args.method {
        StiffnessMethod::Fe => "FE contact",
        StiffnessMethod::Analytic => "analytic slices",
    };
    // The plots of a stage folder with their captions in words, and its data files.
    let listing = |dir: &str| -> (Vec<Link>, Vec<Link>) {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(out.join(dir))
            .map(|rd| rd.filter_map(|e| e.ok()).map(|e| e.path()).collect())
            .unwrap_or_default();
        paths.sort();
        let name = |p: &Path| {
            p.file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        };
        let images = paths
            .iter()
            .filter(|p| p.extension().is_some_and(|x| x == "png"))
            .map(|p| {
                let stem = p
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                (rel(p), plot_caption(dir, &stem, method))
            })
            .collect();
        let files = paths
            .iter()
            .filter_map(|p| file_description(&name(p)).map(|d| (rel(p), d)))
            .collect();
        (images, files)
    };
    let (images, files) = listing("geometry");
    sections.push(Section {
        heading: "Geometry".into(),
        guide: "The face-gear tooth with its undercut and pointing limits and the unloaded \
                contact: check that the contact path of the floated design stays inside the \
                face width, and that the unloaded transmission error is zero for unmodified teeth."
            .into(),
        paragraphs: vec![format!(
            "Design {}: tooth surfaces, design limits and the unloaded contact.",
            args.config.display()
        )],
        images,
        files,
        ..Section::default()
    });
    let (images, files) = listing("stiffness");
    sections.push(Section {
        heading: "Mesh stiffness".into(),
        guide: "k_m over one mesh cycle of the standard and the floated mesh: the dynamics is \
                driven by its mean (the resonance speeds) and by its ripple, the peak-to-peak \
                between the two-pair and the single-pair zones (the parametric excitation)."
            .into(),
        paragraphs: vec![format!(
            "Method: {method}. Standard mesh {} and mesh floated by {float_mm} mm {}.",
            rel(&standard.path),
            rel(&floated.path)
        )],
        images,
        files,
        ..Section::default()
    });
    let summary: serde_json::Value =
        serde_json::to_value(&report.dynamics).context("the dynamics stage's summary")?;
    let (images, files) = listing("dynamics");
    sections.push(Section {
        heading: "Dynamics at the configured speed".into(),
        guide: "One run on the floated table: the motion class with the numbers behind it \
                (Poincaré recurrence, Lyapunov exponent), the mesh deflection λ against the \
                half backlash (contact loss where λ < b), and the dynamic factor, the largest \
                mesh force over the static one."
            .into(),
        tables: vec![(
            "summary.json".into(),
            vec!["quantity".into(), "value".into(), "unit".into()],
            quantity_rows(&summary),
        )],
        images,
        files,
        ..Section::default()
    });
    // Each sweep's page beside its regimes in the report (the two lists were filled together).
    for ((caption, header, (scale, digits), png), sweep) in
        sweep_tables.into_iter().zip(&report.sweeps)
    {
        let rows = interval_rows(&sweep.intervals, scale, digits);
        let dir = png.split('/').next().unwrap_or_default().to_string();
        let (_, files) = listing(&dir);
        sections.push(Section {
            heading: caption.replace(": regime intervals", ""),
            guide: "Each parameter value's Poincaré points (λ at t = k·T_m) after the transient; \
                    shaded bands are the intervals of equal motion, bounded to the sweep step."
                .into(),
            images: vec![(
                png,
                caption.replace(": regime intervals", ": bifurcation diagram"),
            )],
            tables: vec![(caption, header, rows)],
            files,
            ..Section::default()
        });
    }
    sections.extend(regimes.sections);
    let page = render(
        &format!("facegear run: {}", args.config.display()),
        &sections,
    );
    crate::io::write_atomic(&out.join("index.html"), page.as_bytes())?;
    println!(
        "facegear run finished in {:.1} s; open {}",
        t0.elapsed().as_secs_f64(),
        out.join("index.html").display()
    );
    Ok(())
}
