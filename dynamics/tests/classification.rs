//! Classification of synthetic Poincaré sets with known answers, and of gear runs whose class
//! is checked independently from their time series.

use crate::common;

use common::*;
use dynamics::lyapunov::largest_exponent_map;
use dynamics::samples::{circle_points, henon, henon_jacobian_times, henon_points};
use dynamics::{
    classify, run_regime, zero_one_test, ClassifySettings, Evidence, IntegratorSettings, Motion,
    RegimeSettings, RunLabel, NSTATE,
};

fn set() -> ClassifySettings {
    ClassifySettings::default()
}

/// Evidence of a synthetic set: its size A, no integrator floor.
fn ev(size: f64, lyapunov: Option<f64>, k: Option<f64>) -> Evidence {
    Evidence {
        attractor_size: size,
        accuracy_floor: 0.0,
        lyapunov_per_period: lyapunov,
        zero_one_k: k,
    }
}

#[test]
fn fixed_point_two_and_four_cycles() {
    // Rounding-level scatter (1e-12 relative) around the cycle points.
    let jitter = |k: usize| 1e-12 * ((k * 7919) % 13) as f64;
    let fixed: Vec<[f64; 2]> = (0..100)
        .map(|k| [2e-5 + jitter(k) * 2e-5, 0.1e-5])
        .collect();
    assert_eq!(
        classify(&fixed, &ev(2e-5, Some(-0.5), None), &set()).motion,
        Motion::Periodic(1)
    );
    let c2 = [[1.0, 0.0], [0.3, 0.7]];
    let two: Vec<[f64; 2]> = (0..100)
        .map(|k| [c2[k % 2][0] + jitter(k), c2[k % 2][1]])
        .collect();
    assert_eq!(
        classify(&two, &ev(1.0, Some(-0.3), None), &set()).motion,
        Motion::Periodic(2)
    );
    let c4 = [[1.0, 0.0], [0.3, 0.7], [1.0, 0.05], [0.31, 0.69]];
    let four: Vec<[f64; 2]> = (0..100)
        .map(|k| [c4[k % 4][0] + jitter(k), c4[k % 4][1]])
        .collect();
    // Points 0 and 2 differ by 0.05 ≫ 1e-4 of the set's size: a 4-cycle, not a 2-cycle.
    assert_eq!(
        classify(&four, &ev(1.0, Some(-0.3), None), &set()).motion,
        Motion::Periodic(4)
    );
    // A fixed point at the origin of size 0: exactly repeating.
    let zero = vec![[0.0, 0.0]; 50];
    assert_eq!(
        classify(&zero, &ev(0.0, None, None), &set()).motion,
        Motion::Periodic(1)
    );
}

#[test]
fn circle_is_quasi_periodic_and_henon_is_chaotic() {
    // The rotation by the golden mean has exponent 0 exactly.
    // Its 0–1 test value from the first coordinate: regular (measured below 0.2).
    let circle = circle_points(500, [3e-5, 0.0], 1e-5);
    let xs: Vec<f64> = circle.iter().map(|p| p[0]).collect();
    let k_circle = zero_one_test(&xs).expect("valid");
    eprintln!("circle K = {k_circle:?}");
    let c = classify(&circle, &ev(1e-5, Some(0.0), k_circle), &set());
    assert_eq!(c.motion, Motion::QuasiPeriodic);
    // Hénon: its largest exponent from the map's Jacobian, 0.4192 per iteration (Sprott 2003).
    let l = largest_exponent_map(henon, henon_jacobian_times, [0.1, 0.1], 1000, 200_000);
    eprintln!("Hénon λ₁ = {l:.4}");
    assert!((l - 0.4192).abs() < 0.005, "Hénon exponent {l}");
    let hp = henon_points(2000);
    let hx: Vec<f64> = hp.iter().map(|p| p[0]).collect();
    let k_henon = zero_one_test(&hx).expect("valid");
    eprintln!("Hénon K = {k_henon:?}");
    let h = classify(&hp, &ev(1.0, Some(l), k_henon), &set());
    assert_eq!(h.motion, Motion::Chaotic);
    // Without an exponent neither can be told apart from a long period: unresolved; with a
    // positive exponent but a regular K the evidence disagrees: unresolved.
    assert_eq!(
        classify(&circle, &ev(1e-5, None, k_circle), &set()).motion,
        Motion::Unresolved
    );
    assert_eq!(
        classify(&hp, &ev(1.0, Some(l), k_circle), &set()).motion,
        Motion::Unresolved
    );
}

fn run(speed_rpm: f64) -> (dynamics::RunOutput, Motion) {
    let mut p = seed_params();
    p.pinion_speed_rpm = speed_rpm;
    let m = model(&p, &synthetic_table());
    let settings = IntegratorSettings {
        record_timeseries: true,
        ..IntegratorSettings::default()
    };
    let lab = RunLabel {
        name: "speed-rpm".into(),
        value: speed_rpm,
    };
    let r = (run_regime(
        &m,
        &settings,
        &RegimeSettings::default(),
        &[0.0; NSTATE],
        &lab,
    )
    .expect("run"),)
        .0;
    (r.output, r.regime.motion)
}

