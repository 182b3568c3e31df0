//! The face-gear mesh cycle on FE compliances ([`fem::cycle::face_gear`]), standard and
//! floated.

use fem::cycle::CycleSettings;
use geometry::FaceGearDrive;

use fem::cycle::face_gear::*;
use fem::fe_bodies::face_gear_fe_compliance;
use geometry::Design;

fn drive(float_m: f64) -> FaceGearDrive {
    let text = include_str!("../../examples/seed-helicopter.toml");
    match Design::from_toml_str(text, "seed-helicopter.toml") {
        Ok(Design::FaceGear(mut d)) => {
            d.misalignment.float_offset_m = float_m;
            d
        }
        other => panic!("seed-helicopter.toml is not a face-gear drive: {other:?}"),
    }
}

/// The seed drive with the FE compliance of both bodies (computed once, reused for both
/// floats and both torques): every position in equilibrium and complementary to 1e-8; at
/// zero float no unloaded TE. Near zero load (10 N·m) the load centre sits at the TCA
/// contact radius within one axial strip, at zero float and at 0.1 mm (the contact moves the
/// way the TCA says). At 400 N·m the loaded band is wider than the TCA point (the gap opens
/// more slowly outward than inward: measured g_min = 3.9 µm at 6 mm inward, 2.9 µm at 6 mm
/// outward, and the annulus ends 10 mm inward of L), so the load centre sits outward of the
/// TCA point; the 0.1 mm float still moves it outward by most of the TCA's shift.
#[test]
fn fe_face_gear_cycle_standard_and_floated() {
    // The contact cycle is the subject, on the held-base sector its figures were measured on
    // (the whole face gear is tested in fem/tests/face_gear_whole_body.rs).
    let mesh = fem::mesh::settings::MeshSettings {
        face_gear_model: fem::mesh::settings::BodyModel::Sector,
        ..fem::mesh::settings::MeshSettings::default()
    };
    let t0 = std::time::Instant::now();
    let (pc, fc, stats) = match face_gear_fe_compliance(&drive(0.0), &mesh, 1) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    eprintln!(
        "compliance in {:.1} s: patches {:?}, pinion {} dofs, face {} dofs",
        t0.elapsed().as_secs_f64(),
        stats.patches,
        stats.pinion.n_free_dofs,
        stats.gear.n_free_dofs
    );
    let mut centres = Vec::new();
    for torque in [400.0, 10.0] {
        let settings = CycleSettings {
            positions: 4,
            pinion_torque_n_m: torque,
            ..CycleSettings::face_gear_defaults()
        };
        for float in [0.0, 1e-4] {
            let d = drive(float);
            let res = match face_gear_mesh_cycle(&d, &pc, &fc, &settings, &|| {}) {
                Ok(r) => r,
                Err(e) => panic!("{e}"),
            };
            let mut lc = 0.0;
            let mut tca = 0.0;
            for r in &res {
                let b = &r.base;
                eprintln!(
                    "T {torque} float {float:e}: phase {:.3} k {:.4e} TE0 {:.2e} pairs {} n {} pmax {:.0} MPa R_load {:.5} R_tca {:.5} forces {:?} res {:.1e}",
                    b.mesh_phase, b.k_mesh_n_per_m, b.unloaded_te_m, b.pairs_in_contact,
                    b.candidates, b.max_pressure_pa * 1e-6, r.load_centre_radius_m,
                    r.tca_radius_m, b.tooth_force_n, b.residuals.max()
                );
                // The 1e-8 on equilibrium and complementarity.
                assert!(b.residuals.max() < 1e-8, "{:?}", b.residuals);
                lc += r.load_centre_radius_m / res.len() as f64;
                tca += r.tca_radius_m / res.len() as f64;
                if float == 0.0 {
                    // The aligned drive is conjugate at the TCA point: the first contact
                    // is at θ₀ = 0 up to Newton's tolerance of gap_m (1e-12 m).
                    assert!(b.unloaded_te_m.abs() < 1e-9, "TE0 {}", b.unloaded_te_m);
                }
                if torque < 100.0 {
                    // Near zero load the band shrinks onto the unloaded contact: the load
                    // centre within one axial strip (the grid spacing along the face).
                    assert!(
                        (r.load_centre_radius_m - r.tca_radius_m).abs() < r.strip_spacing_m,
                        "load centre {} vs TCA {}",
                        r.load_centre_radius_m,
                        r.tca_radius_m
                    );
                }
            }
            centres.push((lc, tca));
        }
    }
    let ((lc0, tca0), (lc1, tca1)) = (centres[0], centres[1]);
    eprintln!("400 N·m: load centre {lc0:.5} -> {lc1:.5} m, TCA {tca0:.5} -> {tca1:.5} m");
    eprintln!(
        "10 N·m: load centre {:.5} -> {:.5} m",
        centres[2].0, centres[3].0
    );
    // The seed's TCA: L = 0.200 m aligned, 0.2053 m at 0.1 mm float (the example's comment,
    // L·(1 + float/(r_ps − r_p1))); 0.2 % = 0.4 mm, the TCA's variation over the cycle.
    approx::assert_relative_eq!(tca0, 0.200, max_relative = 2e-3);
    approx::assert_relative_eq!(tca1, 0.2053, max_relative = 2e-3);
    // The float moves the loaded centre outward by at least half the TCA's shift.
    assert!(lc1 - lc0 > 0.5 * (tca1 - tca0), "{lc0} -> {lc1}");
    // Edge contact (issue item 7): over the 32 positions at 400 N·m the leaving pair ends
    // on the face gear's top edge, so some loaded points are edge points (at the top-land
    // height, 1e-9 m), all of them at positions where another pair bears as well (two or,
    // since the entering pair is a candidate before its theoretical start, three pairs;
    // this asserted exactly two while the candidate window left the entering pair out), and
    // they carry a few per cent of the load there, not all of it.
    let settings = CycleSettings {
        pinion_torque_n_m: 400.0,
        ..CycleSettings::face_gear_defaults()
    };
    let d = drive(0.0);
    let res = match face_gear_mesh_cycle(&d, &pc, &fc, &settings, &|| {}) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let z_top = d.top_land_z_m();
    let mut edge_positions = 0;
    for r in &res {
        let b = &r.base;
        let total: f64 = b.points.iter().map(|p| p.force_n).sum();
        let on_edge: f64 = b
            .points
            .iter()
            .filter(|p| (p.point_m.z - z_top).abs() < 1e-9)
            .map(|p| p.force_n)
            .sum();
        if on_edge > 0.0 {
            edge_positions += 1;
            assert!(
                b.pairs_in_contact >= 2,
                "edge load at phase {}",
                b.mesh_phase
            );
            assert!(on_edge < 0.5 * total, "edge {on_edge} N of {total} N");
        }
    }
    eprintln!("edge contact at {edge_positions} of 32 positions");
    assert!(
        edge_positions >= 2,
        "edge contact at {edge_positions} positions"
    );
}
