//! The lane pool against the scalar runs: the same outputs to the bit, whichever runs share a
//! batch, with runs of two step counts and of different lengths arriving together, runs that
//! lose contact, and a run that blows up (its error, not a number).

use std::sync::Mutex;

use dynamics::{simulate, IntegratorSettings, Model, RunLabel, RunOutput};

use crate::common::{model, seed_params, synthetic_table};

/// Twenty runs: speeds 2000–11 500 rpm, some with 40 µm of harmonic static TE (contact loss and
/// back-side impacts), 128 or 256 steps per period, transients of 0–97 periods.
fn runs() -> Vec<(Model, IntegratorSettings, RunLabel)> {
    let table = synthetic_table();
    (0..20)
        .map(|i| {
            let mut p = seed_params();
            p.pinion_speed_rpm = 2000.0 + 500.0 * i as f64;
            p.static_te_amplitude_m = if i % 3 == 0 { 40e-6 } else { 0.0 };
            let settings = IntegratorSettings {
                steps_per_period: if i % 4 == 1 { 256 } else { 128 },
                transient_periods: (i * 37) % 98,
                record_periods: 10 + (i * 13) % 40,
                lyapunov: false,
                ..IntegratorSettings::default()
            };
            let label = RunLabel {
                name: "speed-rpm".into(),
                value: p.pinion_speed_rpm,
            };
            (model(&p, &table), settings, label)
        })
        .collect()
}

#[test]
fn pooled_runs_equal_the_scalar_runs_to_the_bit() {
    let runs = runs();
    let pooled: Mutex<Vec<Option<RunOutput>>> = Mutex::new(vec![None; runs.len()]);
    let index: Vec<usize> = (0..runs.len()).collect();
    dynamics::lane_pool::for_each(&index, |&i| {
        let (m, s, label) = &runs[i];
        let out = simulate(m, s, &[0.0; 12], label).expect("a finite run");
        pooled.lock().expect("not poisoned")[i] = Some(out);
    });
    let pooled = pooled.into_inner().expect("not poisoned");
    let mut lost_contact = 0;
    for (i, (m, s, label)) in runs.iter().enumerate() {
        let scalar = simulate(m, s, &[0.0; 12], label).expect("a finite run");
        let got = pooled[i].as_ref().expect("every item ran");
        assert_eq!(got, &scalar, "run {i} in the pool");
        assert_eq!(got.poincare.len(), s.record_periods);
        lost_contact += usize::from(scalar.statistics.contact_loss_fraction > 0.0);
    }
    assert!(lost_contact >= 3, "{lost_contact} runs lost contact");
}

#[test]
fn a_pooled_run_that_blows_up_gives_the_scalar_error() {
    let table = synthetic_table();
    let mut p = seed_params();
    p.pinion_speed_rpm = 500.0;
    let m = model(&p, &table);
    // 4 steps per mesh period at 500 rpm is far beyond RK4's stability limit: the state
    // overflows.
    assert!(dynamics::step_choice::rk4_min_steps_per_period(&m) > 4);
    let s = IntegratorSettings {
        steps_per_period: 4,
        transient_periods: 200,
        record_periods: 10,
        lyapunov: false,
        auto_steps: false,
        ..IntegratorSettings::default()
    };
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: 500.0,
    };
    let scalar = simulate(&m, &s, &[0.0; 12], &label)
        .expect_err("unstable")
        .to_string();
    let pooled = Mutex::new(None);
    dynamics::lane_pool::for_each(&[()], |_| {
        *pooled.lock().expect("not poisoned") = Some(simulate(&m, &s, &[0.0; 12], &label));
    });
    let pooled = pooled
        .into_inner()
        .expect("not poisoned")
        .expect("the item ran");
    assert_eq!(pooled.expect_err("unstable").to_string(), scalar);
}
