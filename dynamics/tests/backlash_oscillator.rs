//! The 6-DOF model made a single-degree-of-freedom backlash oscillator (issue 9): the folds that
//! pseudo-arclength continuation locates on its P1 branch against the jumps of slow brute-force
//! sweeps up and down, and against a one-harmonic harmonic-balance (HB) estimate of the reduced
//! equation written here.
//!
//! # The model
//!
//! The seed config (T_p = 400 N·m, b = 50 µm, ζ_m = 0.03, ζ_s = 0.02, the seed's masses, inertias
//! and radii) with three changes: a constant mesh stiffness k = 8.1e8 N/m (the synthetic table's
//! mean, no parametric excitation), all four support stiffnesses 10³ k = 8.1e11 N/m (the next
//! mode at 47.7 kHz, 10.0 times the mesh mode's 4.77 kHz), and a harmonic static transmission error
//! e(t) = e_a sin ω_m t with e_a = 1.2 µm (`static_te_amplitude_m`), ω_m = 2π N_p n_p/60.
//!
//! # The reduction
//!
//! With u = cos γ (w_p − w_g) − e(t) the rotational part of λ, the torsional rows of
//! `M q'' + C q' + K q = p − F g` (`dynamics/src/model.rs`: M₃ = I_p/R_p², M₆ = I_g/R_g²,
//! g₃ = −g₆ = cos γ, p₃ = −p₆ = T_p/R_p) give, since 1/M₃ + 1/M₆ = 1/m_e,
//!
//! ```text
//! m u'' + F = F₀ + m e_a ω_m² sin ω_m t,   m = m_e / cos²γ,   F₀ = T_p/(R_p cos γ)
//! ```
//!
//! (m_e the model's `equivalent_mass_kg`, F₀ its `static_mesh_force_n`; the forcing is −m e''.)
//! The supports add λ − u = Σ g_j q_j (j = y_p, z_p, y_g, z_g), quasi-statically −F c_s with
//! c_s = Σ g_j²/k_j; in contact F = k_m(λ − b) + c_m λ' then reads F = k (u − b) + c u' with
//! the series values k = k_m/(1 + k_m c_s) and c = c_m/(1 + k_m c_s)² (k_m c_s = 2e-3 here), and
//! the contact condition λ > b is u > b. Out of contact F = 0 and λ = u. So
//!
//! ```text
//! m u'' + c H(|u| > b) u' + k f(u) = F₀ + F₁ sin ω t,   F₁ = m e_a ω²,   ω = ω_m
//! f(u) = u − b (u > b), 0 (|u| ≤ b), u + b (u < −b);   c = c_m/(1+k_m c_s)², c_m = 2 ζ_m √(k_m m_e)
//! ```
//!
//! in SI: m = 0.89960 kg, k = 8.0838e8 N/m, c = 1462.0 N·s/m (ζ = c/(2√(km)) = 0.0271: the
//! model's mesh damping acts in contact only, so c carries H), F₀ = 14123.2 N (λ_s = F₀/k =
//! 17.47 µm beyond b), F₁ = m e_a ω²; √(k/m) is 4770.94 Hz, the mesh frequency at 11450.3 rpm.
//! What it leaves out: the supports' inertia and damping (their modes ten times above the mesh
//! mode, so their dynamic compliance differs from the static one by (ω/ω_s)² ≲ 1 % of c_s, i.e.
//! ≈ 2e-5 of k) and the lag c c_s of the series spring-damper. The first test checks the
//! reduction on the full model: its mesh-mode eigenfrequency against √(k/m) and the first
//! harmonic of u on the shot P1 orbit at 10700 rpm (no contact loss, r = ω/ω_n = 0.934, where a
//! relative error δ in k moves the amplitude by δ/(1 − r²) ≈ 7.9 δ) against the linear 1-DOF
//! amplitude F₁/|k − mω² + iωc|.
//!
//! # Harmonic balance
//!
//! u ≈ u₀ + A cos θ, θ = ωt − φ. The drive flank is in contact on |θ| < α, cos α = (b − u₀)/A,
//! the back flank on |θ − π| < π − β, cos β = (−b − u₀)/A (both clamped to [−1, 1]), and the
//! describing functions of the dead zone are the closed-form integrals
//!
//! ```text
//! N₀ = [(u₀ − b) α + A sin α + (u₀ + b)(π − β) − A sin β] / π             (mean of f)
//! N₁ = [2(u₀ − b) sin α + A(α + sin α cos α) − 2(u₀ + b) sin β + A(π − β − sin β cos β)] / π
//! D  = [α − sin α cos α + π − β + sin β cos β] / π        (share of c in the sin θ harmonic)
//! ```
//!
//! The mean balance k N₀(u₀, A) = F₀ fixes u₀ (N₀ increases with u₀: bisection), and the
//! first harmonics give (k N₁ − mω²A)² + (cωDA)² = (m e_a ω²)², a quadratic in ω² with roots
//! ω₋(A) ≤ ω₊(A) up to the peak amplitude A_max. The curve leans to lower speeds once the teeth
//! separate (A > λ_s): the upper fold is the maximum of ω₋(A) (just past grazing), the lower
//! fold the minimum of ω over both roots beyond it (at the peak, where the resonance
//! curve turns); both are located by golden section.
//!
//! # The choice
//!
//! ζ_m is the seed's; e_a = 1.2 µm, a static TE amplitude of an accurate gear, makes the linear
//! resonant amplitude e_a/(2ζ) = 22 µm exceed λ_s = 17.5 µm: the teeth separate near resonance
//! and the curve bends over, with one-sided contact loss only (λ_min stays above −b). HB puts the
//! folds at 10899.5 and 11226.5 rpm (a band of 327 rpm, 3 %), resolved by 10 rpm sweep steps.
//!
//! # The tolerance against HB
//!
//! One harmonic is exact for a harmonic motion; the motion's other harmonics come from those of
//! the contact force, whose rms ε relative to the fundamental the HB solution itself gives
//! (4096-point quadrature of f(u₀ + A cos θ), harmonics 2–32): 0.27 % at the upper fold (it
//! lies just past grazing, the separation is brief) and 10.8 % at the lower fold (25 % of the
//! period apart). Neglecting a force harmonic of relative size ε changes the effective
//! stiffness and the contact time by at most of order ε, so the fold frequency by at most ε/2:
//! each fold is asserted within ε/2 of HB (0.14 % and 5.4 %), plus the location accuracy.
//!
//! # The sweeps
//!
//! `run_sweep` with continuation starts from 10800 up to 11350 rpm and back down, in 10 rpm
//! steps (56 values each way, about 100 rpm beyond HB's folds on either side): dopri5 (rtol
//! 1e-9), 40 transient periods from the previous value's final state, 40-period record windows
//! extended until two agree (up to 3000 periods), every P1 label checked by shooting. A jump is
//! the largest change of the amplitude (λ_max − λ_min)/2 between consecutive values.
//!
//! # Measured
//!
//! Reduction: the mesh mode 5.9e-6 below √(k/m); the first harmonic of u at 10700 rpm 2.7e-5
//! above the 1-DOF amplitude (7.6769 µm), its mean minus b on F₀/k to 5e-14. Continuation (31 points,
//! 10800 → 11350 rpm): folds at 11017.922 and 11226.845 rpm (brackets ≤ 2.4e-8 rpm), and a
//! grazing λ_min = +b at 11223.9893 rpm on the way up, 0.0055 rpm above the speed 11223.9838 rpm
//! where the linear 1-DOF amplitude reaches λ_s (asserted within 0.60 rpm: the reduction's 1e-3
//! in amplitude over d ln A/d ln ω = 18.6 there), located to a bracket of 2.2e-6 rpm
//! (asserted ≤ 1e-6 relative) with λ_min − b = 3e-19 m at the point: the grazing and the upper
//! fold lie between the same two branch points, and the location runs along their chord (on
//! the first point's tangent its corrector failed beyond the fold and left a 202 rpm bracket).
//! Sweeps, every value a checked P1: up 17.32 → 21.50
//! µm between 11220 and 11230 rpm, down 22.47 → 12.08 µm between 11020 and 11010 rpm, so each
//! fold lies inside its jump's step (amplitudes of λ). HB: 10899.51 and 11226.48 rpm, the continuation 118.4 rpm
//! (1.09 %) and 0.37 rpm (0.003 %) above, within the 5.4 % and 0.14 % of ε/2. One harmonic
//! underestimates the lower fold: the motion there is 25 % free flight.
//!
//! Cost: 49–51 s wall for the file at a load average of 3–4 on 2 cores (another engineer's runs
//! alongside), the continuation (19–20 s) and the two sweeps (41–44 and 48–51 s) side by side;
//! the reduction test takes under a second.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::sync::Mutex;
use std::time::Instant;

