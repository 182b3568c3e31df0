//! `facegear bench`: RK4 steps per second per core on a model, the wall time of a speed sweep
//! on all cores, and the cells per second of a regime map of checked labels (the figures the
//! README records).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use dynamics::{
    run_map, run_sweep, simulate, IntegratorSettings, MapAxis, MapSpec, MapY, Model, ModelParam,
    RunLabel, SweepSpec, NSTATE,
};

use super::dynamics::inputs_from;

/// Arguments of `facegear bench`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from any folder; the bundled seed design is built into the binary):\n  facegear bench --steps 600"
)]
pub struct BenchArgs {
    /// Configuration file (default: the bundled `examples/seed-helicopter.toml`, built into the
    /// binary, so `bench` runs from any folder).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Mesh-stiffness table (default: the bundled
    /// `examples/seed-helicopter-stiffness-synthetic.csv`, built into the binary).
    #[arg(long)]
    pub table: Option<PathBuf>,
    /// Values of the timed speed sweep, both ends included, as `bifurcation --steps`
    /// (`--sweep-values` is the spelling of earlier versions).
    #[arg(
        allow_hyphen_values = true,
        long = "steps",
        visible_alias = "sweep-values",
        default_value_t = 600
    )]
    pub sweep_values: usize,
    /// First speed of the sweep, rpm, as `bifurcation --from` (`--from-rpm` is the spelling of
    /// earlier versions).
    #[arg(
        allow_hyphen_values = true,
        long = "from",
        visible_alias = "from-rpm",
        default_value_t = 1000.0
    )]
    pub from_rpm: f64,
    /// Last speed of the sweep, rpm, as `bifurcation --to` (`--to-rpm` is the spelling of
    /// earlier versions).
    #[arg(
        allow_hyphen_values = true,
        long = "to",
        visible_alias = "to-rpm",
        default_value_t = 12000.0
    )]
    pub to_rpm: f64,
    /// Steps per mesh period.
    #[arg(allow_hyphen_values = true, long, default_value_t = 128)]
    pub steps_per_period: usize,
    /// Transient periods of each sweep value.
    #[arg(allow_hyphen_values = true, long, default_value_t = 300)]
    pub transient_periods: usize,
    /// Recorded periods of each sweep value.
    #[arg(allow_hyphen_values = true, long, default_value_t = 100)]
    pub record_periods: usize,
    /// Speeds of the timed regime map (the sweep's speed range; 0: no map).
    #[arg(allow_hyphen_values = true, long, default_value_t = 24)]
    pub map_x_steps: usize,
    /// Pinion support stiffnesses of the timed regime map, 5e8 to 2e9 N/m.
    #[arg(allow_hyphen_values = true, long, default_value_t = 8)]
    pub map_y_steps: usize,
}

/// CPU time of this process so far (user + system), s; `None` where /proc is not readable.
fn process_cpu_s() -> Option<f64> {
    cpu_s("/proc/self/stat")
}

/// CPU time of the calling thread so far, s (as [`process_cpu_s`]): on a shared machine the
/// steps per CPU-second do not fall with the load as the steps per second of wall time do.
fn thread_cpu_s() -> Option<f64> {
    cpu_s("/proc/thread-self/stat")
}

fn cpu_s(path: &str) -> Option<f64> {
    let stat = std::fs::read_to_string(path).ok()?;
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    // Linux reports these in clock ticks of 1/100 s (USER_HZ).
    Some(ticks / 100.0)
}

/// The bundled seed design and its synthetic table, built into the binary: `bench` measures the
/// same model wherever it is started.
const SEED_CONFIG: (&str, &str) = (
    "examples/seed-helicopter.toml",
    include_str!("../../../examples/seed-helicopter.toml"),
);
const SEED_TABLE: (&str, &str) = (
    "examples/seed-helicopter-stiffness-synthetic.csv",
    include_str!("../../../examples/seed-helicopter-stiffness-synthetic.csv"),
);

