//! `facegear float-equilibrium`: where the floating pinion of a concentric torque split settles,
//! from the two output paths' torsional stiffness and the mesh stiffness as a function of the float.
//!
//! The mean mesh stiffness k(z) is computed at `--samples` floats over ±max_float_m (in parallel)
//! and interpolated linearly between them; the balance of `fem::reference::torque_split` is then solved on
//! that curve (the lower mesh at +z, the upper at −z: the two face gears share one design).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use fem::reference::analytic::face_gear::{face_gear_mesh_stiffness, FaceGearOptions};
use fem::reference::torque_split::{FloatEquilibrium, TorqueSplit};
use geometry::Design;
use rayon::prelude::*;
use serde::Serialize;

use crate::config::ConfigFile;
use crate::plot::Figure;

/// Arguments of `facegear float-equilibrium`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root):\n  facegear float-equilibrium --config examples/seed-helicopter.toml --write-config out/floated.toml --out out/feq"
)]
pub struct FloatEquilibriumArgs {
    /// Configuration file: a face-gear design with a `[torque_split]` section
    /// (upper_path_torsional_stiffness_n_m_per_rad, lower_path_torsional_stiffness_n_m_per_rad,
    /// optional max_float_m).
    #[arg(long)]
    pub config: PathBuf,
    /// Floats at which the mesh stiffness is computed, spread evenly over ±max_float_m (≥ 3).
    #[arg(allow_hyphen_values = true, long, default_value_t = 9)]
    pub samples: usize,
    /// Mesh positions per stiffness evaluation (default: the config's `[fem] positions`, 20 when
    /// absent).
    #[arg(allow_hyphen_values = true, long)]
    pub positions: Option<usize>,
    /// Also write a copy of the config with `[misalignment]` float_offset_m set to the solution,
    /// ready for `facegear stiffness --config`.
    #[arg(long)]
    pub write_config: Option<PathBuf>,
    /// Output folder (float_equilibrium.json, float_stiffness.csv, float_stiffness.png/.svg).
    #[arg(long)]
    pub out: PathBuf,
}

/// What `float_equilibrium.json` holds.
#[derive(Debug, Serialize)]
struct Report {
    config: String,
    stiffness_method: &'static str,
    inputs: TorqueSplit,
    max_float_m: f64,
    equilibrium: FloatEquilibrium,
    float_offset_mm: f64,
}

