//! The sliced analytic face-gear model ([`fem::reference::analytic::face_gear`]): the load
//! centre follows the float, and the mean stiffness converges with the slices.

use geometry::FaceGearDrive;

use fem::reference::analytic::face_gear::*;

fn seed_drive(float_m: f64) -> FaceGearDrive {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/seed-helicopter.toml"
    );
    let design = geometry::Design::from_file(std::path::Path::new(path)).expect("example");
    let geometry::Design::FaceGear(mut d) = design else {
        panic!("the seed example is a face gear");
    };
    d.misalignment.float_offset_m = float_m;
    d
}

/// The seed example: the contact centre moves with the float the way the geometry's closed
/// form says (u = L·(1 + δ/(r_ps − r_p1)) for the aligned TCA), the stiffness is finite and
/// positive, and more torque spreads the contact (secant stiffness rises with load).
#[test]
fn seed_example_float_moves_the_load_centre() {
    let opts = FaceGearOptions {
        positions: 8,
        slices: 24,
        ..FaceGearOptions::default()
    };
    let std0 = face_gear_mesh_stiffness(&seed_drive(0.0), &opts).expect("standard");
    let fl = face_gear_mesh_stiffness(&seed_drive(1.0e-4), &opts).expect("floated");
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let d = seed_drive(0.0);
    let expected_shift = d.face_pitch_radius_m() * 1.0e-4 / d.shaper_pinion_axis_distance_m();
    let moved = mean(&fl.load_centre_radius_m) - mean(&std0.load_centre_radius_m);
    eprintln!(
        "seed: standard mean {:.4e} N/m, floated {:.4e} N/m, load centre {:.5} -> {:.5} m (TCA shift {:.5} m)",
        std0.mean_n_per_m,
        fl.mean_n_per_m,
        mean(&std0.load_centre_radius_m),
        mean(&fl.load_centre_radius_m),
        expected_shift
    );
    // The load centre follows the unloaded contact within one slice width (0.032/24 m)
    // plus the load spreading asymmetry.
    assert!(
        (moved - expected_shift).abs() < 2.0 * std0.slice_width_m,
        "moved {moved}, expected {expected_shift}"
    );
    for k in std0.k_mesh_n_per_m.iter().chain(&fl.k_mesh_n_per_m) {
        assert!(k.is_finite() && *k > 1e7 && *k < 1e10, "k = {k}");
    }
    let heavy = face_gear_mesh_stiffness(
        &seed_drive(0.0),
        &FaceGearOptions {
            pinion_torque_n_m: 1600.0,
            ..opts
        },
    )
    .expect("heavy");
    assert!(
        heavy.mean_n_per_m > std0.mean_n_per_m,
        "secant stiffness grows with the load"
    );
}

mod convergence {
    use fem::reference::analytic::face_gear::*;

    /// Slicing converges: the mean stiffness of the seed example (8 positions) changes by less
    /// than 2 % from 32 to 64 slices (measured numbers printed; the slice width sets how well
    /// the load band's edges are resolved, an O(w) error of the band length). Measured with the
    /// extended contact: 6.81291e8, 6.81473e8, 6.81323e8 N/m at 16, 32, 64 slices.
    #[test]
    fn mean_stiffness_converges_with_the_slices() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../examples/seed-helicopter.toml"
        );
        let geometry::Design::FaceGear(d) =
            geometry::Design::from_file(std::path::Path::new(path)).expect("example")
        else {
            panic!("the seed example is a face gear");
        };
        let mean = |slices: usize| {
            face_gear_mesh_stiffness(
                &d,
                &FaceGearOptions {
                    slices,
                    positions: 8,
                    ..FaceGearOptions::default()
                },
            )
            .expect("stiffness")
            .mean_n_per_m
        };
        let (m16, m32, m64) = (mean(16), mean(32), mean(64));
        eprintln!("face-gear slices: 16 → {m16:.5e}, 32 → {m32:.5e}, 64 → {m64:.5e} N/m");
        assert!(
            ((m32 - m64) / m64).abs() < 0.02,
            "32 vs 64 slices: {m32:e} vs {m64:e}"
        );
        assert!(((m16 - m64) / m64).abs() >= ((m32 - m64) / m64).abs() - 1e-3);
    }
}