/// The model inputs: the files given, else the bundled ones (named "(built in)" in messages).
fn inputs(args: &BenchArgs) -> Result<(dynamics::DynamicsParams, table::StiffnessTable, String)> {
    let cfg = match &args.config {
        Some(path) => crate::config::ConfigFile::read(path)?,
        None => crate::config::ConfigFile::from_text(
            SEED_CONFIG.1,
            std::path::Path::new(&format!("{} (built in)", SEED_CONFIG.0)),
        )?,
    };
    let (table, name) = match &args.table {
        Some(path) => {
            let name = path.display().to_string();
            let t = table::StiffnessTable::from_csv_path(path)
                .with_context(|| format!("reading the stiffness table {name}"))?;
            (t, name)
        }
        None => {
            let name = format!("{} (built in)", SEED_TABLE.0);
            (
                table::StiffnessTable::from_csv_str(SEED_TABLE.1, &name)?,
                name,
            )
        }
    };
    let (params, table) = inputs_from(&cfg, table, &name)?;
    Ok((params, table, name))
}

fn cpu_name() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into())
}

/// Runs `facegear bench`.
pub fn run(args: BenchArgs) -> Result<()> {
    let (params, table, table_name) = inputs(&args)?;
    let model = Model::new(&params, &table, &table_name)?;
    let threads = rayon::current_num_threads();
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".into());
    println!(
        "CPU: {} ({} rayon threads); 1-minute load average before the bench: {load} (other work on the machine lowers the figures)",
        cpu_name(),
        threads
    );
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: params.pinion_speed_rpm,
    };
    for (what, lyapunov) in [
        ("RK4 steps, state only", false),
        ("RK4 steps, state + tangent (Lyapunov on every step)", true),
    ] {
        let settings = IntegratorSettings {
            steps_per_period: args.steps_per_period,
            transient_periods: if lyapunov { 0 } else { 40_000 },
            record_periods: if lyapunov { 40_000 } else { 1 },
            lyapunov,
            lyapunov_align_periods: 0,
            ..IntegratorSettings::default()
        };
        let mut best = f64::INFINITY;
        let mut best_cpu = f64::INFINITY;
        let mut steps = 0;
        for _ in 0..3 {
            let t = Instant::now();
            let c = thread_cpu_s();
            let out = simulate(&model, &settings, &[0.0; NSTATE], &label)?;
            best = best.min(t.elapsed().as_secs_f64());
            if let (Some(a), Some(b)) = (c, thread_cpu_s()) {
                best_cpu = best_cpu.min(b - a);
            }
            steps = out.steps;
        }
        let per_cpu = per_cpu_second(steps, best_cpu);
        println!(
            "{what}: {:.2} million steps/s on one core ({} steps in {:.3} s, best of 3, {} steps/period, {} rpm){per_cpu}",
            steps as f64 / best / 1e6,
            steps,
            best,
            args.steps_per_period,
            params.pinion_speed_rpm
        );
    }
    bench_lanes(&args, &params, &model)?;
    let spec = SweepSpec {
        param: ModelParam::SpeedRpm,
        from: args.from_rpm,
        to: args.to_rpm,
        steps: args.sweep_values,
        continuation: false,
        shard: None,
        starts: 1,
    };
    let settings = IntegratorSettings {
        steps_per_period: args.steps_per_period,
        transient_periods: args.transient_periods,
        record_periods: args.record_periods,
        ..IntegratorSettings::default()
    };
    let t = Instant::now();
    let count = std::sync::atomic::AtomicUsize::new(0);
    run_sweep(
        &params,
        &table,
        "bench",
        &spec,
        &settings,
        &dynamics::RegimeSettings::default(),
        &Default::default(),
        |_| {
            count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        },
    )?;
    let wall = t.elapsed().as_secs_f64();
    print_sweep(&args, count.into_inner(), wall, threads);
    if args.map_x_steps > 0 && args.map_y_steps > 0 {
        bench_map(&args, &params, &table, &settings, threads)?;
    }
    Ok(())
}

/// "; N million per CPU-second of the thread", or nothing where the thread's CPU time is unknown.
fn per_cpu_second(steps: u64, best_cpu_s: f64) -> String {
    if best_cpu_s.is_finite() && best_cpu_s > 0.0 {
        format!(
            "; {:.2} million per CPU-second of the thread",
            steps as f64 / best_cpu_s / 1e6
        )
    } else {
        String::new()
    }
}

