//! Invariants and closed forms of the gear model: energy conservation, linear modes, the
//! steady state of the linear forced response.

use crate::common;

use approx::assert_relative_eq;
use common::*;
use dynamics::{simulate, Integrator, IntegratorSettings, RunLabel, NSTATE};
use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};

fn label() -> RunLabel {
    RunLabel {
        name: "test".into(),
        value: 0.0,
    }
}

/// Relative energy drift max_t |E(t) − E(0)| / max_t Σ|terms of E| of a dopri5 run from `x0`
/// (E = KE + support strain + mesh strain − work of the torques; its value is near 0 from rest,
/// so the scale is the sum of the magnitudes of its terms), and the share of samples with the
/// teeth apart. Also returns the drift relative to the largest kinetic energy.
fn energy_drift(b_m: f64, x0: &[f64; NSTATE], periods: usize) -> (f64, f64, f64) {
    let mut p = undamped(seed_params());
    p.half_backlash_m = b_m;
    let m = model(&p, &constant_table(8.1e8));
    let settings = IntegratorSettings {
        integrator: Integrator::Dopri5,
        steps_per_period: 16,
        transient_periods: 0,
        record_periods: periods,
        lyapunov: false,
        record_timeseries: true,
        rtol: 1e-13,
        atol_m: 1e-20,
        ..IntegratorSettings::default()
    };
    let out = simulate(&m, &settings, x0, &label()).expect("run");
    let ts = out.timeseries.expect("time series");
    let e0 = m.conservative_energy_j(0.0, x0);
    let mut drift: f64 = 0.0;
    let mut ke_max: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for (t, x) in ts.t_s.iter().zip(&ts.states) {
        drift = drift.max((m.conservative_energy_j(*t, x) - e0).abs());
        let ke: f64 = (0..6).map(|j| 0.5 * m.mass_kg[j] * x[6 + j].powi(2)).sum();
        let strain: f64 = (0..6)
            .map(|j| 0.5 * m.support_stiffness_n_per_m[j] * x[j].powi(2))
            .sum();
        let work: f64 = (0..6).map(|j| (m.applied_force_n[j] * x[j]).abs()).sum();
        let (lam, _) = m.mesh_deflection(x, &m.excitation_at(*t));
        let f = (lam.abs() - b_m).max(0.0);
        let mesh = 0.5 * m.k_mean_n_per_m * f * f;
        ke_max = ke_max.max(ke);
        scale = scale.max(ke + strain + work + mesh);
    }
    (
        drift / scale,
        out.statistics.contact_loss_fraction,
        drift / ke_max,
    )
}

#[test]
fn dopri5_conserves_energy_with_contact_loss() {
    // From rest with b = 50 µm: the torque drives the pinion across the backlash, the teeth
    // hit and separate again every cycle (no damping keeps them apart).
    let (drift, loss, drift_ke) = energy_drift(5e-5, &[0.0; NSTATE], 1000);
    assert!(loss > 0.05, "the run must lose contact (loss share {loss})");
    // Here the kinetic energy is of the order of E's terms, so the drift is small relative to
    // it too (measured ≈ 1e-11).
    assert!(
        drift_ke < 1e-9,
        "drift relative to the kinetic energy {drift_ke:e}"
    );
    // The contract: 1e-9 relative over 1000 mesh periods (events put each switch on the
    // surface, so the only error is dopri5's at rtol = 1e-13, accumulated over ~1e5 steps).
    eprintln!("energy drift (relative to Σ|terms|): {drift:e}");
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
}

#[test]
fn dopri5_conserves_energy_without_contact_loss() {
    let mut p = undamped(seed_params());
    p.half_backlash_m = 5e-5;
    let m = model(&p, &constant_table(8.1e8));
    // Start at the static equilibrium with a small velocity: the teeth stay in contact.
    let mut x0 = m.static_equilibrium().expect("loaded");
    x0[6] = 0.05;
    x0[8] = -0.1;
    let (drift, loss, _) = energy_drift(5e-5, &x0, 1000);
    assert_eq!(loss, 0.0, "the run must stay in contact");
    eprintln!("energy drift (relative to Σ|terms|): {drift:e}");
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
}

