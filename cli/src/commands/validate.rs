//! `facegear validate`: the computed mesh stiffness of a design against a published curve and,
//! for spur pairs, against ISO 6336-1 Method B.
//!
//! The computed curve is the FE contact k_m(φ) of a spur pair (`--method fe`, the default), the
//! analytic potential-energy k_m(φ) of the design (`--method analytic`), or any stiffness table given with `--computed` (for instance the FE table that
//! `facegear stiffness` wrote). Outputs in `--out`: `comparison.json` (every number),
//! `comparison.csv` (the aligned curves), `overlay.png`/`.svg`, `computed_k_mesh.csv` (the
//! analytic table), `iso6336.json` for spur pairs. Exit status 1 when a relative error exceeds
//! the tolerance.

use std::path::{Path, PathBuf};

use crate::config::ConfigFile;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use fem::job::stiffness::{run_stiffness, StiffnessMethod as JobMethod, StiffnessRequest};
use fem::mesh::settings::MeshSettings;
use fem::reference::analytic::{
    face_gear_mesh_stiffness, spur_mesh_stiffness, FaceGearOptions, SpurOptions,
};
use fem::reference::iso6336::Iso6336Pair;
use fem::reference::iso_comparison::{compare_with_iso, IsoComparison};
use fem::reference::validate::{compare, Comparison, CurveMetrics, ReferenceCurve};
use geometry::Design;
use serde::Serialize;
use table::{DesignSummary, StiffnessTable, TableMeta, TableMethod};

use crate::plot::Figure;

/// Which stiffness `validate` computes for the design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// The potential-energy method (spur pairs; face gears by slicing), milliseconds to a second.
    Analytic,
    /// The FE contact analysis of `fem::job::stiffness` (spur pairs), tens of seconds.
    Fe,
}

/// Arguments of `facegear validate`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root): facegear's FE k_m of the spur case against CalculiX's on the same sector bodies\n  facegear validate --config examples/spur-validation-sector.toml \\\n    --reference data/reference/spur_validation_calculix.csv --no-iso --tolerance-pct 10 --out out/v"
)]
pub struct ValidateArgs {
    /// Design configuration (TOML).
    #[arg(long)]
    pub config: PathBuf,
    /// Published reference curve (CSV with `# source:`; columns `mesh_phase` or
    /// `pinion_angle_rad` or `time_s`, and `k_mesh_n_per_m`). Optional for spur pairs, which
    /// are always checked against ISO 6336-1 Method B.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Leave out the ISO 6336-1 Method B check of a spur pair: for a reduced mesh compared with
    /// a reference curve computed on the same mesh (ISO's values describe the full gears, not a
    /// sector with one element across the face width). Needs `--reference`.
    #[arg(long)]
    pub no_iso: bool,
    /// Tolerance on every relative error, percent.
    #[arg(allow_hyphen_values = true, long, default_value_t = 20.0)]
    pub tolerance_pct: f64,
    /// How the design's stiffness is computed [default: fe, as in every command; not with
    /// `--computed`]. `fe` computes spur pairs; a face gear's FE table comes from `facegear
    /// stiffness` and is given with `--computed` (or use `--method analytic`).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Compare this stiffness table (e.g. written by `facegear stiffness`) instead of
    /// computing one.
    #[arg(long)]
    pub computed: Option<PathBuf>,
    /// Positions over one mesh cycle (default: the config's `[fem] positions`, 20 when absent,
    /// for every method).
    #[arg(allow_hyphen_values = true, long)]
    pub positions: Option<usize>,
    /// Float offset of the pinion for a face-gear design, mm (overrides
    /// `[misalignment]` float_offset_m).
    #[arg(allow_hyphen_values = true, long)]
    pub float_mm: Option<f64>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// The `[fem]` and `[operating]` values `validate` takes from the configuration.
#[derive(Debug, Clone)]
pub struct ConfigExtras {
    /// `[fem] bore_radius_ratio`: the bore radius over the root radius.
    pub bore_radius_ratio: f64,
    /// `[operating] pinion_torque_n_m`, N·m.
    pub pinion_torque_n_m: f64,
    /// `[fem] positions`: mesh positions per cycle.
    pub fem_positions: usize,
    /// The `[fem]` mesh settings.
    pub mesh: MeshSettings,
}

/// The values `validate` takes from a read configuration ([`ConfigExtras`]).
///
/// # Errors
/// A missing `[operating] pinion_torque_n_m`, naming its key.
pub fn extras(cfg: &ConfigFile) -> Result<ConfigExtras> {
    Ok(ConfigExtras {
        bore_radius_ratio: cfg.fem.mesh.bore_radius_ratio,
        pinion_torque_n_m: cfg.pinion_torque_n_m()?,
        fem_positions: cfg.fem.positions,
        mesh: cfg.fem.mesh,
    })
}

/// What `comparison.json` holds.
#[derive(Debug, Serialize)]
struct Report<'a> {
    config: String,
    computed_from: String,
    computed: CurveMetrics,
    single_pair_n_per_m: f64,
    single_pair_definition: String,
    tolerance_pct: f64,
    reference: Option<&'a Comparison>,
    iso6336: Option<&'a IsoComparison>,
    pass: bool,
}

