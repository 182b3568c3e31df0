//! The face-gear outputs of `facegear stiffness`: per float and torque of the job
//! (`fem::job::stiffness`) the table and its plots, and the float study beside the tables.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use fem::job::stiffness::{FeBodies, StiffnessRun};
use table::StiffnessTable;

use super::stiffness::{
    float_path, float_tag, plot_table, report_fields, write_points_vtk, StiffnessArgs, WrittenTable,
};

/// Writes and reports the FE run of a face-gear drive ([`fem::job::stiffness::run_stiffness`]):
/// per (float, torque) case the table and its plots, the VTK fields (`--vtk`), the mean load
/// centre and the root stresses; the loaded-TE study over the torques and the float study over
/// the floats.
///
/// # Errors
/// Unwritable outputs.
pub(super) fn report_face_gear_fe(
    drive: &geometry::FaceGearDrive,
    args: &StiffnessArgs,
    run: &StiffnessRun,
    cfg_name: &str,
) -> Result<Vec<WrittenTable>> {
    use crate::commands::stiffness_torques::{case_path, write_lte};
    let Some(stats) = run.stats else {
        bail!("the FE run of {cfg_name} returned no FE sizes");
    };
    let n_floats = if args.float_mm.is_empty() {
        1
    } else {
        args.float_mm.len()
    };
    let n_torques = run.cases.len() / n_floats.max(1);
    let mut written = Vec::with_capacity(run.cases.len());
    for (i, case) in run.cases.iter().enumerate() {
        // The float as the user gave it (mm), or the config's.
        let f_mm = args
            .float_mm
            .get(i / n_torques.max(1))
            .copied()
            .unwrap_or(case.float_offset_m * 1e3);
        let (table, torque) = (&case.table, case.torque_n_m);
        let out = case_path(&args.out, n_floats, f_mm, n_torques, torque);
        write_table_at(table, &out, f_mm, "FE contact")?;
        if let (Some(dir), Some(FeBodies::FaceGear(bodies))) = (&args.vtk, &run.bodies) {
            let sub = if n_floats > 1 {
                dir.join(format!("float{}mm", float_tag(f_mm)))
            } else {
                dir.clone()
            };
            write_points_vtk(&sub, &case.positions)?;
            let mut d = drive.clone();
            d.misalignment.float_offset_m = case.float_offset_m;
            let tv = std::time::Instant::now();
            let bar = crate::progress::bar(case.positions.len() as u64, "VTK fields");
            let tick = || bar.inc(1);
            let fields = fem::position_fields::write_face_gear_fields(
                &sub,
                bodies,
                &d,
                &case.face_positions,
                &tick,
            )
            .with_context(|| format!("writing the VTK fields into {}", sub.display()))?;
            bar.finish_and_clear();
            report_fields(&sub, &fields, tv.elapsed().as_secs_f64());
        }
        let res = &case.face_positions;
        let lc = res.iter().map(|r| r.load_centre_radius_m).sum::<f64>() / res.len() as f64;
        println!(
            "float {f_mm:.3} mm, {torque} N·m: mean k_m {:.4e} N/m, mean load centre radius {lc:.5} m ({:.1} s) → {}",
            table.mean_k_mesh_n_per_m(),
            table.meta.wall_time_s.unwrap_or(run.total_s),
            out.display()
        );
        let peak = |f: &dyn Fn(&fem::stress::cycle::PositionStress) -> f64| {
            case.stresses
                .iter()
                .map(f)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        println!(
            "  root stress (max over the cycle): pinion {:.1} MPa, face gear {:.1} MPa (stresses {:.2} s)",
            peak(&|s| s.pinion.tension_pa) * 1e-6,
            peak(&|s| s.gear.tension_pa) * 1e-6,
            case.stress_s
        );
        written.push(WrittenTable {
            float_mm: f_mm,
            torque_n_m: torque,
            path: out,
            table: table.clone(),
        });
    }
    write_lte(&run.lte, &run.lte_peak_to_peak, &args.out, cfg_name)?;
    println!(
        "pinion {} dofs, face gear {} dofs; compliance {:.1} s; total {:.1} s",
        stats.pinion.n_free_dofs, stats.gear.n_free_dofs, stats.compliance_s, run.total_s
    );
    let study = fem::job::float_study::float_study(run).unwrap_or_default();
    write_float_study(args, &study, "FE contact")?;
    Ok(written)
}

/// Writes one face-gear float's table (`T.csv`, or `T_float0.1mm.csv` when there are several
/// floats) and its plots; returns the table's path.
pub(super) fn write_float_table(
    table: &StiffnessTable,
    args: &StiffnessArgs,
    n_floats: usize,
    f_mm: f64,
    method: &str,
) -> Result<PathBuf> {
    let out = if n_floats > 1 {
        float_path(&args.out, f_mm)
    } else {
        args.out.clone()
    };
    write_table_at(table, &out, f_mm, method)?;
    Ok(out)
}

/// Writes a face-gear table at `out` with its plots.
pub(super) fn write_table_at(
    table: &StiffnessTable,
    out: &Path,
    f_mm: f64,
    method: &str,
) -> Result<()> {
    table
        .write_csv_atomic(out)
        .with_context(|| format!("writing {}", out.display()))?;
    plot_table(
        table,
        out,
        &format!(
            "face gear, {method}, float {} mm",
            float_tag(f_mm).replace('m', "−")
        ),
        None,
    )
}

/// Writes `float_summary.csv` and its plots beside the tables when several floats were run.
pub(super) fn write_float_study(
    args: &StiffnessArgs,
    summary: &[fem::job::float_study::FloatRow],
    method: &str,
) -> Result<()> {
    if summary.len() > 1 {
        let dir = args
            .out
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        crate::float_study::write_summary(dir, method, summary)?;
        println!("float study: {}", dir.join("float_summary.csv").display());
    }
    Ok(())
}
