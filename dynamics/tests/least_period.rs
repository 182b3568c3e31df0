//! The least period of a set of Poincaré points (dynamics::floquet_check::least_period), which
//! the Floquet check of a periodic label compares with the label.

use dynamics::floquet_check::least_period;

#[test]
fn the_least_period_is_the_smallest_divisor_whose_shift_repeats_the_points() {
    let a = [1e-6, 2e-6];
    let b = [3e-6, -1e-6];
    let c = [0.0, 4e-6];
    // A P1 orbit seen as two or four points.
    assert_eq!(least_period(&[a, a], 1e-9), 1);
    assert_eq!(least_period(&[a, [a[0] + 5e-10, a[1]], a, a], 1e-9), 1);
    // A true P2, and a P2 seen as four points.
    assert_eq!(least_period(&[a, b], 1e-9), 2);
    assert_eq!(least_period(&[a, b, a, b], 1e-9), 2);
    // A P3: no proper divisor but 1, which does not repeat.
    assert_eq!(least_period(&[a, b, c], 1e-9), 3);
    // Two points 2 nm apart are one point at a 5 nm tolerance, two at 1 nm.
    let near = [a[0] + 2e-9, a[1]];
    assert_eq!(least_period(&[a, near], 5e-9), 1);
    assert_eq!(least_period(&[a, near], 1e-9), 2);
    assert_eq!(least_period(&[a], 1e-9), 1);
}
