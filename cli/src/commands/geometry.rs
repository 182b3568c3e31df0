//! `facegear geometry`: the tooth surfaces, design limits and unloaded contact of a design, as
//! files (report.json, STL, VTK, CSV) and pictures (PNG + SVG).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use geometry::export::{write_stl_binary, write_surface_csv, write_vtk_structured_grid};
use geometry::{
    ContactPathSummary, Design, DesignLimits, FaceGearDrive, Flank, FlankModification,
    Misalignment, SpurPair, TcaResult, ToothSide, ToothSurface, UnloadedTe,
};
use serde::Serialize;

use super::geometry_plots::{
    plot_contact_path, plot_section, plot_spur_section, plot_spur_te, plot_te,
};

/// Options of `facegear geometry`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root):\n  facegear geometry --config examples/seed-helicopter.toml --out out/geometry"
)]
pub struct GeometryArgs {
    /// The design file (TOML).
    #[arg(long)]
    pub config: PathBuf,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Sections of each tooth surface across the face width.
    #[arg(allow_hyphen_values = true, long, default_value_t = 21)]
    pub rows: usize,
    /// Points per profile segment (root, fillet, flank, top land) of each section.
    #[arg(allow_hyphen_values = true, long, default_value_t = 16)]
    pub points_per_segment: usize,
    /// TCA positions per mesh cycle (one angular pitch of the pinion; default: the config's
    /// `[fem] positions`, 20 when absent, as in every command).
    #[arg(allow_hyphen_values = true, long)]
    pub positions: Option<usize>,
    /// Mesh cycles of the TCA.
    #[arg(allow_hyphen_values = true, long, default_value_t = 2)]
    pub cycles: usize,
}

/// The TCA of one flank side, as reported: `unloaded_te_amplitude_rad` = max |Δφ₂ − mean Δφ₂|
/// (the excitation), `unloaded_te_mean_offset_rad` = mean Δφ₂ (a constant rotation of the face
/// gear, no excitation).
#[derive(Debug, Serialize)]
struct FlankReport {
    side: ToothSide,
    contact_ratio: f64,
    unloaded_te_amplitude_rad: f64,
    unloaded_te_mean_offset_rad: f64,
    contact_path: ContactPathSummary,
}

impl FlankReport {
    fn from(r: &TcaResult) -> Self {
        Self {
            side: r.side,
            contact_ratio: r.contact_ratio,
            unloaded_te_amplitude_rad: r.unloaded_te_amplitude_rad,
            unloaded_te_mean_offset_rad: r.unloaded_te_mean_offset_rad,
            contact_path: r.path_summary,
        }
    }
}

/// The unloaded TE of the modified flanks on one side, as reported.
#[derive(Debug, Serialize)]
struct UnloadedTeReport {
    side: ToothSide,
    unloaded_te_along_line_of_action_peak_to_peak_m: f64,
    unloaded_te_along_line_of_action_max_m: f64,
    unloaded_te_along_line_of_action_min_m: f64,
    unloaded_te_along_line_of_action_mean_m: f64,
    unloaded_transmission_error_peak_to_peak_rad: f64,
}

impl UnloadedTeReport {
    fn from(r: &UnloadedTe) -> Self {
        Self {
            side: r.side,
            unloaded_te_along_line_of_action_peak_to_peak_m: r.peak_to_peak_m,
            unloaded_te_along_line_of_action_max_m: r.max_m,
            unloaded_te_along_line_of_action_min_m: r.min_m,
            unloaded_te_along_line_of_action_mean_m: r.mean_m,
            unloaded_transmission_error_peak_to_peak_rad: r.peak_to_peak_rad,
        }
    }
}

/// The modifications and the unloaded TE they cause, as reported.
#[derive(Debug, Serialize)]
struct ModifiedFlanksReport {
    note: &'static str,
    pinion_modification: FlankModification,
    #[serde(skip_serializing_if = "Option::is_none")]
    shaper_modification: Option<FlankModification>,
    drive: UnloadedTeReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    coast: Option<UnloadedTeReport>,
}

