//! Long calls without the interpreter lock, interruptible with Ctrl-C.
//!
//! The work runs on a scoped worker thread while the calling thread (Python's main thread,
//! where signal handlers run) releases the GIL and, every [`POLL`], takes it back briefly to
//! run `PyErr_CheckSignals`. A pending `KeyboardInterrupt` (or any exception a Python signal
//! handler raises) requests the work's [`Cancel`] flag; the library loop stops before its next
//! unit of work (a sweep value, a float, a torque), the worker is joined so nothing keeps
//! running behind Python's back, and the exception is raised. Work that has no poll point
//! inside (one dynamics run, one FE compliance) finishes first; the interrupt is raised when
//! it returns.

use std::time::Duration;

use dynamics::Cancel;
use pyo3::prelude::*;

/// How often the waiting thread checks for signals.
pub const POLL: Duration = Duration::from_millis(50);

/// Runs `work(cancel)` without the GIL; raises the signal's exception if one arrived.
pub fn run<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&Cancel) -> PyResult<T> + Send,
{
    let cancel = Cancel::new();
    let mut interrupted: Option<PyErr> = None;
    let result = py.detach(|| {
        std::thread::scope(|s| {
            let worker = s.spawn(|| work(&cancel));
            while !worker.is_finished() {
                std::thread::park_timeout(POLL);
                if interrupted.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        cancel.request();
                        interrupted = Some(e);
                    }
                }
            }
            worker.join()
        })
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    match result {
        Ok(r) => r,
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(pyo3::panic::PanicException::new_err(format!(
                "facegear worker thread panicked (a broken invariant; please report it): {what}"
            )))
        }
    }
}
