//! The check of a sweep folder's rows on disk ([`dynamics::sweep_store::check`]): the three
//! files read (a missing one is empty) and handed to the library's verdict.

use std::path::Path;

use anyhow::Result;
pub use dynamics::sweep_store::check::Checked;
use dynamics::sweep_store::check::{check_sweep, SweepTexts};

use crate::commands::bifurcation::{BIFURCATION, FINAL_STATES, REGIMES};

/// The text of a file, or empty if the file does not exist.
fn text_of(path: &Path) -> Result<String> {
    if !path.exists() {
        return Ok(String::new());
    }
    crate::io::read_text(path)
}

/// Checks the rows of the sweep folder `dir` against its grid `values`, the indices of its shard
/// and the Poincaré points per successful value (`record_periods`).
///
/// # Errors
/// A file exists but cannot be read.
pub fn check_folder(
    dir: &Path,
    values: &[f64],
    shard_indices: &[usize],
    record_periods: usize,
) -> Result<Checked> {
    let paths = [REGIMES, BIFURCATION, FINAL_STATES].map(|f| dir.join(f));
    let names = paths.clone().map(|p| p.display().to_string());
    let [r, b, f] = paths.map(|p| text_of(&p));
    let (r, b, f) = (r?, b?, f?);
    let files = SweepTexts {
        regimes: (&names[0], &r),
        bifurcation: (&names[1], &b),
        final_states: (&names[2], &f),
    };
    Ok(check_sweep(files, values, shard_indices, record_periods))
}
