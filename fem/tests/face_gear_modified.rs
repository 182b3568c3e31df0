//! The face-gear FE cycle with modified flanks: the bundled relieved seed design
//! (`examples/seed-helicopter-relieved.toml`: a 10 µm linear tip relief from d = 62.8 mm and a
//! 5 µm lead crown on the pinion) at zero float, FE compliance of both bodies (default mesh,
//! computed once). The FE's unloaded TE (r_b1·θ₀, the first contact of its candidate lattice)
//! against the geometry's least separation of the same modified flanks with the face gear held
//! at the same angle (`FaceGearDrive::unloaded_contact_at`, golden-section over the whole
//! flank), and the unmodified design's zero unloaded TE. Eight positions keep it to seconds.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::cycle::face_gear::face_gear_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::fe_bodies::{face_gear_fe_compliance, FACE_GEAR_LOADED_SIDE};
use fem::mesh::settings::MeshSettings;
use geometry::{Design, FaceGearDrive};
use std::f64::consts::PI;

fn drive(file: &str) -> FaceGearDrive {
    let text =
        std::fs::read_to_string(format!("{}/../examples/{file}", env!("CARGO_MANIFEST_DIR")))
            .unwrap()
            .replacen("float_offset_m = 1.0e-4", "float_offset_m = 0.0", 1);
    match Design::from_toml_str(&text, file).unwrap() {
        Design::FaceGear(d) => d,
        Design::Spur(_) => panic!("a face-gear file"),
    }
}

/// At 40 N·m (a light load keeps the profile lattice fine: its step is 6 Hertz half-widths over
/// 10 intervals, ∝ √T), at 8 positions: 0 ≤ TE_FE − TE_geometry ≤ bound, where the bound is what
/// the lattice can miss of the least separation: along the face, half a strip spacing Δz = 1 mm
/// on a gap of lead curvature K + H (the crown's K = 8·C_β/b² = 0.031 m⁻¹ and the face gear's own
/// lead mismatch, H ≤ 1 m⁻¹; `fem::cycle::face_gear` measures g = 3.9 µm at 6 mm, H ≈ 0.22
/// m⁻¹), ½·(K + H)·(Δz/2)²; along the profile, the relief's slope over half a profile step,
/// (C_a/L_relief)·Δs/2; and 1 nm for the Newton and golden-section tolerances. The unmodified
/// design's FE unloaded TE stays ≤ 1e-12 m (its perfect flanks touch at the TCA point).
#[test]
fn the_fe_unloaded_te_of_the_relieved_seed_is_the_geometrys_least_separation() {
    let nominal = drive("seed-helicopter.toml");
    let relieved = drive("seed-helicopter-relieved.toml");
    // On the held-base sector, as measured (the modification, not the body, is the subject).
    let sector = MeshSettings {
        face_gear_model: fem::mesh::settings::BodyModel::Sector,
        ..MeshSettings::default()
    };
    let (pc, fc, _) = face_gear_fe_compliance(&nominal, &sector, 1).unwrap();
    let settings = CycleSettings {
        positions: 8,
        pinion_torque_n_m: 40.0,
        ..CycleSettings::face_gear_defaults()
    };
    let fe = face_gear_mesh_cycle(&relieved, &pc, &fc, &settings, &|| {}).unwrap();
    let plain = face_gear_mesh_cycle(&nominal, &pc, &fc, &settings, &|| {}).unwrap();
    for r in &plain {
        assert!(
            r.base.unloaded_te_m.abs() <= 1e-12,
            "nominal TE0 {}",
            r.base.unloaded_te_m
        );
    }
    let p = &relieved.pinion;
    let m = relieved.pinion_modification;
    let tip = m.tip_relief.unwrap();
    let rb1 = p.base_radius_m();
    let b = p.face_width_m;
    let dz = b / settings.axial_points as f64;
    let k_crown = 8.0 * m.crowning_m / (b * b);
    // The profile step (fem::face_gear_position): Hertz half-width of the whole load on a quarter
    // of the face width, pinion ρ = r_p sin α on a flat flank.
    let e_star = relieved.material.youngs_modulus_pa
        / (2.0 * (1.0 - relieved.material.poisson_ratio.powi(2)));
    let force = settings.pinion_torque_n_m / rb1;
    let rho = p.pitch_radius_m() * p.pressure_angle_rad.sin();
    let hertz_b = (4.0 * force / (0.25 * b) * rho / (PI * e_star)).sqrt();
    let ds = 2.0 * settings.window_half_widths * hertz_b / (settings.profile_points - 1) as f64;
    let (ts, ta) = (tip.start_roll_rad, tip.end_roll_rad);
    let relief_length = 0.5 * rb1 * (ta * ta - ts * ts);
    let bound =
        0.5 * (k_crown + 1.0) * (0.5 * dz).powi(2) + tip.amount_m / relief_length * 0.5 * ds + 1e-9;
    let mut te = Vec::new();
    for r in &fe {
        let g = relieved
            .unloaded_contact_at(
                FACE_GEAR_LOADED_SIDE,
                r.base.pinion_angle_rad,
                r.face_gear_angle_rad,
            )
            .unwrap()
            .unwrap();
        let d = r.base.unloaded_te_m - g.unloaded_te_m;
        eprintln!(
            "phase {:.3}: FE {:.4e} m, geometry {:.4e} m (pair {}, t {:.4}, z {:.2e}), difference {d:.2e} m (bound {bound:.2e})",
            r.base.mesh_phase, r.base.unloaded_te_m, g.unloaded_te_m, g.pair, g.pinion_roll_rad, g.pinion_axial_m
        );
        assert!(
            d >= -1e-9 && d <= bound,
            "FE {} vs geometry {}",
            r.base.unloaded_te_m,
            g.unloaded_te_m
        );
        assert!(r.base.residuals.max() < 1e-8, "{:?}", r.base.residuals);
        te.push(g.unloaded_te_m);
    }
    // The relief is seen where the relieved tip would bear alone: a non-zero unloaded TE.
    let max = te.iter().copied().fold(0.0, f64::max);
    assert!(max > 1e-7, "largest unloaded TE {max}");
}
