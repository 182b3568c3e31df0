//! The pictures of `facegear geometry`: the face-gear contact path on its flank, the unloaded
//! transmission error of both flanks (nominal and modified), and the transverse sections of a
//! face-gear drive and a spur pair (PNG + SVG through [`crate::plot::Figure`]).

use std::f64::consts::PI;
use std::path::Path;

use anyhow::Result;
use geometry::{ContactPoint, FaceGearDrive, Flank, SpurPair, TcaResult, UnloadedTe};
use nalgebra::{Point3, Vector3};

use crate::plot::{Figure, Mark, Series};

/// One polyline per tooth, all in one colour, the first one labelled.
fn teeth_series(mut fig: Figure, label: &str, color: usize, teeth: Vec<Vec<(f64, f64)>>) -> Figure {
    for (i, points) in teeth.into_iter().enumerate() {
        fig = fig.series(Series {
            label: (i == 0).then(|| label.to_string()),
            points,
            mark: Mark::Line,
            color,
        });
    }
    fig
}

/// The drive flank of a face-gear tooth seen along its normal: radius across, height up; its
/// boundaries and the contact paths.
pub(super) fn plot_contact_path(
    d: &FaceGearDrive,
    drive: &TcaResult,
    standard: &TcaResult,
    stem: &Path,
) -> Result<()> {
    let (r1, r2) = (d.face_gear.inner_radius_m, d.face_gear.outer_radius_m);
    let n = 41;
    let mut top = Vec::new();
    let mut bottom = Vec::new();
    for i in 0..n {
        let r = r1 + (r2 - r1) * i as f64 / (n - 1) as f64;
        top.push((1e3 * r, 1e3 * d.top_land_z_m()));
        if let Ok(p) =
            d.flank_point_at_radius(Flank::Drive.face_gear_side(), r, d.shaper.tip_roll_rad())
        {
            bottom.push((1e3 * r, 1e3 * p.point_m.z));
        }
    }
    let zr = 1e3 * d.root_z_m();
    let zt = 1e3 * d.top_land_z_m();
    let path = |r: &TcaResult| -> Vec<(f64, f64)> {
        r.path
            .iter()
            .map(|c| (1e3 * c.face_radius_m, 1e3 * c.point_face_m[2]))
            .collect()
    };
    let f = 1e3 * d.misalignment.float_offset_m;
    Figure::new(
        &format!(
            "Face-gear tooth (drive flank): contact path, float {f:.3} mm, beside the standard one"
        ),
        "face-gear radius (mm)",
        "height z₂ (mm)",
    )
    .line("top land", top)
    .line("flank/fillet edge (shaper tip)", bottom)
    .line("inner radius", vec![(1e3 * r1, zr), (1e3 * r1, zt)])
    .line("outer radius", vec![(1e3 * r2, zr), (1e3 * r2, zt)])
    .line("contact path, standard (no misalignment)", path(standard))
    .line("contact path, this design's misalignment", path(drive))
    .x_range(1e3 * (r1 - 0.05 * (r2 - r1)), 1e3 * (r2 + 0.05 * (r2 - r1)))
    .y_range(zr - 0.3, zt + 0.5)
    .save(stem)?;
    Ok(())
}

pub(super) fn te_points(r: &TcaResult) -> Vec<(f64, f64)> {
    r.points
        .iter()
        .map(|c| {
            (
                c.phi1_rad.to_degrees(),
                1e6 * (c.transmission_error_rad - r.unloaded_te_mean_offset_rad),
            )
        })
        .collect()
}