/// Runs the command.
///
/// # Errors
/// Bad config, a failing stiffness evaluation, or no equilibrium inside ±max_float_m.
pub fn run(args: FloatEquilibriumArgs) -> Result<()> {
    let config = ConfigFile::read(&args.config)?;
    let Design::FaceGear(drive) = config.design().clone() else {
        bail!(
            "{}: float-equilibrium needs a face-gear drive ([face_gear] and [shaper] sections); this is a spur pair",
            args.config.display()
        );
    };
    if args.samples < 3 {
        bail!("--samples {} must be at least 3", args.samples);
    }
    let torque = config.pinion_torque_n_m()?;
    let split_section = config.torque_split()?;
    let upper = split_section.upper_path_torsional_stiffness_n_m_per_rad;
    let lower = split_section.lower_path_torsional_stiffness_n_m_per_rad;
    let max_float_m = split_section.max_float_m;
    crate::design_check::check_float_range(
        &drive,
        max_float_m,
        &args.config.display().to_string(),
    )?;
    let mean_radius = (drive.face_gear.inner_radius_m + drive.face_gear.outer_radius_m) / 2.0;
    let gear_radius = config
        .dynamics
        .and_then(|d| d.gear_mean_contact_radius_m)
        .unwrap_or(mean_radius);
    let bore = config.fem.mesh.bore_radius_ratio;
    let split = TorqueSplit {
        pinion_torque_n_m: torque,
        pinion_pitch_radius_m: drive.pinion.pitch_radius_m(),
        gear_mean_contact_radius_m: gear_radius,
        pressure_angle_rad: drive.pinion.pressure_angle_rad,
        upper_path_torsional_stiffness_n_m_per_rad: upper,
        lower_path_torsional_stiffness_n_m_per_rad: lower,
    };

    let floats: Vec<f64> = (0..args.samples)
        .map(|i| -max_float_m + 2.0 * max_float_m * i as f64 / (args.samples - 1) as f64)
        .collect();
    let opts = FaceGearOptions {
        positions: args.positions.unwrap_or(config.fem.positions),
        pinion_torque_n_m: torque,
        pinion_bore_ratio: bore,
        ..FaceGearOptions::default()
    };
    let bar = crate::progress::bar(floats.len() as u64, "floats");
    let k_mean: Vec<f64> = floats
        .par_iter()
        .map(|&z| {
            let mut d = drive.clone();
            d.misalignment.float_offset_m = z;
            let k = face_gear_mesh_stiffness(&d, &opts)
                .map(|m| m.mean_n_per_m)
                .with_context(|| format!("mesh stiffness at a float of {:.4} mm", z * 1e3));
            bar.inc(1);
            k
        })
        .collect::<Result<_>>()?;
    bar.finish_and_clear();

    let interp = |z: f64| -> f64 {
        let h = floats[1] - floats[0];
        let s = ((z - floats[0]) / h).clamp(0.0, (floats.len() - 1) as f64);
        let i = (s.floor() as usize).min(floats.len() - 2);
        let t = s - i as f64;
        k_mean[i] * (1.0 - t) + k_mean[i + 1] * t
    };
    let eq = split
        .solve(interp, max_float_m)
        .with_context(|| format!("float equilibrium of {}", args.config.display()))?;

    // The folder is this run's until it returns (a second run into it is refused).
    let _lock = crate::out_dir::OutDirLock::acquire(&args.out)?;
    let mut csv = String::from(
        "# float-equilibrium samples: the lower mesh at float z (the upper mesh sees -z)\n\
         # units: float_offset_m m, k_mean_n_per_m N/m\n# method: analytic slices (fem::reference::analytic::face_gear)\n\
         float_offset_m,k_mean_n_per_m\n",
    );
    for (z, k) in floats.iter().zip(&k_mean) {
        csv.push_str(&format!("{z:.9e},{k:.9e}\n"));
    }
    crate::io::write_atomic(&args.out.join("float_stiffness.csv"), csv.as_bytes())?;
    let report = Report {
        config: args.config.display().to_string(),
        stiffness_method:
            "analytic slices (fem::reference::analytic::face_gear), mean over one mesh cycle",
        inputs: split,
        max_float_m,
        equilibrium: eq,
        float_offset_mm: eq.float_offset_m * 1e3,
    };
    crate::io::write_json_atomic(&args.out.join("float_equilibrium.json"), &report)?;
    Figure::new(
        "Mean mesh stiffness against the float (lower mesh +z, upper mesh −z)",
        "float toward the lower face gear z (mm)",
        "mean k_m (N/m)",
    )
    .line(
        "k(z), analytic",
        floats
            .iter()
            .zip(&k_mean)
            .map(|(z, k)| (z * 1e3, *k))
            .collect(),
    )
    .dots(
        "lower mesh at equilibrium",
        vec![(eq.float_offset_m * 1e3, eq.lower_mesh_stiffness_n_per_m)],
        6,
    )
    .dots(
        "upper mesh at equilibrium",
        vec![(-eq.float_offset_m * 1e3, eq.upper_mesh_stiffness_n_per_m)],
        6,
    )
    .save(&args.out.join("float_stiffness"))?;

    if let Some(path) = &args.write_config {
        let text = config.with_number("misalignment", "float_offset_m", eq.float_offset_m)?;
        let header = format!(
            "# {} with the float of `facegear float-equilibrium` ({:.6} mm)\n",
            args.config.display(),
            eq.float_offset_m * 1e3
        );
        crate::io::write_atomic(path, format!("{header}{text}").as_bytes())?;
    }
    println!(
        "float equilibrium: z = {:.5} mm toward the lower face gear; mesh force {:.1} N each; \
         k_lower = {:.4e} N/m, k_upper = {:.4e} N/m; wrote {}",
        eq.float_offset_m * 1e3,
        eq.mesh_normal_force_n,
        eq.lower_mesh_stiffness_n_per_m,
        eq.upper_mesh_stiffness_n_per_m,
        args.out.display()
    );
    if let Some(path) = &args.write_config {
        println!(
            "next: facegear stiffness --config {} --out {}",
            path.display(),
            args.out.join("stiffness").display()
        );
    }
    Ok(())
}