/// Times the lane RK4 (`dynamics::integrate::rk4_lanes`): eight runs of the model at once, one
/// per SIMD lane, from the static equilibrium, state only; prints lane-steps per second.
fn bench_lanes(args: &BenchArgs, params: &dynamics::DynamicsParams, model: &Model) -> Result<()> {
    use dynamics::integrate::rk4_lanes::{LaneStatistics, Rk4Lanes, LANES};
    let start = model.static_equilibrium().unwrap_or([0.0; NSTATE]);
    let periods = 40_000 / LANES;
    let mut best = f64::INFINITY;
    let mut best_cpu = f64::INFINITY;
    let mut steps = 0;
    for _ in 0..3 {
        let mut lanes = Rk4Lanes::new(model, args.steps_per_period, &start);
        let mut stats = LaneStatistics::new();
        let t = Instant::now();
        let c = thread_cpu_s();
        for _ in 0..periods {
            lanes.period(&mut stats);
        }
        best = best.min(t.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (c, thread_cpu_s()) {
            best_cpu = best_cpu.min(b - a);
        }
        if lanes.state(0).iter().any(|v| !v.is_finite()) {
            return Err(anyhow::anyhow!("the lane bench's state is not finite"));
        }
        steps = (periods * LANES * lanes.steps_per_period()) as u64;
    }
    let per_cpu = per_cpu_second(steps, best_cpu);
    println!(
        "RK4 steps, state only, {LANES} runs at once in SIMD lanes: {:.2} million steps/s on one core ({} lane-steps in {:.3} s, best of 3, {} steps/period, {} rpm){per_cpu}",
        steps as f64 / best / 1e6,
        steps,
        best,
        args.steps_per_period,
        params.pinion_speed_rpm
    );
    Ok(())
}

/// Times a regime map from rest over the sweep's speeds × pinion support stiffness 5e8–2e9 N/m,
/// every label checked as `regime-map` checks it, and prints cells per second and CPU per cell.
fn bench_map(
    args: &BenchArgs,
    params: &dynamics::DynamicsParams,
    table: &table::StiffnessTable,
    settings: &IntegratorSettings,
    threads: usize,
) -> Result<()> {
    let spec = MapSpec {
        x_param: ModelParam::SpeedRpm,
        x: MapAxis {
            from: args.from_rpm,
            to: args.to_rpm,
            steps: args.map_x_steps,
        },
        y: MapY::Param {
            param: ModelParam::PinionSupportStiffness,
            axis: MapAxis {
                from: 5e8,
                to: 2e9,
                steps: args.map_y_steps,
            },
            table: (table, "bench"),
        },
        shard: None,
    };
    let cpu0 = process_cpu_s();
    let t = Instant::now();
    let classes = std::sync::Mutex::new(std::collections::BTreeMap::<String, usize>::new());
    let cells = run_map(
        params,
        &spec,
        settings,
        &dynamics::RegimeSettings::default(),
        &Default::default(),
        |c| {
            if let Ok(mut m) = classes.lock() {
                *m.entry(c.motion.to_string()).or_default() += 1;
            }
        },
    )?;
    let wall = t.elapsed().as_secs_f64();
    let cpu = match (cpu0, process_cpu_s()) {
        (Some(a), Some(b)) => format!("{:.1} ms of CPU per cell", (b - a) / cells as f64 * 1e3),
        _ => "CPU time unknown".into(),
    };
    let classes = classes
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .map(|(k, n)| format!("{k} ×{n}"))
        .collect::<Vec<_>>()
        .join(", ");
    println!(
        "regime map {}..{} rpm × 5e8..2e9 N/m, {} × {} cells from rest, checked labels ({classes}): {:.2} s wall on {} threads, {:.1} cells/s, {cpu}",
        args.from_rpm,
        args.to_rpm,
        args.map_x_steps,
        args.map_y_steps,
        wall,
        threads,
        cells as f64 / wall,
    );
    Ok(())
}

fn print_sweep(args: &BenchArgs, count: usize, wall: f64, threads: usize) {
    println!(
        "speed sweep {}..{} rpm, {} labelled values (≥ {} transient periods, two record windows of {} periods that must agree, the transient extended up to {} periods, and the accuracy re-run at 2× steps), {} steps/period: {:.2} s wall on {} threads",
        args.from_rpm,
        args.to_rpm,
        count,
        args.transient_periods,
        args.record_periods,
        dynamics::RegimeSettings::default().max_transient_periods,
        args.steps_per_period,
        wall,
        threads,
    );
}
