//! The structured box mesh ([`fem::mesh::block`]): element and node counts, volume and
//! boundary sets.

use approx::assert_relative_eq;
use fem::mesh::block::*;

#[test]
fn counts_volume_and_boundary() {
    let m = block([2.0, 1.0, 0.5], [4, 3, 2]);
    assert_eq!(m.n_nodes(), 5 * 4 * 3);
    assert_eq!(m.n_elements(), 24);
    // Exact volume of a box made of parallelepipeds: round-off only.
    assert_relative_eq!(m.volume_m3(), 1.0, max_relative = 1e-13);
    assert_eq!(m.boundary_facets().len(), 2 * (4 * 3 + 3 * 2 + 4 * 2));
    let (n, a) = m.facet_normal_area(m.facet_set("x1").expect("set")[0]);
    assert_relative_eq!(n[0], 1.0, epsilon = 1e-14);
    assert_relative_eq!(a, (1.0 / 3.0) * 0.25, max_relative = 1e-13);
    assert!(m.check_jacobians().is_ok());
}
