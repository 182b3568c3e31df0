//! Gauss–Legendre quadrature on [−1, 1] and its tensor products on the reference cube.

/// Gauss–Legendre points and weights on [−1, 1] with `n` points (1 ≤ n ≤ 4), exact for
/// polynomials of degree 2n − 1.
///
/// ```text
/// n = 1: ξ = 0, w = 2
/// n = 2: ξ = ±1/√3, w = 1
/// n = 3: ξ = 0, ±√(3/5); w = 8/9, 5/9
/// n = 4: ξ = ±√(3/7 ∓ 2/7 √(6/5)); w = (18 ± √30)/36
/// ```
/// (Abramowitz & Stegun, Table 25.4.)
///
/// # Panics
/// If n is not 1..=4: a programming error, never a user input.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    match n {
        1 => vec![(0.0, 2.0)],
        2 => {
            let a = 1.0 / 3.0_f64.sqrt();
            vec![(-a, 1.0), (a, 1.0)]
        }
        3 => {
            let a = (3.0_f64 / 5.0).sqrt();
            vec![(-a, 5.0 / 9.0), (0.0, 8.0 / 9.0), (a, 5.0 / 9.0)]
        }
        4 => {
            let s = (6.0_f64 / 5.0).sqrt();
            let a = (3.0 / 7.0 - 2.0 / 7.0 * s).sqrt();
            let b = (3.0 / 7.0 + 2.0 / 7.0 * s).sqrt();
            let wa = (18.0 + 30.0_f64.sqrt()) / 36.0;
            let wb = (18.0 - 30.0_f64.sqrt()) / 36.0;
            vec![(-b, wb), (-a, wa), (a, wa), (b, wb)]
        }
        _ => panic!("gauss_legendre: {n} points not tabulated (1..=4)"),
    }
}

/// The n×n×n tensor-product Gauss rule on [−1, 1]³: ((ξ, η, ζ), weight).
pub fn gauss_cube(n: usize) -> Vec<([f64; 3], f64)> {
    let g = gauss_legendre(n);
    let mut out = Vec::with_capacity(n * n * n);
    for &(z, wz) in &g {
        for &(y, wy) in &g {
            for &(x, wx) in &g {
                out.push(([x, y, z], wx * wy * wz));
            }
        }
    }
    out
}

/// The n×n tensor-product Gauss rule on [−1, 1]²: ((s, t), weight).
pub fn gauss_square(n: usize) -> Vec<([f64; 2], f64)> {
    let g = gauss_legendre(n);
    let mut out = Vec::with_capacity(n * n);
    for &(t, wt) in &g {
        for &(s, ws) in &g {
            out.push(([s, t], ws * wt));
        }
    }
    out
}
