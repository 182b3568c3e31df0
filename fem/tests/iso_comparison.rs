//! The comparison of FE results with ISO 6336 ([`fem::reference::iso_comparison`]): the ISO
//! values against themselves pass at zero tolerance.

use fem::reference::iso6336::Iso6336Pair;

use approx::assert_relative_eq;
use fem::reference::iso_comparison::*;

#[test]
fn iso_comparison_of_the_iso_values_themselves_passes_at_zero_tolerance() {
    let pair = Iso6336Pair::from_shifts(
        0.004,
        [25, 40],
        [0.0, 0.0],
        20f64.to_radians(),
        0.0,
        0.02,
        [1.0, 1.0],
        [1.25, 1.25],
        206e9,
    )
    .expect("pair");
    let iso = pair.stiffness().expect("iso");
    let c = compare_with_iso(
        &pair,
        iso.mesh_stiffness_n_per_m,
        iso.single_stiffness_n_per_m,
        0.0,
    )
    .expect("compares");
    assert!(c.pass);
    let c = compare_with_iso(
        &pair,
        0.8 * iso.mesh_stiffness_n_per_m,
        iso.single_stiffness_n_per_m,
        10.0,
    )
    .expect("compares");
    assert!(!c.pass);
    assert_relative_eq!(c.metrics[0].relative_error, -0.2, max_relative = 1e-12);
}