const MODIFIED_NOTE: &str = "unloaded TE of the modified flanks: the smallest separation of the modified flanks with the driven member where the nominal flanks touch (point of least separation), metres along the line of action (positive: the driven member lags) and as the angle error in rad; zero for nominal flanks; modifications remove material along the flank normal, amounts in metres, rolls in rad";

/// report.json of a face-gear drive.
#[derive(Debug, Serialize)]
struct FaceGearReport {
    kind: &'static str,
    config: String,
    frame: &'static str,
    units: &'static str,
    drive_flank_note: &'static str,
    inner_radius_limit_m: f64,
    outer_radius_limit_m: f64,
    limits: DesignLimits,
    inner_radius_m: f64,
    outer_radius_m: f64,
    face_pitch_radius_m: f64,
    contact_ratio: f64,
    unloaded_te_amplitude_rad: f64,
    contact_path: ContactPathSummary,
    misalignment: Misalignment,
    drive: FlankReport,
    coast: FlankReport,
    standard_drive: FlankReport,
    unloaded_te_modified_flanks: ModifiedFlanksReport,
    pinion_pitch_radius_m: f64,
    shaper_pitch_radius_m: f64,
    top_land_z_m: f64,
    root_z_m: f64,
    files: Vec<String>,
}

/// report.json of a spur pair.
#[derive(Debug, Serialize)]
struct SpurReport {
    kind: &'static str,
    config: String,
    frame: &'static str,
    units: &'static str,
    centre_distance_m: f64,
    working_pressure_angle_rad: f64,
    contact_ratio: f64,
    transmission_error_note: &'static str,
    unloaded_te_modified_flanks: ModifiedFlanksReport,
    pinion: SpurGearReport,
    gear: SpurGearReport,
    files: Vec<String>,
}

#[derive(Debug, Serialize)]
struct SpurGearReport {
    teeth: u32,
    pitch_radius_m: f64,
    base_radius_m: f64,
    tip_radius_m: f64,
    root_radius_m: f64,
    form_radius_m: f64,
    base_pitch_m: f64,
}

/// Runs `facegear geometry`.
///
/// # Errors
/// The design is invalid (the error names the file, the key and the limit), or a file cannot
/// be written.
pub fn run(args: GeometryArgs) -> Result<()> {
    let cfg = crate::config::ConfigFile::read(&args.config)?;
    run_with(&cfg, args)
}

/// As [`run`], on a config already read (`args.config` only names it).
///
/// # Errors
/// As [`run`].
pub fn run_with(cfg: &crate::config::ConfigFile, args: GeometryArgs) -> Result<()> {
    let positions = args.positions.unwrap_or(cfg.fem.positions);
    if positions < 2 {
        anyhow::bail!("--positions {positions}: at least 2 TCA positions per mesh cycle (e.g. 32)");
    }
    let design = cfg.design().clone();
    if let Design::FaceGear(d) = &design {
        // Before any file is written: a float off the face fails the TCA below.
        crate::design_check::check_float(
            d,
            d.misalignment.float_offset_m,
            &format!(
                "{}: [misalignment] float_offset_m = {:e} m",
                args.config.display(),
                d.misalignment.float_offset_m
            ),
        )?;
    }
    // The folder is this run's until it returns (a second run into it is refused).
    let _lock = crate::out_dir::OutDirLock::acquire(&args.out)?;
    match design {
        Design::FaceGear(d) => run_face_gear(&args, positions, &d),
        Design::Spur(p) => run_spur(&args, positions, &p),
    }
}

fn write_surface(
    dir: &Path,
    stem: &str,
    s: &ToothSurface,
    solid: &[geometry::export::Triangle],
    files: &mut Vec<String>,
) -> Result<()> {
    let stl = dir.join(format!("{stem}.stl"));
    write_stl_binary(&stl, &s.name, &s.frame, solid)
        .with_context(|| format!("writing {}", stl.display()))?;
    let vtk = dir.join(format!("{stem}.vtk"));
    write_vtk_structured_grid(&vtk, s).with_context(|| format!("writing {}", vtk.display()))?;
    let csv = dir.join(format!("{stem}.csv"));
    write_surface_csv(&csv, s).with_context(|| format!("writing {}", csv.display()))?;
    files.extend([
        format!("{stem}.stl"),
        format!("{stem}.vtk"),
        format!("{stem}.csv"),
    ]);
    Ok(())
}

