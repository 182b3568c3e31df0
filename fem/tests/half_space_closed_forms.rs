//! The half-space influence coefficients ([`fem::contact::half_space`]) against their closed
//! forms: Love's rectangle (shared roots, centre, far field) and Boussinesq's surface limit.

use approx::assert_relative_eq;
use fem::contact::half_space::*;

/// Love's bracket with each logarithm as a difference of asinh (the textbook evaluation).
fn love_by_asinh(x: f64, y: f64, a: f64, b: f64, f: f64) -> f64 {
    let ln_ratio = |s: f64, q: f64, t: f64| {
        let ta = t.abs();
        if ta == 0.0 {
            0.0
        } else {
            (s / ta).asinh() - (q / ta).asinh()
        }
    };
    let (xp, xm, yp, ym) = (x + a, x - a, y + b, y - b);
    let bracket = xp * ln_ratio(yp, ym, xp)
        + yp * ln_ratio(xp, xm, yp)
        + xm * ln_ratio(ym, yp, xm)
        + ym * ln_ratio(xm, xp, ym);
    f / std::f64::consts::PI / (4.0 * a * b) * bracket
}

#[test]
fn love_shared_roots_equal_asinh_form() {
    // The same closed form evaluated two ways, inside, on the edges and corners of the patch,
    // and far away in every quadrant: they agree to round-off (1e-12 relative; the bracket
    // has no cancellation larger than a factor of ~10 at these points).
    let (a, b, f) = (0.2e-3, 0.5e-3, 4.4e-12);
    for &x in &[0.0, 0.1e-3, 0.2e-3, -0.2e-3, 0.35e-3, -1.7e-3, 5e-3, -40e-3] {
        for &y in &[0.0, 0.5e-3, -0.5e-3, 0.3e-3, -2.2e-3, 9e-3, -30e-3] {
            let got = love_rectangle_displacement(x, y, a, b, f);
            let want = love_by_asinh(x, y, a, b, f);
            assert!(got.is_finite() && got > 0.0, "L({x}, {y}) = {got}");
            assert_relative_eq!(got, want, max_relative = 1e-12);
        }
    }
}

#[test]
fn love_square_centre_matches_johnson() {
    // Johnson (1985) §3.4: centre of a uniformly loaded square of side 2a:
    // ū = (8/π)·ln(1+√2)·p·a·(1−ν²)/E = 2.2444 p a (1−ν²)/E. Exact closed form, so 1e-12.
    let a = 1e-3;
    let f = 1.0 / 200e9;
    let u = love_rectangle_displacement(0.0, 0.0, a, a, f);
    let p = 1.0 / (4.0 * a * a);
    let expected = 8.0 / std::f64::consts::PI * (1.0 + 2f64.sqrt()).ln() * p * a * f;
    assert_relative_eq!(u, expected, max_relative = 1e-12);
}

#[test]
fn love_far_field_is_point_force() {
    // Far from the patch the rectangle acts as a point force: ū → (1−ν²)/(πE r); at r = 100a
    // the next term is O((a/r)²) = 1e-4 relative, so 1e-3.
    let a = 1e-3;
    let f = 1.0 / 200e9;
    let r = 100.0 * a;
    let u = love_rectangle_displacement(r, 0.0, a, 0.5 * a, f);
    assert_relative_eq!(u, f / (std::f64::consts::PI * r), max_relative = 1e-3);
}

#[test]
fn boussinesq_surface_limit() {
    // At depth → 0 the Boussinesq displacement is (1−ν²)/(πE r): exact, so 1e-12.
    let (e, nu, r) = (206e9, 0.3, 2e-3);
    let u = boussinesq_depth_displacement(r, 0.0, e, nu);
    assert_relative_eq!(
        u,
        (1.0 - nu * nu) / (std::f64::consts::PI * e * r),
        max_relative = 1e-12
    );
}
