//! Sweeps: shards joined equal the whole sweep, resume equals an uninterrupted run (also with
//! continuation), a failing value is recorded and the sweep goes on.

use crate::common;

use std::collections::BTreeMap;
use std::sync::Mutex;

use common::*;
use dynamics::{
    run_sweep, IntegratorSettings, ModelParam, Motion, RegimeSettings, Shard, SweepPoint, SweepSpec,
};

/// The label checks with the transient limit at its minimum (two windows): these tests are
/// about shards, resume and continuation, not about long transients, and stay fast.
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

fn spec(continuation: bool, shard: Option<Shard>) -> SweepSpec {
    SweepSpec {
        param: ModelParam::SpeedRpm,
        from: 5000.0,
        to: 11000.0,
        steps: 31,
        continuation,
        shard,
        starts: 1,
    }
}

fn sweep(spec: &SweepSpec, done: &BTreeMap<usize, Option<dynamics::State>>) -> Vec<SweepPoint> {
    let out = Mutex::new(Vec::new());
    run_sweep(
        &seed_params(),
        &synthetic_table(),
        "synthetic",
        spec,
        &settings(),
        &regime(),
        done,
        |p| out.lock().expect("lock").push(p),
    )
    .expect("sweep runs");
    let mut v = out.into_inner().expect("lock");
    v.sort_by_key(|p| p.index);
    v
}

#[test]
fn shards_joined_equal_the_whole_sweep() {
    let whole = sweep(&spec(false, None), &BTreeMap::new());
    assert_eq!(whole.len(), 31);
    let mut joined = Vec::new();
    for i in 0..4 {
        let part = sweep(
            &spec(false, Some(Shard { index: i, count: 4 })),
            &BTreeMap::new(),
        );
        assert!(part.iter().all(|p| p.index % 4 == i));
        joined.extend(part);
    }
    joined.sort_by_key(|p| p.index);
    // Bit for bit: each value's run is deterministic whatever thread or shard runs it.
    assert_eq!(joined, whole);
    // The sweep is not trivial: more than one regime.
    let kinds: std::collections::BTreeSet<String> =
        whole.iter().map(|p| p.motion.to_string()).collect();
    assert!(kinds.len() >= 2, "{kinds:?}");
}

#[test]
fn resumed_continuation_equals_the_uninterrupted_one() {
    let whole = sweep(&spec(true, None), &BTreeMap::new());
    // "Killed" after 12 values: those are done, with their final states on file.
    let done: BTreeMap<usize, Option<dynamics::State>> = whole[..12]
        .iter()
        .map(|p| (p.index, p.final_state))
        .collect();
    let rest = sweep(&spec(true, None), &done);
    assert_eq!(rest.len(), 31 - 12);
    assert_eq!(&rest[..], &whole[12..]);
    // Continuation differs from independent runs somewhere (it follows the previous branch).
    let independent = sweep(&spec(false, None), &BTreeMap::new());
    assert_ne!(independent, whole);
}

#[test]
fn a_failing_value_is_recorded_and_the_sweep_goes_on() {
    // 8 RK4 steps per period, asked for (no automatic raise): beyond RK4's stability limit
    // (ω_max h > 1.39, half of 2.78) at low speed where h = T_m/8 is long, refused with the
    // number needed; within it at high speed.
    let s = SweepSpec {
        param: ModelParam::SpeedRpm,
        from: 2000.0,
        to: 60000.0,
        steps: 3,
        continuation: false,
        shard: None,
        starts: 1,
    };
    let set = IntegratorSettings {
        steps_per_period: 8,
        auto_steps: false,
        transient_periods: 50,
        record_periods: 20,
        ..IntegratorSettings::default()
    };
    let out = Mutex::new(Vec::new());
    run_sweep(
        &seed_params(),
        &synthetic_table(),
        "synthetic",
        &s,
        &set,
        &regime(),
        &BTreeMap::new(),
        |p| out.lock().expect("lock").push(p),
    )
    .expect("the sweep itself does not fail");
    let mut v = out.into_inner().expect("lock");
    v.sort_by_key(|p| p.index);
    assert_eq!(v[0].motion, Motion::Failed);
    let msg = v[0].error.clone().expect("message");
    assert!(
        msg.contains("speed-rpm = 2000") && msg.contains("at least 40 steps per period"),
        "{msg}"
    );
    assert_ne!(
        v[2].motion,
        Motion::Failed,
        "60000 rpm is stable at 8 steps/period: {:?}",
        v[2].error
    );
    assert!(v[2].statistics.is_some());
}

#[test]
fn shard_specs_are_checked() {
    assert_eq!(
        "2/5".parse::<Shard>().expect("valid"),
        Shard { index: 2, count: 5 }
    );
    for bad in ["5/5", "1/0", "x/2", "3", "-1/2"] {
        let e = bad.parse::<Shard>().expect_err(bad).to_string();
        assert!(e.contains(bad), "{e}");
    }
}
