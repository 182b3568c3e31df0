//! Convergence orders of the integrators, the Lyapunov exponent against published values and
//! closed forms, and the failure of a diverging run.

use crate::common;

use approx::assert_relative_eq;
use common::*;
use dynamics::integrate::{rk4_step, OdeSystem};
use dynamics::lyapunov::{largest_exponent, BenettinSettings};
use dynamics::samples::{LinearOscillator, Lorenz};
use dynamics::{
    simulate, DynamicsError, Integrator, IntegratorSettings, Model, RunLabel, State, NSTATE,
};

fn label() -> RunLabel {
    RunLabel {
        name: "speed-rpm".into(),
        value: 6000.0,
    }
}

/// A smooth case: constant k_m, a harmonic transmission error, started at the loaded static
/// equilibrium so the teeth never separate (no switching; the right-hand side is analytic).
fn smooth_model() -> Model {
    let mut p = seed_params();
    p.static_te_amplitude_m = 1e-6;
    model(&p, &constant_table(8.1e8))
}

fn final_state(m: &Model, integrator: Integrator, s: usize, rtol: f64, periods: usize) -> State {
    let x0 = m.static_equilibrium().expect("loaded");
    let settings = IntegratorSettings {
        integrator,
        steps_per_period: s,
        transient_periods: periods - 1,
        record_periods: 1,
        lyapunov: false,
        rtol,
        atol_m: 1e-18,
        ..IntegratorSettings::default()
    };
    let out = simulate(m, &settings, &x0, &label()).expect("smooth run");
    assert_eq!(
        out.statistics.contact_loss_fraction, 0.0,
        "the smooth case stays in contact"
    );
    out.final_state
}

/// Max-norm distance over positions (m) and velocities / ω_m (m).
fn distance(m: &Model, a: &State, b: &State) -> f64 {
    let w = std::f64::consts::TAU * m.mesh_frequency_hz;
    (0..NSTATE)
        .map(|i| (a[i] - b[i]).abs() / if i < 6 { 1.0 } else { w })
        .fold(0.0, f64::max)
}

#[test]
fn rk4_converges_with_order_four() {
    let m = smooth_model();
    let periods = 10;
    let reference = final_state(&m, Integrator::Rk4, 8192, 1e-9, periods);
    let steps = [96, 192, 384, 768];
    let errors: Vec<f64> = steps
        .iter()
        .map(|&s| {
            distance(
                &m,
                &final_state(&m, Integrator::Rk4, s, 1e-9, periods),
                &reference,
            )
        })
        .collect();
    for k in 0..steps.len() - 1 {
        let order = (errors[k] / errors[k + 1]).log2();
        eprintln!(
            "S = {} → {}: error {:e} → {:e}, order {order:.3}",
            steps[k],
            steps[k + 1],
            errors[k],
            errors[k + 1]
        );
        // Classical RK4 is 4th order; ±0.3 allows the pre-asymptotic terms at the coarsest S.
        assert!(
            (order - 4.0).abs() <= 0.3,
            "observed order {order} between S = {} and {}",
            steps[k],
            steps[k + 1]
        );
    }
}

#[test]
fn dopri5_meets_its_tolerance_and_converges() {
    let m = smooth_model();
    let periods = 10;
    let reference = final_state(&m, Integrator::Rk4, 8192, 1e-9, periods);
    let scale = (0..6).map(|i| reference[i].abs()).fold(0.0, f64::max);
    for rtol in [1e-6, 1e-8, 1e-10] {
        let x = final_state(&m, Integrator::Dopri5, 64, rtol, periods);
        let err = distance(&m, &x, &reference) / scale;
        eprintln!("dopri5 rtol {rtol:e}: global error {err:e} (relative to the largest position)");
        // Local control at rtol gives a global error of the same order over ~10 periods
        // (~100 steps); 10·rtol bounds it with room for the accumulation.
        assert!(err <= 10.0 * rtol, "rtol {rtol:e}: global error {err:e}");
    }
}

#[test]
fn lorenz_largest_exponent_is_0906() {
    let sys = Lorenz::classical();
    let settings = BenettinSettings {
        step: 0.005,
        transient_steps: 2_000,
        align_steps: 2_000,
        steps: 4_000_000, // 2·10⁴ time units
        renorm_steps: 20,
    };
    let l = largest_exponent(&sys, 0.0, [1.0, 1.0, 20.0], &settings);
    eprintln!("Lorenz λ₁ = {l:.4}");
    let (exact, tol) = Lorenz::LARGEST_EXPONENT;
    assert!(
        (l - exact).abs() <= tol,
        "Lorenz λ₁ = {l}, published {exact} ± {tol}"
    );
}

