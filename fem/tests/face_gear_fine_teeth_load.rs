//! The fine teeth of the seed face-gear drive against its load. The FE cycle refuses a position
//! at which a flank unit outside the compliance grids (the `[fem] fine_teeth` teeth of both
//! bodies) could touch under the loaded approach, rather than leave a bearing pair out; the
//! compliance is computed once for every float and torque of a run, so the grids cannot follow
//! the load within one. The example (`examples/seed-helicopter.toml`) therefore meshes enough
//! fine teeth for its torques up to 800 N·m (twice its rated 400 N·m), and this test holds it to
//! that on a reduced mesh: every count of its mesh halved (`refined(0.5)`, the fine-teeth count
//! kept), 8 positions (the phase 0.875 at which the full mesh refuses five fine teeth among
//! them), both floats.

use fem::cycle::face_gear::face_gear_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::fe_bodies::face_gear_fe_compliance;
use fem::mesh::settings::MeshSettings;
use geometry::{Design, FaceGearDrive};

const SEED: &str = include_str!("../../examples/seed-helicopter.toml");

fn drive(float_m: f64) -> FaceGearDrive {
    match Design::from_toml_str(SEED, "seed-helicopter.toml") {
        Ok(Design::FaceGear(mut d)) => {
            d.misalignment.float_offset_m = float_m;
            d
        }
        other => panic!("seed-helicopter.toml is not a face-gear drive: {other:?}"),
    }
}

/// The smallest margin (clearance of the nearest flank unit left out minus the loaded approach,
/// m) over the cycle at each float, or the cycle's error.
fn margins(mesh: &MeshSettings, torque_n_m: f64) -> Result<Vec<f64>, String> {
    let (pc, fc, _) = face_gear_fe_compliance(&drive(0.0), mesh, 1).map_err(|e| e.to_string())?;
    let settings = CycleSettings {
        positions: 8,
        pinion_torque_n_m: torque_n_m,
        ..CycleSettings::face_gear_defaults()
    };
    [0.0, 1e-4]
        .iter()
        .map(|&f| {
            let r = face_gear_mesh_cycle(&drive(f), &pc, &fc, &settings, &|| {})
                .map_err(|e| e.to_string())?;
            Ok(r.iter()
                .map(|p| p.base.window.min_excluded_clearance_m - p.base.window.loaded_approach_m)
                .fold(f64::INFINITY, f64::min))
        })
        .collect()
}

/// At 800 N·m the example's fine teeth hold at both floats, with every unit left out clear of
/// the loaded approach (asserted > 0; measured 42.8 µm at least). Five fine teeth (the
/// library's default) are refused by an error that names the key: on this reduced mesh at
/// 800 N·m only by a hair (loaded approach 87.19 µm against a clearance of 87.01 µm; the full
/// mesh: 89.8 against 87.0), so the refusal is asserted at 1000 N·m, where it is clear.
#[test]
fn the_example_meshes_enough_fine_teeth_for_800_n_m() {
    let example = MeshSettings::from_toml_str(SEED).expect("the example's [fem]");
    assert!(example.fine_teeth > 5, "the example sets fine_teeth");
    let reduced = MeshSettings {
        fine_teeth: example.fine_teeth,
        ..example.refined(0.5)
    };
    let held = margins(&reduced, 800.0).expect("the example's fine teeth hold at 800 N·m");
    println!(
        "fine_teeth = {}, 800 N·m: smallest margin {:.2} / {:.2} µm at 0 / 0.1 mm",
        reduced.fine_teeth,
        held[0] * 1e6,
        held[1] * 1e6
    );
    assert!(held.iter().all(|&m| m > 0.0), "{held:?}");
    let five = MeshSettings {
        fine_teeth: 5,
        ..reduced
    };
    match margins(&five, 1000.0) {
        Ok(m) => panic!("five fine teeth held at 1000 N·m: margins {m:?}"),
        Err(e) => {
            println!("fine_teeth = 5, 1000 N·m: {e}");
            assert!(e.contains("fine_teeth"), "{e}");
        }
    }
}
