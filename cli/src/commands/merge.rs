//! `facegear merge DIR... --out DIR`: joins the shards of one sweep into one sweep folder (or the
//! shards of one regime map, [`crate::regime_map_store::merge`]).
//!
//! Every shard's rows are checked as `--resume` checks them (parse, parameter on the grid and in
//! the shard, Poincaré points per value); a shard with a row that cannot be trusted is refused,
//! naming the value and why. A merge that would miss values exits with an error listing them
//! (and the shards they belong to) unless `--allow-partial`.

use std::collections::BTreeSet;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use dynamics::{Shard, SweepSpec};

use super::bifurcation::{read_record, record_param, write_sorted, SweepData, SweepRecord};
use crate::sweep_check::check_folder;

/// Arguments of `facegear merge`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root): a sweep in two shards, then joined\n  facegear bifurcation --config examples/seed-helicopter.toml \\\n    --table examples/seed-helicopter-stiffness-synthetic.csv \\\n    --param speed-rpm --from 6000 --to 8000 --steps 8 --shard 0/2 --out out/sweep/shard-0\n  facegear bifurcation --config examples/seed-helicopter.toml \\\n    --table examples/seed-helicopter-stiffness-synthetic.csv \\\n    --param speed-rpm --from 6000 --to 8000 --steps 8 --shard 1/2 --out out/sweep/shard-1\n  facegear merge out/sweep/shard-0 out/sweep/shard-1 --out out/sweep/merged"
)]
pub struct MergeArgs {
    /// The shard folders (outputs of `facegear bifurcation --shard I/N`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder of the merged sweep.
    #[arg(long)]
    pub out: PathBuf,
    /// Write the merge even when values of the sweep are in none of the shards.
    #[arg(long)]
    pub allow_partial: bool,
    /// Replace the sweep that --out holds.
    #[arg(long)]
    pub force: bool,
}

/// The sweep a record describes: its grid and the indices of its shard.
fn grid(rec: &SweepRecord) -> Result<(Vec<f64>, Vec<usize>)> {
    let shard: Option<Shard> = rec.shard.as_deref().map(str::parse).transpose()?;
    let spec = SweepSpec {
        param: record_param(rec)?,
        from: rec.from,
        to: rec.to,
        steps: rec.steps,
        continuation: rec.continuation,
        shard,
        starts: rec.starts.unwrap_or(1),
    };
    Ok((spec.values()?, spec.shard_indices()))
}

/// Runs `facegear merge`.
pub fn run(args: MergeArgs) -> Result<()> {
    let out_abs = std::path::absolute(&args.out).unwrap_or(args.out.clone());
    for dir in &args.dirs {
        if std::path::absolute(dir).is_ok_and(|d| d == out_abs) {
            bail!(
                "--out {} is also one of the shards to merge; merge into another folder",
                args.out.display()
            );
        }
    }
    if super::regime_map::holds_map(&args.dirs[0]) {
        return crate::regime_map_store::merge(
            &args.dirs,
            &args.out,
            args.allow_partial,
            args.force,
        );
    }
    let first = read_record(&args.dirs[0])?;
    let param = record_param(&first)?;
    let (values, _) = grid(&first)?;
    let mut all = SweepData::default();
    let mut seen: BTreeSet<usize> = BTreeSet::new();
    for dir in &args.dirs {
        let rec = read_record(dir)?;
        if !rec.same_sweep(&first) {
            bail!(
                "{}: a different sweep than {} (parameter, range, values, speed or integration settings differ)",
                dir.display(),
                args.dirs[0].display()
            );
        }
        let (_, indices) = grid(&rec).with_context(|| format!("{}: sweep.json", dir.display()))?;
        let c = check_folder(dir, &values, &indices, rec.settings.record_periods)?;
        if let Some((i, why)) = c.untrusted.iter().next() {
            bail!(
                "{}: {} of its values cannot be trusted (first: {} = {}: {why}); run `facegear bifurcation … --resume` on that shard first",
                dir.display(),
                c.untrusted.len(),
                rec.param,
                values[*i]
            );
        }
        if let Some(line) = c.stray_lines.first() {
            bail!(
                "{}: {} lines belong to no value of the shard (first: {line}); repair or re-run that shard",
                dir.display(),
                c.stray_lines.len()
            );
        }
        for &i in c.done.keys() {
            if !seen.insert(i) {
                bail!(
                    "{}: value {} = {} is also in another shard",
                    dir.display(),
                    rec.param,
                    values[i]
                );
            }
        }
        all.bifurcation.extend(c.kept.bifurcation);
        all.final_states.extend(c.kept.final_states);
        all.regimes.extend(c.kept.regimes);
    }
    let missing: Vec<usize> = (0..first.steps).filter(|i| !seen.contains(i)).collect();
    if !missing.is_empty() && !args.allow_partial {
        let shown: Vec<String> = missing
            .iter()
            .take(20)
            .map(|&i| format!("{} (index {i})", values[i]))
            .collect();
        let more = missing.len().saturating_sub(20);
        let count = first
            .shard
            .as_deref()
            .and_then(|s| s.parse::<Shard>().ok())
            .map_or(1, |s| s.count);
        let shards: BTreeSet<usize> = missing.iter().map(|i| i % count).collect();
        bail!(
            "{} of {} values are in none of the shards: {}{}; they belong to shard{} {} of {count}: \
             run or resume {}, or pass --allow-partial to merge without them",
            missing.len(),
            first.steps,
            shown.join(", "),
            if more > 0 { format!(", … and {more} more") } else { String::new() },
            if shards.len() == 1 { "" } else { "s" },
            shards.iter().map(|s| format!("{s}/{count}")).collect::<Vec<_>>().join(", "),
            if shards.len() == 1 { "it" } else { "them" }
        );
    }
    let _lock = crate::out_dir::OutDirLock::acquire(&args.out)?;
    let mut rec = first.clone();
    rec.shard = None;
    crate::sweep_folder::claim(&args.out, &rec, &values, &[], false, args.force)?;
    crate::io::write_json_atomic(&args.out.join("sweep.json"), &rec)?;
    write_sorted(&args.out, &mut all, param, rec.table.as_deref())?;
    crate::io::write_atomic(
        &args.out.join(super::bifurcation::REGIME_INTERVALS),
        dynamics::intervals_csv(
            &crate::commands::regime_map::column(param.name()),
            &dynamics::regime_intervals(&all.regimes),
        )
        .as_bytes(),
    )?;
    if !missing.is_empty() {
        eprintln!(
            "warning: --allow-partial: {} of {} values are in none of the shards",
            missing.len(),
            rec.steps
        );
    }
    println!(
        "merged {} folders: {} of {} values, {} Poincaré points; wrote {}",
        args.dirs.len(),
        all.regimes.len(),
        rec.steps,
        all.bifurcation.len(),
        args.out.display()
    );
    Ok(())
}
