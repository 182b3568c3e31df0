//! A table over several mesh cycles (metadata `cycles`: a design with manufacturing errors
//! spans one pinion revolution, N₁ cycles) drives the dynamics: its excitation is periodic over
//! the revolution, the run's period and its Poincaré section are the revolution, and the
//! spectrum of a linear run has the shaft-order sidebands f_m ± f_m/N₁.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use dynamics::samples::seed_params;
use dynamics::{amplitude_spectrum, simulate, IntegratorSettings, Model, RunLabel, StiffnessTable};
use std::f64::consts::TAU;

/// Pinion teeth of the seed design: the table spans 25 mesh cycles.
const CYCLES: usize = 25;
const ROWS_PER_CYCLE: usize = 16;

/// A revolution table: k_m constant (k_mean of the seed's synthetic table) and an amplitude-
/// modulated static TE e(φ) = A·(1 + μ·cos(2πφ/C))·sin(2πφ), the shape a runout or a run of
/// pitch deviations gives the mesh harmonic (A = 2 µm, μ = 0.5).
fn revolution_table() -> StiffnessTable {
    let n = CYCLES * ROWS_PER_CYCLE;
    let phase: Vec<f64> = (0..n).map(|i| i as f64 / ROWS_PER_CYCLE as f64).collect();
    let te: Vec<f64> = phase
        .iter()
        .map(|&p| 2e-6 * (1.0 + 0.5 * (TAU * p / CYCLES as f64).cos()) * (TAU * p).sin())
        .collect();
    let meta = dynamics::TableMeta {
        cycles: CYCLES,
        ..Default::default()
    };
    StiffnessTable::new(meta, phase, vec![8.1e8; n], Some(te), vec![]).unwrap()
}

#[test]
fn a_table_over_cycles_validates_against_its_metadata_and_interpolates_periodically() {
    let t = revolution_table();
    assert_eq!(t.cycles().unwrap(), CYCLES);
    let e = t.static_te_interpolant().unwrap();
    // Periodic over C = 25, not over 1: e(φ + 25) = e(φ), e(φ + 1) ≠ e(φ) (the modulation).
    assert!((e.value(3.3) - e.value(28.3)).abs() < 1e-18);
    assert!((e.value(3.25) - e.value(4.25)).abs() > 1e-7);
    // A phase beyond the declared cycles, and a bad `cycles`, are refused with the file's name.
    let mut bad = t.clone();
    bad.meta.cycles = 24;
    let err = bad.validate("rev.csv").unwrap_err().to_string();
    assert!(
        err.contains("rev.csv") && err.contains("outside [0, 24)"),
        "{err}"
    );
    bad.meta.cycles = 0;
    let err = bad.validate("rev.csv").unwrap_err().to_string();
    assert!(
        err.contains("cycles: 0") && err.contains("1..=1000"),
        "{err}"
    );
    let text = t.to_csv_string().replace("# cycles: 25", "# cycles: zero");
    let err = StiffnessTable::from_csv_str(&text, "rev.csv")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("rev.csv") && err.contains("cycles: zero"),
        "{err}"
    );
    // The CSV round trip keeps it.
    let back = StiffnessTable::from_csv_str(&t.to_csv_string(), "rev.csv").unwrap();
    assert_eq!(back, t);
}

/// A linear run (no backlash: b = 0, the mesh never switches; k_m constant) on the revolution
/// table: the model's period is 25 mesh periods; once the transient has died the Poincaré
/// section, taken once per revolution, is one point (spread below 1e-9 of the vibration's
/// amplitude; a section once per mesh period would hold 25 distinct points), and the λ spectrum has its three largest peaks at mesh orders 1 and 1 ± 1/25
/// (the sidebands f_m ± f_shaft), each on its bin to the FFT resolution 1/(8·25) of an order.
#[test]
fn a_linear_run_on_a_revolution_table_shows_the_shaft_order_sidebands() {
    let mut p = seed_params().unwrap();
    p.half_backlash_m = 0.0;
    p.static_te_amplitude_m = 0.0;
    let model = Model::new(&p, &revolution_table(), "revolution").unwrap();
    assert_eq!(model.cycles, CYCLES);
    assert!((model.period_s() - CYCLES as f64 * model.mesh_period_s()).abs() < 1e-18);
    let steps = 256;
    let settings = IntegratorSettings {
        steps_per_period: steps,
        // 40 revolutions (1000 mesh periods) of transient, 8 recorded revolutions.
        transient_periods: 40,
        record_periods: 8,
        lyapunov: false,
        record_timeseries: true,
        ..IntegratorSettings::default()
    };
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: p.pinion_speed_rpm,
    };
    let out = simulate(&model, &settings, &[0.0; 12], &label).unwrap();
    let ts = out.timeseries.unwrap();
    assert_eq!(
        ts.lambda_m.len(),
        8 * CYCLES * steps,
        "C·S samples per period"
    );
    let lam = &out.poincare.lambda_m;
    assert_eq!(lam.len(), 8);
    // The vibration's amplitude: half the peak-to-peak of λ (its mean is the static deflection).
    let (lo, hi) = ts
        .lambda_m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let amp = 0.5 * (hi - lo);
    let spread = lam.iter().fold(0.0f64, |a, v| a.max((v - lam[0]).abs()));
    assert!(spread < 1e-9 * amp, "section spread {spread} of {amp}");

    let dt = model.mesh_period_s() / steps as f64;
    let sp = amplitude_spectrum(&ts.lambda_m, dt, model.mesh_frequency_hz);
    let resolution = 1.0 / (8.0 * CYCLES as f64);
    assert!((sp.resolution_hz / model.mesh_frequency_hz - resolution).abs() < 1e-12);
    // Local maxima, largest first.
    let a = &sp.amplitude;
    let mut peaks: Vec<(f64, f64)> = (1..a.len() - 1)
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .map(|k| (sp.mesh_order[k], a[k]))
        .collect();
    peaks.sort_by(|x, y| y.1.total_cmp(&x.1));
    let mut top: Vec<f64> = peaks.iter().take(3).map(|p| p.0).collect();
    top.sort_by(f64::total_cmp);
    let want = [1.0 - 1.0 / CYCLES as f64, 1.0, 1.0 + 1.0 / CYCLES as f64];
    for (got, w) in top.iter().zip(want) {
        assert!(
            (got - w).abs() <= 0.5 * resolution + 1e-12,
            "peaks at mesh orders {top:?}, want {want:?}"
        );
    }
    // The amplitudes: each line of e (carrier ≈ A, sidebands ≈ μA/2) through the model's frequency
    // response H(ω) = gᵀZ⁻¹g·(k + iωc_m) − 1 from e to λ, Z = K_lin − ω²M + iωC_lin (the
    // linear model of Model::linear_matrices; b = 0 and k_m constant make it exact). Every
    // line sits on a bin (a whole number of revolutions is recorded) and the lines are 8 bins
    // apart, so the Hann window gives each its amplitude. The 2e-3 tolerance is RK4's error:
    // at the table's rows e' jumps, which the fixed step meets at its ends (its last stage
    // takes the next segment's slope), so the error falls only about as h²: measured 0.7 % at
    // 64 steps per mesh period, 0.1 % at 256 (the steps used).
    let at = |order: f64| {
        peaks
            .iter()
            .find(|p| (p.0 - order).abs() <= 0.5 * resolution + 1e-12)
            .unwrap()
            .1
    };
    let e = model.static_te.as_ref().unwrap();
    for order in want {
        let h = response(&model, TAU * model.mesh_frequency_hz * order);
        let expected = line_amplitude(e, order) * h;
        let got = at(order);
        assert!(
            (got - expected).abs() < 2e-3 * expected,
            "order {order}: amplitude {got}, H·E = {expected}"
        );
    }
}