use crate::backlash_hb::Oscillator;
use crate::common;

use dynamics::{
    continue_branches, find_periodic_orbit, run_sweep, BifurcationKind, ContinuationSettings,
    ContinuationSpec, DynamicsParams, Integrator, IntegratorSettings, MapSettings, Model,
    ModelParam, Motion, PoincareMap, RegimeSettings, ShootingSettings, StiffnessTable, SweepPoint,
    SweepSpec, NSTATE,
};
use nalgebra::{DMatrix, SymmetricEigen};

/// k_m, N/m: the synthetic table's mean.
const K_MESH_N_PER_M: f64 = 8.1e8;
/// The support stiffnesses over k_m.
const SUPPORT_OVER_MESH: f64 = 1e3;
/// e_a, m.
const TE_AMPLITUDE_M: f64 = 1.2e-6;
const SOURCE: &str = "constant table";
/// The brute-force sweeps' range and step, rpm.
const SWEEP_FROM_RPM: f64 = 10800.0;
const SWEEP_TO_RPM: f64 = 11350.0;
const SWEEP_STEP_RPM: f64 = 10.0;

fn params() -> DynamicsParams {
    let mut p = common::seed_params();
    let ks = SUPPORT_OVER_MESH * K_MESH_N_PER_M;
    p.pinion_support_stiffness_y_n_per_m = ks;
    p.pinion_support_stiffness_z_n_per_m = ks;
    p.gear_support_stiffness_y_n_per_m = ks;
    p.gear_support_stiffness_z_n_per_m = ks;
    p.static_te_amplitude_m = TE_AMPLITUDE_M;
    p
}

