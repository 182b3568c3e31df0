//! The far teeth of the whole face gear: the body meshed with every tooth (`[fem]
//! face_coarse_teeth = "all"`) is the reference, and the default count of coarse teeth either
//! side of the fine ones, the rest of the ring toothless, must give a mean k_m within the
//! issue's 0.5 % of it.

use fem::cycle::face_gear::face_gear_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::fe_bodies::face_gear_fe_compliance;
use fem::mesh::blank::FaceGearBlank;
use fem::mesh::face_gear_whole::{face_gear_whole, FaceGearWholeMesh};
use fem::mesh::settings::{CoarseTeeth, MeshSettings};
use std::collections::HashMap;

use crate::example_designs::seed_drive as drive;

fn mesh(s: &MeshSettings) -> FaceGearWholeMesh {
    face_gear_whole(&drive(), s, &FaceGearBlank::default(), 0).expect("the whole face gear meshes")
}

/// Mean k_m (N/m) of the seed drive at 400 N·m, float 0, over `positions` positions, and the
/// face gear's free dofs.
fn mean_k_mesh(s: &MeshSettings, positions: usize) -> (f64, usize) {
    let d = drive();
    let (pc, fc, stats) = face_gear_fe_compliance(&d, s, 1).expect("the bodies");
    let settings = CycleSettings {
        positions,
        pinion_torque_n_m: 400.0,
        ..CycleSettings::face_gear_defaults()
    };
    let r = face_gear_mesh_cycle(&d, &pc, &fc, &settings, &|| {}).expect("the cycle");
    let k = r.iter().map(|p| p.base.k_mesh_n_per_m).sum::<f64>() / r.len() as f64;
    assert!(k.is_finite() && k > 0.0, "{k}");
    (k, stats.gear.n_free_dofs)
}

/// Every tooth meshed: N₂ teeth, no toothless ring, and the ring closes on itself (the last
/// tooth's mid-space line on the first one's: no two nodes left within 0.1 µm of each other),
/// on the default counts.
#[test]
fn all_toothed_face_gear_closes_on_itself() {
    let s = MeshSettings {
        face_coarse_teeth: CoarseTeeth::All,
        ..MeshSettings::default()
    };
    let w = mesh(&s);
    let n = drive().face_gear.teeth as usize;
    assert_eq!(w.body.teeth.len(), n);
    let mut sorted = w.body.teeth.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), n, "every tooth once");
    assert_eq!(w.fine_teeth.len(), s.fine_teeth);
    let mut seen: HashMap<[i64; 3], usize> = HashMap::new();
    for (i, x) in w.body.mesh.nodes_m.iter().enumerate() {
        let key = [0, 1, 2].map(|k| (x[k] * 1e7).round() as i64);
        if let Some(j) = seen.insert(key, i) {
            panic!("nodes {j} and {i} coincide at {x:?}: the ring does not close");
        }
    }
    println!(
        "all-toothed face gear: {} nodes, {} elements",
        w.body.mesh.n_nodes(),
        w.body.mesh.n_elements()
    );
}

/// The default coarse-tooth count against the all-toothed body, reduced: every count of the
/// default mesh halved (`refined(0.5)`, both bodies; the coarse teeth at a quarter of the default
/// fine density), 8 positions, float 0, so that the all-toothed body factorizes in tens of
/// seconds; what the far teeth do (stiffen the ring they stand on) is there at either density.
/// Asserted: the default's mean k_m within 0.5 % of the all-toothed body's, and the toothless
/// ring without coarse teeth more than 0.5 % off (the reduced case sees the lumping). The full
/// case (README, the face-gear body): −0.31 % at the default, −1.00 % with 2 coarse teeth.
#[test]
fn default_coarse_teeth_lie_within_half_a_per_cent_of_the_all_toothed_face_gear() {
    let base = MeshSettings::default().refined(0.5);
    let at = |c: CoarseTeeth| {
        mean_k_mesh(
            &MeshSettings {
                face_coarse_teeth: c,
                ..base
            },
            8,
        )
    };
    let default = MeshSettings::default().face_coarse_teeth;
    let (all, def, none) = (
        at(CoarseTeeth::All),
        at(default),
        at(CoarseTeeth::PerSide(0)),
    );
    let rel = |a: f64, b: f64| a / b - 1.0;
    println!(
        "mean k_m (N/m), reduced case: all-toothed {:.5e} ({} face-gear dofs); default ({default}) \
         {:.5e} ({:+.3} %, {} dofs); no coarse tooth {:.5e} ({:+.3} %, {} dofs)",
        all.0,
        all.1,
        def.0,
        100.0 * rel(def.0, all.0),
        def.1,
        none.0,
        100.0 * rel(none.0, all.0),
        none.1
    );
    assert!(
        rel(def.0, all.0).abs() < 0.005,
        "default {def:?} vs all {all:?}"
    );
    assert!(
        rel(none.0, all.0).abs() > 0.005,
        "none {none:?} vs all {all:?}"
    );
}
