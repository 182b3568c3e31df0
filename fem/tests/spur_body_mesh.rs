//! The spur body mesh ([`fem::mesh::spur`]): whole and sector meshes, valid and on the profile.

use fem::mesh::settings::{BodyModel, MeshSettings};
use std::f64::consts::PI;

use approx::assert_relative_eq;
use fem::mesh::spur::*;
use geometry::{Design, SpurPair};

pub(crate) fn spur_pair() -> SpurPair {
    let text = include_str!("../../examples/spur-validation.toml");
    match Design::from_toml_str(text, "spur-validation.toml") {
        Ok(Design::Spur(p)) => p,
        other => panic!("spur-validation.toml is not a spur pair: {other:?}"),
    }
}

#[test]
fn whole_pinion_mesh_is_valid_and_follows_the_profile() {
    let pair = spur_pair();
    let g = &pair.pinion;
    let s = MeshSettings::default();
    let body = spur_body(g, &s, 0).expect("meshes");
    let m = &body.mesh;
    // Positive Jacobian at every Gauss point (checked inside, repeated here as the test).
    assert!(m.check_jacobians().is_ok());
    let (_, q) = m.min_scaled_jacobian();
    assert!(q > 0.2, "min scaled Jacobian {q}");
    // Conforming: no interior face is unmatched, so the boundary is exactly the outer
    // surface: its area equals 2 × (transverse area) + b × (outer + bore perimeters).
    let bnd = m.boundary_facets();
    let b = g.face_width_m;
    let vol = m.volume_m3();
    let area_ends: f64 = bnd
        .iter()
        .map(|&f| m.facet_normal_area(f))
        .filter(|(nrm, _)| nrm.z.abs() > 0.999)
        .map(|(_, a)| a)
        .sum();
    // The end faces are flat: area of both = 2 V / b (prismatic body), round-off only.
    assert_relative_eq!(area_ends, 2.0 * vol / b, max_relative = 1e-9);
    // The transverse area lies between the root disc and the tip disc minus the bore.
    let ri = body.bore_radius_m;
    let a_t = vol / b;
    assert!(a_t > PI * (g.root_radius_m().powi(2) - ri * ri));
    assert!(a_t < PI * (g.tip_radius_m().powi(2) - ri * ri));
    // Every flank node lies on the involute: radius and polar angle obey
    // θ(r) = ψ_b − inv(acos(r_b/r)) (half_thickness_angle_at) to round-off.
    let nodes = m.facet_set_nodes("tooth0_right_flank").expect("set");
    for &nd in &nodes {
        let p = m.nodes_m[nd];
        let r = (p.x * p.x + p.y * p.y).sqrt();
        let th = p.x.atan2(p.y);
        assert_relative_eq!(th, g.half_thickness_angle_at(r), epsilon = 1e-9);
    }
    // Hub nodes on the bore circle.
    for &nd in m.node_set("hub").expect("hub") {
        let p = m.nodes_m[nd];
        assert_relative_eq!((p.x * p.x + p.y * p.y).sqrt(), ri, max_relative = 1e-12);
    }
    println!(
        "pinion whole: {} nodes, {} elements, min scaled Jacobian {q:.3}",
        m.n_nodes(),
        m.n_elements()
    );
}

#[test]
fn sector_mesh_has_cut_faces_and_valid_elements() {
    let pair = spur_pair();
    let s = MeshSettings {
        model: BodyModel::Sector,
        sector_teeth: 5,
        ..MeshSettings::default()
    };
    let body = spur_body(&pair.gear, &s, 0).expect("meshes");
    assert_eq!(body.teeth, vec![0, 1, 2, 38, 39]);
    assert!(body.mesh.check_jacobians().is_ok());
    let cut = body.mesh.facet_set("cut").expect("cut");
    // Two cut planes, each (rim layers × root columns...) × face-width layers facets: one
    // rim column of facets per plane, so 2 · rim_elements · face_width_elements.
    assert_eq!(cut.len(), 2 * s.rim_elements * s.face_width_elements);
}
