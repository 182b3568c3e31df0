//! Low speeds (issue 13, item 10) on the bundled seed config and synthetic table: at 1 rpm the
//! mesh period is 2.4 s, the motion quasi-static, and both integrators used to fail there
//! ("non-finite … the step is too large") because the Lyapunov tangent vector, renormalised
//! only at period ends, underflowed within the period (its vibration decays by e^{−576} in
//! one period). These tests run where it failed.

use crate::common;

use common::*;
use dynamics::step_choice::{highest_natural_frequency_rad_per_s, rk4_min_steps_per_period};
use dynamics::tangent_renormalization::renormalizations_per_period;
use dynamics::{
    run_regime, simulate, DynamicsError, Integrator, IntegratorSettings, Model, Motion,
    RegimeSettings, RunLabel, NSTATE,
};

fn at(speed_rpm: f64) -> (Model, RunLabel) {
    let mut p = seed_params();
    p.pinion_speed_rpm = speed_rpm;
    let lab = RunLabel {
        name: "speed-rpm".into(),
        value: speed_rpm,
    };
    (model(&p, &synthetic_table()), lab)
}

/// Short runs: 1 transient period (the impact from rest through the backlash decays at
/// ≈ 240 1/s, i.e. by e^{−576} within it), 1 align period, 1 recorded period.
fn short(integrator: Integrator, steps: usize) -> IntegratorSettings {
    IntegratorSettings {
        integrator,
        steps_per_period: steps,
        transient_periods: 2,
        record_periods: 1,
        lyapunov: true,
        lyapunov_align_periods: 1,
        record_timeseries: true,
        auto_steps: false,
        ..IntegratorSettings::default()
    }
}

#[test]
fn dopri5_at_1_rpm_gives_the_quasi_static_deflection() {
    let (m, lab) = at(1.0);
    // The renormalisations per period this needs (1 at ordinary speeds).
    assert!(renormalizations_per_period(&m) > 100);
    let out = simulate(&m, &short(Integrator::Dopri5, 64), &[0.0; NSTATE], &lab)
        .expect("dopri5 at 1 rpm");
    let ts = out.timeseries.as_ref().expect("time series");
    // Quasi-static: the mesh carries F_s = T_p/(R_p cos γ) at every instant, so
    // λ(t) = b + F_s / k_m(t) (no static TE in this table). The dynamic terms are of the order
    // (ω_m/ω_n)² ≈ (2.6/4.6e4)² and c_m λ'/F_s ≈ 1e-5 at the ramps of k_m.
    let fs = m.static_mesh_force_n();
    let mut worst = 0.0f64;
    for (t, lam) in ts.t_s.iter().zip(&ts.lambda_m) {
        let k = m.excitation_at(*t).k_mesh_n_per_m;
        let lam_qs = m.half_backlash_m + fs / k;
        worst = worst.max(((lam - lam_qs) / (lam_qs - m.half_backlash_m)).abs());
    }
    eprintln!(
        "1 rpm dopri5: {} samples, worst |λ − λ_qs| / (F_s/k_m) = {worst:.3e}",
        ts.t_s.len()
    );
    assert_eq!(ts.t_s.len(), 64);
    // 1e-4 of the mesh deflection: ten times the largest dynamic term above.
    assert!(worst < 1e-4, "worst relative deviation {worst:e}");
    // The largest Lyapunov exponent is the decay of the least damped vibration, as RK4 at its
    // stable step gives it (−240 1/s) and as dopri5 gives it at 200 rpm (−228 1/s).
    let dopri = out.lyapunov.expect("λ₁").per_s;
    let rk = simulate(
        &m,
        &short(Integrator::Rk4, rk4_min_steps_per_period(&m)),
        &[0.0; NSTATE],
        &lab,
    )
    .expect("rk4 at 1 rpm at its stable step")
    .lyapunov
    .expect("λ₁")
    .per_s;
    eprintln!("1 rpm: λ₁ dopri5 {dopri:.2} 1/s, rk4 {rk:.2} 1/s");
    assert!(dopri.is_finite() && rk.is_finite());
    // Two integrators, one exponent: within 3 % (one recorded period of 2.4 s each).
    assert!(
        ((dopri - rk) / rk).abs() < 0.03,
        "dopri5 {dopri} vs rk4 {rk}"
    );
    assert!((-260.0..-220.0).contains(&rk), "λ₁ = {rk}");
}

