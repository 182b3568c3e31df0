//! Progress bars for long work (sweeps, mesh positions): a bar with the rate and the time left,
//! and a spinner with the elapsed time for a stage whose steps the library does not count.

use std::collections::HashMap;
use std::sync::Mutex;
use std::time::Duration;

use fem::progress::{Observer, Stage};
use indicatif::{ProgressBar, ProgressState, ProgressStyle};

/// A rate in plain units: whole items per second from 10/s up (`115/s`), one decimal below
/// (`2.5/s`), and the seconds per item below one a second (`4.2 s each`); nothing before the
/// first item (indicatif's rate is 0 or not finite then).
pub fn rate_text(per_sec: f64) -> String {
    if !per_sec.is_finite() || per_sec <= 0.0 {
        String::new()
    } else if per_sec >= 9.95 {
        format!("{per_sec:.0}/s")
    } else if per_sec >= 0.995 {
        format!("{per_sec:.1}/s")
    } else {
        format!("{:.1} s each", 1.0 / per_sec)
    }
}

/// [`rate_text`] with the unit counted: `12 positions/s`, `2.5 load points/s`, `4.2 s per
/// position` (`unit` plural, its singular without the final s).
pub fn rate_text_in(per_sec: f64, unit: &str) -> String {
    if !per_sec.is_finite() || per_sec <= 0.0 {
        String::new()
    } else if per_sec >= 0.995 {
        let t = rate_text(per_sec);
        format!("{} {unit}/s", t.trim_end_matches("/s"))
    } else {
        format!("{:.1} s per {}", 1.0 / per_sec, unit.trim_end_matches('s'))
    }
}

/// A progress bar over `len` items of `what` (e.g. "speed values"), drawn on stderr.
///
/// indicatif hides the bar when stderr is not a terminal (CI, redirected output), so logs stay clean.
pub fn bar(len: u64, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    let style = ProgressStyle::with_template(
        "{msg:>14} [{elapsed_precise}] [{wide_bar}] {pos}/{len} {rate} · {eta} left",
    )
    .map(|s| {
        s.with_key(
            "rate",
            |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = w.write_str(&rate_text(state.per_sec()));
            },
        )
    })
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .progress_chars("=> ");
    pb.set_style(style);
    pb.set_message(what.to_string());
    pb
}

/// A bar over `len` units of `what`, its rate in those units (`340 load points/s`).
pub fn bar_in(len: u64, what: &str, unit: &'static str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    let style = ProgressStyle::with_template(
        "{msg:>14} [{elapsed_precise}] [{wide_bar}] {pos}/{len} {rate} · {eta} left",
    )
    .map(|s| {
        s.with_key(
            "rate",
            move |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = w.write_str(&rate_text_in(state.per_sec(), unit));
            },
        )
    })
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .progress_chars("=> ");
    pb.set_style(style);
    pb.set_message(what.to_string());
    pb
}

/// One bar per stage of an FE job (`fem::progress`): FE meshes and factorization in bodies,
/// compliance in load points, positions per cycle, each with its rate and time left; a stage
/// that starts again (the next case's positions) starts its bar again.
#[derive(Default)]
pub struct StageBars {
    bars: Mutex<HashMap<Stage, ProgressBar>>,
}

impl StageBars {
    /// No bar yet.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Observer for StageBars {
    fn progress(&self, stage: Stage, done: u64, total: u64) {
        let Ok(mut bars) = self.bars.lock() else {
            return;
        };
        let pb = bars
            .entry(stage)
            .or_insert_with(|| bar_in(total, stage.name(), stage.unit()));
        if done == 0 {
            pb.reset();
        }
        pb.set_length(total);
        pb.set_position(done);
        if total > 0 && done >= total {
            pb.finish_and_clear();
        }
    }
}

/// A spinner with the elapsed time for one stage of work that reports no count (the FE bodies'
/// meshing, factorization and compliance inside one library call), drawn on stderr and hidden
/// when stderr is not a terminal. `finish` it with what the stage did.
pub fn stage(what: &str) -> ProgressBar {
    let pb = ProgressBar::new_spinner();
    let style = ProgressStyle::with_template("{msg:>14} [{elapsed_precise}] {spinner}")
        .unwrap_or_else(|_| ProgressStyle::default_spinner());
    pb.set_style(style);
    pb.set_message(what.to_string());
    pb.enable_steady_tick(Duration::from_millis(200));
    pb
}
