//! Periodic orbits by shooting and their Floquet multipliers, checked against physics that does
//! not share their code: matrix exponentials of a piecewise-constant linear system (Meissner),
//! central finite differences of the Poincaré map, and a long simulation by the run integrator.

use crate::common;

use approx::assert_relative_eq;
use dynamics::floquet::multipliers;
use dynamics::relative_coordinates::{RelMatrix, RelState};
use dynamics::{
    find_periodic_orbit, simulate, Integrator, IntegratorSettings, MapSettings, Model, PoincareMap,
    RunLabel, ShootingSettings, StiffnessTable, NREL, NSTATE,
};
use nalgebra::SMatrix;

/// A speed of the seed model with a P1 orbit whose teeth separate each period (found with
/// `facegear orbit`, see the README).
const CONTACT_LOSS_SPEED_RPM: f64 = 8500.0;

type M12 = SMatrix<f64, NSTATE, NSTATE>;

/// The 12×12 system matrix of the model in drive contact with mesh stiffness k:
/// A = [[0, I], [−M⁻¹(K + k g gᵀ), −M⁻¹(C + c_m g gᵀ)]].
fn drive_matrix(m: &Model, k: f64) -> M12 {
    let g = &m.mesh_direction;
    let mut a = M12::zeros();
    for i in 0..6 {
        a[(i, 6 + i)] = 1.0;
        for j in 0..6 {
            let mut kk = k * g[i] * g[j];
            let mut cc = m.mesh_damping_n_s_per_m * g[i] * g[j];
            if i == j {
                kk += m.support_stiffness_n_per_m[i];
                cc += m.support_damping_n_s_per_m[i];
            }
            a[(6 + i, j)] = -kk * m.inv_mass_per_kg[i];
            a[(6 + i, 6 + j)] = -cc * m.inv_mass_per_kg[i];
        }
    }
    a
}