fn run_face_gear(args: &GeometryArgs, positions: usize, d: &FaceGearDrive) -> Result<()> {
    let dir = &args.out;
    let mut files = Vec::new();
    let limits = d.limits().context("computing the design limits")?;
    // The modified surfaces (the nominal ones when the design has no [modification]).
    let face = d
        .modified_face_tooth_surface(args.rows, args.points_per_segment)
        .context("generating the face-gear tooth surface")?;
    write_surface(
        dir,
        "face_gear_tooth",
        &face,
        &d.face_tooth_solid(&face),
        &mut files,
    )?;
    let pin = d
        .modified_pinion_tooth_surface(args.rows, args.points_per_segment)
        .context("generating the pinion tooth surface")?;
    write_surface(
        dir,
        "pinion_tooth",
        &pin,
        &d.pinion.tooth_solid(&pin),
        &mut files,
    )?;

    let path_points = 41;
    let drive = d
        .tca(
            Flank::Drive.face_gear_side(),
            positions,
            args.cycles,
            path_points,
        )
        .context("TCA of the drive flank")?;
    let coast = d
        .tca(
            Flank::Coast.face_gear_side(),
            positions,
            args.cycles,
            path_points,
        )
        .context("TCA of the coast flank")?;
    let mut standard = d.clone();
    standard.misalignment = Misalignment::default();
    let std_drive = standard
        .tca(
            Flank::Drive.face_gear_side(),
            positions,
            args.cycles,
            path_points,
        )
        .context("TCA of the standard (aligned) drive")?;

    let drive_modified = d
        .unloaded_te(Flank::Drive.face_gear_side(), positions, args.cycles)
        .context("unloaded TE of the modified drive flanks")?;
    let coast_modified = d
        .unloaded_te(Flank::Coast.face_gear_side(), positions, args.cycles)
        .context("unloaded TE of the modified coast flanks")?;

    write_tca_csv(
        &dir.join("tca.csv"),
        &[(&drive, &drive_modified), (&coast, &coast_modified)],
    )?;
    files.push("tca.csv".to_string());

    plot_contact_path(d, &drive, &std_drive, &dir.join("contact_path"))?;
    plot_te(
        d,
        [&drive, &coast, &std_drive],
        [&drive_modified, &coast_modified],
        args.cycles,
        &dir.join("transmission_error"),
    )?;
    plot_section(d, &drive, &dir.join("transverse_section"))?;
    for stem in ["contact_path", "transmission_error", "transverse_section"] {
        files.push(format!("{stem}.png"));
        files.push(format!("{stem}.svg"));
    }

    let report = FaceGearReport {
        kind: "face_gear",
        config: args.config.display().to_string(),
        frame: geometry::face_gear::FACE_GEAR_FRAME,
        units: "SI: metres, radians",
        drive_flank_note: "drive = right flanks (y > 0 side of each tooth), closed by a pinion turning -phi1 about x_f: the flanks the FE loads (geometry::Flank); coast = left flanks",
        inner_radius_limit_m: limits.inner_radius_limit_m,
        outer_radius_limit_m: limits.outer_radius_limit_m,
        limits,
        inner_radius_m: d.face_gear.inner_radius_m,
        outer_radius_m: d.face_gear.outer_radius_m,
        face_pitch_radius_m: d.face_pitch_radius_m(),
        contact_ratio: drive.contact_ratio,
        unloaded_te_amplitude_rad: drive.unloaded_te_amplitude_rad.max(coast.unloaded_te_amplitude_rad),
        contact_path: drive.path_summary,
        misalignment: d.misalignment,
        drive: FlankReport::from(&drive),
        coast: FlankReport::from(&coast),
        standard_drive: FlankReport::from(&std_drive),
        unloaded_te_modified_flanks: ModifiedFlanksReport {
            note: MODIFIED_NOTE,
            pinion_modification: d.pinion_modification,
            shaper_modification: (!d.shaper_modification.is_none()).then_some(d.shaper_modification),
            drive: UnloadedTeReport::from(&drive_modified),
            coast: Some(UnloadedTeReport::from(&coast_modified)),
        },
        pinion_pitch_radius_m: d.pinion.pitch_radius_m(),
        shaper_pitch_radius_m: d.shaper.pitch_radius_m(),
        top_land_z_m: d.top_land_z_m(),
        root_z_m: d.root_z_m(),
        files: {
            files.push("report.json".to_string());
            files
        },
    };
    crate::io::write_json_atomic(&dir.join("report.json"), &report)?;
    println!(
        "face gear: undercut limit {:.3} mm, pointing limit {:.3} mm (design {:.3}..{:.3} mm); contact ratio {:.4}; max TE {:.3e} rad; contact at R {:.3}..{:.3} mm (standard {:.3} mm)",
        1e3 * limits.inner_radius_limit_m,
        1e3 * limits.outer_radius_limit_m,
        1e3 * d.face_gear.inner_radius_m,
        1e3 * d.face_gear.outer_radius_m,
        drive.contact_ratio,
        report.unloaded_te_amplitude_rad,
        1e3 * drive.path_summary.radius_min_m,
        1e3 * drive.path_summary.radius_max_m,
        1e3 * std_drive.path_summary.radius_mean_m,
    );
    println!(
        "modified flanks: unloaded TE along the line of action {:.4} um peak to peak (drive), {:.4} um (coast)",
        1e6 * drive_modified.peak_to_peak_m,
        1e6 * coast_modified.peak_to_peak_m,
    );
    println!("wrote {} files to {}", report.files.len(), dir.display());
    Ok(())
}

