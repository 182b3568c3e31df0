//! `facegear stiffness`: the mesh stiffness k_m(t) of a design by contact analysis at N mesh
//! positions, written as the stiffness table of `docs/dynamics-model.md`, with plots.
//!
//! The work is the library's stiffness job (`fem::job::stiffness::run_stiffness`): `--method
//! fe` computes the FE compliance of both bodies once (mesh, sparse Cholesky, compliance at the
//! flank patches) and solves the contact exactly at every position of every float and torque
//! (`fem::cycle::spur`, `fem::cycle::face_gear`); `--method analytic` the potential-energy
//! model of `fem::reference::analytic` (spur pairs and face gears; for face gears `--float-mm`
//! sets the pinion float, one table per value). This command checks the flags, calls the job
//! with one progress bar per stage, writes the tables and draws the plots.
//!
//! `--out` is a folder: one table is `k_mesh.csv`; several `--float-mm` values write one table
//! each, named by the float exactly as the number it is (`k_mesh_float0.1mm.csv`,
//! `k_mesh_float0.003mm.csv`, `k_mesh_float0mm.csv`; `m` for minus), each with its plots
//! `k_mesh_float0.1mm_k_mesh.png/.svg`. [`run`] returns the tables it wrote, so a caller (`facegear
//! run`) takes them by the paths written rather than by rebuilding a name from a float.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use fem::cycle::PositionResult;
use fem::job::stiffness::{run_stiffness, StiffnessMethod as JobMethod, StiffnessRequest};
use geometry::Design;
use table::{StiffnessTable, TableMeta, TableMethod};

use super::stiffness_face_gear::{write_float_study, write_float_table};
use crate::plot::Figure;

/// How the stiffness is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StiffnessMethod {
    /// FE compliance + exact contact at every position (spur pairs and face gears).
    Fe,
    /// Potential-energy tooth model (spur pairs and face gears).
    Analytic,
}

/// Arguments of `facegear stiffness`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root): the FE float study of the seed drive\n  facegear stiffness --config examples/seed-helicopter.toml --float-mm \"0, 0.05, 0.1\" --out out/float"
)]
pub struct StiffnessArgs {
    /// Design configuration (TOML).
    #[arg(long)]
    pub config: PathBuf,
    /// Pinion float offset(s) in mm, comma separated (face-gear designs; spaces after the commas
    /// are fine: `--float-mm "0, 0.1"`): one table per value.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::list_flag::number)]
    pub float_mm: Vec<f64>,
    /// Pinion torque(s) in N·m, comma separated (`--method fe`): one table per torque from the
    /// compliance computed once (it does not depend on the load), and `lte_summary.csv` with the
    /// loaded TE over load beside them (default: `[operating] pinion_torque_n_m`, one table).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::list_flag::number)]
    pub torque_n_m: Vec<f64>,
    /// With several torques, `lte_summary.csv`'s peak-to-peak loaded TE has its extremes refined
    /// between the positions until the bound on its error is at most this (m; `fem::lte_extrema`,
    /// as `relief-map`).
    #[arg(long, default_value_t = 20e-9, allow_hyphen_values = true)]
    pub pp_tolerance_m: f64,
    /// The most halvings of the position step in that refinement (0: the sampled peak-to-peak
    /// over the positions alone, no extra contact solves).
    #[arg(long, default_value_t = 10)]
    pub pp_max_levels: usize,
    /// Positions over one mesh cycle (default: the config's `[fem] positions`, 20 when absent).
    #[arg(allow_hyphen_values = true, long)]
    pub positions: Option<usize>,
    /// Method.
    #[arg(long, value_enum, default_value = "fe")]
    pub method: StiffnessMethod,
    /// Write, for ParaView, into this folder: both FE meshes at every position (placed where
    /// they mesh) with their displacement and nodal contact pressure (`pinion_NNN.vtk`,
    /// `gear_NNN.vtk` or `face_gear_NNN.vtk`), the loaded contact points with force and
    /// pressure (`contact_NNN.vtk`), and one `.vtk.series` per set (time = mesh phase).
    /// Keeps both factorizations in memory during the position loop.
    #[arg(long)]
    pub vtk: Option<PathBuf>,
    /// Output folder: the table `k_mesh.csv` (one float and one torque), or one table per float
    /// `k_mesh_float0.1mm.csv` (the float in mm, exactly) and per torque `k_mesh_torque400Nm.csv`, with the plots of each
    /// (`…_k_mesh.png`, `…_load_share.png`), `float_summary.csv` for several floats and
    /// `lte_summary.csv` for several torques.
    #[arg(long)]
    pub out: PathBuf,
}

/// The name of the stiffness table in the `--out` folder, from which the per-float and
/// per-torque names derive.
pub const TABLE_FILE: &str = "k_mesh.csv";