pub(super) fn plot_te(
    d: &FaceGearDrive,
    [drive, coast, standard]: [&TcaResult; 3],
    [drive_mod, coast_mod]: [&UnloadedTe; 2],
    cycles: usize,
    stem: &Path,
) -> Result<()> {
    // The modified flanks' Δφ2, about the nominal mean of their side (the relief's dip shows).
    let modified = |m: &UnloadedTe, nominal: &TcaResult| -> Vec<(f64, f64)> {
        m.points
            .iter()
            .map(|c| {
                (
                    c.phi1_rad.to_degrees(),
                    1e6 * (c.transmission_error_rad - nominal.unloaded_te_mean_offset_rad),
                )
            })
            .collect()
    };
    let span = [drive, coast, standard]
        .iter()
        .map(|r| 1e6 * r.unloaded_te_amplitude_rad)
        .chain(
            [(drive_mod, drive), (coast_mod, coast)]
                .iter()
                .flat_map(|(m, n)| modified(m, n))
                .map(|(_, y)| y.abs()),
        )
        .fold(0.0, f64::max);
    // A flat error is shown on a ±1 µrad scale, not blown up to its rounding noise.
    let y = (1.2 * span).max(1.0);
    let x_max = drive
        .points
        .last()
        .map(|c| c.phi1_rad.to_degrees())
        .unwrap_or(1.0);
    let mut fig = Figure::new(
        &format!(
            "Transmission error Δφ₂ − mean over {cycles} cycles (N1 = {}, N2 = {})",
            d.pinion.teeth, d.face_gear.teeth
        ),
        "pinion angle φ₁ (deg)",
        "Δφ₂ − mean (µrad)",
    )
    .line("drive flank", te_points(drive))
    .line("coast flank", te_points(coast))
    .line("standard, drive flank", te_points(standard));
    if d.is_modified() {
        fig = fig
            .line(
                &format!(
                    "drive flank, modified: unloaded TE {:.3} µm p-p along the line of action",
                    1e6 * drive_mod.peak_to_peak_m
                ),
                modified(drive_mod, drive),
            )
            .line(
                &format!(
                    "coast flank, modified: {:.3} µm p-p",
                    1e6 * coast_mod.peak_to_peak_m
                ),
                modified(coast_mod, coast),
            );
    }
    fig.x_range(0.0, x_max.max(1e-6))
        .y_range(-y, y)
        .save(stem)?;
    Ok(())
}

/// The transverse section at the contact's x_f: pinion teeth (plane x_f = u_s) and face-gear
/// teeth (the cylindrical section at R = u_s, unrolled: arc length across, z up).
pub(super) fn plot_section(d: &FaceGearDrive, drive: &TcaResult, stem: &Path) -> Result<()> {
    let c: &ContactPoint = &drive.points[0];
    let u = c.face_u_s_m;
    let phi1 = c.phi1_rad;
    let phi2 = c.phi2_rad;
    let prof = d.pinion.tooth_profile(12)?;
    let n1 = f64::from(d.pinion.teeth);
    let n2 = f64::from(d.face_gear.teeth);
    let mut fig = Figure::new(
        &format!(
            "Transverse section at x_f = {:.2} mm (face gear: cylinder R = x_f, unrolled)",
            1e3 * u
        ),
        "y_f (mm)",
        "z_f (mm)",
    );
    let mut pinion_pts = Vec::new();
    for j in -3..=3 {
        let pose = d.pinion_pose(phi1 - 2.0 * PI * f64::from(j) / n1);
        let z1 = u - d.mid_face_m() - d.misalignment.pinion_axial_shift_m;
        pinion_pts.push(
            prof.iter()
                .map(|q| {
                    let p = pose * Point3::new(q.point_m.x, q.point_m.y, z1);
                    (1e3 * p.y, 1e3 * p.z)
                })
                .collect::<Vec<_>>(),
        );
    }
    let sec = d.face_section(
        u.clamp(d.face_gear.inner_radius_m, d.face_gear.outer_radius_m),
        12,
    )?;
    let mut face_pts = Vec::new();
    for k in -4..=4 {
        let a = phi2 + 2.0 * PI * f64::from(k) / n2;
        face_pts.push(
            sec.iter()
                .map(|p| {
                    let v: Vector3<f64> = p.point_m;
                    let ang = v.y.atan2(v.x) + a;
                    (1e3 * v.xy().norm() * ang, 1e3 * v.z)
                })
                .collect::<Vec<_>>(),
        );
    }
    fig = teeth_series(fig, "pinion", 0, pinion_pts);
    fig = teeth_series(fig, "face gear", 1, face_pts);
    fig = fig.series(Series {
        label: Some("contact".to_string()),
        points: vec![(1e3 * c.point_f_m[1], 1e3 * c.point_f_m[2])],
        mark: Mark::Dots(5),
        color: 3,
    });
    // From below the face gear's root to a few modules above its top land (the pinion's
    // meshing teeth); x over ±3.5 pitches.
    let m = d.pinion.module_m;
    let half = 1e3 * 3.5 * PI * m;
    fig.x_range(-half, half)
        .y_range(
            1e3 * (d.root_z_m() - 1.5 * m),
            1e3 * (d.top_land_z_m() + 3.0 * m),
        )
        .size(1000, 520)
        .save(stem)?;
    Ok(())
}

