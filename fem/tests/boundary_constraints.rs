//! The held dofs ([`fem::boundary`]): the rigid rotation of the hub and the dof map that
//! skips held dofs.

use nalgebra::Vector3;

use approx::assert_relative_eq;
use fem::boundary::*;

#[test]
fn quarter_turn_about_z() {
    let u = rigid_rotation_displacement(
        &Vector3::zeros(),
        &Vector3::z_axis(),
        std::f64::consts::FRAC_PI_2,
        &Vector3::new(1.0, 0.0, 0.0),
    );
    // (1,0,0) → (0,1,0): exact up to round-off in cos(π/2).
    assert_relative_eq!(u, Vector3::new(-1.0, 1.0, 0.0), epsilon = 1e-15);
}

#[test]
fn dof_map_skips_held() {
    let mut c = Constraints::free(3);
    c.hold_node(1).expect("in range");
    c.hold_dof(2, 0).expect("in range");
    let m = c.dof_map();
    assert_eq!(m.n_free, 5);
    assert_eq!(m.free[3..6], [None, None, None]);
    assert_eq!(m.free[6], None);
    assert_eq!(m.free[8], Some(4));
    assert!(c.hold_node(3).is_err());
}