/// e^A by scaling and squaring of a Taylor polynomial (Moler & Van Loan, "Nineteen dubious
/// ways to compute the exponential of a matrix", SIAM Rev. 45 (2003), method 3), on
/// D A D⁻¹ with D = diag(1 for positions, 1/ω for velocities) so that the entries are of one
/// size (k/m ~ 1e9 against 1 otherwise), then scaled back: X = D A D⁻¹/2ˢ with ‖X‖₁ ≤ 1/8,
/// Taylor to degree 18 (truncation < (1/8)¹⁹/19! ≈ 1e-34), then s squarings.
fn expm(a: &M12, omega: f64) -> M12 {
    let d = |i: usize| if i < 6 { 1.0 } else { 1.0 / omega };
    let w = M12::from_fn(|i, j| a[(i, j)] * d(i) / d(j));
    let norm1 = (0..NSTATE)
        .map(|j| (0..NSTATE).map(|i| w[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let s = (norm1 * 8.0).log2().ceil().max(0.0) as i32;
    let x = w / 2f64.powi(s);
    let mut term = M12::identity();
    let mut e = M12::identity();
    for k in 1..=18 {
        term = term * x / k as f64;
        e += term;
    }
    for _ in 0..s {
        e = e * e;
    }
    M12::from_fn(|i, j| e[(i, j)] * d(j) / d(i))
}

/// R Φ₁₂ E: a 12-state monodromy on the relative coordinates.
fn reduced(map: &PoincareMap, phi: &M12) -> RelMatrix {
    let rc = map.coords();
    let mut out = RelMatrix::zeros();
    for c in 0..NREL {
        let mut e = RelState::zeros();
        e[c] = 1.0;
        let x = nalgebra::SVector::<f64, NSTATE>::from(rc.embed(&e));
        let y = phi * x;
        let mut ya = [0.0; NSTATE];
        ya.copy_from_slice(y.as_slice());
        out.set_column(c, &rc.reduce(&ya));
    }
    out
}

/// A two-level k_m table: k_1 on [0, a), k_2 on [a, 1), each jump a ramp of width w.
fn square_wave_table(k1: f64, k2: f64, a: f64, w: f64) -> StiffnessTable {
    StiffnessTable::new(
        dynamics::TableMeta::default(),
        vec![0.0, a - w, a, 1.0 - w],
        vec![k1, k1, k2, k2],
        None,
        vec![],
    )
    .expect("valid square-wave table")
}

#[test]
fn meissner_square_wave_multipliers_equal_the_product_of_matrix_exponentials() {
    // Two stiffness levels (double/single contact), the load large enough that the teeth never
    // separate: the model is then linear with piecewise-constant coefficients, a Meissner
    // equation, whose monodromy is exactly Φ = e^{A₁ w/2 T} e^{A₂ (1−a) T} e^{A₁ (a − w/2) T}.
    // The ramps of width w are replaced by steps at their midpoints; the error is O((wT‖A‖)²)
    // ≈ 1e-18 at w = 1e-7, far below the 1e-8 asserted.
    let (k1, k2, a, w) = (1.1e9, 0.55e9, 0.6, 1e-7);
    let params = common::seed_params()
        .with_speed_rpm(3000.0, "test")
        .expect("valid speed");
    let model = common::model(&params, &square_wave_table(k1, k2, a, w));
    let settings = ShootingSettings {
        map: MapSettings {
            rtol: 1e-12,
            ..MapSettings::default()
        },
        transient_periods: 20,
        ..ShootingSettings::default()
    };
    let start = model.static_equilibrium().expect("loaded");
    let orbit = find_periodic_orbit(&model, &start, Some(1), &settings).expect("orbit");
    let map = PoincareMap::new(&model, settings.map);
    // No contact loss on the orbit (else the system is not linear).
    let samples = map.sample(&orbit.state, 1, 2048).expect("samples");
    let lam_min = samples
        .iter()
        .map(|s| s.lambda_m)
        .fold(f64::INFINITY, f64::min);
    // (8 µm of margin at these levels; the sampled minimum is within O((2π/2048)²) of the true one.)
    assert!(lam_min > model.half_backlash_m, "λ_min = {lam_min:e}");

    let tm = model.mesh_period_s();
    let (a1, a2) = (drive_matrix(&model, k1), drive_matrix(&model, k2));
    let om = std::f64::consts::TAU * model.mesh_frequency_hz;
    let phi12 = expm(&(a1 * (0.5 * w * tm)), om)
        * expm(&(a2 * ((1.0 - a) * tm)), om)
        * expm(&(a1 * ((a - 0.5 * w) * tm)), om);
    let exact = multipliers(&map.coords().weighted(&reduced(&map, &phi12))).expect("eigenvalues");
    eprintln!("exact multipliers: {exact:?}");
    // Not a trivial case: the multipliers are spread and the orbit is stable.
    assert!(exact[0].abs() < 1.0 && exact[0].abs() > 0.5);
    assert!(exact[NREL - 1].abs() < 0.5);
    let mut worst = 0.0f64;
    for e in &exact {
        let d = orbit
            .multipliers
            .iter()
            .map(|m| (m.re - e.re).hypot(m.im - e.im))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d);
    }
    eprintln!("largest multiplier error {worst:e}");
    assert!(worst <= 1e-8, "largest multiplier error {worst:e}");
    assert!(orbit.newton_residual <= 1e-10);
}

/// The seed model (bundled config, synthetic table) at `speed_rpm`.
fn seed_model(speed_rpm: f64) -> Model {
    let params = common::seed_params()
        .with_speed_rpm(speed_rpm, "test")
        .expect("valid speed");
    common::model(&params, &common::synthetic_table())
}

#[test]
fn saltation_monodromy_equals_central_finite_differences_with_contact_loss() {
    // An orbit whose teeth separate every period: the flow crosses |λ| = b, where the mesh
    // damping force jumps, so the monodromy needs the saltation matrix. Central differences of
    // the map (dopri5 at rtol 1e-12, steps of 1e-6 of the orbit size: truncation ~(1e-6·|u|/
    // amplitude)² ≈ 1e-8, integration noise ~1e-16 m / 1e-10 m ≈ 1e-6) must agree to 1e-5.
    let model = seed_model(CONTACT_LOSS_SPEED_RPM);
    let settings = ShootingSettings {
        map: MapSettings {
            rtol: 1e-12,
            ..MapSettings::default()
        },
        ..ShootingSettings::default()
    };
    let orbit = find_periodic_orbit(&model, &[0.0; NSTATE], None, &settings).expect("orbit");
    let n = orbit.period_mesh_cycles;
    let map = PoincareMap::new(&model, settings.map);
    let samples = map.sample(&orbit.state, n, 1024).expect("samples");
    let st = dynamics::orbit_statistics(&model, &samples).expect("statistics");
    eprintln!(
        "P{n}, max |μ| {:.6}, contact loss {:.4}, residual {:e}",
        orbit.max_abs_multiplier, st.contact_loss_fraction, orbit.newton_residual
    );
    assert!(st.contact_loss_fraction > 0.02, "{st:?}");

    let rc = *map.coords();
    let u = orbit.relative_state;
    let size = rc.norm_m(&u);
    let mut fd = RelMatrix::zeros();
    for j in 0..NREL {
        let h = 1e-6 * size / rc.weight(j);
        let mut up = u;
        up[j] += h;
        let mut um = u;
        um[j] -= h;
        let col = (map.map(&up, n).expect("map") - map.map(&um, n).expect("map")) / (2.0 * h);
        fd.set_column(j, &col);
    }
    let scale = rc.weighted(&fd).norm();
    let rel = rc.weighted(&(orbit.monodromy - fd)).norm() / scale;
    eprintln!("monodromy vs central differences: {rel:e} (Frobenius, weighted)");
    assert!(rel <= 1e-5, "relative difference {rel:e}");
    // Without the saltation the variational equation misses the jump: clearly wrong.
    let bare = PoincareMap::new(
        &model,
        MapSettings {
            saltation: false,
            ..settings.map
        },
    );
    let (_, phi0) = bare.map_with_jacobian(&u, n).expect("map");
    let rel0 = rc.weighted(&(phi0 - fd)).norm() / scale;
    eprintln!("without saltation: {rel0:e}");
    assert!(rel0 > 1e-2, "without saltation {rel0:e}");
}

#[test]
fn shooting_finds_the_p1_orbit_a_long_simulation_converges_to_at_6000_rpm() {
    let model = seed_model(6000.0);
    // A short transient, so that Newton (not the transient) brings the point onto the orbit.
    let settings = ShootingSettings {
        transient_periods: 5,
        ..ShootingSettings::default()
    };
    let orbit = find_periodic_orbit(&model, &[0.0; NSTATE], None, &settings).expect("orbit");
    eprintln!(
        "P{}, max |μ| {:.6}, residual {:e} after {} iterations",
        orbit.period_mesh_cycles,
        orbit.max_abs_multiplier,
        orbit.newton_residual,
        orbit.newton_iterations
    );
    assert_eq!(orbit.period_mesh_cycles, 1);
    // No contact loss at 6000 rpm: the map is affine there, and one Newton step is exact.
    assert!(orbit.newton_iterations >= 1);
    assert!(orbit.stable && orbit.max_abs_multiplier < 1.0);
    assert!(orbit.newton_residual <= 1e-10);
    // The run integrator (its own dopri5 loop), from rest, long enough that the transient has
    // decayed below 1e-12 m at the computed rate: max|μ|^N · 1e-4 m ≤ 1e-12 m.
    let periods = ((1e-8f64).ln() / orbit.max_abs_multiplier.ln()).ceil() as usize + 50;
    eprintln!("simulating {periods} periods");
    assert!(periods < 20_000);
    let run = IntegratorSettings {
        integrator: Integrator::Dopri5,
        transient_periods: periods - 1,
        record_periods: 1,
        lyapunov: false,
        rtol: 1e-11,
        atol_m: 1e-17,
        ..IntegratorSettings::default()
    };
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: 6000.0,
    };
    let out = simulate(&model, &run, &[0.0; NSTATE], &label).expect("run");
    let x = out.final_state;
    let omega = std::f64::consts::TAU * model.mesh_frequency_hz;
    let mut worst = 0.0f64;
    for (j, (a, b)) in x.iter().zip(&orbit.state).enumerate() {
        let w = if j < 6 { 1.0 } else { 1.0 / omega };
        worst = worst.max(((a - b) * w).abs());
    }
    eprintln!("largest difference of the Poincaré point {worst:e} m");
    assert!(worst <= 1e-9, "Poincaré point differs by {worst:e} m");
    // The orbit is not trivial: λ at the Poincaré point lies in drive contact.
    let ex = model.excitation_at_phase(0.0);
    let (lam, _) = model.mesh_deflection(&orbit.state, &ex);
    assert_relative_eq!(lam, out.poincare.lambda_m[0], max_relative = 1e-6);
}

#[test]
fn the_period_three_orbit_at_10500_rpm_is_found_without_being_told_its_period() {
    // The sweep's P3 window (10480–10900 rpm): the period is read from the simulated Poincaré
    // points, shooting converges on P³, and a long run of `simulate` visits the same three
    // points (to 1e-9 m), in the same cyclic order.
    let model = seed_model(10500.0);
    let settings = ShootingSettings::default();
    let orbit = find_periodic_orbit(&model, &[0.0; NSTATE], None, &settings).expect("orbit");
    eprintln!(
        "P{}, max |μ| {:.6}, residual {:e}",
        orbit.period_mesh_cycles, orbit.max_abs_multiplier, orbit.newton_residual
    );
    assert_eq!(orbit.period_mesh_cycles, 3);
    assert!(orbit.stable && orbit.newton_residual <= 1e-10);
    let map = PoincareMap::new(&model, settings.map);
    let mut points = vec![orbit.state];
    for k in 0..2 {
        points.push(map.advance(&points[k], 1).expect("map"));
    }
    // Three distinct points: the split is far above the 1e-9 m asserted below.
    let dist = |a: &[f64; NSTATE], b: &[f64; NSTATE]| {
        (0..6).map(|j| (a[j] - b[j]).abs()).fold(0.0, f64::max)
    };
    let split = dist(&points[0], &points[1])
        .min(dist(&points[1], &points[2]))
        .min(dist(&points[0], &points[2]));
    eprintln!("smallest split of the three points {split:e} m");
    assert!(split > 1e-7);
    // max |μ| is the multiplier of P³: per three periods.
    let periods = 3 * ((1e-8f64).ln() / orbit.max_abs_multiplier.ln()).ceil() as usize + 50;
    let run = IntegratorSettings {
        integrator: Integrator::Dopri5,
        transient_periods: periods,
        record_periods: 3,
        lyapunov: false,
        rtol: 1e-11,
        atol_m: 1e-17,
        ..IntegratorSettings::default()
    };
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: 10500.0,
    };
    let out = simulate(&model, &run, &[0.0; NSTATE], &label).expect("run");
    let first = &out.poincare.states[0];
    let start = (0..3)
        .min_by(|&a, &b| dist(first, &points[a]).total_cmp(&dist(first, &points[b])))
        .expect("three points");
    let mut worst = 0.0f64;
    for k in 0..3 {
        worst = worst.max(dist(&out.poincare.states[k], &points[(start + k) % 3]));
    }
    eprintln!("simulated {periods} periods; largest difference {worst:e} m");
    assert!(worst <= 1e-9, "Poincaré points differ by {worst:e} m");
}
