//! The filleted cantilever of the root-stress checks ([`fem::stress::samples`]): its mesh is
//! valid.

use std::f64::consts::PI;

use fem::stress::samples::*;

#[test]
fn filleted_cantilever_mesh_is_valid() {
    let c = FilletedCantilever::tooth_like();
    let m = c.mesh();
    m.check_jacobians().expect("positive Jacobians");
    // Volume: tooth + base + the two fillet corners (square minus quarter disc).
    let (s, h, r, b) = (c.thickness_m, c.height_m, c.fillet_radius_m, c.width_m);
    let area = s * h + (3.0 * s + 2.0 * r) * s + 2.0 * r * r * (1.0 - PI / 4.0) + s * r;
    // The fillet arcs are polygons of 12 chords: the area is short by < 0.1 %.
    let v = m.volume_m3();
    assert!((v / (area * b) - 1.0).abs() < 1e-3, "{v} vs {}", area * b);
}
