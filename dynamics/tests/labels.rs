//! Labels backed by numbers (issue 9, item 4): the 0–1 test on signals with known answers, the
//! RK4 step choice, and the cases of the issue on the bundled seed config and synthetic table,
//! each reproduced by hand first (figures in the comments: `facegear dynamics --config
//! examples/seed-helicopter.toml --table examples/seed-helicopter-stiffness-synthetic.csv
//! --speed-rpm V`, summary.json).

use crate::common;

use common::*;
use dynamics::step_choice::rk4_min_steps_per_period;
use dynamics::{
    run_regime, zero_one_test, DynamicsError, Integrator, IntegratorSettings, Motion, RegimeRun,
    RegimeSettings, RunLabel, NSTATE,
};

#[test]
fn zero_one_test_tells_chaos_from_regular_signals() {
    // Logistic map x ← r x (1 − x) at r = 3.97: chaotic (λ ≈ 0.42 per iteration).
    let mut x = 0.3;
    for _ in 0..1000 {
        x = 3.97 * x * (1.0 - x);
    }
    let chaotic: Vec<f64> = (0..2000)
        .map(|_| {
            x = 3.97 * x * (1.0 - x);
            x
        })
        .collect();
    let k = zero_one_test(&chaotic).expect("valid").expect("fluctuates");
    eprintln!("logistic r = 3.97: K = {k:.4}");
    // Gottwald & Melbourne (2009) report K within a few 0.01 of 1 for N = 2000 chaotic samples.
    assert!(k > 0.95, "logistic K = {k}");
    // A sine sampled off resonance (frequency 0.1237 per sample, irrational to the sampling):
    // regular, K ≈ 0.
    let sine: Vec<f64> = (0..2000)
        .map(|j| (std::f64::consts::TAU * 0.1237 * j as f64).sin() + 0.3)
        .collect();
    let k = zero_one_test(&sine).expect("valid").expect("fluctuates");
    eprintln!("sine: K = {k:.4}");
    assert!(k.abs() < 0.05, "sine K = {k}");
    // A constant series has no fluctuation: no value; too short or non-finite: refused.
    assert_eq!(zero_one_test(&[2.0; 200]).expect("valid"), None);
    assert!(matches!(
        zero_one_test(&[1.0; 50]),
        Err(DynamicsError::Setting { .. })
    ));
    let mut bad = sine.clone();
    bad[7] = f64::NAN;
    assert!(zero_one_test(&bad).is_err());
}

fn labelled(speed_rpm: f64, settings: &IntegratorSettings) -> RegimeRun {
    let mut p = seed_params();
    p.pinion_speed_rpm = speed_rpm;
    let m = model(&p, &synthetic_table());
    let lab = RunLabel {
        name: "speed-rpm".into(),
        value: speed_rpm,
    };
    match run_regime(
        &m,
        settings,
        &RegimeSettings::default(),
        &[0.0; NSTATE],
        &lab,
    ) {
        Ok(r) => r,
        Err(e) => panic!("{speed_rpm} rpm: {e}"),
    }
}

fn rk4() -> IntegratorSettings {
    IntegratorSettings::default()
}

#[test]
fn low_speeds_choose_enough_rk4_steps_or_refuse_with_the_number() {
    let mut p = seed_params();
    p.pinion_speed_rpm = 1000.0;
    let m = model(&p, &synthetic_table());
    // ω_max = 46305 rad/s (largest eigenvalue of M^{-1/2}(K_s + k_max g gᵀ)M^{-1/2}), h ≤
    // 0.5·2.78/ω_max = 3.002e-5 s; T_m = 60/(25·1000) = 2.4e-3 s: S_min = ⌈79.95⌉ = 80.
    assert_eq!(rk4_min_steps_per_period(&m), 80);
    let lab = RunLabel {
        name: "speed-rpm".into(),
        value: 1000.0,
    };
    let asked = IntegratorSettings {
        steps_per_period: 64,
        auto_steps: false,
        transient_periods: 20,
        record_periods: 10,
        ..IntegratorSettings::default()
    };
    match run_regime(&m, &asked, &RegimeSettings::default(), &[0.0; NSTATE], &lab) {
        Err(DynamicsError::StepsTooFew { steps, needed, .. }) => {
            assert_eq!((steps, needed), (64, 80));
        }
        other => panic!("expected StepsTooFew, got {other:?}"),
    }
    let auto = IntegratorSettings {
        auto_steps: true,
        ..asked
    };
    let r = run_regime(&m, &auto, &RegimeSettings::default(), &[0.0; NSTATE], &lab)
        .expect("auto steps run");
    assert_eq!(r.regime.steps_per_period, 80);
}

#[test]
fn long_chaotic_transients_end_on_p1_not_on_a_chaos_label() {
    // By hand (rk4, 128 steps): 7078.5 rpm stays chaotic-looking (λ₁·T_m ≈ 0.38, K ≈ 0.99
    // over periods 300–500) until about 6000 periods, then P1; 7096.8 rpm until about 2000.
    // The old labels after 300 periods were "chaotic" for both.
    for (speed, used_min, used_max) in [(7078.5, 6000, 6400), (7096.8, 2000, 2400)] {
        let r = labelled(speed, &rk4()).regime;
        eprintln!(
            "{speed} rpm: {} after {} periods, λ₁T {:?}, shift {:?}",
            r.motion,
            r.transient_periods_used,
            r.lyapunov.map(|l| l.per_period),
            r.accuracy.point_shift_m
        );
        assert_eq!(r.motion, Motion::Periodic(1), "{speed} rpm");
        // Measured: 6180 and 2220 periods.
        assert!(
            (used_min..=used_max).contains(&r.transient_periods_used),
            "{speed} rpm: transient {}",
            r.transient_periods_used
        );
        assert!(r.windows_agree && r.accuracy.passed);
        // A stable P1: clearly negative exponent (measured −0.110 and −0.111 per period).
        assert!(r.lyapunov.expect("exponent").per_period < -0.05);
    }
}