/// What `stiffness` writes into its folder, for the messages.
const TABLE_NAMES: &str = "k_mesh.csv (or k_mesh_float<F>mm.csv per float) and its plots";

/// A table `stiffness` wrote: the case it holds, where it is and the table itself, so that a
/// caller (`run`) hands it on in memory rather than reading its file back (the file's numbers
/// are the same: the writer prints round-trip decimals).
#[derive(Debug, Clone, PartialEq)]
pub struct WrittenTable {
    /// The pinion float, mm (as given to `--float-mm`, or the config's).
    pub float_mm: f64,
    /// The pinion torque, N·m.
    pub torque_n_m: f64,
    /// The table's path.
    pub path: PathBuf,
    /// The table as written.
    pub table: StiffnessTable,
}

/// `T.csv` → `T_float0.1mm.csv`.
pub fn float_path(out: &Path, float_mm: f64) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    out.with_file_name(format!("{stem}_float{}mm.csv", float_tag(float_mm)))
}

/// The float's tag in a table name: the float in mm exactly, as the shortest decimal that
/// reads back to the same number (`0.1`, `0.003`, `0`, `m0.05` for −0.05 mm; never an
/// exponent), so two different floats never share a name and the name gives the float back.
pub fn float_tag(float_mm: f64) -> String {
    let sign = if float_mm < 0.0 { "m" } else { "" };
    format!("{sign}{}", float_mm.abs())
}

pub fn plot_table(
    table: &StiffnessTable,
    out: &Path,
    title: &str,
    iso: Option<(f64, f64)>,
) -> Result<()> {
    let stem = out.with_extension("");
    let phase = &table.mesh_phase;
    let k: Vec<(f64, f64)> = phase
        .iter()
        .zip(&table.k_mesh_n_per_m)
        .map(|(p, k)| (*p, k * 1e-8))
        .collect();
    let mut fig = Figure::new(
        &format!("Mesh stiffness: {title}"),
        "mesh phase",
        "k_m (1e8 N/m)",
    )
    .line("k_m", k);
    if let Some((c_prime, c_gamma)) = iso {
        fig = fig
            .line(
                "ISO 6336-1 B: c_γα·b",
                vec![(0.0, c_gamma * 1e-8), (1.0, c_gamma * 1e-8)],
            )
            .line(
                "ISO 6336-1 B: c′·b",
                vec![(0.0, c_prime * 1e-8), (1.0, c_prime * 1e-8)],
            );
    }
    let mean = table.mean_k_mesh_n_per_m();
    fig = fig.line("mean", vec![(0.0, mean * 1e-8), (1.0, mean * 1e-8)]);
    fig.save(&PathBuf::from(format!("{}_k_mesh", stem.display())))?;
    let mut shares = Figure::new(
        &format!("Load shares: {title}"),
        "mesh phase",
        "load share (1)",
    );
    for (name, col) in &table.extra_columns {
        if name.starts_with("load_share") {
            shares = shares.line(
                name,
                phase.iter().copied().zip(col.iter().copied()).collect(),
            );
        }
    }
    shares.save(&PathBuf::from(format!("{}_load_share", stem.display())))?;
    Ok(())
}

/// The loaded contact points of every position as VTK files in `dir`
/// ([`fem::position_fields::write_contact_points_vtk`]).
pub fn write_points_vtk(dir: &Path, results: &[PositionResult]) -> Result<()> {
    fem::position_fields::write_contact_points_vtk(dir, results)
        .with_context(|| format!("writing the contact points into {}", dir.display()))
}

/// Prints what `--vtk` wrote: file count, total size, time, and the largest nodal pressure and
/// displacement over the cycle.
pub fn report_fields(dir: &Path, written: &fem::position_fields::WrittenFields, seconds: f64) {
    let bytes: u64 = written
        .files
        .iter()
        .filter_map(|f| std::fs::metadata(f).ok())
        .map(|m| m.len())
        .sum();
    let max_p = written
        .positions
        .iter()
        .flat_map(|p| p.max_nodal_pressure_pa)
        .fold(0.0, f64::max);
    let max_u = written
        .positions
        .iter()
        .flat_map(|p| p.max_displacement_m)
        .fold(0.0, f64::max);
    let series = written
        .files
        .iter()
        .filter(|f| f.to_string_lossy().ends_with(".vtk.series"))
        .count();
    println!(
        "VTK: {} mesh files and {series} series, {:.1} MB, {seconds:.1} s → {} (largest nodal contact pressure {:.0} MPa, largest displacement {:.1} µm; open the .vtk.series files in ParaView)",
        written.files.len() - series,
        bytes as f64 / 1e6,
        dir.display(),
        max_p * 1e-6,
        max_u * 1e6
    );
}

