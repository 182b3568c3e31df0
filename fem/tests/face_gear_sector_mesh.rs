//! The face-gear sector mesh ([`fem::mesh::face_gear`]): valid elements on the generated
//! flank.

use fem::mesh::settings::MeshSettings;
use geometry::ToothSide;

use fem::mesh::face_gear::*;

use crate::example_designs::seed_drive as drive;

#[test]
fn face_gear_sector_is_valid_and_on_the_generated_flank() {
    let d = drive();
    let s = MeshSettings::default();
    let sec = face_gear_sector(&d, &s, 0).expect("meshes");
    let m = &sec.mesh;
    assert!(m.check_jacobians().is_ok());
    let (_, q) = m.min_scaled_jacobian();
    println!(
        "face-gear sector: {} nodes, {} elements, min scaled Jacobian {q:.3}",
        m.n_nodes(),
        m.n_elements()
    );
    assert!(q > 0.1, "min scaled Jacobian {q}");
    // Flank nodes lie on the generated surface: at the node's radius, the geometry's flank
    // point at the node's shaper roll is the node (they were placed there; round-off).
    for (l, &r) in sec.radii_m.iter().enumerate() {
        let t = sec.flank_roll_rad[l][s.flank_elements / 2];
        let p = d
            .flank_point_at_radius(ToothSide::Right, r, t)
            .expect("on flank");
        let hit = m
            .nodes_m
            .iter()
            .map(|x| (x - p.point_m).norm())
            .fold(f64::INFINITY, f64::min);
        // The node was created at p (tooth 0 at offset 0): the merge tolerance bounds it.
        assert!(
            hit < 1e-6 * d.shaper.module_m,
            "node {hit:e} m from the flank point"
        );
    }
    // Base nodes all at z_b.
    for &n in m.node_set("base").expect("base") {
        approx::assert_relative_eq!(m.nodes_m[n].z, sec.base_z_m, epsilon = 1e-12);
    }
    // Five teeth, both flanks each, plus two cut planes.
    assert_eq!(sec.teeth, vec![158, 159, 0, 1, 2]);
    assert!(
        m.facet_set("tooth0_left_flank").expect("flank").len()
            == s.flank_elements * s.face_radial_elements
    );
    assert_eq!(
        m.facet_set("cut").expect("cut").len(),
        2 * s.rim_elements * s.face_radial_elements
    );
}
