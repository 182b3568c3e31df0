//! The involute function inv α = tan α − α and its Newton inverse (geometry::involute).

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use approx::assert_relative_eq;
use geometry::involute::{inv, inv_inverse};

#[test]
fn inverse_round_trips() {
    for deg in [0.5_f64, 14.5, 20.0, 25.0, 40.0, 70.0] {
        let a = deg.to_radians();
        // 1e-11 relative: inv α = tan α − α loses digits to cancellation at small α (≈ α³/3),
        // about ε·α/inv α ≈ 1e-12 at 0.5°; Newton itself stops at a step of 1e-15·α.
        assert_relative_eq!(inv_inverse(inv(a)).unwrap(), a, max_relative = 1e-11);
    }
    assert!(inv_inverse(-1.0).is_err());
    assert!(inv_inverse(f64::NAN).is_err());
}