#[test]
fn rk4_at_low_speed_takes_the_steps_its_stability_needs_or_names_them() {
    // The transients: the start from rest decays at ≈ 240 1/s, so 30 periods (0.36 s) at
    // 200 rpm and the 2 periods (4.8 s) of `short` at 1 rpm leave nothing of it.
    for (speed, needed, transient) in [(200.0, 400, 30), (1.0, 79_952, 2)] {
        let (m, lab) = at(speed);
        // S_min = ⌈T_m ω_max / (0.5·2.78)⌉ with ω_max = 46305.1 rad/s and T_m = 60/(25 n):
        // 200 rpm: 0.012·46305.1/1.39 = 399.8; 1 rpm: 2.4·46305.1/1.39 = 79951.9.
        assert!((highest_natural_frequency_rad_per_s(&m) - 46305.1).abs() < 0.1);
        assert_eq!(rk4_min_steps_per_period(&m), needed);
        // The default 128 steps really are unstable there (what the issue saw): the stiffest
        // mode grows from rounding until the state overflows (within 100 periods at 200 rpm,
        // h ω_max = 4.3; in the first period at 1 rpm, h ω_max = 868).
        let unstable = IntegratorSettings {
            lyapunov: false,
            transient_periods: 100,
            ..short(Integrator::Rk4, 128)
        };
        assert!(matches!(
            simulate(&m, &unstable, &[0.0; NSTATE], &lab),
            Err(DynamicsError::NonFiniteState { .. })
        ));
        // Asked for 128: refused with the number to pass.
        let asked = IntegratorSettings {
            record_timeseries: false,
            transient_periods: transient,
            // A period is recognised from a few recurrent points (one is unresolved).
            record_periods: 4,
            ..short(Integrator::Rk4, 128)
        };
        let rs = RegimeSettings {
            max_transient_periods: 0,
            ..RegimeSettings::default()
        };
        let e = run_regime(&m, &asked, &rs, &[0.0; NSTATE], &lab)
            .expect_err("too few steps")
            .to_string();
        assert!(
            e.contains(&format!("--steps-per-period {needed}")),
            "{speed} rpm: {e}"
        );
        // Left to choose: it runs at S_min and labels the quasi-static motion P1.
        let auto = IntegratorSettings {
            auto_steps: true,
            ..asked
        };
        let r = run_regime(&m, &auto, &rs, &[0.0; NSTATE], &lab)
            .unwrap_or_else(|e| panic!("{speed} rpm: {e}"));
        let g = &r.regime;
        eprintln!(
            "{speed} rpm: {} at {} steps/period (windows {}, refined {} with a point shift of \
             {:?} m against {:.3e} m), λ₁ = {:.1} 1/s",
            g.motion,
            g.steps_per_period,
            g.window_motion,
            g.accuracy.refined_motion,
            g.accuracy.point_shift_m,
            g.accuracy.shift_tolerance_m,
            g.lyapunov.map_or(f64::NAN, |l| l.per_s)
        );
        assert_eq!(g.steps_per_period, needed);
        // Stable at S_min: two windows agree on the quasi-static P1 and so does the refined
        // run at 2·S_min. (Whether S_min is also accurate enough for the label is the accuracy
        // check's verdict, printed above: at 200 rpm the P1 point moves by 6.0 µm of the
        // 104 µm orbit under refinement, beyond the 1 % it allows, so the label is
        // `unconverged`; at 1 rpm it stands.)
        assert_eq!(g.window_motion, Motion::Periodic(1), "{speed} rpm");
        assert!(g.windows_agree, "{speed} rpm");
        assert_eq!(
            g.accuracy.refined_motion,
            Motion::Periodic(1),
            "{speed} rpm"
        );
        assert!(g.lyapunov.is_some_and(|l| l.per_s < -200.0), "{speed} rpm");
    }
}
