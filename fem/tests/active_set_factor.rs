//! The Cholesky factor of the contact solver's active block ([`fem::contact::active_factor`]):
//! joins and leaves keep it the factor of the remaining block.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use nalgebra::DMatrix;

use fem::contact::active_factor::*;
use nalgebra::DVector;

/// Joins and leaves in an arbitrary order give the factor of the remaining block: its
/// solves equal nalgebra's Cholesky of that block to 1e-12 relative.
#[test]
fn joins_and_leaves_keep_the_factor_of_the_active_block() {
    let n = 12;
    let c = DMatrix::from_fn(n, n, |i, j| {
        let d = i as f64 - j as f64;
        1.0 / (1.0 + d * d) + if i == j { 0.5 } else { 0.0 }
    });
    let mut f = ActiveFactor::default();
    for j in [3, 0, 7, 11, 5, 9, 1] {
        assert!(f.join(&c, j));
    }
    f.leave(0);
    // A block join gives the factor of joining one by one.
    let mut g = f.clone();
    assert!(f.join_many(&c, &[10, 4, 6]));
    for j in [10, 4, 6] {
        assert!(g.join(&c, j));
    }
    assert_eq!(f.active(), g.active());
    for (a, b) in f.rows().iter().zip(g.rows()) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-13 * y.abs().max(1.0));
        }
    }
    f.leave(3);
    f.leave(5);
    assert!(f.join(&c, 2));
    f.leave(f.active().len() - 1);
    assert!(f.join(&c, 8));
    f.leave(1);
    let a = f.active().to_vec();
    let m = a.len();
    let block = DMatrix::from_fn(m, m, |i, j| c[(a[i], a[j])]);
    let b: Vec<f64> = (0..m).map(|i| 1.0 + i as f64).collect();
    let want = block
        .cholesky()
        .unwrap()
        .solve(&DVector::from_vec(b.clone()));
    let got = f.solve(&b);
    for i in 0..m {
        assert!((got[i] - want[i]).abs() <= 1e-12 * want.amax(), "{i}");
    }
    // A block that is not positive definite is refused and the factor left as it was.
    let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    let mut g = ActiveFactor::default();
    assert!(g.join(&indefinite, 0));
    assert!(!g.join(&indefinite, 1));
    assert_eq!(g.active(), [0]);
    assert_eq!(g.solve(&[3.0]), vec![3.0]);
}
