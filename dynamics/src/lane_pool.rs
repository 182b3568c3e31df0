//! Many labelled runs at once, their plain RK4 integration in SIMD lanes
//! ([`crate::integrate::rk4_lanes`]).
//!
//! A labelled run ([`crate::regime::run_regime_with`]) is a chain of integrations (the
//! transient, the record windows, the refined re-run) with classification, shooting and tests
//! between them, and which integration comes next depends on the last one's result. So the runs
//! cannot be stepped in lockstep. Instead [`for_each`] runs each item (a map cell, a sweep
//! value) on a thread of its own, and every [`simulate`](crate::simulate) of plain RK4 that
//! such a thread asks for (state only: no Lyapunov tangent, no time series) is handed to a lane
//! worker and the thread waits for its result. A worker keeps [`LANES`] runs of the same steps
//! per period in its lanes and advances them one period at a time; a run that ends leaves its
//! lane to the next one waiting, at its own period 0, while the others go on. Everything else
//! (the tangent windows, dopri5, shooting, classification) runs on the item's thread as before.
//!
//! The output of a run is the scalar [`simulate`](crate::simulate)'s to the bit (the lane step is
//! the scalar step lane by lane, `dynamics/tests/lane_pool.rs` compares them), so which runs share
//! a batch, and in which order, changes no result: a map or a sweep gives the same rows with
//! and without the pool. A run shorter than [`MIN_POOLED_PERIODS`] (the one-period accuracy
//! floors) stays on its thread: handing it over costs more than it saves.
//!
//! Threads: one lane worker per core (rayon's thread count) and [`ITEM_THREADS_PER_WORKER`] item
//! threads per worker, enough that the lanes stay full while some items shoot or classify.
//! A worker that panics hands its runs and the waiting ones back to their threads, which then
//! integrate them themselves, and the panic is raised when the items are done.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{sync_channel, SyncSender};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use crate::error::Result;
use crate::integrate::rk4_lanes::{LaneStatistics, Rk4Lanes, LANES};
use crate::integrate::Integrator;
use crate::model::{Model, State};
use crate::poincare::PoincareSection;
use crate::simulation::{close_state, Accumulator, IntegratorSettings, RunLabel, RunOutput};

/// Runs shorter than this many periods are integrated on their own thread.
pub const MIN_POOLED_PERIODS: usize = 8;

/// A worker stops refilling its lanes with runs of its own steps per period once a run of
/// another has waited this long, so that it drains and takes that one (no run starves).
pub const MAX_WAIT: Duration = Duration::from_millis(100);

/// Item threads per lane worker.
pub const ITEM_THREADS_PER_WORKER: usize = 3 * LANES;

thread_local! {
    /// The pool of the item thread this is (None elsewhere).
    static POOL: RefCell<Option<Arc<Pool>>> = const { RefCell::new(None) };
}

/// One run handed to a worker.
struct Job {
    model: Box<Model>,
    steps_per_period: usize,
    transient_periods: usize,
    record_periods: usize,
    initial: State,
    label: RunLabel,
    reply: SyncSender<Result<RunOutput>>,
    queued: Instant,
}

/// The queue of runs waiting for a lane.
struct Pool {
    queue: Mutex<VecDeque<Job>>,
    wake: Condvar,
    done: AtomicBool,
    /// A worker panicked: no run is handed over any more, and the waiting ones are returned.
    broken: AtomicBool,
}

/// Whether `settings` are a plain RK4 run the lanes can do (state only).
fn poolable(settings: &IntegratorSettings) -> bool {
    settings.integrator == Integrator::Rk4
        && !settings.lyapunov
        && !settings.record_timeseries
        && settings.transient_periods + settings.record_periods >= MIN_POOLED_PERIODS
}

/// The run done by a lane worker if this thread is an item thread of [`for_each`] and the run
/// is one the lanes do; `None` otherwise (the caller integrates it itself).
pub(crate) fn simulate_in_lanes(
    model: &Model,
    settings: &IntegratorSettings,
    initial: &State,
    label: &RunLabel,
) -> Option<Result<RunOutput>> {
    if !poolable(settings) {
        return None;
    }
    let pool = POOL.with(|p| p.borrow().clone())?;
    let (reply, answer) = sync_channel(1);
    let job = Job {
        model: Box::new(model.clone()),
        steps_per_period: settings.steps_per_period,
        transient_periods: settings.transient_periods,
        record_periods: settings.record_periods,
        initial: *initial,
        label: label.clone(),
        reply,
        queued: Instant::now(),
    };
    {
        // `broken` is set and read under the queue's lock: no run is queued after the clear.
        let mut queue = pool.queue.lock().unwrap_or_else(|e| e.into_inner());
        if pool.broken.load(Ordering::Acquire) {
            return None;
        }
        queue.push_back(job);
    }
    pool.wake.notify_one();
    // A worker that failed drops the job's sender (with its lanes, or from the queue when the
    // pool breaks): the caller then integrates the run itself.
    answer.recv().ok()
}

/// The item threads [`for_each`] runs `items` items on: [`ITEM_THREADS_PER_WORKER`] per lane
/// worker (one per rayon thread), at most one per item. That many items may be running at once,
/// so that many may still finish after a [`crate::Cancel`] request (it is polled before each).
pub fn item_threads(items: usize) -> usize {
    (rayon::current_num_threads().max(1) * ITEM_THREADS_PER_WORKER).min(items)
}