fn write_tca_csv(path: &Path, results: &[(&TcaResult, &UnloadedTe)]) -> Result<()> {
    let mut t = String::from(
        "# facegear unloaded TCA: the contact carrying the mesh at each pinion angle\n# frame: S_f (origin O at the axes' intersection, z_f along the face-gear axis toward the pinion, x_f along the shaper axis away from O) and S_2 (face gear, tooth 0 of the carrying pair)\n# units: metres, radians; te_rad = phi2 - (N1/N2) phi1 of the nominal flanks\n# unloaded_te_modified_m: the smallest separation of the modified flanks along the line of action (m, positive: the face gear lags), te_modified_rad the angle error with them in contact; modified_pair, modified_pinion_axial_m, modified_pinion_roll_rad, modified_face_radius_m: where that contact sits\n",
    );
    t += "side,phi1_rad,phi2_rad,te_rad,pair,x_f_m,y_f_m,z_f_m,x_2_m,y_2_m,z_2_m,face_radius_m,pinion_axial_m,pinion_roll_rad,face_u_s_m,face_theta_s_rad,unloaded_te_modified_m,te_modified_rad,modified_pair,modified_pinion_axial_m,modified_pinion_roll_rad,modified_face_radius_m\n";
    for (r, m) in results {
        for (c, u) in r.points.iter().zip(&m.points) {
            let side = if c.side == ToothSide::Left {
                "left"
            } else {
                "right"
            };
            t += &format!(
                "{side},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                c.phi1_rad,
                c.phi2_rad,
                c.transmission_error_rad,
                c.pair,
                c.point_f_m[0],
                c.point_f_m[1],
                c.point_f_m[2],
                c.point_face_m[0],
                c.point_face_m[1],
                c.point_face_m[2],
                c.face_radius_m,
                c.pinion_axial_m,
                c.pinion_roll_rad,
                c.face_u_s_m,
                c.face_theta_s_rad,
                u.unloaded_te_m,
                u.transmission_error_rad,
                u.pair,
                u.pinion_axial_m,
                u.pinion_roll_rad,
                u.mate_radius_m
            );
        }
    }
    crate::io::write_atomic(path, t.as_bytes())
}

