//! `facegear crosscheck`: facegear's FE mesh stiffness beside CalculiX's, position by position.
//!
//! facegear's cycle runs on the config's mesh refined for CalculiX's contact
//! (`fem::export_crosscheck::contact_mesh`), then each selected position is written as a contact
//! deck (`fem::export_contact`: both bodies placed at facegear's unloaded contact, penalty
//! surface-to-surface contact, the pinion torque on a rigid hub, the gear hub held) and solved by
//! `ccx`, one position after another (ccx uses the threads itself). Writes into `--out`:
//! `crosscheck.csv` (units in its header), `crosscheck_k_mesh.png/.svg`, and each position's
//! `position_NNN.inp/.dat/.log` so that any of them can be rerun or inspected.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use fem::export_ccx::{ccx_version, run_contact_deck, CcxContactResult};
use fem::export_crosscheck::spur_crosscheck_reference;
use geometry::Design;

use crate::io::{ensure_dir, write_atomic};
use crate::plot::{Figure, Mark, Series};

/// Options of `facegear crosscheck`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (the README's table; about 2 min of ccx per position on two cores):\n  facegear crosscheck --config examples/spur-validation.toml --positions 10 --sector-teeth 5 --face-width-elements 1 --out out/crosscheck"
)]
pub struct CrosscheckArgs {
    /// The design file (TOML, a spur pair); its `[fem]` section sets the mesh, refined on the
    /// flanks for CalculiX.
    #[arg(long)]
    pub config: PathBuf,
    /// Positions N over one mesh cycle (default: `[fem] positions`, else 20).
    #[arg(long)]
    pub positions: Option<usize>,
    /// Cross-check only these position indices (comma separated, 0 ≤ I < N; default: all).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<usize>,
    /// Longest flank element along the profile (mm) of the mesh both codes use.
    #[arg(long, default_value_t = 0.2)]
    pub flank_element_mm: f64,
    /// Penalty stiffness over its default 100·E/h (a penalty study: run 1 and 4).
    #[arg(long, default_value_t = 1.0)]
    pub penalty_factor: f64,
    /// Reduce both bodies to sectors of this many teeth, all fine (a reduced model for ccx).
    #[arg(long)]
    pub sector_teeth: Option<usize>,
    /// Override `[fem] face_width_elements` (the spur contact is a uniform line along it).
    #[arg(long)]
    pub face_width_elements: Option<usize>,
    /// Threads for ccx (OMP_NUM_THREADS).
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// One row of `crosscheck.csv`.
struct Row {
    position: usize,
    phase: f64,
    k_facegear: f64,
    k_ccx: f64,
    pairs_facegear: usize,
    shares_facegear: Vec<f64>,
    ccx: CcxContactResult,
}

/// Runs `facegear crosscheck`.
///
/// # Errors
/// ccx not installed, a config that is not a spur pair or is invalid, a failed ccx run, an
/// unwritable output folder.
pub fn run(args: CrosscheckArgs) -> Result<()> {
    let Some(version) = ccx_version() else {
        bail!("`ccx` (CalculiX) is not on PATH: the cross-check needs CalculiX 2.20 (Debian: apt-get install calculix-ccx)");
    };
    let cfg = crate::config::ConfigFile::read(&args.config)?;
    let name = cfg.file();
    let design = cfg.design().clone();
    let Design::Spur(pair) = &design else {
        bail!("{name} is a face-gear drive: the CalculiX cross-check is built for spur pairs (the face-gear contact deck is not written yet)");
    };
    let torque = cfg.pinion_torque_n_m()?;
    let positions = args.positions.unwrap_or(cfg.fem.positions);
    if let Some(bad) = args.only.iter().find(|&&m| m >= positions) {
        bail!("--only {bad}: a position index must be below --positions {positions}");
    }
    let selected: Vec<usize> = if args.only.is_empty() {
        (0..positions).collect()
    } else {
        args.only.clone()
    };
    let mut mesh = cfg.fem.mesh;
    if let Some(n) = args.sector_teeth {
        mesh.model = fem::mesh::settings::BodyModel::Sector;
        mesh.sector_teeth = n;
        mesh.fine_teeth = n;
    }
    if let Some(n) = args.face_width_elements {
        mesh.face_width_elements = n;
    }
    mesh.validate()
        .context("--sector-teeth / --face-width-elements")?;
    ensure_dir(&args.out)?;
    eprintln!("{version}; facegear FE cycle on the contact mesh…");
    let bar = crate::progress::bar(positions as u64, "facegear");
    let tick = || bar.inc(1);
    let reference = spur_crosscheck_reference(
        pair,
        &mesh,
        1e-3 * args.flank_element_mm,
        positions,
        torque,
        &tick,
    )
    .with_context(|| format!("facegear's FE cycle of {name}"))?;
    bar.finish_and_clear();
    eprintln!(
        "mesh: {:?}, {} flank elements (longest {:.3} mm); {} + {} free dofs",
        reference.mesh.model,
        reference.mesh.flank_elements,
        1e3 * reference.flank_element_m,
        reference.free_dofs[0],
        reference.free_dofs[1]
    );
    let bar = crate::progress::bar(selected.len() as u64, "ccx positions");
    let mut rows = Vec::new();
    for &m in &selected {
        let r = &reference.facegear[m];
        bar.set_message(format!("ccx position {m}"));
        let deck = reference.deck(pair, m, args.penalty_factor)?;
        let stem = format!("position_{m:03}");
        let ccx = run_contact_deck(&deck, torque, &args.out, &stem, args.threads)
            .with_context(|| format!("CalculiX at position {m}"))?;
        bar.inc(1);
        // Printed above the bar, and also when stderr is not a terminal (the bar is hidden then).
        bar.suspend(|| {
            eprintln!(
                "position {m:>3} (phase {:.3}): k_m facegear {:.4e}, CalculiX {:.4e} N/m ({:+.2} %), ccx {:.0} s",
                r.mesh_phase,
                r.k_mesh_n_per_m,
                ccx.k_mesh_n_per_m,
                100.0 * (ccx.k_mesh_n_per_m / r.k_mesh_n_per_m - 1.0),
                ccx.wall_s
            );
        });
        let total: f64 = r.tooth_force_n.iter().map(|t| t.1).sum();
        let shares_facegear = ccx
            .tooth_moment_n_m
            .iter()
            .map(|(k, _)| {
                let f = r
                    .tooth_force_n
                    .iter()
                    .find(|t| t.0 == *k)
                    .map_or(0.0, |t| t.1);
                if total > 0.0 {
                    f / total
                } else {
                    0.0
                }
            })
            .collect();
        rows.push(Row {
            position: m,
            phase: r.mesh_phase,
            k_facegear: r.k_mesh_n_per_m,
            k_ccx: ccx.k_mesh_n_per_m,
            pairs_facegear: r.pairs_in_contact,
            shares_facegear,
            ccx,
        });
    }
    bar.finish_and_clear();
    write_csv(&args, &rows, &reference, &version, torque)?;
    plot(&args, &rows, &name)?;
    let worst = rows
        .iter()
        .map(|r| (r.k_ccx / r.k_facegear - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "{} positions cross-checked; largest |k_m CalculiX / facegear − 1| = {:.2} %; {}",
        rows.len(),
        100.0 * worst,
        args.out.join("crosscheck.csv").display()
    );
    Ok(())
}

fn tooth_label(k: i32) -> String {
    if k < 0 {
        format!("m{}", -k)
    } else {
        format!("{k}")
    }
}

fn write_csv(
    args: &CrosscheckArgs,
    rows: &[Row],
    reference: &fem::export_crosscheck::SpurCrosscheck,
    version: &str,
    torque: f64,
) -> Result<()> {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# facegear {} crosscheck of {}\n# solver: {version}, C3D8I both bodies, surface-to-surface penalty contact (linear, K = {} x 100 E/h), gear hub held, pinion hub rigid under T_p\n# pinion_torque_n_m: {torque}\n# positions: {}\n# mesh: {:?} (sector_teeth {}), face_width_elements {}, flank_elements {}, longest flank element {:.4e} m, free dofs {} + {}\n# k_mesh_definition: T_p / (r_b1^2 * (theta - theta_0)), both codes\n# units: mesh_phase 1, k_mesh_* N/m, relative_difference 1 (CalculiX/facegear - 1), pairs_in_contact_facegear 1, load_share_* 1, torque_balance_calculix 1 (sum of tooth moments / T_p), calculix_wall_s s",
        env!("CARGO_PKG_VERSION"),
        args.config.display(),
        args.penalty_factor,
        reference.positions,
        reference.mesh.model,
        reference.mesh.sector_teeth,
        reference.mesh.face_width_elements,
        reference.mesh.flank_elements,
        reference.flank_element_m,
        reference.free_dofs[0],
        reference.free_dofs[1],
    );
    let teeth: Vec<i32> = rows
        .first()
        .map(|r| r.ccx.tooth_moment_n_m.iter().map(|t| t.0).collect())
        .unwrap_or_default();
    s.push_str("position,mesh_phase,k_mesh_facegear_n_per_m,k_mesh_calculix_n_per_m,relative_difference,pairs_in_contact_facegear");
    for &k in &teeth {
        let _ = write!(
            s,
            ",load_share_facegear_pinion_tooth_{0},load_share_calculix_pinion_tooth_{0}",
            tooth_label(k)
        );
    }
    s.push_str(",torque_balance_calculix,calculix_wall_s\n");
    for r in rows {
        let _ = write!(
            s,
            "{},{:.6},{:.6e},{:.6e},{:.6e},{}",
            r.position,
            r.phase,
            r.k_facegear,
            r.k_ccx,
            r.k_ccx / r.k_facegear - 1.0,
            r.pairs_facegear
        );
        for (i, &k) in teeth.iter().enumerate() {
            let _ = write!(
                s,
                ",{:.5},{:.5}",
                r.shares_facegear.get(i).copied().unwrap_or(0.0),
                r.ccx.load_share(k)
            );
        }
        let _ = writeln!(s, ",{:.6},{:.1}", r.ccx.torque_balance, r.ccx.wall_s);
    }
    write_atomic(&args.out.join("crosscheck.csv"), s.as_bytes())
}

fn plot(args: &CrosscheckArgs, rows: &[Row], name: &str) -> Result<()> {
    let pts = |f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.phase, f(r))).collect()
    };
    let fig = Figure::new(
        &format!("k_m over the mesh cycle: facegear FE contact vs CalculiX 2.20 ({name})"),
        "mesh phase (1)",
        "k_m (N/m)",
    )
    .x_range(0.0, 1.0)
    .series(Series {
        label: Some("facegear (influence coefficients + Love near field)".into()),
        points: pts(&|r| r.k_facegear),
        mark: Mark::Line,
        color: 0,
    })
    .series(Series {
        label: Some("facegear, positions".into()),
        points: pts(&|r| r.k_facegear),
        mark: Mark::Dots(4),
        color: 0,
    })
    .series(Series {
        label: Some("CalculiX (penalty surface-to-surface contact)".into()),
        points: pts(&|r| r.k_ccx),
        mark: Mark::Dots(6),
        color: 1,
    });
    fig.save(&args.out.join("crosscheck_k_mesh"))?;
    Ok(())
}
