//! The candidate window of the contact solve ([`fem::contact::candidate_window`]): it widens
//! until nothing outside it can touch.

use fem::error::FemError;

use fem::contact::candidate_window::*;

/// A 1-D model with an exact answer: unit springs of stiffness k at gaps h_u (a_u = r_b = 1),
/// total load L. The loaded approach δ solves Σ k·max(0, δ − h_u) = L; a first window that
/// holds only the first spring must widen until every spring with h_u < δ is in.
#[test]
fn window_widens_until_nothing_outside_can_touch() {
    let gaps = [0.0, 1e-6, 2e-6, 5e-6, 40e-6, 80e-6];
    let k = 1e6; // N/m
    let load = 10.0; // N
    let units: Vec<WindowUnit> = gaps
        .iter()
        .map(|&h| WindowUnit {
            gap_m: h,
            approach_m_per_rad: 1.0,
            eligible: true,
        })
        .collect();
    let solve = |inc: &[bool]| -> Result<WindowSolve<f64>, FemError> {
        // Springs in the set, solved exactly by sorting (piecewise linear).
        let mut hs: Vec<f64> = gaps
            .iter()
            .zip(inc)
            .filter(|(_, &i)| i)
            .map(|(&h, _)| h)
            .collect();
        hs.sort_by(f64::total_cmp);
        let mut delta = f64::INFINITY;
        for n in 1..=hs.len() {
            let d = (load / k + hs[..n].iter().sum::<f64>()) / n as f64;
            if n == hs.len() || d <= hs[n] {
                delta = d;
                break;
            }
        }
        Ok(WindowSolve {
            solution: delta,
            theta0_rad: hs[0],
            theta_rad: delta,
        })
    };
    let (delta, check) = match solve_in_window(&units, 1.0, 0.5e-6, 0, solve) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    // Exact: springs 0, 1, 2 bear (δ = (1e-5 + 3e-6)/3 = 4.333e-6 < 5e-6).
    approx::assert_relative_eq!(delta, 13e-6 / 3.0, max_relative = 1e-12);
    // The first solve (spring 0 alone, Δ = 10 µm) fails the check (spring 1 at 1 µm could
    // touch); the window widens to 1.5·10 µm, takes springs 0..=3 (the 5 µm one carries
    // nothing) and leaves out the 40 µm one, which cannot touch.
    assert!(check.min_excluded_clearance_m > check.loaded_approach_m);
    assert_eq!(check.min_excluded_clearance_m, 40e-6);
    assert_eq!(check.units_included, 4);
    assert_eq!(check.solves, 2, "{check:?}");
    // A first window that already holds everything needs one solve and gives the same δ.
    let (delta_wide, wide) = match solve_in_window(&units, 1.0, 1.0, 0, solve) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(wide.solves, 1);
    approx::assert_relative_eq!(delta_wide, delta, max_relative = 1e-12);
    assert!(solve_in_window(&units, 1.0, f64::NAN, 0, solve).is_err());
    // A unit off the grids that could touch (the 1 µm spring) is refused, not dropped.
    let mut off_grid = units.clone();
    off_grid[1].eligible = false;
    assert!(matches!(
        solve_in_window(&off_grid, 1.0, 0.5e-6, 3, solve),
        Err(FemError::InvalidContactProblem { position: 3, .. })
    ));
}