/// A computed curve with the single-pair stiffness to set beside ISO's c′·b.
struct Computed {
    table: StiffnessTable,
    single_pair_n_per_m: f64,
    single_pair_definition: String,
    label: String,
}

/// The single-pair stiffness of a computed table (N/m) and how it was taken
/// ([`fem::single_pair::single_pair_stiffness`]).
///
/// # Errors
/// A table with no single-pair position, saying which flag gives it one.
pub fn single_pair_from_table(table: &StiffnessTable) -> Result<(f64, String)> {
    fem::single_pair::single_pair_stiffness(table)
        .map(|(v, how)| (v, how.describe().to_string()))
        .ok_or_else(|| {
            anyhow::anyhow!(
                "the table has no position with a single pair in contact: its single-pair \
                 stiffness cannot be compared with ISO c′·b (use more --positions)"
            )
        })
}

fn compute(args: &ValidateArgs, design: &Design, extras: &ConfigExtras) -> Result<Computed> {
    if let Some(path) = &args.computed {
        let table = StiffnessTable::from_csv_path(path)
            .with_context(|| format!("reading the computed table {}", path.display()))?;
        let (single, def) = single_pair_from_table(&table)?;
        return Ok(Computed {
            table,
            single_pair_n_per_m: single,
            single_pair_definition: def,
            label: format!("computed ({})", path.display()),
        });
    }
    match (args.method.unwrap_or(MethodArg::Fe), design) {
        (MethodArg::Analytic, Design::Spur(pair)) => {
            let opts = SpurOptions {
                pinion_bore_ratio: extras.bore_radius_ratio,
                gear_bore_ratio: extras.bore_radius_ratio,
                positions: args.positions.unwrap_or(extras.fem_positions),
                pinion_torque_n_m: extras.pinion_torque_n_m,
                ..SpurOptions::default()
            };
            let m = spur_mesh_stiffness(pair, &opts)
                .with_context(|| format!("analytic stiffness of {}", args.config.display()))?;
            let meta = TableMeta {
                pinion_torque_n_m: Some(extras.pinion_torque_n_m),
                bore_radius_ratio: Some(extras.bore_radius_ratio),
                float_offset_m: Some(0.0),
                ..validate_meta(&args.config, design)
            };
            let table = m.to_table(meta)?;
            Ok(Computed {
                table,
                single_pair_n_per_m: m.pitch_point_pair_stiffness_n_per_m,
                single_pair_definition: "one tooth pair in contact at the pitch point".into(),
                label: "analytic (potential energy)".into(),
            })
        }
        (MethodArg::Analytic, Design::FaceGear(drive)) => {
            let mut drive = drive.clone();
            if let Some(mm) = args.float_mm {
                if !mm.is_finite() {
                    bail!("--float-mm {mm} is not a finite number");
                }
                drive.misalignment.float_offset_m = mm * 1e-3;
            }
            let opts = FaceGearOptions {
                positions: args.positions.unwrap_or(extras.fem_positions),
                pinion_torque_n_m: extras.pinion_torque_n_m,
                pinion_bore_ratio: extras.bore_radius_ratio,
                ..FaceGearOptions::default()
            };
            if opts.pinion_torque_n_m <= 0.0 {
                bail!(
                    "{}: [operating] pinion_torque_n_m must be > 0 for the face-gear stiffness (a point contact has no stiffness at zero load)",
                    args.config.display()
                );
            }
            let m = face_gear_mesh_stiffness(&drive, &opts)
                .with_context(|| format!("analytic face-gear stiffness of {}", args.config.display()))?;
            let meta = TableMeta {
                pinion_torque_n_m: Some(opts.pinion_torque_n_m),
                bore_radius_ratio: Some(opts.pinion_bore_ratio),
                ..validate_meta(&args.config, design)
            };
            let table = m.to_table(meta)?;
            let (single, def) = single_pair_from_table(&table)?;
            Ok(Computed {
                table,
                single_pair_n_per_m: single,
                single_pair_definition: def,
                label: format!(
                    "analytic slices (float {:.3} mm)",
                    drive.misalignment.float_offset_m * 1e3
                ),
            })
        }
        (MethodArg::Fe, Design::Spur(_)) => {
            // The library's stiffness job, as `facegear stiffness --method fe` runs it: the same
            // table and metadata (fem::table_meta::fe_spur), at one torque.
            let version = env!("CARGO_PKG_VERSION");
            let request = StiffnessRequest {
                design: design.clone(),
                mesh: extras.mesh,
                positions: args.positions.unwrap_or(extras.fem_positions),
                floats_m: Vec::new(),
                torques_n_m: vec![extras.pinion_torque_n_m],
                method: JobMethod::Fe,
                meta: TableMeta {
                    source: Some(format!("facegear {version} validate --method fe")),
                    ..validate_meta(&args.config, design)
                },
                keep_bodies: false,
                lte_peak_to_peak: fem::lte_extrema::ExtremaSettings::default(),
            };
            let run = run_stiffness(&request, &crate::progress::StageBars::new())
                .with_context(|| format!("FE stiffness of {}", args.config.display()))?;
            if let Some(stats) = run.stats {
                eprintln!(
                    "FE bodies: pinion {} dofs, gear {} dofs meshed, factorized and their flank compliance computed in {:.1} s",
                    stats.pinion.n_free_dofs, stats.gear.n_free_dofs, stats.compliance_s
                );
            }
            let Some(case) = run.cases.into_iter().next() else {
                bail!("the FE run of {} returned no table", args.config.display());
            };
            let table = case.table;
            let (single, def) = single_pair_from_table(&table)?;
            Ok(Computed {
                table,
                single_pair_n_per_m: single,
                single_pair_definition: def,
                label: "FE contact analysis".into(),
            })
        }
        (MethodArg::Fe, Design::FaceGear(_)) => bail!(
            "{}: --method fe (the default) computes spur pairs; the FE face-gear stiffness is computed by `facegear stiffness`: pass its table with --computed, or use --method analytic",
            args.config.display()
        ),
    }
}