/// Runs `facegear stiffness`.
///
/// Returns the tables written, in the order of the floats (then the torques).
///
/// # Errors
/// Unreadable or invalid config, FE or contact failures, unwritable outputs.
pub fn run(args: StiffnessArgs) -> Result<Vec<WrittenTable>> {
    let cfg = crate::config::ConfigFile::read(&args.config)?;
    run_with(&cfg, args)
}

/// As [`run`], on a config already read (`args.config` only names it): `run` hands over the
/// copies of the config it wrote itself without reading them back.
///
/// # Errors
/// As [`run`].
pub fn run_with(cfg: &crate::config::ConfigFile, args: StiffnessArgs) -> Result<Vec<WrittenTable>> {
    let cfg_name = cfg.file();
    let design = cfg.design().clone();
    // The potential-energy model has no initial gaps to modify: refuse the section rather than
    // give the nominal flanks' stiffness for a modified design (the FE contact applies it).
    if cfg.has_modification() && args.method == StiffnessMethod::Analytic {
        bail!(
            "{cfg_name}: [modification] is applied by the FE contact's initial gaps (--method fe), not by --method analytic (a potential-energy model of nominal teeth); use --method fe, or remove the section for the nominal analytic stiffness"
        );
    }
    // Nor has it tooth pairs to turn by their errors' rotations (the FE gaps apply them).
    let has_errors = match &design {
        Design::Spur(p) => !p.errors.is_none(),
        Design::FaceGear(d) => !d.errors.is_none(),
    };
    if has_errors && args.method == StiffnessMethod::Analytic {
        bail!(
            "{cfg_name}: [errors] is applied by the FE contact's gaps (--method fe: each tooth pair turned by the rotation its errors imply, over one pinion revolution), not by --method analytic (a model of perfect teeth over one mesh cycle); use --method fe, or remove the section"
        );
    }
    let torque = cfg.pinion_torque_n_m()?;
    let torques = crate::commands::stiffness_torques::torques(&args, torque)?;
    // Every flag is checked before the compliance (minutes of FE on a fine mesh).
    let positions = match args.positions {
        Some(p) if p < 2 => bail!("--positions {p}: at least 2 positions per mesh cycle (e.g. 20)"),
        Some(p) => p,
        None => cfg.fem.positions,
    };
    // Refused here rather than after minutes of FE compliance.
    let method = match args.method {
        StiffnessMethod::Fe => JobMethod::Fe,
        StiffnessMethod::Analytic => JobMethod::Analytic,
    };
    fem::job::stiffness::check_loaded_te_positions(method, positions, torques.len()).with_context(
        || {
            format!(
                "--positions {positions} with {} torques (the loaded-TE study, lte_summary.csv)",
                torques.len()
            )
        },
    )?;
    let lte_peak_to_peak = fem::lte_extrema::ExtremaSettings {
        tolerance_m: args.pp_tolerance_m,
        max_levels: args.pp_max_levels,
    };
    lte_peak_to_peak
        .check()
        .context("--pp-tolerance-m / --pp-max-levels")?;
    if let Some(bad) = args.float_mm.iter().find(|v| !v.is_finite()) {
        bail!("--float-mm {bad} is not a finite number");
    }
    for (i, a) in args.float_mm.iter().enumerate() {
        if let Some(b) = args.float_mm[..i]
            .iter()
            .find(|b| float_tag(**b) == float_tag(*a))
        {
            bail!("--float-mm lists {b} and {a}, the same float: give each float once");
        }
    }
    match &design {
        Design::Spur(_) if !args.float_mm.is_empty() => bail!(
            "--float-mm applies to face-gear designs; {cfg_name} is a spur pair, which has no pinion float"
        ),
        Design::FaceGear(drive) => {
            for &f_mm in &args.float_mm {
                crate::design_check::check_float(drive, f_mm * 1e-3, &format!("--float-mm {f_mm}"))?;
            }
            if args.float_mm.is_empty() {
                let f = drive.misalignment.float_offset_m;
                crate::design_check::check_float(
                    drive,
                    f,
                    &format!("{cfg_name}: [misalignment] float_offset_m = {f:e} m"),
                )?;
            }
            if args.method == StiffnessMethod::Fe {
                let mesh = cfg.fem.mesh;
                let floats: Vec<f64> = if args.float_mm.is_empty() {
                    vec![drive.misalignment.float_offset_m]
                } else {
                    args.float_mm.iter().map(|f| f * 1e-3).collect()
                };
                crate::design_check::check_fe_teeth(
                    drive,
                    mesh.fine_teeth,
                    (mesh.face_gear_model == fem::mesh::settings::BodyModel::Sector)
                        .then_some(mesh.face_sector_teeth),
                    &floats,
                    &cfg_name,
                )?;
            }
        }
        Design::Spur(_) => {}
    }
    // A run killed between the write and the rename of a table or a plot leaves its hidden
    // temporary in the folder; the next run into the folder removes those of dead processes.
    let folder = crate::io::out_folder(&args.out, TABLE_NAMES)?;
    crate::out_dir::remove_stale_temporaries(&folder);
    // From here on `args.out` is the table's path in the folder, from which the names of
    // several floats' or torques' tables derive (`k_mesh_float0.1mm.csv`).
    let mut args = args;
    args.out = folder.join(TABLE_FILE);
    let version = env!("CARGO_PKG_VERSION");
    let mut meta = TableMeta::new(TableMethod::Fe);
    meta.source =
        Some(format!("facegear {version} stiffness --method {:?}", args.method).to_lowercase());
    meta.tool_version = Some(version.to_string());
    meta.design_file = Some(cfg_name.clone());
    let request = StiffnessRequest {
        design: design.clone(),
        mesh: cfg.fem.mesh,
        positions,
        floats_m: args.float_mm.iter().map(|f| f * 1e-3).collect(),
        torques_n_m: torques,
        method,
        meta,
        keep_bodies: args.vtk.is_some(),
        lte_peak_to_peak,
    };
    if method == JobMethod::Fe {
        eprintln!(
            "FE compliance of {} (computed once for every float and torque)…",
            match &design {
                Design::Spur(_) => "both bodies".to_string(),
                Design::FaceGear(_) => format!(
                    "the pinion and the face gear ({})",
                    fem::fe_bodies::face_gear_body_model(&cfg.fem.mesh)
                ),
            }
        );
    }
    let run = run_stiffness(&request, &crate::progress::StageBars::new())
        .with_context(|| format!("stiffness of {cfg_name}"))?;
    if let Some(stats) = run.stats {
        eprintln!(
            "FE bodies: pinion {} dofs, {} {} dofs meshed, factorized and their flank compliance ({} + {} patches) computed in {:.1} s",
            stats.pinion.n_free_dofs,
            if matches!(design, Design::Spur(_)) { "gear" } else { "face gear" },
            stats.gear.n_free_dofs,
            stats.patches[0],
            stats.patches[1],
            stats.compliance_s
        );
    }
    let written = match (&design, args.method) {
        (Design::Spur(pair), StiffnessMethod::Fe) => {
            crate::commands::stiffness_torques::report_spur_fe(
                pair,
                &args,
                &run,
                &cfg_name,
                cfg.fem.mesh.model,
            )?
        }
        (Design::Spur(_), StiffnessMethod::Analytic) => {
            let (Some(case), Some(iso)) = (run.cases.first(), run.iso) else {
                bail!("the analytic run of {cfg_name} returned no table");
            };
            let table = &case.table;
            table
                .write_csv_atomic(&args.out)
                .with_context(|| format!("writing {}", args.out.display()))?;
            plot_table(
                table,
                &args.out,
                "spur pair, potential energy",
                Some((iso.single_stiffness_n_per_m, iso.mesh_stiffness_n_per_m)),
            )?;
            println!(
                "mean k_m {:.4e} N/m (ISO c_γα·b {:.4e}); pitch-point pair {:.4e} N/m (ISO c′·b {:.4e})",
                table.mean_k_mesh_n_per_m(),
                iso.mesh_stiffness_n_per_m,
                case.pitch_point_pair_n_per_m.unwrap_or(f64::NAN),
                iso.single_stiffness_n_per_m
            );
            println!("table: {}", args.out.display());
            vec![WrittenTable {
                float_mm: 0.0,
                torque_n_m: case.torque_n_m,
                path: args.out.clone(),
                table: table.clone(),
            }]
        }
        (Design::FaceGear(_), StiffnessMethod::Analytic) => {
            let n = run.cases.len();
            let mut written = Vec::with_capacity(n);
            for (i, case) in run.cases.iter().enumerate() {
                let f_mm = args
                    .float_mm
                    .get(i)
                    .copied()
                    .unwrap_or(case.float_offset_m * 1e3);
                let table = &case.table;
                let out = write_float_table(table, &args, n, f_mm, "analytic")?;
                println!(
                    "float {f_mm:.3} mm: mean k_m {:.4e} N/m → {}",
                    table.mean_k_mesh_n_per_m(),
                    out.display()
                );
                written.push(WrittenTable {
                    float_mm: f_mm,
                    torque_n_m: case.torque_n_m,
                    path: out,
                    table: table.clone(),
                });
            }
            let study = fem::job::float_study::float_study(&run).unwrap_or_default();
            write_float_study(&args, &study, "analytic slices")?;
            written
        }
        (Design::FaceGear(drive), StiffnessMethod::Fe) => {
            super::stiffness_face_gear::report_face_gear_fe(drive, &args, &run, &cfg_name)?
        }
    };
    Ok(written)
}
