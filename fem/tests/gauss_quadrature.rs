//! Gauss–Legendre quadrature ([`fem::quadrature`]): exact to degree 2n − 1, and the cube rule
//! integrates the volume.

use approx::assert_relative_eq;
use fem::quadrature::*;

#[test]
fn exact_to_degree_2n_minus_1() {
    for n in 1..=4 {
        for k in 0..(2 * n) {
            let q: f64 = gauss_legendre(n)
                .iter()
                .map(|&(x, w)| w * x.powi(k as i32))
                .sum();
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            // 1e-14: only rounding in the tabulated points.
            assert_relative_eq!(q, exact, epsilon = 1e-14);
        }
    }
}

#[test]
fn cube_rule_integrates_volume() {
    let v: f64 = gauss_cube(2).iter().map(|&(_, w)| w).sum();
    assert_relative_eq!(v, 8.0, epsilon = 1e-14);
}
