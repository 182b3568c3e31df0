//! `facegear bench`: RK4 steps per second per core on a model, and the wall time of a speed
//! sweep on all cores (the figures the README records).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use dynamics::{
    run_sweep, simulate, IntegratorSettings, Model, ModelParam, RunLabel, SweepSpec, NSTATE,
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
        allow_negative_numbers = true,
        long = "steps",
        visible_alias = "sweep-values",
        default_value_t = 600
    )]
    pub sweep_values: usize,
    /// First speed of the sweep, rpm, as `bifurcation --from` (`--from-rpm` is the spelling of
    /// earlier versions).
    #[arg(
        allow_negative_numbers = true,
        long = "from",
        visible_alias = "from-rpm",
        default_value_t = 1000.0
    )]
    pub from_rpm: f64,
    /// Last speed of the sweep, rpm, as `bifurcation --to` (`--to-rpm` is the spelling of
    /// earlier versions).
    #[arg(
        allow_negative_numbers = true,
        long = "to",
        visible_alias = "to-rpm",
        default_value_t = 12000.0
    )]
    pub to_rpm: f64,
    /// Steps per mesh period.
    #[arg(allow_negative_numbers = true, long, default_value_t = 128)]
    pub steps_per_period: usize,
    /// Transient periods of each sweep value.
    #[arg(allow_negative_numbers = true, long, default_value_t = 300)]
    pub transient_periods: usize,
    /// Recorded periods of each sweep value.
    #[arg(allow_negative_numbers = true, long, default_value_t = 100)]
    pub record_periods: usize,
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
        let mut steps = 0;
        for _ in 0..3 {
            let t = Instant::now();
            let out = simulate(&model, &settings, &[0.0; NSTATE], &label)?;
            best = best.min(t.elapsed().as_secs_f64());
            steps = out.steps;
        }
        println!(
            "{what}: {:.2} million steps/s on one core ({} steps in {:.3} s, best of 3, {} steps/period, {} rpm)",
            steps as f64 / best / 1e6,
            steps,
            best,
            args.steps_per_period,
            params.pinion_speed_rpm
        );
    }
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
    println!(
        "speed sweep {}..{} rpm, {} labelled values (≥ {} transient periods, two record windows of {} periods that must agree, the transient extended up to {} periods, and the accuracy re-run at 2× steps), {} steps/period: {:.2} s wall on {} threads",
        args.from_rpm,
        args.to_rpm,
        count.into_inner(),
        args.transient_periods,
        args.record_periods,
        dynamics::RegimeSettings::default().max_transient_periods,
        args.steps_per_period,
        wall,
        threads,
    );
    Ok(())
}
