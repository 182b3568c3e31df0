//! `facegear dynamics`: one run of the 6-DOF model, its files and its pictures.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use dynamics::{
    amplitude_spectrum, gear_radius, DynamicsParams, GearRadiusSource, Integrator,
    IntegratorSettings, Model, RegimeSettings, RunLabel, StiffnessTable, NSTATE, STATE_NAMES,
};

use crate::config::ConfigFile;
use crate::plot::Figure;

/// The integrator choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Classical RK4, fixed step T_m / steps-per-period (reproducible default).
    Rk4,
    /// Dormand–Prince 5(4), adaptive, backlash surfaces located as events (accurate).
    Dopri5,
}

/// Integration options shared by `dynamics`, `bifurcation` and `bench`.
#[derive(Debug, Clone, Args)]
pub struct IntegrationArgs {
    /// Integrator.
    #[arg(long, value_enum, default_value = "rk4")]
    pub integrator: IntegratorArg,
    /// RK4 steps per mesh period (dopri5: output samples per period). Left out: 128, raised
    /// where RK4's stability needs more (low speeds); given: refused if too few, with the
    /// number needed.
    #[arg(allow_hyphen_values = true, long)]
    pub steps_per_period: Option<usize>,
    /// Mesh periods integrated before recording.
    #[arg(allow_hyphen_values = true, long, default_value_t = 300)]
    pub transient_periods: usize,
    /// The transient is extended window by window up to this many periods until two
    /// successive record windows agree (non-periodic labels are only given at this limit).
    #[arg(long, default_value_t = 10_000)]
    pub max_transient_periods: usize,
    /// Mesh periods recorded (Poincaré points, statistics, spectrum, Lyapunov).
    #[arg(allow_hyphen_values = true, long, default_value_t = 100)]
    pub record_periods: usize,
    /// dopri5 relative tolerance.
    #[arg(allow_hyphen_values = true, long, default_value = "1e-9")]
    pub rtol: f64,
}

impl IntegrationArgs {
    /// The library settings.
    pub fn settings(&self, record_timeseries: bool) -> IntegratorSettings {
        IntegratorSettings {
            integrator: match self.integrator {
                IntegratorArg::Rk4 => Integrator::Rk4,
                IntegratorArg::Dopri5 => Integrator::Dopri5,
            },
            steps_per_period: self.steps_per_period.unwrap_or(DEFAULT_STEPS_PER_PERIOD),
            auto_steps: self.steps_per_period.is_none(),
            transient_periods: self.transient_periods,
            record_periods: self.record_periods,
            record_timeseries,
            rtol: self.rtol,
            ..IntegratorSettings::default()
        }
    }

    /// The label checks.
    pub fn regime(&self) -> RegimeSettings {
        RegimeSettings {
            max_transient_periods: self.max_transient_periods,
            ..RegimeSettings::default()
        }
    }
}

/// The file of a run's largest dynamic stresses ([`dynamics::DynamicStressRecord`]), written when
/// the table has the FE stress columns.
pub const DYNAMIC_STRESS_JSON: &str = "dynamic_stress.json";

/// RK4 steps per mesh period when `--steps-per-period` is left out.
pub const DEFAULT_STEPS_PER_PERIOD: usize = 128;

