//! End-to-end tests over the library crates (issue 5, "Tests it must have"): a design read by
//! `geometry` → mesh stiffness by `fem` → the stiffness table through its CSV text → a `dynamics`
//! run → its classification, with the numbers at each stage checked against physics.
//!
//! 1. [`spur_chain::spur_fe_chain_on_a_coarse_mesh`]: `examples/spur-validation.toml`, FE compliance on a
//!    deliberately coarse mesh, 8 positions, against ISO 6336-1 Method B and the static
//!    deflection.
//! 2. [`face_gear_chain::face_gear_chain_standard_and_floated`]: `examples/seed-helicopter.toml`, the analytic
//!    sliced face-gear stiffness (the FE face-gear contact is not in `fem` yet) at float 0 and at
//!    the configured float, against the geometry's TCA contact radius; dynamics at the
//!    configured speed.
//! 3. [`float_equilibrium::float_equilibrium_on_the_floated_curve`]: `fem::reference::torque_split` on k(z) of the same drive.
//!
//! Run in release mode: `cargo test --release -p facegear-tests --test end_to_end`. Measured
//! on the shared 2-core machine (load average 6-7): 12.5 s for the three tests one at a time
//! (`--test-threads=1`; test 1 1.8 s, test 2 6.5 s, test 3 4.2 s), far inside the issue's two
//! minutes.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use approx::assert_relative_eq;
use dynamics::{
    class_counts, gear_radius, run_map, run_regime, DynamicsParams, DynamicsSections,
    IntegratorSettings, MapAxis, MapCell, MapSpec, MapTable, MapY, MeshGeometry, Model, ModelParam,
    Motion, RegimeSettings, RunLabel, RunOutput, StiffnessTable, NSTATE,
};
use fem::job::float_study::float_study;
use fem::job::stiffness::{run_stiffness, StiffnessMethod, StiffnessRequest};
use fem::mesh::settings::MeshSettings;
use fem::progress::NoProgress;
use fem::reference::analytic::{face_gear_mesh_stiffness, FaceGearOptions, FaceMeshStiffness};
use fem::reference::iso6336::Iso6336Pair;
use fem::reference::torque_split::TorqueSplit;
use geometry::{Design, FaceGearDrive, ToothSide};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("examples")
        .join(name)
}

fn read(path: &Path) -> String {
    match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

fn seed_drive() -> (FaceGearDrive, String) {
    let path = example("seed-helicopter.toml");
    let design = match Design::from_file(&path) {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let Design::FaceGear(drive) = design else {
        panic!("{} is not a face-gear drive", path.display())
    };
    (drive, read(&path))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn std_dev(v: &[f64]) -> f64 {
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// The independent check of a periodic class: a `P<n>` motion repeats after n mesh periods over
/// the WHOLE recorded waveform λ(t) (not only at the Poincaré instants the classifier saw).
/// Returns max_t |λ(t + n T_m) − λ(t)| over the recorded samples and the peak-to-peak of λ.
fn waveform_recurrence(run: &RunOutput, n: usize, steps_per_period: usize) -> (f64, f64) {
    let Some(ts) = run.timeseries.as_ref() else {
        panic!("the run kept no time series")
    };
    let lag = n * steps_per_period;
    let lam = &ts.lambda_m;
    let d = (0..lam.len() - lag)
        .map(|i| (lam[i + lag] - lam[i]).abs())
        .fold(0.0, f64::max);
    let hi = lam.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = lam.iter().copied().fold(f64::INFINITY, f64::min);
    (d, hi - lo)
}

/// The identity behind "mean λ = static deflection": in a bounded steady state the mean of
/// every acceleration vanishes, so the pinion's torsional equation gives
///
/// ```text
/// ⟨F⟩ cos γ = T_p/R_p  ⇒  ⟨F⟩ = F_s = T_p/(R_p cos γ)
/// F = k(t)(λ − b) + c_m λ'  (no contact loss),  ⟨c_m λ'⟩ = c_m Δλ/T_rec → 0
/// ⟨k(λ − b)⟩ = k̄(λ̄ − b) + cov(k, λ)  ⇒  λ̄ − b − F_s/k̄ = −cov(k, λ)/k̄
/// |cov(k, λ)| ≤ σ_k σ_λ   (Cauchy–Schwarz)
/// ```
///
/// Returns (λ̄, F_s/k̄ + b, the Cauchy–Schwarz bound σ_k σ_λ/k̄, ⟨F⟩) from the recorded samples,
/// k̄ the time average of k_m(t) along the same samples.
fn static_deflection_check(model: &Model, run: &RunOutput) -> (f64, f64, f64, f64) {
    let Some(ts) = run.timeseries.as_ref() else {
        panic!("the run kept no time series")
    };
    let k: Vec<f64> = ts
        .t_s
        .iter()
        .map(|&t| model.excitation_at(t).k_mesh_n_per_m)
        .collect();
    let k_bar = mean(&k);
    let lam_bar = mean(&ts.lambda_m);
    let predicted = model.static_mesh_force_n() / k_bar + model.half_backlash_m;
    let bound = std_dev(&k) * std_dev(&ts.lambda_m) / k_bar;
    (lam_bar, predicted, bound, mean(&ts.mesh_force_n))
}

/// The tolerance of a mean over the recorded samples against the time integral it stands for:
/// S = 128 uniform samples per period of a periodic signal with kinks (the piecewise-linear
/// k_m(φ)), rectangle rule O(1/S²) = 6e-5.
const SAMPLED_MEAN_REL: f64 = 1e-4;

/// Integration settings of the runs: the crate's defaults (rk4, 128 steps per mesh period, 300
/// transient and 100 recorded periods, Lyapunov estimate) with the time series kept. 300
/// periods damp a mode at or above the mesh frequency with ζ ≥ 0.02 by e^(−2π·0.02·300) ≈ 4e-17;
/// the P1 recurrences measured below (1e-19 to 1e-17 m) show the transient gone.
fn run_settings() -> IntegratorSettings {
    IntegratorSettings {
        record_timeseries: true,
        ..IntegratorSettings::default()
    }
}

/// The sliced face-gear stiffness of the seed example at one float.
fn face_stiffness(
    drive: &FaceGearDrive,
    float_m: f64,
    torque_n_m: f64,
    positions: usize,
) -> FaceMeshStiffness {
    let mut d = drive.clone();
    d.misalignment.float_offset_m = float_m;
    let opts = FaceGearOptions {
        positions,
        pinion_torque_n_m: torque_n_m,
        ..FaceGearOptions::default()
    };
    match face_gear_mesh_stiffness(&d, &opts) {
        Ok(m) => m,
        Err(e) => panic!("float {float_m:e} m: {e}"),
    }
}

/// The labelled run of `model` from rest with [`run_settings`] and the default regime settings
/// (what both dynamics stages check).
fn labelled_run_from_rest(model: &Model, speed_rpm: f64) -> (RunOutput, dynamics::Regime) {
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: speed_rpm,
    };
    match run_regime(
        model,
        &run_settings(),
        &RegimeSettings::default(),
        &[0.0; NSTATE],
        &label,
    ) {
        Ok(r) => (r.output, r.regime),
        Err(e) => panic!("{e}"),
    }
}

mod face_gear_chain;
mod float_equilibrium;
mod spur_chain;
mod unit_tests_moved_out;
