//! Issue 9, items 3 and 4: a P-n label carries the Floquet multipliers of its shot orbit (and is
//! refused when the orbit is not the run's), and `starts` finds the coexisting attractors of the
//! bundled seed config and synthetic table.
//!
//! The figures in the comments come from `facegear bifurcation --config
//! examples/seed-helicopter.toml --table examples/seed-helicopter-stiffness-synthetic.csv
//! --param speed-rpm --from 6500 --to 8000 --steps 31 --starts 4` (regimes.csv).

use crate::common;

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::Instant;

use common::*;
use dynamics::attractors::random_start;
use dynamics::{
    check_periodic_label, run_regime, run_sweep, simulate, FloquetStatus, IntegratorSettings,
    ModelParam, Motion, RegimeRun, RegimeSettings, RelativeCoordinates, RunLabel, ShootingSettings,
    StartKind, SweepPoint, SweepSpec, NREL,
};

fn seed_model(speed_rpm: f64) -> dynamics::Model {
    let mut p = seed_params();
    p.pinion_speed_rpm = speed_rpm;
    model(&p, &synthetic_table())
}

fn label(v: f64) -> RunLabel {
    RunLabel {
        name: "speed-rpm".into(),
        value: v,
    }
}

fn labelled_from_rest(m: &dynamics::Model, v: f64) -> RegimeRun {
    run_regime(
        m,
        &IntegratorSettings::default(),
        &RegimeSettings::default(),
        &[0.0; dynamics::NSTATE],
        &label(v),
    )
    .expect("the labelled run succeeds")
}

fn shooting() -> ShootingSettings {
    ShootingSettings {
        max_iterations: 12,
        ..ShootingSettings::default()
    }
}

#[test]
fn p1_label_carries_floquet_multipliers_that_match_the_lyapunov_exponent() {
    // 6500 rpm: P1 without contact loss (the sweep: max |μ| = 0.91426, λ₁ = −251.6 1/s).
    let m = seed_model(6500.0);
    let t0 = Instant::now();
    let run = labelled_from_rest(&m, 6500.0);
    let run_s = t0.elapsed().as_secs_f64();
    assert_eq!(run.regime.motion, Motion::Periodic(1));
    let t1 = Instant::now();
    let check = check_periodic_label(&m, &run, &shooting()).expect("a P-n label is checked");
    let check_s = t1.elapsed().as_secs_f64();
    let mu = check.max_abs_multiplier.expect("converged");
    eprintln!(
        "6500 rpm: max|μ| = {mu:.6}, Newton iterations {}, residual {:.2e}, orbit shift {:.2e} m \
         (tolerance {:.2e} m); labelled run {run_s:.3} s, Floquet check {check_s:.3} s",
        check.newton_iterations,
        check.newton_residual.unwrap_or(f64::NAN),
        check.orbit_shift_m.unwrap_or(f64::NAN),
        check.shift_tolerance_m
    );
    assert_eq!(check.status, FloquetStatus::Stable);
    assert_eq!(check.multipliers.len(), NREL);
    // The run's point is on the orbit to RK4's error (~1e-8 m): Newton needs few iterations.
    assert!(check.newton_iterations <= 3, "{}", check.newton_iterations);
    assert!(check
        .orbit_shift_m
        .is_some_and(|d| d <= check.shift_tolerance_m));
    // An independent number: the Benettin exponent of a long RK4 run on the orbit (tangent by
    // RK4 on the same steps, no saltation matrix needed without contact loss) converges to
    // ln max|μ| per period. The second modulus is 0.896, so after 400 align periods the
    // leading direction dominates by (0.896/0.914)^400 ≈ 4e-4; over 2000 recorded periods the
    // rotation of the complex pair averages out to O(1/2000) in the mean log growth.
    let long = IntegratorSettings {
        transient_periods: 0,
        lyapunov_align_periods: 400,
        record_periods: 2000,
        ..IntegratorSettings::default()
    };
    let x = *run.output.poincare.states.last().expect("points");
    let out = simulate(&m, &long, &x, &label(6500.0)).expect("long run");
    let lyap = out.lyapunov.expect("exponent").per_period;
    eprintln!("ln max|μ| = {:.6}, Benettin λ₁·T_m = {lyap:.6}", mu.ln());
    assert!(
        (lyap - mu.ln()).abs() <= 0.01 * mu.ln().abs(),
        "λ₁ T = {lyap}, ln|μ| = {}",
        mu.ln()
    );
}

