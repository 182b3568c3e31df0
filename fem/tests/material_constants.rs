//! Isotropic linear elasticity ([`fem::material`]): uniaxial stress recovers E, and unphysical
//! constants are refused.

use approx::assert_relative_eq;
use fem::material::*;

#[test]
fn uniaxial_stress_recovers_youngs_modulus() {
    // Under σ_xx alone, ε_xx = σ/E and ε_yy = −ν σ/E: invert D and read the compliance.
    let m = Material::steel();
    let c = m
        .elasticity()
        .try_inverse()
        .expect("D is positive definite");
    // 1e-12: a 6×6 inversion of O(1e11) entries loses a few digits at most.
    assert_relative_eq!(1.0 / c[(0, 0)], 206.0e9, max_relative = 1e-12);
    assert_relative_eq!(-c[(1, 0)] / c[(0, 0)], 0.3, max_relative = 1e-12);
    assert_relative_eq!(1.0 / c[(3, 3)], m.shear_modulus_pa(), max_relative = 1e-12);
}

#[test]
fn rejects_unphysical_constants() {
    assert!(Material::new(-1.0, 0.3).is_err());
    assert!(Material::new(f64::NAN, 0.3).is_err());
    assert!(Material::new(1.0, 0.5).is_err());
    assert!(Material::new(1.0, -1.0).is_err());
}
