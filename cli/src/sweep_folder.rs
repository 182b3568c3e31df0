//! Who may write into a sweep folder: a sweep starts only in a folder that holds no sweep, goes
//! on with `--resume` only in a folder holding the same sweep (after [`check_folder`] has
//! checked every kept row), and replaces another sweep only with `--force`.

use std::path::Path;

use anyhow::{bail, Context, Result};

use crate::commands::bifurcation::{read_record, SweepRecord, SWEEP};
use crate::sweep_check::{check_folder, Checked};

/// How many lines of a list a message shows before "… and N more".
const SHOWN: usize = 12;

/// One line describing a sweep record ([`SweepRecord::describe`]).
pub fn describe(r: &SweepRecord) -> String {
    r.describe()
}

/// Whether `dir` holds any file of a sweep.
pub fn holds_sweep(dir: &Path) -> bool {
    crate::folder_outputs::SWEEP_OUTPUTS.holds_run(dir)
}

/// Removes the sweep files of `dir` (for `--force`): the data, the record and the pictures and
/// interval table drawn from them ([`crate::folder_outputs::SWEEP_OUTPUTS`]).
///
/// # Errors
/// A file exists and cannot be removed.
pub fn remove_sweep(dir: &Path) -> Result<()> {
    crate::folder_outputs::SWEEP_OUTPUTS.remove(dir).map(|_| ())
}

/// Claims the (locked) folder `dir` for the sweep `record` with the grid `values` and the
/// shard's indices, and returns what it may keep: nothing for a new sweep or with `force`, the
/// checked rows with `resume`.
///
/// # Errors
/// The folder holds a sweep and neither `resume` nor `force` is given; with `resume`, it holds
/// another sweep or sweep data without its `sweep.json`; a file cannot be read or removed.
pub fn claim(
    dir: &Path,
    record: &SweepRecord,
    values: &[f64],
    shard_indices: &[usize],
    resume: bool,
    force: bool,
) -> Result<Checked> {
    // A regime map's folder, like a sweep's for the map, is taken only with --force, which
    // removes every file of the map.
    let map = crate::folder_outputs::REGIME_MAP_OUTPUTS;
    if map.holds_run(dir) {
        if !force {
            bail!(
                "{} holds a regime map; write the sweep into another folder, or pass --force to replace it",
                dir.display()
            );
        }
        map.remove(dir)?;
    }
    if !holds_sweep(dir) {
        return Ok(Checked::default());
    }
    if force {
        eprintln!(
            "note: {}: replacing the sweep it holds (--force)",
            dir.display()
        );
        remove_sweep(dir)?;
        return Ok(Checked::default());
    }
    if !dir.join(SWEEP).exists() {
        bail!(
            "{} holds sweep data but no {SWEEP}, so its rows cannot be checked against this sweep; \
             pass --force to replace them or choose another --out",
            dir.display()
        );
    }
    let old = read_record(dir).with_context(|| {
        format!(
            "{} holds an unreadable {SWEEP} (--force replaces the folder's sweep)",
            dir.display()
        )
    })?;
    if resume && old.regime.is_none() {
        bail!(
            "{}: written before labels were checked (no `regime` in it): its labels cannot be \
             mixed with checked ones; use another --out, or --force to replace it",
            dir.join(SWEEP).display()
        );
    }
    if resume && old.starts.is_none() {
        bail!(
            "{}: written before attractors were numbered (no `starts` in it): its files lack the \
             `attractor` column; use another --out, or --force to replace it",
            dir.join(SWEEP).display()
        );
    }
    let same = old.same_sweep(record) && old.shard == record.shard;
    if !resume {
        bail!(
            "{} already holds {} sweep ({}); pass --resume to continue it{} or --force to replace it",
            dir.display(),
            if same { "this" } else { "another" },
            describe(&old),
            if same { "" } else { " (with its own arguments)" }
        );
    }
    if !same {
        bail!(
            "{}: holds a different sweep ({}; this run is {}); use another --out, or --force to replace it",
            dir.join(SWEEP).display(),
            describe(&old),
            describe(record)
        );
    }
    let checked = check_folder(dir, values, shard_indices, record.settings.record_periods)?;
    report(dir, record, values, shard_indices.len(), &checked);
    Ok(checked)
}

/// Says what `--resume` keeps, what it re-runs and why, and which lines it dropped.
fn report(dir: &Path, record: &SweepRecord, values: &[f64], total: usize, c: &Checked) {
    let rerun = c.untrusted.len();
    eprintln!(
        "resume {}: {} of {total} values kept, {rerun} re-run because their rows cannot be trusted, {} not run yet",
        dir.display(),
        c.done.len(),
        total - c.done.len() - rerun
    );
    for (k, (i, why)) in c.untrusted.iter().enumerate() {
        if k == SHOWN {
            eprintln!("  … and {} more values re-run", rerun - SHOWN);
            break;
        }
        eprintln!("  re-run {} = {}: {why}", record.param, values[*i]);
    }
    for (k, line) in c.stray_lines.iter().enumerate() {
        if k == SHOWN {
            eprintln!("  … and {} more lines dropped", c.stray_lines.len() - SHOWN);
            break;
        }
        eprintln!("  dropped {line}");
    }
}