#[test]
fn free_response_spectrum_peaks_are_the_eigenfrequencies_of_m_inv_k() {
    let mut p = undamped(seed_params());
    p.half_backlash_m = 0.0;
    let m = model(&p, &constant_table(8.1e8));
    // Eigenvalues of M⁻¹K via the symmetric M^{-1/2} K M^{-1/2}.
    let (mass, k, _) = m.linear_matrices();
    let ks = DMatrix::from_fn(6, 6, |i, j| k[i][j] / (mass[i] * mass[j]).sqrt());
    let eig = SymmetricEigen::new(ks);
    let mut freqs_hz: Vec<f64> = eig
        .eigenvalues
        .iter()
        .filter(|&&w2| w2 > 1.0) // drop the rigid rotation (ω² = 0 to rounding)
        .map(|w2| w2.sqrt() / std::f64::consts::TAU)
        .collect();
    freqs_hz.sort_by(f64::total_cmp);
    assert_eq!(
        freqs_hz.len(),
        5,
        "five elastic modes and one rigid rotation"
    );
    // Free response about the static equilibrium from a generic displacement.
    let mut x0 = m.static_equilibrium().expect("loaded");
    for (j, v) in [1.0, -0.7, 0.4, 0.9, -1.3, 0.2].iter().enumerate() {
        x0[j] += v * 1e-6;
    }
    let settings = IntegratorSettings {
        integrator: Integrator::Dopri5,
        steps_per_period: 64,
        transient_periods: 0,
        record_periods: 2000,
        lyapunov: false,
        record_timeseries: true,
        rtol: 1e-11,
        ..IntegratorSettings::default()
    };
    let out = simulate(&m, &settings, &x0, &label()).expect("run");
    let ts = out.timeseries.expect("time series");
    // A generic combination of the coordinates shows every mode.
    let w = [1.0, 0.8, 0.6, -0.9, 1.1, -0.5];
    let signal: Vec<f64> = ts
        .states
        .iter()
        .map(|x| (0..6).map(|j| w[j] * x[j]).sum())
        .collect();
    let dt = m.mesh_period_s() / 64.0;
    let sp = dynamics::amplitude_spectrum(&signal, dt, m.mesh_frequency_hz);
    let peaks = sp.peak_frequencies_hz(5);
    for f in &freqs_hz {
        eprintln!("mode {f:.3} Hz, peaks {peaks:?}, Δf {}", sp.resolution_hz);
        let nearest = peaks
            .iter()
            .map(|p| (p - f).abs())
            .fold(f64::INFINITY, f64::min);
        // Within the spectral resolution Δf = 1/(N Δt) (= 1.25 Hz here).
        assert!(
            nearest <= sp.resolution_hz,
            "mode {f:.2} Hz: nearest peak {nearest:.3} Hz away (Δf = {:.3} Hz); peaks {peaks:?}",
            sp.resolution_hz
        );
    }
}

#[test]
fn forced_linear_gear_poincare_point_is_the_analytic_steady_state() {
    // b = 0, constant k_m, harmonic transmission error e = e_a sin(ω_m t): a linear forced
    // system M q'' + C_lin q' + K_lin q = p + (k e + c_m e') g. Steady state:
    // q = q_s + Im(Q e^{iωt}), (K_lin − ω²M + iωC_lin) Q = (k + iωc_m) e_a g; at t = kT_m the
    // Poincaré point is x* = (q_s + Im Q, ω Re Q).
    let mut p = seed_params();
    p.half_backlash_m = 0.0;
    p.static_te_amplitude_m = 2e-6;
    let m = model(&p, &constant_table(8.1e8));
    let (mass, k, c) = m.linear_matrices();
    let w = std::f64::consts::TAU * m.mesh_frequency_hz;
    let a = DMatrix::from_fn(6, 6, |i, j| {
        Complex::new(
            k[i][j] - if i == j { w * w * mass[i] } else { 0.0 },
            w * c[i][j],
        )
    });
    let rhs = DVector::from_fn(6, |i, _| {
        Complex::new(m.k_mean_n_per_m, w * m.mesh_damping_n_s_per_m)
            * p.static_te_amplitude_m
            * m.mesh_direction[i]
    });
    let q = a.lu().solve(&rhs).expect("nonsingular at ω ≠ 0");
    let qs = m.static_equilibrium().expect("loaded");
    let settings = IntegratorSettings {
        integrator: Integrator::Dopri5,
        transient_periods: 400,
        record_periods: 5,
        lyapunov: false,
        rtol: 1e-11,
        ..IntegratorSettings::default()
    };
    let out = simulate(&m, &settings, &[0.0; NSTATE], &label()).expect("run");
    let x = out.poincare.states.last().expect("points");
    let amp = q.iter().map(|z| z.norm()).fold(0.0, f64::max);
    for j in 0..6 {
        // Transient e^{−ζωt} after 400 periods and rtol 1e-11: agreement to 1e-6 of the
        // amplitude (positions) and of ω·amplitude (velocities).
        assert!(
            (x[j] - (qs[j] + q[j].im)).abs() <= 1e-6 * amp,
            "q[{j}]: {} vs {}",
            x[j],
            qs[j] + q[j].im
        );
        assert!(
            (x[6 + j] - w * q[j].re).abs() <= 1e-6 * w * amp,
            "v[{j}]: {} vs {}",
            x[6 + j],
            w * q[j].re
        );
    }
    // The amplitude of λ itself: |g·Q − e_a·(unit)| at the section equals the simulated value.
    let lam_exact: f64 = (0..6)
        .map(|j| m.mesh_direction[j] * (qs[j] + q[j].im))
        .sum();
    assert_relative_eq!(
        *out.poincare.lambda_m.last().expect("λ"),
        lam_exact,
        max_relative = 1e-6
    );
}
