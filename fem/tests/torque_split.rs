//! The torque split of the split-path drive ([`fem::reference::torque_split`]): the float that
//! balances the two meshes, against hand calculation, and the named input errors.

use approx::assert_relative_eq;
use fem::reference::torque_split::*;

fn split(k_upper: f64, k_lower: f64) -> TorqueSplit {
    TorqueSplit {
        pinion_torque_n_m: 400.0,
        pinion_pitch_radius_m: 0.03125,
        gear_mean_contact_radius_m: 0.206,
        pressure_angle_rad: 25f64.to_radians(),
        upper_path_torsional_stiffness_n_m_per_rad: k_upper,
        lower_path_torsional_stiffness_n_m_per_rad: k_lower,
    }
}

#[test]
fn equally_stiff_paths_do_not_float() {
    // Any even stiffness law: symmetric paths balance at z = 0 exactly (bisection to 1e-12 m).
    let eq = split(1e7, 1e7)
        .solve(|z| 4e8 * (1.0 - 1e3 * z), 5e-4)
        .expect("solved");
    assert!(
        eq.float_offset_m.abs() < 1e-11,
        "float {}",
        eq.float_offset_m
    );
}

#[test]
fn a_softer_lower_path_floats_the_pinion_toward_it_by_the_hand_calculated_amount() {
    // Hand calculation with constant mesh stiffness (the mesh term vanishes):
    // F = 400 / (2 · 0.03125 · cos 25°) = 7061.6 N; R_g² cos²α = 0.206² · 0.82139 = 0.034856 m²;
    // 1/K_l − 1/K_u = 1/5e6 − 1/1e7 = 1e-7 rad/(N·m); sin 25° = 0.42262;
    // z = 7061.6 · 0.034856 · 1e-7 / (2 · 0.42262) = 2.9121e-5 m.
    let eq = split(1e7, 5e6).solve(|_| 4e8, 5e-4).expect("solved");
    assert_relative_eq!(eq.float_offset_m, 2.9121e-5, max_relative = 1e-4);
    assert_relative_eq!(eq.mesh_normal_force_n, 7061.6, max_relative = 1e-4);
    // The opposite imbalance floats the other way by the same amount.
    let back = split(5e6, 1e7).solve(|_| 4e8, 5e-4).expect("solved");
    assert_relative_eq!(back.float_offset_m, -eq.float_offset_m, max_relative = 1e-9);
}

#[test]
fn a_stiffness_that_grows_with_the_float_reduces_the_float() {
    // When the lower mesh stiffens as the pinion moves into it, 1/k_l − 1/k_u < 0 for z > 0,
    // which pulls the float back: the solution lies below the constant-stiffness value and
    // satisfies the balance to the bisection tolerance.
    let s = split(1e7, 5e6);
    let law = |z: f64| 4e8 * (1.0 + 1e3 * z);
    let eq = s.solve(law, 5e-4).expect("solved");
    assert!(eq.float_offset_m > 0.0 && eq.float_offset_m < 2.9121e-5);
    let g = s.balancing_float_m(law(eq.float_offset_m), law(-eq.float_offset_m));
    assert!((eq.float_offset_m - g).abs() < 1e-11);
}

#[test]
fn bad_inputs_are_named() {
    let err = split(0.0, 5e6)
        .solve(|_| 4e8, 5e-4)
        .expect_err("zero stiffness");
    assert!(err
        .to_string()
        .contains("upper_path_torsional_stiffness_n_m_per_rad"));
    let err = split(1e7, 5e6).solve(|_| f64::NAN, 5e-4).expect_err("NaN");
    assert!(matches!(err, TorqueSplitError::BadStiffness { .. }));
    let err = split(1e7, 1e3)
        .solve(|_| 4e8, 1e-6)
        .expect_err("bound too small");
    assert!(matches!(err, TorqueSplitError::NotBracketed { .. }));
}