/// The amplitude 2·|(1/C)·∫₀ᶜ e(φ)·exp(−2πiνφ) dφ| of the line at mesh order ν of the table's
/// interpolant e (what the dynamics runs on: the piecewise-linear interpolant of A·(1 + μ
/// cos)·sin has its lines at A and μA/2 times sinc²(ν/16), 0.988 at 16 rows per cycle), by
/// the trapezoidal rule at 64 points per row (error O(h²) at the kinks: below 1e-6 of a line).
fn line_amplitude(e: &dynamics::PeriodicLinear, order: f64) -> f64 {
    let n = CYCLES * ROWS_PER_CYCLE * 64;
    let h = CYCLES as f64 / n as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for i in 0..n {
        let phi = i as f64 * h;
        let v = e.value(phi);
        re += v * (TAU * order * phi).cos();
        im -= v * (TAU * order * phi).sin();
    }
    2.0 * (re * re + im * im).sqrt() * h / CYCLES as f64
}

/// |H(ω)| of the linear model from e to λ (see the test).
fn response(model: &Model, omega: f64) -> f64 {
    use nalgebra::{Complex, DMatrix, DVector};
    let (m, k, c) = model.linear_matrices();
    let z = DMatrix::from_fn(6, 6, |i, j| {
        let mass = if i == j { m[i] } else { 0.0 };
        Complex::new(k[i][j] - omega * omega * mass, omega * c[i][j])
    });
    let g = DVector::from_iterator(
        6,
        model.mesh_direction.iter().map(|&v| Complex::new(v, 0.0)),
    );
    let q = z.lu().solve(&g).unwrap();
    let ggq: Complex<f64> = g.iter().zip(q.iter()).map(|(a, b)| a * b).sum();
    let km = Complex::new(model.k_mean_n_per_m, omega * model.mesh_damping_n_s_per_m);
    (ggq * km - Complex::new(1.0, 0.0)).norm()
}

/// The excitation the dynamics runs on is the table's `static_te_m`: at every row of the
/// revolution table e(φ_i) equals the column exactly (the interpolant passes through its nodes),
/// half way between rows it is their mean, and the config's harmonic `static_te_amplitude_m` e_a
/// only adds e_a·sin(2πφ) on top.
#[test]
fn the_dynamics_excitation_is_the_tables_static_te() {
    let table = revolution_table();
    let te = table.static_te_m.clone().unwrap();
    let mut p = seed_params().unwrap();
    p.static_te_amplitude_m = 0.0;
    let model = Model::new(&p, &table, "revolution").unwrap();
    for (i, &phase) in table.mesh_phase.iter().enumerate() {
        assert_eq!(model.excitation_at_phase(phase).te_m, te[i], "row {i}");
        // A phase one revolution later gives the same excitation.
        let later = model.excitation_at_phase(phase + CYCLES as f64).te_m;
        assert!((later - te[i]).abs() < 1e-18, "row {i}: {later}");
        let j = (i + 1) % te.len();
        let mid = phase + 0.5 / ROWS_PER_CYCLE as f64;
        let want = 0.5 * (te[i] + te[j]);
        assert!((model.excitation_at_phase(mid).te_m - want).abs() < 1e-18);
    }
    p.static_te_amplitude_m = 3e-6;
    let with_harmonic = Model::new(&p, &table, "revolution").unwrap();
    for (i, &phase) in table.mesh_phase.iter().enumerate() {
        let want = te[i] + 3e-6 * (TAU * phase).sin();
        assert!((with_harmonic.excitation_at_phase(phase).te_m - want).abs() < 1e-18);
    }
}