#[test]
fn damped_oscillator_exponent_is_minus_zeta_omega_n() {
    let osc = LinearOscillator {
        omega_n: 2.0 * std::f64::consts::PI * 50.0,
        zeta: 0.05,
        force_per_mass: 0.0,
        omega: 0.0,
    };
    let settings = BenettinSettings {
        step: 1e-4,
        transient_steps: 0,
        align_steps: 200,
        steps: 1_000_000, // 100 s = 5000 periods
        renorm_steps: 10,
    };
    let l = largest_exponent(&osc, 0.0, [1.0, 0.0], &settings);
    eprintln!(
        "damped oscillator λ₁ = {l:.4}, −ζω_n = {:.4}",
        osc.largest_exponent()
    );
    // Within 2 % (the issue). The Euclidean norm of (δx, δv) swings by up to a factor ω_n
    // within each period, so the finite-time error is ≤ ln(ω_n)/T ≈ 0.06 1/s (0.4 %) at T = 100 s.
    assert_relative_eq!(l, osc.largest_exponent(), max_relative = 0.02);
}

#[test]
fn damped_oscillator_free_response_matches_its_closed_form() {
    let osc = LinearOscillator {
        omega_n: 10.0,
        zeta: 0.1,
        force_per_mass: 0.0,
        omega: 0.0,
    };
    let mut x = [1.0, 0.5];
    let h = 1e-3;
    for i in 0..5000 {
        rk4_step(&osc, i as f64 * h, h, &mut x);
    }
    let exact = osc.free_response(1.0, 0.5, 5.0);
    // RK4 at ω_n h = 0.01: global error ~ (ω_n h)⁴ ω_n t / 120 ≈ 4e-9 of the amplitude.
    assert!(
        (x[0] - exact[0]).abs() < 1e-8 && (x[1] - exact[1]).abs() < 1e-7,
        "{x:?} vs {exact:?}"
    );
}

#[test]
fn forced_oscillator_poincare_fixed_point_is_the_steady_state() {
    let osc = LinearOscillator {
        omega_n: 10.0,
        zeta: 0.05,
        force_per_mass: 3.0,
        omega: 7.0,
    };
    let period = std::f64::consts::TAU / osc.omega;
    let s = 400;
    let h = period / s as f64;
    let mut x = [0.0, 0.0];
    let mut points = Vec::new();
    for k in 0..200 {
        for i in 0..s {
            rk4_step(&osc, k as f64 * period + i as f64 * h, h, &mut x);
        }
        points.push(x);
    }
    let (amp, phase) = osc.steady_state();
    // At t = kT: x = X cos(−φ), v = X ω sin(φ).
    let fixed = [amp * phase.cos(), amp * osc.omega * phase.sin()];
    let last = points[points.len() - 1];
    // Transient e^{−ζω_n t} = e^{−0.5·180} negligible; RK4 error ~1e-10 of X at ωh = 0.016.
    assert_relative_eq!(last[0], fixed[0], max_relative = 1e-7);
    assert_relative_eq!(last[1], fixed[1], max_relative = 1e-7);
    // The amplitude: √(x² + (v/ω)²) = X.
    assert_relative_eq!(
        (last[0].powi(2) + (last[1] / osc.omega).powi(2)).sqrt(),
        amp,
        max_relative = 1e-7
    );
    // And a fixed point: consecutive section points agree.
    assert!((points[198][0] - last[0]).abs() < 1e-9 * amp);
}

#[test]
fn gear_linear_exponent_is_the_least_damped_mode() {
    // b = 0, constant k_m: the linear system x' = A x. Its largest exponent is the largest real
    // part of the eigenvalues of A once the rigid rotation (eigenvalue 0, projected out) is
    // excluded.
    let mut p = seed_params();
    p.half_backlash_m = 0.0;
    let m = model(&p, &constant_table(8.1e8));
    let (mass, k, c) = m.linear_matrices();
    let a = nalgebra::DMatrix::from_fn(12, 12, |i, j| {
        if i < 6 {
            if j == i + 6 {
                1.0
            } else {
                0.0
            }
        } else if j < 6 {
            -k[i - 6][j] / mass[i - 6]
        } else {
            -c[i - 6][j - 6] / mass[i - 6]
        }
    });
    let eig = a.complex_eigenvalues();
    let max_re = eig
        .iter()
        .filter(|z| z.norm() > 1.0)
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let settings = IntegratorSettings {
        transient_periods: 50,
        record_periods: 400,
        lyapunov_align_periods: 50,
        ..IntegratorSettings::default()
    };
    let out = simulate(&m, &settings, &[0.0; NSTATE], &label()).expect("run");
    let l = out.lyapunov.expect("exponent").per_s;
    eprintln!("gear linear λ₁ = {l:.3} 1/s, max Re(eig A) = {max_re:.3} 1/s");
    // 2 % as for the oscillator (finite-time estimate over 400 periods).
    assert_relative_eq!(l, max_re, max_relative = 0.02);
}