/// The P2 of the 24 × 8 regime map of the README (speed 1000–12000 rpm × pinion support
/// stiffness 5e8–2e9 N/m): 12000 rpm at 5e8 + 1.5e9/7 N/m, with contact loss.
fn p2_model() -> dynamics::Model {
    let mut p = seed_params();
    p.pinion_speed_rpm = 12000.0;
    let p = ModelParam::PinionSupportStiffness
        .apply(&p, 5e8 + 1.5e9 / 7.0, "support")
        .expect("stiffness");
    model(&p, &synthetic_table())
}

#[test]
fn a_p_n_label_off_its_orbit_or_without_one_is_refused() {
    let m = p2_model();
    let run = labelled_from_rest(&m, 12000.0);
    assert_eq!(run.regime.motion, Motion::Periodic(2));
    let good = check_periodic_label(&m, &run, &shooting()).expect("checked");
    eprintln!(
        "12000 rpm P2: max|μ| = {:?}, iterations {}, shift {:?} m, least period {:?}",
        good.max_abs_multiplier,
        good.newton_iterations,
        good.orbit_shift_m,
        good.orbit_period_mesh_cycles
    );
    assert_eq!(good.status, FloquetStatus::Stable);
    assert_eq!(good.orbit_period_mesh_cycles, Some(2));
    assert!(good.max_abs_multiplier.is_some_and(|mu| mu < 1.0));
    // The run's λ moved by 10 tolerances: Newton still finds the orbit from the (unchanged)
    // state, but the run's points are not on it.
    let mut off = run.clone();
    let shift = 10.0 * good.shift_tolerance_m;
    off.output
        .poincare
        .lambda_m
        .iter_mut()
        .for_each(|l| *l += shift);
    let c = check_periodic_label(&m, &off, &shooting()).expect("checked");
    assert_eq!(c.status, FloquetStatus::OtherOrbit);
    assert!(c
        .orbit_shift_m
        .is_some_and(|d| (d - shift).abs() <= 0.2 * shift));
    assert!(!c.passed());
    // A start far from any orbit (λ' of 0.3 m/s) with one Newton iteration allowed.
    let mut far = run.clone();
    if let Some(x) = far.output.poincare.states.last_mut() {
        x[8] += 0.3;
    }
    let one = ShootingSettings {
        max_iterations: 1,
        ..ShootingSettings::default()
    };
    let c = check_periodic_label(&m, &far, &one).expect("checked");
    assert_eq!(c.status, FloquetStatus::NotConverged);
    assert!(c.error.is_some() && c.max_abs_multiplier.is_none());
    // Not a P-n label: nothing to check.
    let mut chaotic = run;
    chaotic.regime.motion = Motion::Chaotic;
    assert!(check_periodic_label(&m, &chaotic, &shooting()).is_none());
}

#[test]
fn rk4s_p5_at_7250_rpm_is_a_p1_of_the_flow_and_is_refused() {
    // 7250 rpm from rest at 128 RK4 steps per period: five points spread over 0.24 µm that the
    // refined re-run at 256 steps repeats, but Newton on P⁵ (dopri5, rtol 1e-11) lands on a
    // stable P1 within the shift tolerance of them, and a dopri5 run from rest is P1 too.
    let m = seed_model(7250.0);
    let run = labelled_from_rest(&m, 7250.0);
    assert_eq!(run.regime.motion, Motion::Periodic(5));
    let c = check_periodic_label(&m, &run, &shooting()).expect("checked");
    eprintln!(
        "7250 rpm P5: status {:?}, least period {:?}, max|μ| of P⁵ {:?}, shift {:?} m (tolerance {:.3e} m, τ {:.3e} m)",
        c.status, c.orbit_period_mesh_cycles, c.max_abs_multiplier, c.orbit_shift_m,
        c.shift_tolerance_m, run.regime.tolerance_m
    );
    assert_eq!(c.status, FloquetStatus::ShorterPeriod);
    assert_eq!(c.orbit_period_mesh_cycles, Some(1));
    assert!(c.max_abs_multiplier.is_some_and(|mu| mu < 1.0));
    let (regime, _) = dynamics::checked_regime(&m, &run);
    assert_eq!(regime.motion, Motion::Unconverged);
    let dopri = IntegratorSettings {
        integrator: dynamics::Integrator::Dopri5,
        rtol: 1e-11,
        ..IntegratorSettings::default()
    };
    let exact = run_regime(
        &m,
        &dopri,
        &RegimeSettings::default(),
        &[0.0; dynamics::NSTATE],
        &label(7250.0),
    )
    .expect("dopri5 run");
    assert_eq!(exact.regime.motion, Motion::Periodic(1));
}

