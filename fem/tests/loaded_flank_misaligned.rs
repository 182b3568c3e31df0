//! The FE loads the flank the geometry calls the drive flank ([`geometry::Flank::Drive`]):
//! under an offset error ΔE and a shaft-angle error Δγ, which move the contact along the face in
//! opposite senses on the two flanks, the FE's light-load contact centre lies where the
//! geometry's TCA of the drive flank puts it, and away from where the coast flank's TCA puts it.
//!
//! The seed design at zero float with ΔE and Δγ set, the FE compliance of both bodies with the
//! default flank mesh on coarser bodies (computed once), 8 positions at 2 N·m (a light load: the
//! contact ellipse is short, so its load centre is near the TCA point; the bound below says how
//! near).

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::cycle::face_gear::face_gear_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::fe_bodies::face_gear_fe_compliance;
use fem::mesh::settings::{CoarseTeeth, MeshSettings};
use geometry::{Design, FaceGearDrive, Flank};
use std::f64::consts::PI;

fn misaligned_seed(offset_error_m: f64, shaft_angle_error_rad: f64) -> FaceGearDrive {
    let path = format!(
        "{}/../examples/seed-helicopter.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replacen("float_offset_m = 1.0e-4", "float_offset_m = 0.0", 1)
        .replacen(
            "offset_error_m = 0.0",
            &format!("offset_error_m = {offset_error_m:e}"),
            1,
        )
        .replacen(
            "shaft_angle_error_rad = 0.0",
            &format!("shaft_angle_error_rad = {shaft_angle_error_rad:e}"),
            1,
        );
    match Design::from_toml_str(&text, &path).unwrap() {
        Design::FaceGear(d) => d,
        Design::Spur(_) => panic!("a face-gear file"),
    }
}

/// The face-gear radius of `flank`'s TCA contact for pinion tooth k at the FE position's φ₁,
/// weighted by the FE's force on each pair.
fn tca_radius(drive: &FaceGearDrive, flank: Flank, phi1: f64, forces: &[(i32, f64)]) -> f64 {
    let pitch1 = 2.0 * PI / f64::from(drive.pinion.teeth);
    let (mut sum, mut w) = (0.0, 0.0);
    for &(k, f) in forces.iter().filter(|p| p.1 > 0.0) {
        let c = drive
            .solve_contact(
                flank.face_gear_side(),
                phi1 + pitch1 * f64::from(k),
                None,
                None,
            )
            .unwrap();
        sum += f * c.face_radius_m;
        w += f;
    }
    sum / w
}

/// ΔE = 0.15 mm and Δγ = 0.2 mrad put the drive flank's contact at R ≈ 207.4 mm and the coast
/// flank's at ≈ 199.0 mm (the float-free, aligned contact is at the pitch radius, 200 mm). At 2
/// N·m the FE's loaded patch is about 4 mm long along R (21–32 loaded points on strips Δz = 1 mm
/// apart). Asserted at every position:
/// - the geometry's drive-flank TCA radius (weighted by the FE's pair forces) is the FE's own
///   TCA radius to 1e-9 m: the FE and the geometry name the same flank;
/// - the FE's load centre is within a quarter of the patch's half length of that TCA radius (a
///   patch about its point of first contact moves its centroid only through the asymmetry of
///   the gap across it; measured: at most 0.23 mm of a 0.5 mm bound);
/// - the coast flank's TCA radius lies outside the loaded patch by more than 2Δz (measured
///   ≥ 6.3 mm): loading the coast flank would fail the second check by far.
#[test]
fn the_fe_bears_where_the_tca_of_the_drive_flank_puts_the_contact() {
    let drive = misaligned_seed(1.5e-4, 2.0e-4);
    // The flanks meshed as by default (the contact grid the patch is read on), the bodies
    // under them coarser: the check is where the contact lies, not how stiff the bodies are.
    let mesh = MeshSettings {
        rim_elements: 3,
        face_coarse_teeth: CoarseTeeth::PerSide(2),
        ..MeshSettings::default()
    };
    let (pc, fc, _) = face_gear_fe_compliance(&drive, &mesh, 1).unwrap();
    let settings = CycleSettings {
        positions: 8,
        pinion_torque_n_m: 2.0,
        ..CycleSettings::face_gear_defaults()
    };
    let fe = face_gear_mesh_cycle(&drive, &pc, &fc, &settings, &|| {}).unwrap();
    for r in &fe {
        let forces = &r.base.tooth_force_n;
        let at_drive = tca_radius(&drive, Flank::Drive, r.base.pinion_angle_rad, forces);
        let at_coast = tca_radius(&drive, Flank::Coast, r.base.pinion_angle_rad, forces);
        let radii: Vec<f64> = r
            .base
            .points
            .iter()
            .filter(|p| p.force_n > 0.0)
            .map(|p| p.point_m.x.hypot(p.point_m.y))
            .collect();
        let lo = radii.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = radii.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let half_length = 0.5 * (hi - lo);
        let dz = r.strip_spacing_m;
        eprintln!(
            "phase {:.3}: FE load centre {:.3} mm (patch {:.3}..{:.3} mm, {} points), TCA drive {:.3} mm, coast {:.3} mm",
            r.base.mesh_phase,
            1e3 * r.load_centre_radius_m,
            1e3 * lo,
            1e3 * hi,
            radii.len(),
            1e3 * at_drive,
            1e3 * at_coast
        );
        assert!(radii.len() >= 5, "a patch, not a point: {}", radii.len());
        assert!(
            (at_drive - r.tca_radius_m).abs() < 1e-9,
            "geometry drive TCA {at_drive} vs the FE's own {}",
            r.tca_radius_m
        );
        assert!(
            (r.load_centre_radius_m - at_drive).abs() <= 0.25 * half_length,
            "load centre {} vs drive TCA {at_drive} (half length {half_length})",
            r.load_centre_radius_m
        );
        let outside = (lo - at_coast).max(at_coast - hi);
        assert!(
            outside > 2.0 * dz,
            "coast TCA {at_coast} vs patch {lo}..{hi}"
        );
    }
}
