//! A sweep stopped through its [`Cancel`] flag: it stops between values, the values it ran
//! are those of the uncancelled sweep bit for bit, and the count it returns is what it handed
//! over (what the Python binding relies on for Ctrl-C). The flag itself: a request made on
//! another thread is seen, and stays.

use crate::common;

use std::collections::BTreeMap;
use std::sync::Mutex;

use common::*;
use dynamics::{
    run_sweep, run_sweep_cancellable, Cancel, IntegratorSettings, ModelParam, RegimeSettings,
    SweepPoint, SweepSpec,
};

/// Short runs (two windows, no transient extension): the test is about where the loop stops.
fn regime() -> RegimeSettings {
    RegimeSettings {
        max_transient_periods: 0,
        ..RegimeSettings::default()
    }
}

fn settings() -> IntegratorSettings {
    IntegratorSettings {
        transient_periods: 100,
        record_periods: 40,
        ..IntegratorSettings::default()
    }
}

fn spec(continuation: bool) -> SweepSpec {
    SweepSpec {
        param: ModelParam::SpeedRpm,
        from: 5000.0,
        to: 11000.0,
        // An independent sweep runs up to `lane_pool::item_threads` values at once: enough
        // values that most of them have not started when the first one finishes.
        steps: if continuation { 12 } else { 240 },
        continuation,
        shard: None,
        starts: 1,
    }
}

/// Runs the sweep, requesting the stop once `stop_after` values have been handed over.
fn sweep(spec: &SweepSpec, stop_after: Option<usize>) -> (usize, Vec<SweepPoint>, bool) {
    let cancel = Cancel::new();
    let out = Mutex::new(Vec::new());
    let ran = run_sweep_cancellable(
        &seed_params(),
        &synthetic_table(),
        "synthetic",
        spec,
        &settings(),
        &regime(),
        &BTreeMap::new(),
        &cancel,
        |p| {
            let mut v = out.lock().expect("lock");
            v.push(p);
            if stop_after.is_some_and(|n| v.len() >= n) {
                cancel.request();
            }
        },
    )
    .expect("sweep runs");
    let mut v = out.into_inner().expect("lock");
    v.sort_by_key(|p| p.index);
    (ran, v, cancel.is_requested())
}

#[test]
fn a_continuation_sweep_stops_after_the_value_that_requested_it() {
    let (ran, part, stopped) = sweep(&spec(true), Some(3));
    assert!(stopped);
    assert_eq!(ran, 3);
    assert_eq!(part.len(), 3);
    // The values it ran are the first three of the whole sweep, bit for bit (same starts).
    let (ran_all, whole, stopped_all) = sweep(&spec(true), None);
    assert!(!stopped_all);
    assert_eq!(ran_all, 12);
    assert_eq!(&whole[..3], &part[..]);
}

#[test]
fn an_independent_sweep_starts_no_value_after_the_request() {
    let (ran, part, stopped) = sweep(&spec(false), Some(1));
    assert!(stopped);
    // Values already running when the first one finished may still finish (one per item
    // thread of the lane pool), none starts after: far fewer than the 240.
    let threads = dynamics::lane_pool::item_threads(240);
    assert_eq!(ran, part.len());
    assert!(
        (1..=threads).contains(&ran) && ran < 240,
        "{ran} values ran on {threads} item threads"
    );
    // And the uncancelled entry point still runs everything.
    let out = Mutex::new(0usize);
    let n = run_sweep(
        &seed_params(),
        &synthetic_table(),
        "synthetic",
        &spec(false),
        &settings(),
        &regime(),
        &BTreeMap::new(),
        |_| *out.lock().expect("lock") += 1,
    )
    .expect("sweep runs");
    assert_eq!((n, out.into_inner().expect("lock")), (240, 240));
}

#[test]
fn a_request_is_seen_from_another_thread_and_stays() {
    let c = Cancel::new();
    assert!(!c.is_requested());
    std::thread::scope(|s| {
        s.spawn(|| c.request());
    });
    assert!(c.is_requested());
    c.request();
    assert!(c.is_requested());
}