#[test]
fn a_p2_label_whose_shot_orbit_is_the_p1_twice_is_refused() {
    // 6500 rpm: P1 (above). The run is relabelled P2 with every other Poincaré point moved by
    // half the shift tolerance: two points a classifier with τ = δ/4 would call distinct, both
    // within the shift tolerance of the P1 orbit that Newton on P² finds from the last point.
    // The distance to the run's points alone would let the P2 stand.
    let m = seed_model(6500.0);
    let run = labelled_from_rest(&m, 6500.0);
    assert_eq!(run.regime.motion, Motion::Periodic(1));
    let mut p2 = run.clone();
    p2.regime.motion = Motion::Periodic(2);
    let delta = 0.5 * run.regime.accuracy.shift_tolerance_m;
    p2.regime.tolerance_m = 0.25 * delta;
    let len = p2.output.poincare.lambda_m.len();
    for k in (0..len).filter(|k| (len - 1 - k) % 2 == 1) {
        p2.output.poincare.lambda_m[k] += delta;
    }
    let c = check_periodic_label(&m, &p2, &shooting()).expect("checked");
    eprintln!(
        "6500 rpm as P2: status {:?}, least period {:?}, shift {:?} m (tolerance {:.3e} m), max|μ| {:?}",
        c.status, c.orbit_period_mesh_cycles, c.orbit_shift_m, c.shift_tolerance_m, c.max_abs_multiplier
    );
    assert!(
        c.orbit_shift_m.is_some_and(|d| d <= c.shift_tolerance_m),
        "the shift alone would pass"
    );
    assert_eq!(c.orbit_period_mesh_cycles, Some(1));
    assert_eq!(c.status, FloquetStatus::ShorterPeriod);
    assert!(!c.passed());
    let (regime, _) = dynamics::checked_regime(&m, &p2);
    assert_eq!(regime.motion, Motion::Unconverged);
    // The real P1 keeps its period.
    let one = check_periodic_label(&m, &run, &shooting()).expect("checked");
    assert_eq!(one.orbit_period_mesh_cycles, Some(1));
    assert_eq!(one.status, FloquetStatus::Stable);
}

#[test]
fn random_starts_move_lambda_by_the_drawn_amount_and_repeat() {
    let m = seed_model(7000.0);
    let rc = RelativeCoordinates::new(&m);
    let ex = m.excitation_at(0.0);
    let w = std::f64::consts::TAU * m.mesh_frequency_hz;
    let mut center = [0.0; dynamics::NSTATE];
    center[0] = 3e-6;
    center[2] = 2e-5;
    center[8] = 1e-3;
    let center = rc.embed(&rc.reduce(&center));
    let (l0, d0) = m.mesh_deflection(&center, &ex);
    let scale = 1e-4;
    let mut seen = Vec::new();
    for k in 3..12 {
        let x = random_start(&m, &center, scale, 17, k);
        assert_eq!(x, random_start(&m, &center, scale, 17, k), "reproducible");
        let (l, d) = m.mesh_deflection(&x, &ex);
        let (a, b) = (l - l0, (d - d0) / w);
        assert!(
            a.abs() <= scale && b.abs() <= scale,
            "Δλ = {a}, Δλ'/ω = {b}"
        );
        // The rigid rotation stays zero: the state is its own relative-coordinate image.
        let back = rc.embed(&rc.reduce(&x));
        for (p, q) in x.iter().zip(&back) {
            assert!((p - q).abs() <= 1e-15 * (1.0 + p.abs()), "{p} vs {q}");
        }
        seen.push(a);
    }
    seen.sort_by(f64::total_cmp);
    seen.dedup();
    assert_eq!(seen.len(), 9, "distinct draws");
    assert_ne!(
        random_start(&m, &center, scale, 17, 3),
        random_start(&m, &center, scale, 18, 3)
    );
}

