//! The springs of the sliced face-gear model ([`fem::reference::analytic::slice_springs`]): the
//! exact approach of piecewise-linear springs and the gap minimiser.

use approx::assert_relative_eq;
use fem::reference::analytic::slice_springs::*;

fn spring(gap_m: f64, stiffness_n_per_m: f64) -> Spring {
    Spring {
        gap_m,
        stiffness_n_per_m,
        pair: 0,
        slice: 0,
        roll_rad: 0.0,
        touch: Touch::Flank,
    }
}

/// The exact spring solve: two springs k = 1 and 3 with gaps 0 and 1. Under F = 0.5 only the
/// first engages (δ = 0.5 < 1); under F = 2 both: 1·δ + 3(δ − 1) = 2 → δ = 1.25.
#[test]
fn approach_of_piecewise_linear_springs() {
    let mut s = vec![spring(1.0, 3.0), spring(0.0, 1.0)];
    assert_relative_eq!(solve_approach(&mut s, 0.5), 0.5, max_relative = 1e-15);
    assert_relative_eq!(solve_approach(&mut s, 2.0), 1.25, max_relative = 1e-15);
    // Equal gaps: a parallel spring, δ = F/Σk.
    let mut e = vec![spring(0.0, 2.0), spring(0.0, 2.0)];
    assert_relative_eq!(solve_approach(&mut e, 8.0), 2.0, max_relative = 1e-15);
}

/// The minimiser finds an interior minimum of a parabola and an end-point minimum of a
/// monotone gap (the pinion's tip edge), and skips where the gap is undefined.
#[test]
fn minimum_inside_and_at_the_tip_edge() {
    let (t, g) = minimise(|t| Some((t - 0.3).powi(2) + 1e-6), 0.0, 1.0)
        .expect("a bracket")
        .expect("defined");
    assert!((t - 0.3).abs() < 1e-6, "t = {t}");
    assert_relative_eq!(g, 1e-6, max_relative = 1e-6);
    let (t, g) = minimise(|t| Some(1.0 - t), 0.0, 1.0)
        .expect("a bracket")
        .expect("defined");
    assert_relative_eq!(t, 1.0, max_relative = 1e-12);
    assert!(g.abs() < 1e-12);
    let (t, _) = minimise(|t| (t < 0.5).then_some(t), 0.0, 1.0)
        .expect("a bracket")
        .expect("defined on half");
    assert!(t < 1e-9);
    assert!(minimise(|_| None, 0.0, 1.0).expect("a bracket").is_none());
}