fn table() -> StiffnessTable {
    common::constant_table(K_MESH_N_PER_M)
}

fn model_at(rpm: f64) -> Model {
    let p = params().with_speed_rpm(rpm, "test").expect("speed");
    common::model(&p, &table())
}

/// The rotational deflection u = λ − Σ g_j q_j (the translations j = y_p, z_p, y_g, z_g).
fn rotational_deflection(model: &Model, lambda_m: f64, x: &[f64; NSTATE]) -> f64 {
    let g = &model.mesh_direction;
    lambda_m - [0, 1, 3, 4].iter().map(|&j| g[j] * x[j]).sum::<f64>()
}

#[test]
fn the_stiffly_supported_model_is_the_single_dof_oscillator() {
    let rpm = 10700.0;
    let model = model_at(rpm);
    let osc = Oscillator::of_model(&model);
    let w_n = (osc.stiffness_n_per_m / osc.mass_kg).sqrt();
    eprintln!(
        "1-DOF: m = {:.6} kg, k = {:.6e} N/m, c = {:.3} N·s/m (ζ = {:.5}), F₀ = {:.2} N, \
         λ_s = {:.4e} m, f_n = {:.3} Hz ({:.2} rpm)",
        osc.mass_kg,
        osc.stiffness_n_per_m,
        osc.damping_n_s_per_m,
        osc.damping_n_s_per_m / (2.0 * (osc.stiffness_n_per_m * osc.mass_kg).sqrt()),
        osc.static_force_n,
        osc.static_deflection_m(),
        w_n / TAU,
        osc.rpm_of_omega(w_n)
    );

    // The full model's linear modes in contact: ω² of M^{-1/2} K M^{-1/2}, the rigid rotation
    // (ω² = 0 to rounding) dropped.
    let (mass, k, _) = model.linear_matrices();
    let ks = DMatrix::from_fn(6, 6, |i, j| k[i][j] / (mass[i] * mass[j]).sqrt());
    let mut w2: Vec<f64> = SymmetricEigen::new(ks)
        .eigenvalues
        .iter()
        .copied()
        .filter(|&v| v > 1.0)
        .collect();
    w2.sort_by(f64::total_cmp);
    assert_eq!(w2.len(), 5);
    let (mesh_mode, next) = (w2[0].sqrt(), w2[1].sqrt());
    let freq_err = mesh_mode / w_n - 1.0;
    eprintln!(
        "mesh mode {:.4} Hz vs √(k/m) {:.4} Hz: {freq_err:.2e} relative; next mode {:.1} Hz \
         ({:.1}× the mesh mode)",
        mesh_mode / TAU,
        w_n / TAU,
        next / TAU,
        next / mesh_mode
    );
    // The supports' inertia enters at (ω_n/ω_s)² ≈ 1e-2 of the support compliance share
    // k_m c_s = 2e-3: ≈ 2e-5; the rest (the series stiffness) is in k.
    assert!(freq_err.abs() < 1e-4, "{freq_err:e}");
    assert!(next > 5.0 * mesh_mode, "the supports' modes lie far above");

    // The linear response at 10700 rpm: the P1 orbit of the full model, its u sampled.
    let orbit = find_periodic_orbit(
        &model,
        &[0.0; NSTATE],
        Some(1),
        &ShootingSettings::default(),
    )
    .expect("the P1 orbit shoots");
    assert!(orbit.stable);
    let map = PoincareMap::new(&model, MapSettings::default());
    let n = 1024;
    let samples = map.sample(&orbit.state, 1, n).expect("samples");
    let b = model.half_backlash_m;
    let lambda_min = samples
        .iter()
        .map(|s| s.lambda_m)
        .fold(f64::INFINITY, f64::min);
    assert!(lambda_min > b, "no contact loss at {rpm} rpm");
    let w = osc.omega_of_rpm(rpm);
    let (mut mean, mut cs, mut sn) = (0.0, 0.0, 0.0);
    for s in &samples {
        let u = rotational_deflection(&model, s.lambda_m, &s.state);
        mean += u / n as f64;
        cs += 2.0 * u * (w * s.t_s).cos() / n as f64;
        sn += 2.0 * u * (w * s.t_s).sin() / n as f64;
    }
    let amp = cs.hypot(sn);
    let amp_1dof = osc.linear_amplitude_m(w);
    let amp_err = amp / amp_1dof - 1.0;
    let mean_err = (mean - b) / osc.static_deflection_m() - 1.0;
    eprintln!(
        "at {rpm} rpm: first harmonic of u {amp:.6e} m vs 1-DOF {amp_1dof:.6e} m \
         ({amp_err:.2e} relative); mean u − b vs λ_s: {mean_err:.2e}; λ_min − b = {:.3e} m",
        lambda_min - b
    );
    // The 2e-5 bound on k moves A by 1/(1 − r²) ≈ 7.9 times as much (r = 0.934), 1.6e-4; the
    // series lag c c_s (≈ ζ k_m c_s ≈ 5e-5) is left out too: within 1e-3.
    assert!(amp_err.abs() < 1e-3, "{amp_err:e}");
    assert!(mean_err.abs() < 1e-6, "{mean_err:e}");
}