/// A speed sweep with `starts`, collected by (value index, attractor).
fn sweep_with_starts(from: f64, to: f64, steps: usize, starts: usize) -> Vec<SweepPoint> {
    let spec = SweepSpec {
        param: ModelParam::SpeedRpm,
        from,
        to,
        steps,
        continuation: false,
        shard: None,
        starts,
    };
    let found = Mutex::new(Vec::new());
    run_sweep(
        &seed_params(),
        &synthetic_table(),
        "synthetic",
        &spec,
        &IntegratorSettings::default(),
        &RegimeSettings::default(),
        &BTreeMap::new(),
        |p: SweepPoint| found.lock().expect("lock").push(p),
    )
    .expect("sweep");
    let mut v = found.into_inner().expect("lock");
    v.sort_by_key(|p| (p.index, p.attractor));
    v
}

fn show(pts: &[&SweepPoint]) {
    for p in pts {
        eprintln!(
            "{} rpm attractor {}: {} (window {:?}, basin {:.2}, from {:?}, λ₁ {:?} 1/s, max|μ| {:?}, contact loss {:?})",
            p.value,
            p.attractor,
            p.motion,
            p.regime.as_ref().map(|r| r.window_motion),
            p.basin_share,
            p.found_from,
            p.lyapunov.map(|l| l.per_s),
            p.floquet.as_ref().and_then(|f| f.max_abs_multiplier),
            p.statistics.map(|s| s.contact_loss_fraction)
        );
    }
}

#[test]
fn starts_find_the_coexisting_attractors_at_7000_and_7050_rpm() {
    // Reduced grid: 7000–7200 rpm in 5 values (the down chain needs the values above), 3
    // starts (zero, up, down); about 10 s of CPU.
    let pts = sweep_with_starts(7000.0, 7200.0, 5, 3);
    for (index, v) in [(0, 7000.0), (1, 7050.0)] {
        let at: Vec<&SweepPoint> = pts.iter().filter(|p| p.index == index).collect();
        show(&at);
        assert_eq!(at.len(), 2, "two attractors at {v} rpm");
        let share: f64 = at.iter().map(|p| p.basin_share).sum();
        assert!((share - 1.0).abs() < 1e-12, "basin shares sum to {share}");
        assert!(at.iter().all(|p| p.attractors == 2));
        // From rest (and from the up-sweep): chaos, λ₁ ≈ +966 and +1059 1/s, K ≈ 0.99.
        let chaos = at[0];
        assert_eq!(chaos.motion, Motion::Chaotic);
        assert!(chaos.found_from.contains(&StartKind::Zero));
        assert!(chaos.lyapunov.is_some_and(|l| l.per_s > 100.0));
        assert!(chaos
            .regime
            .as_ref()
            .and_then(|r| r.zero_one_k)
            .is_some_and(|k| k > 0.9));
        let other = at[1];
        assert_eq!(other.found_from, vec![StartKind::Down]);
        if index == 1 {
            // 7050 rpm from the down-sweep: P1 with 36 % contact loss, Floquet-stable.
            assert_eq!(other.motion, Motion::Periodic(1));
            let fl = other.floquet.as_ref().expect("a P1 is checked");
            assert_eq!(fl.status, FloquetStatus::Stable);
            assert!(fl.max_abs_multiplier.is_some_and(|mu| mu < 1.0));
            assert!(other
                .statistics
                .is_some_and(|s| s.contact_loss_fraction > 0.2));
        } else {
            // 7000 rpm from the down-sweep: a regular attractor (λ₁ ≈ −134 1/s, two windows
            // agree on P5 at 128 steps per period) that is P15 at 256 steps: kept apart from the
            // chaos and labelled unconverged, not P5.
            assert_eq!(other.motion, Motion::Unconverged);
            let r = other.regime.as_ref().expect("numbers");
            assert_eq!(r.window_motion, Motion::Periodic(5));
            assert_eq!(r.accuracy.refined_motion, Motion::Periodic(15));
            assert!(!r.accuracy.passed);
            assert!(other.lyapunov.is_some_and(|l| l.per_s < 0.0));
        }
    }
}
