//! Stopping a long library loop early from outside: a flag that the loop polls between its
//! units of work (between sweep values in [`crate::bifurcation::run_sweep_cancellable`], between
//! map cells in [`crate::regime_map::run_map_cancellable`]).
//!
//! A caller that cannot stop the thread running the loop (a Python binding that watches for
//! Ctrl-C while the loop runs without the interpreter lock, a GUI's Stop button) requests the
//! stop from another thread; the loop finishes the values already running and starts no new
//! one, and returns normally with what it ran. The caller then asks [`Cancel::is_requested`]
//! to tell a stopped loop from a finished one. Polling is one relaxed atomic load per value,
//! nothing against a value's thousands of integration steps.

use std::sync::atomic::{AtomicBool, Ordering};

/// A cancellation request shared between the thread that runs a loop and the one that may
/// stop it. Once requested it stays requested.
#[derive(Debug, Default)]
pub struct Cancel {
    requested: AtomicBool,
}

impl Cancel {
    /// A flag that nothing has requested yet.
    pub const fn new() -> Self {
        Self {
            requested: AtomicBool::new(false),
        }
    }

    /// Asks the loop to stop before its next unit of work (any thread).
    pub fn request(&self) {
        self.requested.store(true, Ordering::Relaxed);
    }

    /// Whether a stop was requested.
    pub fn is_requested(&self) -> bool {
        self.requested.load(Ordering::Relaxed)
    }
}