/// Amplitude (λ_max − λ_min)/2 of each value of a continuation sweep, in sweep order.
fn sweep(from: f64, to: f64) -> Vec<(f64, Motion, f64)> {
    let steps = ((to - from).abs() / SWEEP_STEP_RPM).round() as usize + 1;
    let spec = SweepSpec {
        param: ModelParam::SpeedRpm,
        from,
        to,
        steps,
        continuation: true,
        shard: None,
        starts: 1,
    };
    let settings = IntegratorSettings {
        integrator: Integrator::Dopri5,
        transient_periods: 40,
        record_periods: 40,
        lyapunov: false,
        lyapunov_align_periods: 0,
        ..IntegratorSettings::default()
    };
    let found = Mutex::new(Vec::new());
    run_sweep(
        &params(),
        &table(),
        SOURCE,
        &spec,
        &settings,
        &RegimeSettings {
            max_transient_periods: 3000,
            ..RegimeSettings::default()
        },
        &BTreeMap::new(),
        |pt: SweepPoint| {
            let amp = pt.statistics.map_or(f64::NAN, |s| {
                0.5 * (s.lambda_range_m[1] - s.lambda_range_m[0])
            });
            found
                .lock()
                .expect("lock")
                .push((pt.index, pt.value, pt.motion, amp));
        },
    )
    .expect("the sweep runs");
    let mut found = found.into_inner().expect("lock");
    found.sort_by_key(|p| p.0);
    found.into_iter().map(|(_, v, m, a)| (v, m, a)).collect()
}