/// Arguments of `facegear dynamics`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root):\n  facegear dynamics --config examples/seed-helicopter.toml \\\n    --table examples/seed-helicopter-stiffness-synthetic.csv --speed-rpm 7000 --out out/7000rpm"
)]
pub struct DynamicsArgs {
    /// Configuration file (TOML with `[pinion]`, `[operating]`, `[dynamics]`).
    #[arg(long)]
    pub config: PathBuf,
    /// Mesh-stiffness table (CSV: mesh_phase, k_mesh_n_per_m[, static_te_m]).
    #[arg(long)]
    pub table: PathBuf,
    /// Pinion speed, rpm (overrides the config's operating.pinion_speed_rpm).
    #[arg(allow_hyphen_values = true, long)]
    pub speed_rpm: Option<f64>,
    #[command(flatten)]
    pub integration: IntegrationArgs,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Reads the config (the whole file, validated) and the table, with the files named in errors:
/// N_p, R_p and γ come from the design, R_g from the table's load centre (else from `[dynamics]
/// gear_mean_contact_radius_m`, which is said on stderr).
pub fn load_inputs(config: &Path, table: &Path) -> Result<(DynamicsParams, StiffnessTable)> {
    let cfg = ConfigFile::read(config)?;
    cfg.require_dynamics()?;
    let table_name = table.display().to_string();
    let t = StiffnessTable::from_csv_path(table)
        .with_context(|| format!("reading the stiffness table {table_name}"))?;
    inputs_from(&cfg, t, &table_name)
}

/// The model parameters of a read config and table (`table_name` names the table in messages).
///
/// # Errors
/// The config lacks `[dynamics]` or `[operating]` keys, or its values are out of range.
pub fn inputs_from(
    cfg: &ConfigFile,
    t: StiffnessTable,
    table_name: &str,
) -> Result<(DynamicsParams, StiffnessTable)> {
    cfg.require_dynamics()?;
    let section = cfg.dynamics()?;
    let table_name = table_name.to_string();
    let (rg, source) = gear_radius(&t, &table_name, section, &cfg.file())?;
    match source {
        GearRadiusSource::TableLoadCentre => eprintln!(
            "R_g = {:.4} mm: the load centre of {table_name}",
            rg * 1e3
        ),
        GearRadiusSource::Config => eprintln!(
            "R_g = {:.4} mm from [dynamics] gear_mean_contact_radius_m of {} ({table_name} has no load_centre_radius_m)",
            rg * 1e3,
            cfg.file()
        ),
    }
    let params = DynamicsParams::new(
        &cfg.mesh_geometry(),
        cfg.operating()?,
        section,
        rg,
        &cfg.file(),
    )?;
    Ok((params, t))
}

fn csv_text(header: &[String], rows: impl Iterator<Item = Vec<f64>>) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.serialize(r)?;
    }
    w.into_inner().context("flushing CSV")
}

/// Runs `facegear dynamics`.
pub fn run(args: DynamicsArgs) -> Result<()> {
    run_job(args).map(|_| ())
}

/// Runs `facegear dynamics` and returns the run's summary (the record written to
/// `summary.json`), so `run` takes it from memory rather than from its own file.
pub fn run_job(args: DynamicsArgs) -> Result<dynamics::output::RunSummary> {
    let (params, table) = load_inputs(&args.config, &args.table)?;
    run_job_with(args, params, table)
}

