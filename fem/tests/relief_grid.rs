//! The tip-relief sizing map ([`fem::relief_map`]): its grid values include both ends.

use fem::relief_map::*;

#[test]
fn grid_values_include_both_ends() {
    assert_eq!(grid_values(0.0, 1.0, 3), vec![0.0, 0.5, 1.0]);
    assert_eq!(grid_values(2.0, 5.0, 1), vec![2.0]);
    assert!(grid_values(0.0, 1.0, 0).is_empty());
}