/// The largest exponent from two nearby trajectories (Benettin's renormalised-neighbour
/// form), with RK4 at S steps per period: independent of the variational code and saltation.
fn two_trajectory_exponent(m: &Model, s: usize, transient: usize, periods: usize) -> f64 {
    use dynamics::integrate::rk4::GearRk4;
    let rk = GearRk4::new(m, s);
    let mut x = [0.0; NSTATE];
    for _ in 0..transient {
        for i in 0..s {
            rk.step(&mut x, i);
        }
    }
    let w = std::f64::consts::TAU * m.mesh_frequency_hz;
    let d0 = 1e-10; // m: 1e-5 of the vibration, 1e6 above rounding of the states
    let mut y = x;
    y[0] += d0;
    y[1] -= d0 * 0.5;
    let norm = |a: &State, b: &State| {
        let mut d = [0.0; NSTATE];
        for i in 0..NSTATE {
            d[i] = b[i] - a[i];
        }
        m.remove_rigid_rotation(&mut d);
        (0..NSTATE)
            .map(|i| (d[i] / if i < 6 { 1.0 } else { w }).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let start = norm(&x, &y);
    for i in 0..NSTATE {
        y[i] = x[i] + (y[i] - x[i]) * d0 / start;
    }
    let mut sum = 0.0;
    for _ in 0..periods {
        for i in 0..s {
            rk.step(&mut x, i);
            rk.step(&mut y, i);
        }
        let n = norm(&x, &y);
        sum += (n / d0).ln();
        for i in 0..NSTATE {
            y[i] = x[i] + (y[i] - x[i]) * d0 / n;
        }
    }
    sum / periods as f64
}

#[test]
fn chaotic_gear_exponent_agrees_with_two_nearby_trajectories() {
    let mut p = seed_params();
    p.pinion_speed_rpm = 7000.0;
    let m = model(&p, &synthetic_table());
    let settings = IntegratorSettings {
        transient_periods: 300,
        record_periods: 2000,
        ..IntegratorSettings::default()
    };
    let out = simulate(&m, &settings, &[0.0; NSTATE], &label()).expect("run");
    let variational = out.lyapunov.expect("exponent").per_period;
    let neighbour = two_trajectory_exponent(&m, 128, 300, 2000);
    eprintln!("7000 rpm λ₁ T_m: variational {variational:.4}, two trajectories {neighbour:.4}");
    assert!(
        variational > 0.1,
        "7000 rpm is chaotic: λ₁ T_m = {variational}"
    );
    // Both estimate the same exponent over 2000 periods; they differ by the finite-time
    // fluctuation (a few %) and the neighbour's finite separation: 10 %.
    assert_relative_eq!(variational, neighbour, max_relative = 0.10);
    // The default 100 recorded periods give the exponent within 25 % of the 2000-period one.
    let short = simulate(&m, &IntegratorSettings::default(), &[0.0; NSTATE], &label())
        .expect("run")
        .lyapunov
        .expect("exponent")
        .per_period;
    eprintln!("7000 rpm λ₁ T_m over 100 periods: {short:.4}");
    assert_relative_eq!(short, variational, max_relative = 0.25);
}

#[test]
fn a_diverging_run_stops_with_time_and_parameter_value() {
    // RK4 with 4 steps per period at 1000 rpm: ω_max h ≈ 50, far outside RK4's stability
    // region: the state overflows within a few periods.
    let mut p = seed_params();
    p.pinion_speed_rpm = 1000.0;
    let m = model(&p, &synthetic_table());
    let settings = IntegratorSettings {
        steps_per_period: 4,
        ..IntegratorSettings::default()
    };
    let lab = RunLabel {
        name: "speed-rpm".into(),
        value: 1000.0,
    };
    match simulate(&m, &settings, &[0.0; NSTATE], &lab) {
        Err(DynamicsError::NonFiniteState {
            time_s,
            param,
            param_value,
            ..
        }) => {
            assert!(time_s > 0.0 && time_s < 300.0 * m.mesh_period_s());
            assert_eq!(param, "speed-rpm");
            assert_eq!(param_value, 1000.0);
            let msg = simulate(&m, &settings, &[0.0; NSTATE], &lab)
                .expect_err("diverges")
                .to_string();
            assert!(
                msg.contains("t = ") && msg.contains("speed-rpm = 1000"),
                "{msg}"
            );
        }
        other => panic!("expected NonFiniteState, got {other:?}"),
    }
}

#[test]
fn lorenz_is_an_ode_system() {
    // The Lorenz right-hand side at a known point (by hand).
    let mut dx = [0.0; 3];
    Lorenz::classical().rhs(0.0, &[1.0, 2.0, 3.0], &mut dx);
    assert_eq!(dx, [10.0, 1.0 * 25.0 - 2.0, 2.0 - 8.0]);
}