/// Runs `f` on every item, on item threads whose plain RK4 runs share SIMD lanes (module doc).
/// Items are taken in order by whichever thread is free.
pub fn for_each<T, F>(items: &[T], f: F)
where
    T: Sync,
    F: Fn(&T) + Sync,
{
    let workers = rayon::current_num_threads().max(1);
    let threads = item_threads(items.len());
    if threads == 0 {
        return;
    }
    let pool = Arc::new(Pool {
        queue: Mutex::new(VecDeque::new()),
        wake: Condvar::new(),
        done: AtomicBool::new(false),
        broken: AtomicBool::new(false),
    });
    let next = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..workers {
            let pool = Arc::clone(&pool);
            s.spawn(move || {
                let worked = std::panic::catch_unwind(AssertUnwindSafe(|| work(&pool)));
                if let Err(e) = worked {
                    // Return every waiting run to its thread, then report the panic.
                    let mut queue = pool.queue.lock().unwrap_or_else(|e| e.into_inner());
                    pool.broken.store(true, Ordering::Release);
                    queue.clear();
                    drop(queue);
                    std::panic::resume_unwind(e);
                }
            });
        }
        let items_done: Vec<_> = (0..threads)
            .map(|_| {
                let pool = Arc::clone(&pool);
                let (next, f) = (&next, &f);
                s.spawn(move || {
                    POOL.with(|p| *p.borrow_mut() = Some(pool));
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break };
                        f(item);
                    }
                })
            })
            .collect();
        let mut panic = None;
        for h in items_done {
            if let Err(e) = h.join() {
                panic = Some(e);
            }
        }
        pool.done.store(true, Ordering::Release);
        pool.wake.notify_all();
        if let Some(e) = panic {
            std::panic::resume_unwind(e);
        }
    });
}

/// A run in a lane.
struct Slot {
    job: Job,
    period: usize,
    section: PoincareSection,
}

/// A lane worker: fills its lanes from the queue and advances them a period at a time until
/// the item threads are done and the queue is empty.
fn work(pool: &Pool) {
    let mut lanes: Option<Rk4Lanes> = None;
    let mut slots: [Option<Slot>; LANES] = std::array::from_fn(|_| None);
    let mut stats = LaneStatistics::new();
    loop {
        if slots.iter().any(Option::is_none) {
            let mut queue = pool.queue.lock().unwrap_or_else(|e| e.into_inner());
            if slots.iter().all(Option::is_none) {
                // Idle: wait for a run, and take the first one's steps per period.
                while queue.is_empty() {
                    if pool.done.load(Ordering::Acquire) {
                        return;
                    }
                    queue = pool
                        .wake
                        .wait_timeout(queue, Duration::from_millis(20))
                        .unwrap_or_else(|e| e.into_inner())
                        .0;
                }
                lanes = None;
            }
            let starving = lanes.as_ref().is_some_and(|b| {
                queue.iter().any(|j| {
                    !b.accepts(&j.model, j.steps_per_period) && j.queued.elapsed() > MAX_WAIT
                })
            });
            for l in 0..LANES {
                if starving {
                    break;
                }
                if slots[l].is_some() {
                    continue;
                }
                let found = queue.iter().position(|j| match &lanes {
                    Some(b) => b.accepts(&j.model, j.steps_per_period),
                    None => true,
                });
                let Some(k) = found else { break };
                let job = queue.remove(k).expect("found in the queue");
                match lanes.as_mut() {
                    Some(b) => {
                        let set = b.set_lane(l, &job.model, job.steps_per_period, &job.initial);
                        debug_assert!(set, "taken because the lanes accept it");
                    }
                    None => {
                        lanes = Some(Rk4Lanes::new(
                            &job.model,
                            job.steps_per_period,
                            &job.initial,
                        ))
                    }
                }
                stats.reset_lane(l);
                slots[l] = Some(Slot {
                    section: PoincareSection::with_capacity(job.record_periods),
                    job,
                    period: 0,
                });
            }
        }
        let Some(batch) = lanes.as_mut() else {
            continue;
        };
        batch.period(&mut stats);
        for (l, slot) in slots.iter_mut().enumerate() {
            let Some(s) = slot.as_mut() else { continue };
            if let Some(result) = close_period(batch, &mut stats, l, s) {
                // The item thread may have gone (a panic): nothing to tell it then.
                let _ = s.job.reply.send(result);
                *slot = None;
            }
        }
    }
}

/// The end of lane `l`'s period: the state checked and its Poincaré point recorded (as every
/// run's, `simulation::close_state`), the statistics started at the record's start; the run's
/// output when it is done (or its error).
fn close_period(
    batch: &Rk4Lanes,
    stats: &mut LaneStatistics,
    l: usize,
    s: &mut Slot,
) -> Option<Result<RunOutput>> {
    let job = &s.job;
    let model = &*job.model;
    let x = batch.state(l);
    let period = s.period;
    s.period += 1;
    let recording = period >= job.transient_periods;
    if let Err(e) = close_state(model, &job.label, &mut s.section, period, &x, recording) {
        return Some(Err(e));
    }
    if s.period == job.transient_periods {
        // The record starts with the next period: its sums start there.
        stats.reset_lane(l);
    }
    let total = job.transient_periods + job.record_periods;
    if s.period < total {
        return None;
    }
    let acc = Accumulator::from_lane(
        stats,
        l,
        (job.record_periods * batch.steps_per_period()) as u64,
        model.half_backlash_m,
    );
    Some(Ok(RunOutput {
        poincare: std::mem::take(&mut s.section),
        timeseries: None,
        statistics: acc.finish(model),
        lyapunov: None,
        final_state: x,
        steps: (total * batch.steps_per_period()) as u64,
    }))
}
