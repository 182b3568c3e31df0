//! Single flank loads ([`fem::single_loads`]): the mid-flank load sums to the force, and the
//! face-gear sector factorizes with its base held.

use geometry::ToothSide;

use fem::boundary::Constraints;
use fem::mesh::face_gear::face_gear_sector;
use fem::mesh::settings::MeshSettings;
use fem::single_loads::*;
use fem::solve::{FactorizedBody, Par};

use crate::example_designs::seed_drive as drive;

#[test]
fn the_mid_flank_load_sums_to_the_force() {
    let d = drive();
    let sec = face_gear_sector(&d, &MeshSettings::default(), 0).expect("meshes");
    let loads = mid_flank_load(&sec, &d, 0, ToothSide::Right, 1000.0).expect("load");
    let total: f64 = loads.iter().map(|(_, f)| f).sum();
    approx::assert_relative_eq!(total, 1000.0, max_relative = 1e-12);
}

#[test]
fn face_gear_sector_factorizes_with_its_base_held() {
    let d = drive();
    let s = MeshSettings::default();
    let sec = face_gear_sector(&d, &s, 0).expect("meshes");
    let mut cons = Constraints::free(sec.mesh.n_nodes());
    cons.hold_set(&sec.mesh, "base").expect("base");
    let fb = FactorizedBody::new(
        sec.mesh.clone(),
        fem::material::Material::steel(),
        fem::element::Formulation::Incompatible,
        &cons,
        Par::Seq,
    )
    .expect("held base: positive definite");
    let loads = mid_flank_load(&sec, &d, 0, ToothSide::Right, 1000.0).expect("load");
    let u = fb.displacement(&loads).expect("solves");
    let a: f64 = loads
        .iter()
        .map(|(p, f)| {
            f / 1000.0
                * p.weights
                    .iter()
                    .map(|&(n, w)| w * p.direction.dot(&u[n]))
                    .sum::<f64>()
        })
        .sum();
    let compliance = a / 1000.0;
    println!(
        "face-gear tooth: approach {a:.4e} m under 1 kN, {compliance:.3e} m/N; {:?}",
        fb.stats
    );
    // Positive (the tooth gives way) and of the order of one tooth's compliance under a line
    // load of point forces: between 1e-11 and 1e-8 m/N for steel teeth of m = 2.5 mm,
    // b = 32 mm (a tooth pair of ~14 N/(mm·µm)·b is 2e-9 m/N; the point loads add local
    // indentation).
    assert!(
        compliance > 1e-11 && compliance < 1e-8,
        "compliance {compliance:e} m/N"
    );
}