/// The metadata every table `validate` computes starts from: the source, the tool version,
/// the config and its design summary (the method's own fields are set by the method).
fn validate_meta(config: &Path, design: &Design) -> TableMeta {
    let version = env!("CARGO_PKG_VERSION");
    TableMeta {
        source: Some(format!("facegear {version} validate --method analytic")),
        tool_version: Some(version.to_string()),
        design_file: Some(config.display().to_string()),
        design: Some(DesignSummary::of_design(design)),
        ..TableMeta::new(TableMethod::Analytic)
    }
}

fn pinion_teeth(design: &Design) -> u32 {
    match design {
        Design::Spur(p) => p.pinion.teeth,
        Design::FaceGear(d) => d.pinion.teeth,
    }
}

fn pct(x: f64) -> String {
    format!("{:+.2} %", 100.0 * x)
}

/// The checks of `validate`'s flags and files that need no computation: the tolerance, the
/// reference (read and parsed), something to compare with, and no flag that would be ignored.
/// Returns the parsed reference.
fn check_inputs(args: &ValidateArgs, design: &Design) -> Result<Option<ReferenceCurve>> {
    let t = args.tolerance_pct;
    if !(t.is_finite() && t >= 0.0) {
        bail!("--tolerance-pct {t}: must be a finite percentage ≥ 0 (e.g. 10)");
    }
    let spur = matches!(design, Design::Spur(_));
    if let Some(mm) = args.float_mm {
        if spur {
            bail!(
                "--float-mm {mm}: {} is a spur pair, which has no pinion float (the flag applies to face-gear designs)",
                args.config.display()
            );
        }
        if let Some(c) = &args.computed {
            bail!(
                "--float-mm {mm} with --computed {}: the table's float is fixed by how it was computed; pass one or the other",
                c.display()
            );
        }
    }
    if let (Some(m), Some(c)) = (args.method, &args.computed) {
        bail!(
            "--method {} with --computed {}: the table's method is fixed by how it was computed; pass one or the other",
            format!("{m:?}").to_lowercase(),
            c.display()
        );
    }
    if let (Some(n), Some(c)) = (args.positions, &args.computed) {
        bail!(
            "--positions {n} with --computed {}: the table's positions are fixed by how it was computed; pass one or the other",
            c.display()
        );
    }
    if let Some(n) = args.positions {
        if n < 2 {
            bail!("--positions {n}: at least 2 positions per mesh cycle");
        }
    }
    let reference = match &args.reference {
        Some(path) => Some(ReferenceCurve::from_path(path, pinion_teeth(design))?),
        None => None,
    };
    if args.no_iso && reference.is_none() {
        bail!(
            "--no-iso without --reference: nothing would be compared (the ISO 6336 check is the comparison of a spur pair without a reference curve)"
        );
    }
    if args.no_iso && !spur {
        bail!(
            "--no-iso: {} is a face-gear design, which has no ISO 6336 check to leave out",
            args.config.display()
        );
    }
    if reference.is_none() && !spur {
        bail!(
            "{} is a face-gear design, which has no ISO 6336 check: pass a published curve with --reference R.csv (nothing would be compared)",
            args.config.display()
        );
    }
    if let Some(path) = &args.computed {
        let table = StiffnessTable::from_csv_path(path)
            .with_context(|| format!("reading the computed table {}", path.display()))?;
        // A table written by `facegear stiffness` names its design: a spur pair's table is not
        // a face gear's curve, nor the other way round.
        let kind = |d: &Design| match d {
            Design::Spur(_) => "spur pair",
            Design::FaceGear(_) => "face-gear design",
        };
        if let Some(d) = table.meta.design_file.as_deref() {
            if let Ok(of_table) = ConfigFile::read(Path::new(d)).map(|c| c.design().clone()) {
                if kind(&of_table) != kind(design) {
                    bail!(
                        "--computed {}: the table was computed for the {} {d}, but {} is a {}",
                        path.display(),
                        kind(&of_table),
                        args.config.display(),
                        kind(design)
                    );
                }
            }
        }
    }
    Ok(reference)
}