/// As [`run_job`], on the model parameters and the table in memory ([`inputs_from`]; `args.table`
/// names the table): `run` hands over the table it computed without reading its file back.
///
/// # Errors
/// Invalid settings or speed, a failed run, unwritable outputs.
pub fn run_job_with(
    args: DynamicsArgs,
    mut params: DynamicsParams,
    table: StiffnessTable,
) -> Result<dynamics::output::RunSummary> {
    if let Some(n) = args.speed_rpm {
        params = params.with_speed_rpm(n, "--speed-rpm")?;
    }
    let source = args.table.display().to_string();
    let model = Model::new(&params, &table, &source)?;
    let settings = args.integration.settings(true);
    settings.validate()?;
    crate::resources::check_timeseries(
        settings.steps_per_period,
        settings.record_periods,
        crate::resources::total_memory_bytes(),
    )?;
    // The folder is this run's until it returns (a second run into it is refused).
    let _lock = crate::out_dir::OutDirLock::acquire(&args.out)?;
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: params.pinion_speed_rpm,
    };
    let started = Instant::now();
    let (labelled, floquet) = dynamics::run_checked_regime(
        &model,
        &settings,
        &args.integration.regime(),
        &[0.0; NSTATE],
        &label,
    )?;
    let wall = started.elapsed().as_secs_f64();
    let (out, regime) = (&labelled.output, &labelled.regime);
    if regime.steps_per_period > settings.steps_per_period {
        eprintln!(
            "note: rk4 at {} rpm: {} steps per mesh period are beyond RK4's stability limit (highest natural frequency ω_max = {:.1} rad/s, h ≤ {:.3e} s); ran with {} steps per period instead (pass --steps-per-period to choose, at least that many)",
            params.pinion_speed_rpm,
            settings.steps_per_period,
            dynamics::step_choice::highest_natural_frequency_rad_per_s(&model),
            dynamics::step_choice::rk4_step_limit_s(&model),
            regime.steps_per_period
        );
    }
    let ts = out
        .timeseries
        .as_ref()
        .context("the run kept no time series (internal error)")?;
    let dir = &args.out;

    let mut header = vec!["t_s".to_string()];
    header.extend(STATE_NAMES.iter().map(|s| s.to_string()));
    header.push("lambda_m".into());
    header.push("mesh_force_n".into());
    let rows = (0..ts.t_s.len()).map(|i| {
        let mut r = Vec::with_capacity(NSTATE + 3);
        r.push(ts.t_s[i]);
        r.extend_from_slice(&ts.states[i]);
        r.push(ts.lambda_m[i]);
        r.push(ts.mesh_force_n[i]);
        r
    });
    crate::io::write_atomic(&dir.join("timeseries.csv"), &csv_text(&header, rows)?)?;

    let mut header = vec!["period_index".to_string()];
    header.extend(STATE_NAMES.iter().map(|s| s.to_string()));
    header.push("lambda_m".into());
    let p = &out.poincare;
    let rows = (0..p.len()).map(|i| {
        let mut r = vec![p.period_index[i] as f64];
        r.extend_from_slice(&p.states[i]);
        r.push(p.lambda_m[i]);
        r
    });
    crate::io::write_atomic(&dir.join("poincare.csv"), &csv_text(&header, rows)?)?;

    let dt = model.mesh_period_s() / regime.steps_per_period as f64;
    let sp = amplitude_spectrum(&ts.lambda_m, dt, model.mesh_frequency_hz);
    let header: Vec<String> = ["frequency_hz", "mesh_order", "amplitude_m"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let rows = (0..sp.frequency_hz.len())
        .map(|i| vec![sp.frequency_hz[i], sp.mesh_order[i], sp.amplitude[i]]);
    crate::io::write_atomic(&dir.join("spectrum.csv"), &csv_text(&header, rows)?)?;

    let st = &out.statistics;
    let summary = dynamics::output::RunSummary::of_run(
        &model,
        &settings,
        args.integration.max_transient_periods,
        &labelled,
        floquet.as_ref(),
        &sp,
        wall,
    );
    crate::io::write_json_atomic(&dir.join("summary.json"), &summary)?;
    // The dynamic root stress and contact pressure, when the table carries the FE stress
    // columns (fem::stress): the same three numbers a sweep or a map reports at this run.
    let stresses = dynamics::CycleStresses::from_table(&table, &source)?
        .map(|s| s.record(&ts.t_s, &ts.mesh_force_n, model.mesh_frequency_hz));
    if let Some(d) = &stresses {
        crate::io::write_json_atomic(&dir.join(DYNAMIC_STRESS_JSON), d)?;
    }

    // Pictures.
    let um = 1e6;
    let title = format!(
        "{} rpm, f_m = {:.1} Hz: {} ({})",
        crate::axis_ticks::title_number(params.pinion_speed_rpm),
        model.mesh_frequency_hz,
        summary.motion,
        crate::bifurcation_diagram::table_subject(&args.table, &table)
    );
    let show = ts.t_s.len().min(10 * regime.steps_per_period);
    let first = ts.t_s.len() - show;
    let t0 = ts.t_s[first];
    let b_um = model.half_backlash_m * um;
    let span = (ts.t_s[ts.t_s.len() - 1] - t0) * 1e3;
    Figure::new(
        &format!("Mesh deflection λ(t), last 10 mesh periods — {title}"),
        "t − t₀ (ms)",
        "λ (µm)",
    )
    .line(
        "λ",
        (first..ts.t_s.len())
            .map(|i| ((ts.t_s[i] - t0) * 1e3, ts.lambda_m[i] * um))
            .collect(),
    )
    .line("+b", vec![(0.0, b_um), (span, b_um)])
    .line("−b", vec![(0.0, -b_um), (span, -b_um)])
    .save(&dir.join("time_history"))?;
    Figure::new(&format!("Phase plane — {title}"), "λ (µm)", "λ' (m/s)")
        .line(
            "recorded periods",
            ts.lambda_m
                .iter()
                .zip(&ts.lambda_rate_m_per_s)
                .map(|(l, d)| (l * um, *d))
                .collect(),
        )
        .dots(
            "Poincaré points",
            p.lambda_m
                .iter()
                .zip(&p.lambda_rate_m_per_s)
                .map(|(l, d)| (l * um, *d))
                .collect(),
            4,
        )
        .save(&dir.join("phase_plane"))?;
    Figure::new(
        &format!("Poincaré map (t = k·T_m) — {title}"),
        "λ (µm)",
        "λ' (m/s)",
    )
    .dots(
        "",
        p.lambda_m
            .iter()
            .zip(&p.lambda_rate_m_per_s)
            .map(|(l, d)| (l * um, *d))
            .collect(),
        3,
    )
    .save(&dir.join("poincare"))?;
    let max_order = 8.0;
    Figure::new(
        &format!(
            "Spectrum of λ (Hann window, Δf = {:.2} Hz) — {title}",
            sp.resolution_hz
        ),
        "frequency / mesh frequency (mesh orders)",
        "amplitude (µm)",
    )
    .line(
        "",
        (0..sp.mesh_order.len())
            .filter(|&i| sp.mesh_order[i] <= max_order)
            .map(|i| (sp.mesh_order[i], sp.amplitude[i] * um))
            .collect(),
    )
    .x_range(0.0, max_order)
    .save(&dir.join("spectrum"))?;

    println!(
        "{} rpm: {} (λ₁ = {} 1/s, 0–1 test K = {}, after {} transient periods{}, accuracy check {}: {}{}), λ rms {:.3} µm, contact loss {:.1} %, max mesh force {:.0} N (dynamic factor {}); wrote {}",
        params.pinion_speed_rpm,
        summary.motion,
        summary
            .lyapunov_per_s
            .map_or("n/a".to_string(), |v| format!("{v:.1}")),
        summary
            .zero_one_k
            .map_or("n/a".to_string(), |v| format!("{v:.2}")),
        summary.transient_periods_used,
        match model.cycles {
            1 => String::new(),
            c => format!(
                " (a period, a Poincaré point and a P-n label count pinion revolutions: the table spans {c} mesh cycles)"
            ),
        },
        summary.accuracy_check.refined,
        summary.accuracy_check.refined_motion,
        floquet_words(&regime.window_motion, floquet.as_ref()),
        st.lambda_rms_m * um,
        100.0 * st.contact_loss_fraction,
        st.max_mesh_force_n,
        st.dynamic_factor
            .map_or("n/a".to_string(), |v| format!("{v:.2}")),
        dir.display()
    );
    if let Some(d) = stresses {
        let mpa = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{:.1} MPa", v * 1e-6));
        let ratio = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{v:.3}"));
        println!(
            "dynamic stresses (max over the record): root pinion {}, gear {}, contact pressure {}; the table's static max {}, {}, {} (ratios {}, {}, {}); wrote {}",
            mpa(d.dynamic_root_stress_pinion_pa),
            mpa(d.dynamic_root_stress_gear_pa),
            mpa(d.dynamic_contact_pressure_pa),
            mpa(d.static_root_stress_pinion_pa),
            mpa(d.static_root_stress_gear_pa),
            mpa(d.static_contact_pressure_pa),
            ratio(d.root_stress_factor_pinion),
            ratio(d.root_stress_factor_gear),
            ratio(d.contact_pressure_factor),
            dir.join(DYNAMIC_STRESS_JSON).display()
        );
    }
    Ok(summary)
}

/// The Floquet check of a P-n label in words, for the run's line (empty for other labels).
fn floquet_words(window: &dynamics::Motion, floquet: Option<&dynamics::FloquetCheck>) -> String {
    let Some(f) = floquet else {
        return String::new();
    };
    let mu = f
        .max_abs_multiplier
        .map_or("n/a".to_string(), |m| format!("{m:.4}"));
    match f.status {
        dynamics::FloquetStatus::Stable => format!(", shot orbit stable, max |μ| = {mu}"),
        dynamics::FloquetStatus::ShorterPeriod => format!(
            "; the window's {window} refused: its shot orbit repeats after {} mesh cycle(s), max |μ| = {mu}",
            f.orbit_period_mesh_cycles.unwrap_or(0)
        ),
        status => format!(
            "; the window's {window} refused: shot orbit {}, max |μ| = {mu}",
            status.name()
        ),
    }
}
