//! Analytic influence coefficients of the elastic half-space: the near-field of the contact.
//!
//! Plane strain, uniform pressure p on the strip |s − s_j| ≤ e of a half-space (Johnson,
//! *Contact Mechanics*, 1985, eq. 2.25 integrated over the strip), surface normal displacement
//! per unit length, relative to a datum at distance `reference_length_m`:
//!
//! ```text
//! ū(x) = (2 / (π E*)) · p · [ 2e·ln ℓ − G(x − s_j + e) + G(x − s_j − e) ],   G(t) = t ln|t| − t
//! ```
//!
//! (the 2/(πE*) of both bodies summed, 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂). The datum only adds a
//! constant to every coefficient, i.e. a rigid approach, which the balance absorbs.
//!
//! Three dimensions, uniform pressure p on the rectangle |x'| ≤ a, |y'| ≤ b of the surface
//! (Love 1929; Johnson eq. 3.25), normal displacement at the surface point (x, y):
//!
//! ```text
//! ū = (1−ν²)/(πE) · p · [ (x+a) ln((y+b)+√((y+b)²+(x+a)²)) / ((y−b)+√((y−b)²+(x+a)²))
//!                        + (y+b) ln((x+a)+√((y+b)²+(x+a)²)) / ((x−a)+√((y+b)²+(x−a)²))
//!                        + (x−a) ln((y−b)+√((y−b)²+(x−a)²)) / ((y+b)+√((y+b)²+(x−a)²))
//!                        + (y−b) ln((x−a)+√((y−b)²+(x−a)²)) / ((x+a)+√((y−b)²+(x+a)²)) ]
//! ```
//!
//! and below a point force P at depth z, radius r (Boussinesq; Johnson eq. 3.22):
//!
//! ```text
//! u_z = P (1+ν) / (2π E) · [ 2(1−ν)/ρ + z²/ρ³ ],   ρ = √(r² + z²)
//! ```

use nalgebra::DMatrix;

/// G(t) = t ln|t| − t with G(0) = 0.
fn g_strip(t: f64) -> f64 {
    if t == 0.0 {
        0.0
    } else {
        t * t.abs().ln() - t
    }
}

/// Plane-strain compliance of uniform-pressure strips: entry (i, j) is the normal approach at
/// strip centre i per unit force per unit length on strip j [m per N/m], both bodies together.
///
/// `centres_m` are the strip centres, `half_width_m` the half-width e of every strip,
/// `e_star_pa` the contact modulus E*, `reference_length_m` the datum ℓ (choose it larger than the
/// contact zone so that the matrix is positive definite).
pub fn plane_strain_strip_compliance(
    centres_m: &[f64],
    half_width_m: f64,
    e_star_pa: f64,
    reference_length_m: f64,
) -> DMatrix<f64> {
    let n = centres_m.len();
    let e = half_width_m;
    let k = 2.0 / (std::f64::consts::PI * e_star_pa);
    DMatrix::from_fn(n, n, |i, j| {
        let d = centres_m[i] - centres_m[j];
        let u_per_pressure =
            k * (2.0 * e * reference_length_m.ln() - g_strip(d + e) + g_strip(d - e));
        u_per_pressure / (2.0 * e)
    })
}

/// s + √(s² + t²) given r = √(s² + t²), without cancellation for s < 0 (there it equals
/// t² / (r − s)).
fn s_plus_r(s: f64, t: f64, r: f64) -> f64 {
    if s >= 0.0 {
        s + r
    } else {
        t * t / (r - s)
    }
}

/// Normal surface displacement \[m\] at (x, y) of a half-space under unit total force spread
/// uniformly over the rectangle |x'| ≤ a, |y'| ≤ b (Love 1929), with `compliance_factor` =
/// (1−ν²)/E of the body [1/Pa] (sum both bodies' factors for the approach).
///
/// The four corners share their distances r_±± = √((x±a)² + (y±b)²), so each evaluation takes
/// four square roots and four logarithms; each log's argument is a ratio of the cancellation-free
/// s + r (a term whose factor x±a or y±b is zero is zero).
pub fn love_rectangle_displacement(x: f64, y: f64, a: f64, b: f64, compliance_factor: f64) -> f64 {
    let xp = x + a;
    let xm = x - a;
    let yp = y + b;
    let ym = y - b;
    let r_pp = (xp * xp + yp * yp).sqrt();
    let r_pm = (xp * xp + ym * ym).sqrt();
    let r_mp = (xm * xm + yp * yp).sqrt();
    let r_mm = (xm * xm + ym * ym).sqrt();
    // f · ln((s₁ + r₁) / (s₂ + r₂)), the pair sharing the transverse coordinate t.
    let term = |f: f64, s1: f64, r1: f64, s2: f64, r2: f64, t: f64| -> f64 {
        if f == 0.0 {
            0.0
        } else {
            f * (s_plus_r(s1, t, r1) / s_plus_r(s2, t, r2)).ln()
        }
    };
    let bracket = term(xp, yp, r_pp, ym, r_pm, xp)
        + term(yp, xp, r_pp, xm, r_mp, yp)
        + term(xm, ym, r_mm, yp, r_mp, xm)
        + term(ym, xm, r_mm, xp, r_pm, ym);
    let pressure = 1.0 / (4.0 * a * b);
    compliance_factor / std::f64::consts::PI * pressure * bracket
}

/// Normal displacement \[m\] at depth `depth_m`, radial distance `radius_m` below a unit normal
/// point force on the surface of a half-space (Boussinesq).
pub fn boussinesq_depth_displacement(
    radius_m: f64,
    depth_m: f64,
    youngs_pa: f64,
    poisson: f64,
) -> f64 {
    let rho = (radius_m * radius_m + depth_m * depth_m).sqrt();
    (1.0 + poisson) / (2.0 * std::f64::consts::PI * youngs_pa)
        * (2.0 * (1.0 - poisson) / rho + depth_m * depth_m / (rho * rho * rho))
}