/// The largest amplitude change between consecutive values of a sweep: the speeds before and
/// after it and the amplitudes there.
fn jump(points: &[(f64, Motion, f64)]) -> (f64, f64, f64, f64) {
    let w = points
        .windows(2)
        .max_by(|a, b| (a[1].2 - a[0].2).abs().total_cmp(&(b[1].2 - b[0].2).abs()))
        .expect("two values");
    (w[0].0, w[1].0, w[0].2, w[1].2)
}

#[test]
fn continuation_folds_lie_between_the_sweep_jumps_and_near_the_harmonic_balance_folds() {
    let start = Instant::now();
    let osc = Oscillator::of_model(&model_at(SWEEP_FROM_RPM));
    let (hb_lo, hb_up) = osc.folds();
    let (eps_lo, eps_up) = (
        osc.harmonic_content(hb_lo.offset_m, hb_lo.amplitude_m),
        osc.harmonic_content(hb_up.offset_m, hb_up.amplitude_m),
    );
    let lam_s = osc.static_deflection_m();
    for (name, f, eps) in [("lower", hb_lo, eps_lo), ("upper", hb_up, eps_up)] {
        eprintln!(
            "HB {name} fold: {:.2} rpm, A = {:.4e} m ({:.4} λ_s), u₀ − A − b = {:.3e} m, \
             u₀ − A + b = {:.3e} m, harmonic content ε = {eps:.4}",
            f.rpm,
            f.amplitude_m,
            f.amplitude_m / lam_s,
            f.offset_m - f.amplitude_m - osc.half_backlash_m,
            f.offset_m - f.amplitude_m + osc.half_backlash_m,
        );
    }
    // One-sided contact loss at both folds (the reduction's f is then the one-sided dead zone).
    assert!(hb_lo.offset_m - hb_lo.amplitude_m > -osc.half_backlash_m);
    assert!(hb_lo.rpm > SWEEP_FROM_RPM && hb_up.rpm < SWEEP_TO_RPM);

    // The continuation of the P1 branch and the two slow sweeps, side by side.
    let (branch, (up, down)) = std::thread::scope(|s| {
        let up = s.spawn(|| {
            let t = Instant::now();
            let r = sweep(SWEEP_FROM_RPM, SWEEP_TO_RPM);
            eprintln!("up-sweep {:.1} s", t.elapsed().as_secs_f64());
            r
        });
        let down = s.spawn(|| {
            let t = Instant::now();
            let r = sweep(SWEEP_TO_RPM, SWEEP_FROM_RPM);
            eprintln!("down-sweep {:.1} s", t.elapsed().as_secs_f64());
            r
        });
        let t = Instant::now();
        let branch = continue_branches(
            &params(),
            &table(),
            SOURCE,
            &ContinuationSpec {
                param: ModelParam::SpeedRpm,
                from: SWEEP_FROM_RPM,
                to: SWEEP_TO_RPM,
                period: Some(1),
            },
            &ContinuationSettings::default(),
        )
        .expect("the branch continues")
        .remove(0);
        eprintln!("continuation {:.1} s", t.elapsed().as_secs_f64());
        (
            branch,
            (
                up.join().expect("up-sweep"),
                down.join().expect("down-sweep"),
            ),
        )
    });
    eprintln!(
        "continuation: {} points, complete {}, events {:?}",
        branch.points.len(),
        branch.complete,
        branch
            .bifurcations
            .iter()
            .map(|b| (b.kind.name(), b.param_value, b.bracket))
            .collect::<Vec<_>>()
    );
    let fmt = |pts: &[(f64, Motion, f64)]| {
        pts.iter()
            .map(|(v, m, a)| format!("{v:.0} {m} {:.3}", a * 1e6))
            .collect::<Vec<_>>()
            .join("; ")
    };
    eprintln!("up-sweep (rpm, label, amplitude µm): {}", fmt(&up));
    eprintln!("down-sweep (rpm, label, amplitude µm): {}", fmt(&down));
    assert!(branch.complete);
    let folds: Vec<f64> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .map(|b| b.param_value)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", branch.bifurcations);
    let (fold_lo, fold_up) = (folds[0].min(folds[1]), folds[0].max(folds[1]));
    // Below the upper fold the motion is linear until u_min = b: the grazing speed is where
    // the 1-DOF amplitude F₁/|k − mω² + iωc| reaches λ_s (bisection below resonance).
    let (mut lo, mut hi) = (
        SWEEP_FROM_RPM,
        osc.rpm_of_omega((osc.stiffness_n_per_m / osc.mass_kg).sqrt()),
    );
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if osc.linear_amplitude_m(osc.omega_of_rpm(mid)) < lam_s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let linear_grazing = 0.5 * (lo + hi);
    let grazings: Vec<_> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Grazing)
        .collect();
    assert_eq!(grazings.len(), 1, "{:?}", branch.bifurcations);
    let g = grazings[0];
    // The reduction's amplitude bound 1e-3 (first test) in speed: over d ln A/d ln ω there.
    let log_slope = {
        let (w, h) = (osc.omega_of_rpm(linear_grazing), 1e-6);
        let amp = |f: f64| osc.linear_amplitude_m(w * f).ln();
        (amp(1.0 + h) - amp(1.0 - h)) / (2.0 * h)
    };
    let grazing_tol = linear_grazing * 1e-3 / log_slope;
    eprintln!(
        "grazing {} at {:.4} rpm (λ_min − b = {:.3e} m there, bracket {:.3e} rpm); 1-DOF \
         linear grazing {linear_grazing:.4} rpm, d ln A/d ln ω = {log_slope:.1}, tolerance \
         {grazing_tol:.3} rpm",
        g.detail, g.param_value, g.test_value, g.bracket
    );
    assert_eq!(g.detail, "lambda_min = +b");
    assert!(g.param_value < fold_up);
    // Located, not only detected: the bracket of the root in the parameter.
    assert!(
        g.bracket <= 1e-6 * g.param_value,
        "grazing bracket {:.3e} rpm",
        g.bracket
    );
    assert!((g.param_value - linear_grazing).abs() <= grazing_tol);

    // Every value of both sweeps is a checked P1.
    for (v, m, _) in up.iter().chain(&down) {
        assert_eq!(*m, Motion::Periodic(1), "{v} rpm");
    }
    // The up-sweep jumps up at the upper fold, the down-sweep down at the lower one.
    let (u0, u1, ua0, ua1) = jump(&up);
    let (d0, d1, da0, da1) = jump(&down);
    eprintln!(
        "up-sweep jumps {:.3} → {:.3} µm between {u0} and {u1} rpm; down-sweep {:.3} → {:.3} µm \
         between {d0} and {d1} rpm; continuation folds {fold_lo:.4} and {fold_up:.4} rpm",
        ua0 * 1e6,
        ua1 * 1e6,
        da0 * 1e6,
        da1 * 1e6
    );
    assert!(ua1 > 1.1 * ua0, "the up-sweep jumps up");
    assert!(da1 < da0 / 1.1, "the down-sweep jumps down");
    let step = SWEEP_STEP_RPM;
    assert!(
        fold_up >= u0 - step && fold_up <= u1 + step,
        "upper fold {fold_up} rpm, up-sweep jump {u0}–{u1} rpm"
    );
    assert!(
        fold_lo >= d1 - step && fold_lo <= d0 + step,
        "lower fold {fold_lo} rpm, down-sweep jump {d0}–{d1} rpm"
    );

    // Against HB, within ε/2 (module doc) plus the located bracket.
    for (name, cont, hb, eps) in [
        ("lower", fold_lo, hb_lo.rpm, eps_lo),
        ("upper", fold_up, hb_up.rpm, eps_up),
    ] {
        let rel = cont / hb - 1.0;
        eprintln!(
            "{name} fold: continuation {cont:.3} rpm, HB {hb:.3} rpm, difference {:.3} rpm \
             ({:.3} %), tolerance ε/2 = {:.3} %",
            cont - hb,
            100.0 * rel,
            50.0 * eps
        );
        assert!(rel.abs() <= 0.5 * eps + 1e-6, "{name} fold: {rel:e}");
    }
    eprintln!("wall time {:.1} s", start.elapsed().as_secs_f64());
}