/// Runs `facegear validate`.
///
/// # Errors
/// Unreadable or invalid inputs (naming the file and row), output failures, and a relative
/// error above the tolerance (after all outputs are written).
pub fn run(args: ValidateArgs) -> Result<()> {
    let config = ConfigFile::read(&args.config)?;
    let design = config.design().clone();
    let extras = extras(&config)?;
    // Every input is checked before anything is computed or written.
    let reference = check_inputs(&args, &design)?;
    // The folder is this run's until it returns (a second run into it is refused).
    let _lock = crate::out_dir::OutDirLock::acquire(&args.out)?;
    let computed = compute(&args, &design, &extras)?;
    let table = &computed.table;
    let own = CurveMetrics::of_samples(
        &(0..fem::reference::validate::ALIGN_SAMPLES)
            .map(|i| table.k_mesh_at(i as f64 / fem::reference::validate::ALIGN_SAMPLES as f64))
            .collect::<Vec<f64>>(),
    );
    if args.computed.is_none() {
        table
            .write_csv_atomic(args.out.join("computed_k_mesh.csv"))
            .context("writing computed_k_mesh.csv")?;
    }

    let comparison = match &reference {
        Some(reference) => Some(compare(
            &table.mesh_phase,
            &table.k_mesh_n_per_m,
            reference,
            args.tolerance_pct,
        )?),
        None => None,
    };
    let iso = match &design {
        Design::Spur(_) if args.no_iso => None,
        Design::Spur(pair) => {
            let iso_pair = Iso6336Pair::from_spur_pair(pair)?;
            let mean = table.mean_k_mesh_n_per_m();
            Some(compare_with_iso(
                &iso_pair,
                mean,
                computed.single_pair_n_per_m,
                args.tolerance_pct,
            )?)
        }
        Design::FaceGear(_) => None,
    };
    let pass = comparison.as_ref().is_none_or(|c| c.pass) && iso.as_ref().is_none_or(|c| c.pass);

    let report = Report {
        config: args.config.display().to_string(),
        computed_from: computed.label.clone(),
        computed: own,
        single_pair_n_per_m: computed.single_pair_n_per_m,
        single_pair_definition: computed.single_pair_definition.clone(),
        tolerance_pct: args.tolerance_pct,
        reference: comparison.as_ref(),
        iso6336: iso.as_ref(),
        pass,
    };
    crate::io::write_json_atomic(&args.out.join("comparison.json"), &report)?;

    println!("computed: {}", computed.label);
    println!(
        "computed k_m: mean {:.5e}, min {:.5e}, max {:.5e}, peak-to-peak {:.5e} N/m, double-contact share {:.4}, single-pair {:.5e} N/m ({})",
        own.mean_n_per_m,
        own.min_n_per_m,
        own.max_n_per_m,
        own.peak_to_peak_n_per_m,
        own.double_contact_share,
        computed.single_pair_n_per_m,
        computed.single_pair_definition
    );
    if comparison.is_none() && iso.is_none() {
        println!("no reference given and no ISO 6336 check for this design: nothing compared");
    }
    if comparison.is_some() || iso.is_some() {
        println!(
            "{:<36} {:>14} {:>14} {:>10}",
            "quantity", "computed", "reference", "rel. err"
        );
    }
    if let Some(c) = &comparison {
        crate::io::write_atomic(&args.out.join("comparison.csv"), c.aligned_csv().as_bytes())?;
        let mut fig = Figure::new(
            "Mesh stiffness: computed vs reference (aligned)",
            "mesh phase (reference)",
            "k_m (1e8 N/m)",
        )
        .line(
            &format!("reference: {}", c.reference_file),
            c.aligned.iter().map(|&(p, r, _)| (p, r / 1e8)).collect(),
        )
        .line(
            &format!("{} shifted by {:.4}", computed.label, c.phase_shift),
            c.aligned.iter().map(|&(p, _, k)| (p, k / 1e8)).collect(),
        );
        fig = fig.x_range(0.0, 1.0);
        fig.save(&args.out.join("overlay"))?;
        println!(
            "reference: {} (source: {})",
            c.reference_file, c.reference_source
        );
        println!(
            "phase shift {:.5} cycle, scale (mean ratio) {:.4}",
            c.phase_shift, c.scale
        );
        for m in &c.metrics {
            println!(
                "{:<36} {:>14.5e} {:>14.5e} {:>10}  {}",
                m.name,
                m.computed,
                m.reference,
                pct(m.relative_error),
                if m.pass { "ok" } else { "FAIL" }
            );
        }
    }
    if let Some(i) = &iso {
        crate::io::write_json_atomic(&args.out.join("iso6336.json"), i)?;
        println!(
            "ISO 6336-1 Method B: c' = {:.4} N/(mm·µm), c_γα = {:.4} N/(mm·µm), ε_α = {:.4}; single-pair computed as {}",
            i.iso.c_prime_n_per_mm_um, i.iso.c_gamma_alpha_n_per_mm_um, i.iso.transverse_contact_ratio, computed.single_pair_definition
        );
        for m in &i.metrics {
            println!(
                "{:<36} {:>14.5e} {:>14.5e} {:>10}  {}",
                m.name,
                m.computed,
                m.reference,
                pct(m.relative_error),
                if m.pass { "ok" } else { "FAIL" }
            );
        }
    }
    println!(
        "tolerance {} %: {}",
        args.tolerance_pct,
        if pass { "PASS" } else { "FAIL" }
    );
    println!("wrote {}", args.out.display());
    if !pass {
        bail!(
            "validation failed: a relative error exceeds {} % (see {})",
            args.tolerance_pct,
            args.out.join("comparison.json").display()
        );
    }
    Ok(())
}