/// max over the last 20 recorded periods of |λ(t + nT) − λ(t)| over the λ range.
fn time_series_recurrence(out: &dynamics::RunOutput, n: usize, s: usize) -> f64 {
    let l = &out.timeseries.as_ref().expect("time series").lambda_m;
    let range = l.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - l.iter().cloned().fold(f64::INFINITY, f64::min);
    let start = l.len() - 20 * s;
    (start..l.len() - n * s)
        .map(|i| (l[i + n * s] - l[i]).abs())
        .fold(0.0, f64::max)
        / range
}

#[test]
fn gear_runs_checked_from_their_time_series() {
    let s = 128;
    // 6000 rpm: P1. Independent check: the whole λ(t) repeats after one mesh period.
    let (out, motion) = run(6000.0);
    assert_eq!(motion, Motion::Periodic(1));
    let r1 = time_series_recurrence(&out, 1, s);
    assert!(r1 < 1e-6, "6000 rpm: λ(t+T) − λ(t) = {r1:e} of the range");
    assert!(out.lyapunov.expect("exponent").per_period < -0.02);
    // 10500 rpm: P3. λ(t) repeats after 3 periods but not after 1 or 2.
    let (out, motion) = run(10500.0);
    assert_eq!(motion, Motion::Periodic(3));
    assert!(time_series_recurrence(&out, 3, s) < 1e-6);
    assert!(time_series_recurrence(&out, 1, s) > 0.05);
    assert!(time_series_recurrence(&out, 2, s) > 0.05);
    // 7000 rpm: chaotic. No recurrence up to 32 periods, λ₁ > 0 (its value is checked against
    // two nearby trajectories in integrators_and_lyapunov.rs).
    let (out, motion) = run(7000.0);
    assert_eq!(motion, Motion::Chaotic);
    for n in 1..=16 {
        assert!(
            time_series_recurrence(&out, n, s) > 0.01,
            "7000 rpm recurs after {n} periods"
        );
    }
}

#[test]
fn quasi_periodic_gear_run_lies_on_a_closed_curve() {
    // 7450 rpm: the Poincaré points fill a closed curve (see poincare.png of that run).
    let mut p = seed_params();
    p.pinion_speed_rpm = 7450.0;
    let m = model(&p, &synthetic_table());
    let settings = IntegratorSettings {
        record_periods: 400,
        ..IntegratorSettings::default()
    };
    let lab = RunLabel {
        name: "speed-rpm".into(),
        value: 7450.0,
    };
    // 400 recorded periods per window: the 0–1 test over 2 × 400 points gives K = 0.07
    // (measured); over 2 × 100 it scatters to 0.58 and the label is `unconverged`.
    let r = run_regime(
        &m,
        &settings,
        &RegimeSettings::default(),
        &[0.0; NSTATE],
        &lab,
    )
    .expect("run");
    let out = r.output;
    assert_eq!(r.regime.motion, Motion::QuasiPeriodic);
    assert!(r.regime.zero_one_k.expect("K") < 0.2);
    let l = out.lyapunov.expect("exponent").per_period;
    assert!(l.abs() < 0.02, "neutral exponent expected, λ₁ T_m = {l}");
    // Independent check that the set is one-dimensional (a curve, not a cloud or a few
    // points): the correlation sum C(r) = #{pairs closer than r} grows as r^D with D ≈ 1, so
    // C(2r)/C(r) ≈ 2 (a 2-D cloud gives 4, a finite periodic set 1). Points normalised by the
    // ranges of λ and λ'/ω_m; r = 2 % and 4 % of the unit box.
    let pts = out.poincare.plane_points(m.mesh_frequency_hz);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in &pts {
        for i in 0..2 {
            lo[i] = lo[i].min(q[i]);
            hi[i] = hi[i].max(q[i]);
        }
    }
    let norm: Vec<[f64; 2]> = pts
        .iter()
        .map(|q| {
            [
                (q[0] - lo[0]) / (hi[0] - lo[0]),
                (q[1] - lo[1]) / (hi[1] - lo[1]),
            ]
        })
        .collect();
    let count = |r: f64| {
        let mut c = 0usize;
        for i in 0..norm.len() {
            for j in i + 1..norm.len() {
                if ((norm[i][0] - norm[j][0]).powi(2) + (norm[i][1] - norm[j][1]).powi(2)).sqrt()
                    < r
                {
                    c += 1;
                }
            }
        }
        c as f64
    };
    let ratio = count(0.04) / count(0.02);
    eprintln!("7450 rpm: C(2r)/C(r) = {ratio:.3}, λ₁ T_m = {l:.4}");
    assert!(
        (1.6..2.6).contains(&ratio),
        "C(2r)/C(r) = {ratio}: not a curve"
    );
}
