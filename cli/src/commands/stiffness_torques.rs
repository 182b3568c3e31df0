//! `facegear stiffness --torque-n-m T1,T2,…`: the FE cycle at several pinion torques from the
//! compliance computed once (linear-elastic bodies: the compliance does not depend on the load),
//! one table per torque (`T.csv` → `T_torque50Nm.csv`) and `lte_summary.csv` with the loaded
//! transmission error over load (`fem::loaded_te`, its peak-to-peak refined between the positions
//! by `fem::job::lte_summary`) and its plot; and the report of a spur pair's
//! FE run (`fem::job::stiffness`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use fem::job::stiffness::{FeBodies, StiffnessRun};
use fem::loaded_te::{least_refined_peak_to_peak, lte_summary_csv, LteSummaryRow};
use fem::lte_extrema::ExtremaSettings;
use fem::mesh::settings::BodyModel;
use geometry::spur::SpurPair;

use super::stiffness::{
    float_path, plot_table, report_fields, write_points_vtk, StiffnessArgs, StiffnessMethod,
    WrittenTable,
};
use crate::plot::Figure;

/// The torques to run: `--torque-n-m` (each finite and > 0, each once), else the config's.
///
/// # Errors
/// A torque that is not finite and positive, one given twice, several torques with
/// `--method analytic` (it has no compliance to reuse; run it once per torque), or with `--vtk`
/// (its fields are written for one solved cycle).
pub fn torques(args: &StiffnessArgs, config_torque_n_m: f64) -> Result<Vec<f64>> {
    if args.torque_n_m.is_empty() {
        return Ok(vec![config_torque_n_m]);
    }
    for (i, &t) in args.torque_n_m.iter().enumerate() {
        if !(t.is_finite() && t > 0.0) {
            bail!("--torque-n-m {t}: each torque must be finite and > 0 N·m (e.g. 50,100,200)");
        }
        if args.torque_n_m[..i].contains(&t) {
            bail!("--torque-n-m lists {t} twice: give each torque once");
        }
    }
    if args.torque_n_m.len() > 1 {
        if args.method == StiffnessMethod::Analytic {
            bail!("--torque-n-m with several torques applies to --method fe (the compliance computed once); run --method analytic once per torque");
        }
        if args.vtk.is_some() {
            bail!("--vtk writes the fields of one solved cycle: give one --torque-n-m with it");
        }
        if args.float_mm.len() > 1 {
            bail!("--torque-n-m with several torques takes at most one --float-mm (one loaded-TE study per run)");
        }
    }
    Ok(args.torque_n_m.clone())
}

/// The torque's tag in a table name: `50Nm`, `12.5Nm` (the value to 1e-9 N·m).
pub fn torque_tag(torque_n_m: f64) -> String {
    let body = format!("{torque_n_m:.9}")
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string();
    format!("{body}Nm")
}

/// The table of one (float, torque) case: `T.csv` for a single case, `T_float0.1mm.csv` over
/// several floats, `T_torque50Nm.csv` over several torques.
pub fn case_path(
    out: &Path,
    n_floats: usize,
    float_mm: f64,
    n_torques: usize,
    torque: f64,
) -> PathBuf {
    if n_floats > 1 {
        float_path(out, float_mm)
    } else if n_torques > 1 {
        let stem = out
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        out.with_file_name(format!("{stem}_torque{}.csv", torque_tag(torque)))
    } else {
        out.to_path_buf()
    }
}

/// Writes `lte_summary.csv` and its plot `lte_summary.png/.svg` beside the tables (nothing
/// for fewer than two torques) and prints where the refined peak-to-peak loaded TE is least.
///
/// # Errors
/// Unwritable outputs.
pub fn write_lte(
    rows: &[LteSummaryRow],
    settings: &ExtremaSettings,
    out: &Path,
    design: &str,
) -> Result<()> {
    if rows.len() < 2 {
        return Ok(());
    }
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    crate::io::ensure_dir(dir)?;
    let csv = dir.join("lte_summary.csv");
    crate::io::write_atomic(&csv, lte_summary_csv(rows, settings, design).as_bytes())?;
    let um = |f: fn(&LteSummaryRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r.row.torque_n_m, f(r) * 1e6))
            .collect()
    };
    Figure::new(
        &format!("Loaded transmission error over load: {design}"),
        "pinion torque (N·m)",
        "TE along the line of action (µm)",
    )
    .line(
        "peak-to-peak loaded TE (refined)",
        um(LteSummaryRow::value_m),
    )
    .line(
        "peak-to-peak over the positions alone",
        um(|r| r.row.loaded_te_peak_to_peak_m),
    )
    .line("1st mesh harmonic", um(|r| r.row.loaded_te_harmonics_m[0]))
    .line("2nd mesh harmonic", um(|r| r.row.loaded_te_harmonics_m[1]))
    .line(
        "peak-to-peak unloaded TE",
        um(|r| r.row.unloaded_te_peak_to_peak_m),
    )
    .save(&dir.join("lte_summary"))?;
    for LteSummaryRow {
        row: r,
        peak_to_peak: pp,
    } in rows
    {
        println!(
            "{:>9.1} N·m: p-p loaded TE {:.4} µm (bound {:.1} nm{}; {:.4} µm over the positions), h1 {:.3}, h2 {:.3}, h3 {:.3} µm, mean k_m {:.4e} N/m, two-pair share {:.2}, max pressure {:.0} MPa",
            r.torque_n_m,
            pp.peak_to_peak_m * 1e6,
            pp.error_bound_m * 1e9,
            if pp.converged { "" } else { ", unconverged" },
            r.loaded_te_peak_to_peak_m * 1e6,
            r.loaded_te_harmonics_m[0] * 1e6,
            r.loaded_te_harmonics_m[1] * 1e6,
            r.loaded_te_harmonics_m[2] * 1e6,
            r.mean_k_mesh_n_per_m,
            r.two_pair_share,
            r.max_contact_pressure_pa * 1e-6
        );
    }
    let unconverged = rows.iter().filter(|r| !r.peak_to_peak.converged).count();
    if unconverged > 0 {
        eprintln!(
            "warning: {unconverged} of {} torques' p-p loaded TE did not converge within {:.1} nm in {} halvings (pp_converged 0 in {})",
            rows.len(),
            settings.tolerance_m * 1e9,
            settings.max_levels,
            csv.display()
        );
    }
    if let Some((t, interior)) = least_refined_peak_to_peak(rows) {
        println!(
            "least p-p loaded TE at {t} N·m ({}); LTE over load: {}",
            if interior {
                "an interior minimum of the torques run"
            } else {
                "at an end of the torques run: no interior minimum"
            },
            csv.display()
        );
    }
    Ok(())
}

