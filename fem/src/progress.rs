//! Progress of long FE work, stage by stage, for whoever shows it (the CLI draws one bar per
//! stage): an [`Observer`] is told `done` of `total` units of a [`Stage`] as they complete.
//! The default is to ignore it ([`NoProgress`]). Reports come per body, per block of 64 load
//! points and per solved position (from rayon's threads), never from an inner loop.
//!
//! The observer is also asked, between the job's units of work (before each (float, torque)
//! case of [`crate::job::stiffness::run_stiffness`]), whether to stop
//! ([`Observer::stop_requested`]): a Python binding that watches for Ctrl-C, a GUI's Stop
//! button. The job then returns [`crate::error::FemError::Stopped`]; the work already running
//! (the FE compliance, one case) finishes first.

use std::sync::atomic::{AtomicU64, Ordering};

/// A stage of an FE stiffness run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Meshing both bodies (units: bodies).
    Bodies,
    /// The sparse Cholesky factorization of both bodies (units: bodies).
    Factorization,
    /// The flank compliance of both bodies, solved in blocks of load points (units: load
    /// points; the total grows as each body, built in parallel, registers its grid).
    Compliance,
    /// The contact solution at each mesh position of one cycle (units: positions).
    Positions,
}

impl Stage {
    /// What the stage does, for a label.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Bodies => "FE meshes",
            Stage::Factorization => "factorization",
            Stage::Compliance => "compliance",
            Stage::Positions => "positions",
        }
    }

    /// The unit the stage counts, plural (`12.3 positions/s`, `340 load points/s`).
    pub fn unit(self) -> &'static str {
        match self {
            Stage::Bodies | Stage::Factorization => "bodies",
            Stage::Compliance => "load points",
            Stage::Positions => "positions",
        }
    }
}

/// Told the progress of each stage: `done` of `total` units (done = 0 when the stage starts,
/// done = total when it ends). Called from several threads; it must return quickly.
pub trait Observer: Sync {
    /// `done` of `total` units of `stage` are complete.
    fn progress(&self, stage: Stage, done: u64, total: u64) {
        let _ = (stage, done, total);
    }

    /// Whether the job should stop before its next unit of work (default: never). Asked from
    /// the job's own thread; it must return quickly.
    fn stop_requested(&self) -> bool {
        false
    }
}

/// The observer that ignores every report.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Observer for NoProgress {}

/// One stage's count, shared by the threads that do its work.
pub struct StageCounter<'a> {
    observer: &'a dyn Observer,
    stage: Stage,
    done: AtomicU64,
    total: AtomicU64,
}

impl<'a> StageCounter<'a> {
    /// A stage of `total` units (0 when the units are registered as they are known); reports
    /// its start.
    pub fn new(observer: &'a dyn Observer, stage: Stage, total: u64) -> Self {
        observer.progress(stage, 0, total);
        Self {
            observer,
            stage,
            done: AtomicU64::new(0),
            total: AtomicU64::new(total),
        }
    }

    /// `n` more units to do.
    pub fn add_total(&self, n: u64) {
        let total = self.total.fetch_add(n, Ordering::Relaxed) + n;
        self.observer
            .progress(self.stage, self.done.load(Ordering::Relaxed), total);
    }

    /// `n` more units done.
    pub fn advance(&self, n: u64) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        self.observer
            .progress(self.stage, done, self.total.load(Ordering::Relaxed));
    }
}
