//! The stiffness job's refusals and its stop between cases (`fem::job::stiffness`): a request
//! it cannot carry out is refused before any FE work, and an observer that asks to stop gets
//! [`FemError::Stopped`] naming the first case not computed, after the cases before it.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::sync::atomic::{AtomicUsize, Ordering};

use fem::error::FemError;
use fem::job::stiffness::{run_stiffness, StiffnessMethod, StiffnessRequest};
use fem::mesh::settings::MeshSettings;
use fem::progress::{NoProgress, Observer};
use geometry::Design;

fn request(text: &str, name: &str, method: StiffnessMethod) -> StiffnessRequest {
    StiffnessRequest {
        design: Design::from_toml_str(text, name).unwrap(),
        mesh: MeshSettings::from_toml_str(text).unwrap(),
        positions: 8,
        floats_m: Vec::new(),
        torques_n_m: vec![400.0],
        method,
        meta: table::TableMeta::new(table::TableMethod::Fe),
        keep_bodies: false,
        lte_peak_to_peak: fem::lte_extrema::ExtremaSettings::default(),
    }
}

/// Says "stop" from its `stop_after`-th question on (0: at once), counting the questions.
struct StopAfter {
    stop_after: usize,
    asked: AtomicUsize,
}

impl Observer for StopAfter {
    fn stop_requested(&self) -> bool {
        self.asked.fetch_add(1, Ordering::Relaxed) >= self.stop_after
    }
}

#[test]
fn a_stop_request_ends_the_job_before_the_next_case() {
    let seed = include_str!("../../examples/seed-helicopter.toml");
    let mut r = request(seed, "seed-helicopter.toml", StiffnessMethod::Analytic);
    r.floats_m = vec![0.0, 1e-4];
    // Not asked to stop: both floats, one table each.
    let run = run_stiffness(&r, &NoProgress).unwrap();
    assert_eq!(run.cases.len(), 2);
    // Asked from the second question on: the first float's case ran, the second did not.
    let stop = StopAfter {
        stop_after: 1,
        asked: AtomicUsize::new(0),
    };
    match run_stiffness(&r, &stop) {
        Err(FemError::Stopped { before }) => {
            assert!(before.contains("float 1e-4 m"), "{before}");
            assert!(before.contains("torque 400 N·m"), "{before}");
        }
        other => panic!("expected a stop before the second float, got {other:?}"),
    }
    assert_eq!(stop.asked.load(Ordering::Relaxed), 2, "asked once per case");
    // Asked at once: nothing computed.
    let at_once = StopAfter {
        stop_after: 0,
        asked: AtomicUsize::new(0),
    };
    match run_stiffness(&r, &at_once) {
        Err(FemError::Stopped { before }) => assert!(before.contains("float 0e0 m"), "{before}"),
        other => panic!("expected a stop before the first float, got {other:?}"),
    }
}

#[test]
fn several_fe_torques_on_too_few_positions_are_refused_before_the_fe_work() {
    let spur = include_str!("../../examples/spur-validation.toml");
    let mut r = request(spur, "spur-validation.toml", StiffnessMethod::Fe);
    r.torques_n_m = vec![100.0, 200.0];
    r.positions = 6;
    // The observer would count the FE stages' reports: none may come before the refusal.
    struct Count(AtomicUsize);
    impl Observer for Count {
        fn progress(&self, _: fem::progress::Stage, _: u64, _: u64) {
            self.0.fetch_add(1, Ordering::Relaxed);
        }
    }
    let count = Count(AtomicUsize::new(0));
    match run_stiffness(&r, &count) {
        Err(FemError::InvalidSetting { key, value, valid }) => {
            assert_eq!((key, value), ("positions", 6.0));
            assert!(valid.contains("more than 6"), "{valid}");
        }
        other => panic!("expected the positions refused, got {other:?}"),
    }
    assert_eq!(count.0.load(Ordering::Relaxed), 0, "no FE stage started");
    // The analytic method has no compliance to share: one torque per job.
    let mut a = request(spur, "spur-validation.toml", StiffnessMethod::Analytic);
    a.torques_n_m = vec![100.0, 200.0];
    match run_stiffness(&a, &NoProgress) {
        Err(FemError::InvalidSetting { key, .. }) => assert_eq!(key, "pinion torques"),
        other => panic!("expected several analytic torques refused, got {other:?}"),
    }
}