/// The transverse section of the spur pair at φ₁ = 0: a few teeth of each gear.
pub(super) fn plot_spur_section(p: &SpurPair, stem: &Path) -> Result<()> {
    let mut pin = Vec::new();
    let mut gear = Vec::new();
    let pp = p.pinion.tooth_profile(12)?;
    let gp = p.gear.tooth_profile(12)?;
    let (n1, n2) = (f64::from(p.pinion.teeth), f64::from(p.gear.teeth));
    for j in -3..=3 {
        let pose = p.pinion_pose(2.0 * PI * f64::from(j) / n1);
        pin.push(
            pp.iter()
                .map(|q| {
                    let v = pose * Point3::new(q.point_m.x, q.point_m.y, 0.0);
                    (1e3 * v.x, 1e3 * v.y)
                })
                .collect::<Vec<_>>(),
        );
        let pose = p.gear_pose(-2.0 * PI * f64::from(j) / n2)?;
        gear.push(
            gp.iter()
                .map(|q| {
                    let v = pose * Point3::new(q.point_m.x, q.point_m.y, 0.0);
                    (1e3 * v.x, 1e3 * v.y)
                })
                .collect::<Vec<_>>(),
        );
    }
    let rp = p.pinion.pitch_radius_m();
    let w = 1e3 * 3.0 * PI * p.pinion.module_m;
    let fig = Figure::new(
        "Transverse section of the spur pair at φ1 = 0",
        "x (mm)",
        "y (mm)",
    );
    let fig = teeth_series(fig, "pinion", 0, pin);
    teeth_series(fig, "gear", 1, gear)
        .x_range(-w, w)
        .y_range(
            1e3 * (rp - 3.0 * p.pinion.module_m),
            1e3 * (rp + 3.0 * p.pinion.module_m),
        )
        .size(900, 600)
        .save(stem)?;
    Ok(())
}

pub(super) fn plot_spur_te(p: &SpurPair, te: &UnloadedTe, stem: &Path) -> Result<()> {
    let pts: Vec<(f64, f64)> = te
        .points
        .iter()
        .map(|c| (c.phi1_rad.to_degrees(), 1e6 * c.unloaded_te_m))
        .collect();
    let y = (1.2 * 1e6 * te.max_m).max(1.0);
    let x_max = pts.last().map_or(1.0, |q| q.0).max(1e-6);
    Figure::new(
        &format!(
            "Unloaded TE of the modified flanks along the line of action (N1 = {}, N2 = {})",
            p.pinion.teeth, p.gear.teeth
        ),
        "pinion angle φ₁ (deg)",
        "unloaded TE (µm)",
    )
    .line(
        &format!("drive flank: {:.3} µm p-p", 1e6 * te.peak_to_peak_m),
        pts,
    )
    .x_range(0.0, x_max)
    .y_range(-0.1 * y, y)
    .save(stem)?;
    Ok(())
}
