//! The minimally augmented test function g(A) of the two-parameter curves
//! (dynamics::curve_conditions::Border).

use dynamics::curve_conditions::Border;
use dynamics::relative_coordinates::RelMatrix;

/// g vanishes exactly where A is singular and changes sign through it, for a diagonal A
/// whose smallest entry d crosses 0: with β = γ = ±e₃ (the SVD at d > 0), A v + β g = 0
/// and γᵀv = 1 give v = γ, g = −d.
#[test]
fn the_bordered_g_of_a_diagonal_matrix_is_minus_its_smallest_entry() {
    let diag = |d: f64| {
        RelMatrix::from_fn(|i, j| if i == j { 1.0 + i as f64 } else { 0.0 })
            - RelMatrix::from_fn(|i, j| if i == 3 && j == 3 { 4.0 - d } else { 0.0 })
    };
    let border = Border::of(&diag(0.01)).expect("svd");
    for d in [0.01, 1e-6, -0.02] {
        let g = border.g(&diag(d)).expect("nonsingular bordered matrix");
        assert!((g + d).abs() <= 1e-14, "d = {d}: g = {g}");
    }
}