#[test]
fn a_p2_split_that_refinement_removes_is_unconverged_not_p2_or_p1() {
    // 8125.2 rpm, 3000 transient periods. By hand: rk4 at 128 steps settles on a P2 of its
    // discrete map with a 39.3 nm split (d₁ = 3.93e-8 m, d₂ = 3e-19 m); rk4 at 256 and 512
    // steps and dopri5 (rtol 1e-9 and 1e-11) give P1 (d₁ < 1e-16 m). The old label was P1 by a
    // 100 nm tolerance floor that hid the split; the split itself is an artifact of the step.
    let settings = IntegratorSettings {
        transient_periods: 3000,
        ..rk4()
    };
    let r = labelled(8125.2, &settings).regime;
    eprintln!(
        "8125.2 rpm rk4: {} (window {}, refined {}), d = {:e} m, τ = {:e} m, ε₁ = {:e} m",
        r.motion,
        r.window_motion,
        r.accuracy.refined_motion,
        r.recurrence_distance_m,
        r.tolerance_m,
        r.one_period_error_m
    );
    // The recurrence tolerance resolves the 39 nm split: the window is P2 ...
    assert_eq!(r.window_motion, Motion::Periodic(2));
    // ... its radius is half the split (measured 1.966e-8 m), τ = 1e-4·A = 5.12e-9 m.
    assert!((r.poincare_radius_m - 1.966e-8).abs() < 0.01e-8);
    // τ below a fifth of the split 2·radius.
    assert!(r.tolerance_m < 0.2 * 2.0 * r.poincare_radius_m);
    // ... and the step-halving check removes it: unconverged.
    assert_eq!(r.accuracy.refined_motion, Motion::Periodic(1));
    assert_eq!(r.motion, Motion::Unconverged);
    // The independent integrator: dopri5 labels P1 and passes its own check.
    let d = labelled(
        8125.2,
        &IntegratorSettings {
            integrator: Integrator::Dopri5,
            ..settings
        },
    )
    .regime;
    eprintln!(
        "8125.2 rpm dopri5: {}, d = {:e} m, shift {:?}",
        d.motion, d.recurrence_distance_m, d.accuracy.point_shift_m
    );
    assert_eq!(d.motion, Motion::Periodic(1));
    // Measured d = 6.3e-17 m and a refined shift of 1.0e-13 m (rtol 1e-9 against 1e-11).
    assert!(d.recurrence_distance_m < 1e-15);
    assert!(d.accuracy.point_shift_m.expect("P1 in both") < 1e-11);
}

#[test]
fn an_unresolved_step_dependent_case_is_unconverged_and_dopri5_gives_p1() {
    // 6931.6 rpm. By hand: rk4 128 steps never settles within 10 000 periods (window
    // unresolved: d₁ = 9.3 µm, λ₁·T_m = −0.119); rk4 2048 steps gives a P2 (270 nm split),
    // which dopri5 started from that P2's state leaves for P1 within 420 periods; dopri5 from
    // rest gives P1 (d₁ = 5.8e-14 m, λ₁·T_m = −0.059) after 2820 periods, refined shift
    // 4.4e-13 m. The old label was "unresolved" with no warning.
    let r = labelled(6931.6, &rk4()).regime;
    eprintln!(
        "6931.6 rpm rk4: {} (window {}), after {} periods",
        r.motion, r.window_motion, r.transient_periods_used
    );
    assert_eq!(r.motion, Motion::Unconverged);
    assert!(!r.windows_agree);
    assert_eq!(r.transient_periods_used, 9900);
    let d = labelled(
        6931.6,
        &IntegratorSettings {
            integrator: Integrator::Dopri5,
            ..rk4()
        },
    )
    .regime;
    eprintln!(
        "6931.6 rpm dopri5: {} after {} periods, d = {:e} m",
        d.motion, d.transient_periods_used, d.recurrence_distance_m
    );
    assert_eq!(d.motion, Motion::Periodic(1));
    assert!(d.accuracy.passed);
}

#[test]
fn a_near_resonant_quasi_periodic_set_is_not_p14() {
    // 7555.9 rpm. By hand: the 14-return distance stays at 2e-8 m from period 500 to 10 000
    // (no phase locking) against an amplitude A = 32.6 µm; the old tolerance 1e-3·|centroid|
    // ≈ 80 nm called it P14. dopri5 over 10 000 periods: quasi-periodic, λ₁·T_m = −0.0037,
    // K = 0.12.
    let r = labelled(7555.9, &rk4()).regime;
    eprintln!(
        "7555.9 rpm: {} λ₁T {:?} K {:?} d₁ {:e} A {:e}",
        r.motion,
        r.lyapunov.map(|l| l.per_period),
        r.zero_one_k,
        r.recurrence_distance_m,
        r.orbit_amplitude_m
    );
    assert_eq!(r.motion, Motion::QuasiPeriodic);
    // Labelled at the transient limit (non-periodic labels are given only there).
    assert_eq!(r.transient_periods_used, 9900);
    // Measured λ₁·T_m = −0.0156 (neutral within 0.02) and K = 0.17 (≤ 0.2: regular).
    let l = r.lyapunov.expect("exponent").per_period;
    assert!(l.abs() < 0.02, "λ₁T = {l}");
    let k = r.zero_one_k.expect("K");
    assert!(k < 0.2, "K = {k}");
    assert_eq!(r.accuracy.refined_motion, Motion::QuasiPeriodic);
}