/// Writes and reports the FE run of a spur pair ([`fem::job::stiffness::run_stiffness`]): per
/// torque the table and its plots, the VTK fields (`--vtk`), k_m against ISO 6336-1 Method B
/// and the root stresses against ISO 6336-3; then the loaded-TE study over the torques.
///
/// # Errors
/// Unwritable outputs.
pub fn report_spur_fe(
    pair: &SpurPair,
    args: &StiffnessArgs,
    run: &StiffnessRun,
    cfg_name: &str,
    model: BodyModel,
) -> Result<Vec<WrittenTable>> {
    let (Some(stats), Some(iso)) = (run.stats, run.iso) else {
        bail!("the FE run of {cfg_name} returned no FE sizes or no ISO 6336 values");
    };
    let n_torques = run.cases.len();
    let mut written = Vec::with_capacity(n_torques);
    for case in &run.cases {
        let (table, res, torque) = (&case.table, &case.positions, case.torque_n_m);
        let positions = table.meta.positions.unwrap_or(res.len());
        let out = case_path(&args.out, 1, 0.0, n_torques, torque);
        table
            .write_csv_atomic(&out)
            .with_context(|| format!("writing {}", out.display()))?;
        plot_table(
            table,
            &out,
            "spur pair, FE contact",
            Some((iso.single_stiffness_n_per_m, iso.mesh_stiffness_n_per_m)),
        )?;
        if let (Some(dir), Some(FeBodies::Spur(bodies))) = (&args.vtk, &run.bodies) {
            write_points_vtk(dir, res)?;
            let tv = std::time::Instant::now();
            let bar = crate::progress::bar(res.len() as u64, "VTK fields");
            let tick = || bar.inc(1);
            let fields = fem::position_fields::write_spur_fields(dir, bodies, pair, res, &tick)
                .with_context(|| format!("writing the VTK fields into {}", dir.display()))?;
            bar.finish_and_clear();
            report_fields(dir, &fields, tv.elapsed().as_secs_f64());
        }
        let mean = table.mean_k_mesh_n_per_m();
        println!(
            "model: {:?} bodies; pinion {} dofs, gear {} dofs; {} positions{} at {torque} N·m in {:.1} s",
            model,
            stats.pinion.n_free_dofs,
            stats.gear.n_free_dofs,
            positions,
            match pair.errors.table_cycles() {
                1 => String::new(),
                c => format!(" per mesh cycle over one pinion revolution ({c} cycles: [errors])"),
            },
            table.meta.wall_time_s.unwrap_or(run.total_s)
        );
        println!(
            "mean k_m            {mean:.4e} N/m   ISO 6336-1 B c_γα·b {:.4e} N/m ({:+.1} %)",
            iso.mesh_stiffness_n_per_m,
            100.0 * (mean / iso.mesh_stiffness_n_per_m - 1.0)
        );
        match fem::single_pair::single_pair_stiffness(table) {
            None => println!("single-pair k_m     (no single-pair position among {positions})     ISO 6336-1 B c′·b {:.4e} N/m", iso.single_stiffness_n_per_m),
            Some((s, how)) => println!("single-pair k_m     {s:.4e} N/m   ISO 6336-1 B c′·b   {:.4e} N/m ({:+.1} %; {})", iso.single_stiffness_n_per_m, 100.0 * (s / iso.single_stiffness_n_per_m - 1.0), how.describe()),
        }
        let nominal = fem::reference::iso6336_strength::nominal_stresses(pair, torque)?;
        let peak = |f: &dyn Fn(&fem::stress::cycle::PositionStress) -> f64| {
            case.stresses
                .iter()
                .map(f)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let (sp, sg) = (peak(&|s| s.pinion.tension_pa), peak(&|s| s.gear.tension_pa));
        println!(
            "root stress (max)   pinion {:.1} MPa, gear {:.1} MPa   ISO 6336-3 B sigma_F0 {:.1}, {:.1} MPa ({:+.1} %, {:+.1} %); stresses {:.2} s",
            sp * 1e-6,
            sg * 1e-6,
            nominal.root_stress_pa[0] * 1e-6,
            nominal.root_stress_pa[1] * 1e-6,
            100.0 * (sp / nominal.root_stress_pa[0] - 1.0),
            100.0 * (sg / nominal.root_stress_pa[1] - 1.0),
            case.stress_s
        );
        println!("table: {}", out.display());
        written.push(WrittenTable {
            float_mm: 0.0,
            torque_n_m: torque,
            path: out,
            table: case.table.clone(),
        });
    }
    write_lte(&run.lte, &run.lte_peak_to_peak, &args.out, cfg_name)?;
    println!(
        "total {:.1} s (compliance {:.1} s, computed once)",
        run.total_s, stats.compliance_s
    );
    Ok(written)
}