fn run_spur(args: &GeometryArgs, positions: usize, p: &SpurPair) -> Result<()> {
    let dir = &args.out;
    let mut files = Vec::new();
    let ps = p.modified_pinion_tooth_surface(args.rows, args.points_per_segment)?;
    write_surface(
        dir,
        "pinion_tooth",
        &ps,
        &p.pinion.tooth_solid(&ps),
        &mut files,
    )?;
    let gs = p.gear.tooth_surface(args.rows, args.points_per_segment)?;
    write_surface(dir, "gear_tooth", &gs, &p.gear.tooth_solid(&gs), &mut files)?;
    let a = p.centre_distance_m()?;
    plot_spur_section(p, &dir.join("transverse_section"))?;
    files.extend([
        "transverse_section.png".to_string(),
        "transverse_section.svg".to_string(),
    ]);
    let g = |s: &geometry::SpurGearDesign| SpurGearReport {
        teeth: s.teeth,
        pitch_radius_m: s.pitch_radius_m(),
        base_radius_m: s.base_radius_m(),
        tip_radius_m: s.tip_radius_m(),
        root_radius_m: s.root_radius_m(),
        form_radius_m: s.form_radius_m(),
        base_pitch_m: s.base_pitch_m(),
    };
    let unloaded = p
        .unloaded_te(positions, args.cycles)
        .context("unloaded TE of the modified spur flanks")?;
    write_spur_te_csv(&dir.join("unloaded_te.csv"), &unloaded)?;
    plot_spur_te(p, &unloaded, &dir.join("transmission_error"))?;
    files.extend([
        "unloaded_te.csv".to_string(),
        "transmission_error.png".to_string(),
        "transmission_error.svg".to_string(),
    ]);
    files.push("report.json".to_string());
    let report = SpurReport {
        kind: "spur",
        config: args.config.display().to_string(),
        frame: "pair frame: pinion centre at the origin, gear centre at (0, a, 0), z along both axes",
        units: "SI: metres, radians",
        centre_distance_m: a,
        working_pressure_angle_rad: p.working_pressure_angle_rad()?,
        contact_ratio: p.contact_ratio()?,
        transmission_error_note: "nominal involutes at the zero-backlash centre distance are conjugate (zero TE; the geometry tests check the posed pair touches on both flanks to 1e-10 m); a [modification.pinion] gives the unloaded TE below (drive flank: the pinion's left flanks)",
        unloaded_te_modified_flanks: ModifiedFlanksReport {
            note: MODIFIED_NOTE,
            pinion_modification: p.pinion_modification,
            shaper_modification: None,
            drive: UnloadedTeReport::from(&unloaded),
            coast: None,
        },
        pinion: g(&p.pinion),
        gear: g(&p.gear),
        files,
    };
    crate::io::write_json_atomic(&dir.join("report.json"), &report)?;
    println!(
        "spur pair: centre distance {:.3} mm, contact ratio {:.4}; unloaded TE of the modified flanks {:.4} um peak to peak; wrote {} files to {}",
        1e3 * a,
        report.contact_ratio,
        1e6 * unloaded.peak_to_peak_m,
        report.files.len(),
        dir.display()
    );
    Ok(())
}

fn write_spur_te_csv(path: &Path, te: &UnloadedTe) -> Result<()> {
    let mut t = String::from(
        "# facegear unloaded TE of the spur pair's modified flanks (drive: pinion left flanks), one row per pinion angle\n# unloaded_te_m: the smallest separation along the line of action with the gear at the conjugate angle (m, positive: the gear lags); te_rad = -unloaded_te_m / r_b2; pair: the pinion tooth of that contact; pinion_axial_m, pinion_roll_rad: where it sits; gear_radius_m: its radius on the gear\n",
    );
    t += "phi1_rad,unloaded_te_m,te_rad,pair,pinion_axial_m,pinion_roll_rad,gear_radius_m\n";
    for c in &te.points {
        t += &format!(
            "{},{},{},{},{},{},{}\n",
            c.phi1_rad,
            c.unloaded_te_m,
            c.transmission_error_rad,
            c.pair,
            c.pinion_axial_m,
            c.pinion_roll_rad,
            c.mate_radius_m
        );
    }
    crate::io::write_atomic(path, t.as_bytes())
}
