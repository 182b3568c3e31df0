//! `facegear bifurcation`: a parameter sweep, written value by value as it finishes, with
//! shards, resume, and the bifurcation diagram with its regimes shaded and labelled.
//!
//! Files in `--out`: `sweep.json` (what was swept), `bifurcation.csv` (`param,attractor,lambda_m`,
//! one row per Poincaré point), `regimes.csv` (`param,attractor,attractors,basin_share,…`, one
//! row per value and attractor), `final_states.csv` (each attractor's final state, for
//! `--continuation --resume`), `bifurcation.png`/`.svg`. An attractor's rows are appended
//! (bifurcation and final state first, its regimes row last, so a regimes row marks a finished
//! attractor and a value is finished when all its `attractors` rows are there); at the end the
//! files are rewritten sorted by the parameter and the attractor.

use std::collections::BTreeMap;
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{bail, Context, Result};
use clap::Args;
use dynamics::sweep_store::{bifurcation_lines, regime_line, regime_row, state_line};
use dynamics::{run_sweep, ModelParam, Shard, SweepPoint, SweepSpec};

use super::dynamics::{load_inputs, IntegrationArgs};
pub use crate::bifurcation_diagram::plot_diagram;
pub use crate::param_arg::ParamArg;

/// Arguments of `facegear bifurcation`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root):\n  facegear bifurcation --config examples/seed-helicopter.toml \\\n    --table examples/seed-helicopter-stiffness-synthetic.csv \\\n    --param speed-rpm --from 1000 --to 12000 --steps 300 --out out/speed"
)]
pub struct BifurcationArgs {
    /// Configuration file.
    #[arg(long)]
    pub config: PathBuf,
    /// Mesh-stiffness table.
    #[arg(long)]
    pub table: PathBuf,
    /// The swept parameter.
    #[arg(long, value_enum)]
    pub param: ParamArg,
    /// First value, in the parameter's unit (rpm, N/m, N·m, 1 or m).
    #[arg(allow_hyphen_values = true, long)]
    pub from: f64,
    /// Last value, in the parameter's unit.
    #[arg(allow_hyphen_values = true, long)]
    pub to: f64,
    /// Number of values, both ends included.
    #[arg(allow_hyphen_values = true, long)]
    pub steps: usize,
    /// Start each value from the previous value's final state (sequential, in sweep order).
    #[arg(long)]
    pub continuation: bool,
    /// K initial states per value: rest, the slow up- and down-sweep states, K − 3 random
    /// states; every distinct attractor is reported with its basin share.
    #[arg(long, default_value_t = 1, conflicts_with = "continuation")]
    pub starts: usize,
    /// Run only shard I/N (0-based I): the values i with i mod N = I.
    #[arg(long)]
    pub shard: Option<String>,
    /// Skip the values already in --out (an interrupted run goes on where it stopped); every
    /// kept row is checked first and the values it cannot trust are run again.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Replace the sweep that --out holds (without it, a folder holding a sweep is refused).
    #[arg(long)]
    pub force: bool,
    /// Pinion speed when another parameter is swept, rpm (overrides the config's
    /// `[operating]` pinion_speed_rpm; not allowed with `--param speed-rpm`).
    #[arg(allow_hyphen_values = true, long)]
    pub speed_rpm: Option<f64>,
    #[command(flatten)]
    pub integration: IntegrationArgs,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

pub use dynamics::sweep_store::{
    SweepData, SweepRecord, BIFURCATION, FINAL_STATES, REGIMES, REGIME_INTERVALS, SWEEP,
};

/// The text of a sweep file, if it exists.
fn read_if_exists(path: &Path) -> Result<Option<(String, String)>> {
    if !path.exists() {
        return Ok(None);
    }
    Ok(Some((
        path.display().to_string(),
        crate::io::read_text(path)?,
    )))
}

/// Reads a sweep folder's three data files (missing files are empty;
/// [`SweepData::from_texts`]), warning about the `regimes.csv` rows it leaves out.
pub fn read_sweep(dir: &Path) -> Result<SweepData> {
    let rp = dir.join(REGIMES);
    let [r, b, f] =
        [rp.clone(), dir.join(BIFURCATION), dir.join(FINAL_STATES)].map(|p| read_if_exists(&p));
    let (r, b, f) = (r?, b?, f?);
    fn named(x: &Option<(String, String)>) -> Option<(&str, String)> {
        x.as_ref().map(|(n, t)| (n.as_str(), t.clone()))
    }
    let (data, ignored) = SweepData::from_texts(named(&r), named(&b), named(&f))?;
    for i in ignored {
        eprintln!(
            "warning: {}: row {} ignored: {}",
            rp.display(),
            i.row,
            i.reason
        );
    }
    Ok(data)
}

/// Writes a sweep's files sorted by the parameter (atomically) and its diagram.
pub fn write_sorted(
    dir: &Path,
    data: &mut SweepData,
    param: ModelParam,
    table: Option<&str>,
) -> Result<()> {
    for (name, text) in data.sorted_files()? {
        crate::io::write_atomic(&dir.join(name), text.as_bytes())?;
    }
    plot_diagram(dir, data, param, table)
}

/// Parses `sweep.json` of a folder.
pub fn read_record(dir: &Path) -> Result<SweepRecord> {
    let path = dir.join(SWEEP);
    let text = crate::io::read_text(&path)?;
    serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

/// The param enum of a record.
pub fn record_param(r: &SweepRecord) -> Result<ModelParam> {
    Ok(r.param()?)
}

/// Runs `facegear bifurcation`; returns the sweep's intervals of equal regime.
pub fn run(args: BifurcationArgs) -> Result<Vec<dynamics::RegimeInterval>> {
    let (params, table) = load_inputs(&args.config, &args.table)?;
    run_with(args, params, &table).map(|s| s.intervals)
}

/// What a sweep found: its intervals of equal regime and its rows (sorted by the parameter), as
/// written to the folder.
#[derive(Debug)]
pub struct SweepResult {
    /// The intervals of equal regime ([`dynamics::regime_intervals()`]).
    pub intervals: Vec<dynamics::RegimeInterval>,
    /// The sweep's rows.
    pub data: SweepData,
}

/// As [`run`], on the model parameters and the table in memory
/// ([`super::dynamics::inputs_from`]; `args.table` names the table): `run` hands over the table
/// it computed, and takes the rows for the continuation's picture, without reading files back.
///
/// # Errors
/// Invalid flags, a folder holding another sweep, a failed write.
pub fn run_with(
    args: BifurcationArgs,
    mut params: dynamics::DynamicsParams,
    table: &dynamics::StiffnessTable,
) -> Result<SweepResult> {
    if let Some(n) = args.speed_rpm {
        if args.param == ParamArg::SpeedRpm {
            bail!("--speed-rpm sets the speed when another parameter is swept; a speed sweep takes its speeds from --from/--to");
        }
        params = params.with_speed_rpm(n, "--speed-rpm")?;
    }
    let shard: Option<Shard> = args
        .shard
        .as_deref()
        .map(str::parse)
        .transpose()
        .context("--shard")?;
    let param = args.param.param();
    let spec = SweepSpec {
        param,
        from: args.from,
        to: args.to,
        steps: args.steps,
        continuation: args.continuation,
        shard,
        starts: args.starts,
    };
    let values = spec.values()?;
    let settings = args.integration.settings(false);
    settings.validate()?;
    let record = SweepRecord {
        param: param.name().into(),
        from: args.from,
        to: args.to,
        steps: args.steps,
        continuation: args.continuation,
        shard: args.shard.clone(),
        settings: settings.clone(),
        speed_rpm: args.speed_rpm,
        regime: Some(args.integration.regime()),
        starts: Some(args.starts),
        table: Some(crate::bifurcation_diagram::table_subject(
            &args.table,
            table,
        )),
    };
    let dir = &args.out;
    // The folder is this run's until it returns (a second run into it is refused).
    let _lock = crate::out_dir::OutDirLock::acquire(dir)?;
    let checked = crate::sweep_folder::claim(
        dir,
        &record,
        &values,
        &spec.shard_indices(),
        args.resume,
        args.force,
    )?;
    let done = checked.done;
    let mut kept = checked.kept;
    crate::io::write_json_atomic(&dir.join(SWEEP), &record)?;
    // Start the append files from what is kept (drops rows of a value cut by a kill).
    write_sorted(dir, &mut kept, param, record.table.as_deref())?;
    let open = |name: &str| {
        OpenOptions::new()
            .append(true)
            .open(dir.join(name))
            .with_context(|| format!("opening {} for appending", dir.join(name).display()))
    };
    let files = Mutex::new((open(BIFURCATION)?, open(FINAL_STATES)?, open(REGIMES)?));
    let todo = spec
        .shard_indices()
        .iter()
        .filter(|i| !done.contains_key(i))
        .count();
    let pb = crate::progress::bar(todo as u64, &format!("{} values", param.name()));
    let write_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    let failures = Mutex::new(0usize);
    let source = args.table.display().to_string();
    run_sweep(
        &params,
        table,
        &source,
        &spec,
        &settings,
        &args.integration.regime(),
        &done,
        |p: SweepPoint| {
            let bif = bifurcation_lines(&p);
            let fin = p
                .final_state
                .map(|s| state_line(p.value, p.attractor, &s))
                .unwrap_or_default();
            if let Some(e) = &p.error {
                pb.println(format!(
                    "warning: {} = {}: failed: {e}",
                    param.name(),
                    p.value
                ));
                if let Ok(mut n) = failures.lock() {
                    *n += 1;
                }
            }
            let result = (|| -> Result<()> {
                let reg = regime_line(&regime_row(&p))?;
                let mut f = files
                    .lock()
                    .map_err(|_| anyhow::anyhow!("writer lock poisoned"))?;
                f.0.write_all(bif.as_bytes())?;
                f.0.flush()?;
                f.1.write_all(fin.as_bytes())?;
                f.1.flush()?;
                f.2.write_all(reg.as_bytes())?;
                f.2.flush()?;
                Ok(())
            })();
            if let Err(e) = result {
                if let Ok(mut slot) = write_error.lock() {
                    slot.get_or_insert(e.context(format!("writing results to {}", dir.display())));
                }
            }
            pb.inc(1);
        },
    )?;
    pb.finish_and_clear();
    if let Some(e) = write_error.into_inner().ok().flatten() {
        return Err(e);
    }
    drop(files);
    let mut data = read_sweep(dir)?;
    write_sorted(dir, &mut data, param, record.table.as_deref())?;
    // The intervals of equal regime, from the rows in memory; a shard's values interleave with
    // the other shards', so only a whole sweep (or `merge`) writes them.
    let intervals = dynamics::regime_intervals(&data.regimes);
    if record.shard.is_none() {
        crate::io::write_atomic(
            &dir.join(REGIME_INTERVALS),
            dynamics::intervals_csv(
                &crate::commands::regime_map::column(param.name()),
                &intervals,
            )
            .as_bytes(),
        )?;
    }
    let fails = failures.into_inner().unwrap_or(0);
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let per_value = dynamics::value_regimes(&data.regimes);
    for (_, m) in &per_value {
        *counts.entry(m.clone()).or_default() += 1;
    }
    println!(
        "{} values ({} run now, {} failed); regimes: {}; wrote {}",
        per_value.len(),
        todo,
        fails,
        counts
            .iter()
            .map(|(k, v)| format!("{k} ×{v}"))
            .collect::<Vec<_>>()
            .join(", "),
        dir.display()
    );
    Ok(SweepResult { intervals, data })
}
