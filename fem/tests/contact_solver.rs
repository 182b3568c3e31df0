//! Tests of the contact solver: a closed-form problem, brute force over active sets, Hertz.

use approx::assert_relative_eq;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

use fem::contact::half_space::plane_strain_strip_compliance;
use fem::contact::*;

fn solve(problem: &ContactProblem) -> ContactSolution {
    match solve_contact(problem, &ContactSettings::default(), 0) {
        Ok(s) => s,
        Err(e) => panic!("contact solve failed: {e}"),
    }
}

/// Independent springs (diagonal C, a = 1): p_i = max(0, (δ − h_i)/c_i), Σ p_i = W.
/// h = (0, 1, 3) µm, c = 1e-9 m/N, W = 3000 N ⇒ δ = (W c + 1 µm)/2 = 2 µm, p = (2000, 1000, 0) N.
#[test]
fn independent_springs_closed_form() {
    let problem = ContactProblem {
        compliance_m_per_n: DMatrix::from_diagonal_element(3, 3, 1e-9),
        initial_gap_m: DVector::from_vec(vec![0.0, 1e-6, 3e-6]),
        approach_per_unit: DVector::from_element(3, 1.0),
        load: 3000.0,
    };
    let s = solve(&problem);
    // Exact arithmetic in a 2×2 solve: round-off only, so 1e-12.
    assert_relative_eq!(s.approach, 2e-6, max_relative = 1e-12);
    assert_relative_eq!(s.force_n[0], 2000.0, max_relative = 1e-12);
    assert_relative_eq!(s.force_n[1], 1000.0, max_relative = 1e-12);
    assert_eq!(s.force_n[2], 0.0);
    assert_eq!(s.active, vec![0, 1]);
    assert_relative_eq!(s.gap_m[2], 1e-6, max_relative = 1e-9);
    assert!(s.residuals.max() < 1e-12, "{:?}", s.residuals);
}

/// A rotation with lever arms: two points at radii 0.05 and 0.1 m, equal springs, no gap:
/// p_i = θ r_i / c, Σ r_i p_i = T ⇒ θ = T c / Σ r_i².
#[test]
fn lever_arms_closed_form() {
    let c = 2e-9;
    let r = [0.05, 0.1];
    let torque = 400.0;
    let problem = ContactProblem {
        compliance_m_per_n: DMatrix::from_diagonal_element(2, 2, c),
        initial_gap_m: DVector::zeros(2),
        approach_per_unit: DVector::from_vec(r.to_vec()),
        load: torque,
    };
    let s = solve(&problem);
    let theta = torque * c / (r[0] * r[0] + r[1] * r[1]);
    // Closed form, round-off only: 1e-12.
    assert_relative_eq!(s.approach, theta, max_relative = 1e-12);
    assert_relative_eq!(s.force_n[0], theta * r[0] / c, max_relative = 1e-12);
    assert_relative_eq!(s.force_n[1], theta * r[1] / c, max_relative = 1e-12);
}

#[test]
fn invalid_problems_are_errors() {
    let good = ContactProblem {
        compliance_m_per_n: DMatrix::identity(2, 2),
        initial_gap_m: DVector::zeros(2),
        approach_per_unit: DVector::from_element(2, 1.0),
        load: 1.0,
    };
    let mut p = good.clone();
    p.load = -1.0;
    assert!(matches!(
        solve_contact(&p, &ContactSettings::default(), 7),
        Err(fem::error::FemError::InvalidContactProblem { position: 7, .. })
    ));
    let mut p = good.clone();
    p.initial_gap_m[1] = f64::NAN;
    assert!(solve_contact(&p, &ContactSettings::default(), 0).is_err());
    let mut p = good.clone();
    p.approach_per_unit = DVector::from_element(2, -1.0);
    assert!(solve_contact(&p, &ContactSettings::default(), 0).is_err());
    let mut p = good;
    p.compliance_m_per_n = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, -1.0]));
    p.initial_gap_m = DVector::from_vec(vec![0.0, 0.0]);
    p.load = 10.0;
    assert!(matches!(
        solve_contact(&p, &ContactSettings::default(), 3),
        Err(fem::error::FemError::ContactNotPositiveDefinite { position: 3, .. })
    ));
}

/// Brute force: try every non-empty active set, keep the one that satisfies every KKT condition.
fn brute_force(problem: &ContactProblem) -> Option<(DVector<f64>, f64)> {
    let n = problem.len();
    let c = &problem.compliance_m_per_n;
    let mut found = None;
    for mask in 1u32..(1 << n) {
        let set: Vec<usize> = (0..n).filter(|i| mask & (1 << i) != 0).collect();
        let m = set.len();
        // Full KKT block [C_AA −a_A; a_Aᵀ 0] solved by LU (independent of the solver's Cholesky).
        let mut k = DMatrix::zeros(m + 1, m + 1);
        let mut rhs = DVector::zeros(m + 1);
        for (r, &i) in set.iter().enumerate() {
            for (q, &j) in set.iter().enumerate() {
                k[(r, q)] = c[(i, j)];
            }
            k[(r, m)] = -problem.approach_per_unit[i];
            k[(m, r)] = problem.approach_per_unit[i];
            rhs[r] = -problem.initial_gap_m[i];
        }
        rhs[m] = problem.load;
        let Some(x) = k.lu().solve(&rhs) else {
            continue;
        };
        let mut p = DVector::zeros(n);
        for (r, &i) in set.iter().enumerate() {
            p[i] = x[r];
        }
        let delta = x[m];
        let gap = &problem.initial_gap_m + c * &p - &problem.approach_per_unit * delta;
        let scale = (c * &p).amax();
        let ok_p = set.iter().all(|&i| p[i] >= -1e-12 * p.amax());
        let ok_g = (0..n).all(|i| gap[i] >= -1e-9 * scale);
        if ok_p && ok_g {
            found = Some((p, delta));
        }
    }
    found
}

fn spd_problem(
    n: usize,
    entries: &[f64],
    gaps: &[f64],
    weights: &[f64],
    load: f64,
) -> ContactProblem {
    // C = B Bᵀ + 0.1 I (well conditioned, SPD), in units of 1e-9 m/N; gaps in µm.
    let b = DMatrix::from_fn(n, n, |i, j| entries[i * n + j]);
    let c = (&b * b.transpose() + DMatrix::identity(n, n) * 0.1) * 1e-9;
    ContactProblem {
        compliance_m_per_n: c,
        initial_gap_m: DVector::from_fn(n, |i, _| gaps[i] * 1e-6),
        approach_per_unit: DVector::from_fn(n, |i, _| weights[i]),
        load,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// Random SPD problems: the active-set answer equals the brute-force enumeration.
    #[test]
    fn matches_brute_force(
        n in 1usize..=7,
        entries in prop::collection::vec(-1.0f64..1.0, 49),
        gaps in prop::collection::vec(-2.0f64..5.0, 7),
        weights in prop::collection::vec(0.2f64..1.5, 7),
        load in 10.0f64..5000.0,
    ) {
        let problem = spd_problem(n, &entries, &gaps, &weights, load);
        let s = solve_contact(&problem, &ContactSettings::default(), 0)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        // The acceptance criterion of the solver (1e-8) is what the issue demands.
        prop_assert!(s.residuals.equilibrium_rel < 1e-8, "{:?}", s.residuals);
        prop_assert!(s.residuals.complementarity_rel < 1e-8, "{:?}", s.residuals);
        prop_assert!(s.residuals.penetration_rel < 1e-8, "{:?}", s.residuals);
        let (p_bf, delta_bf) = brute_force(&problem)
            .ok_or_else(|| TestCaseError::fail("brute force found no solution"))?;
        // The QP is strictly convex: one solution. Two different factorisations of systems with
        // condition ≲ 1e3 agree to ~1e-13; 1e-8 relative to the largest force leaves margin.
        let pmax = p_bf.amax();
        for i in 0..n {
            prop_assert!((s.force_n[i] - p_bf[i]).abs() <= 1e-8 * pmax,
                "point {i}: active set {} vs brute force {}", s.force_n[i], p_bf[i]);
        }
        prop_assert!((s.approach - delta_bf).abs() <= 1e-8 * delta_bf.abs().max(1e-6 * 1e-3));
    }

    /// Larger random problems (brute force impossible): the residuals prove the solution.
    #[test]
    fn large_problems_satisfy_kkt(
        entries in prop::collection::vec(-1.0f64..1.0, 60 * 60),
        gaps in prop::collection::vec(0.0f64..5.0, 60),
        load in 10.0f64..5000.0,
    ) {
        let weights = vec![1.0; 60];
        let problem = spd_problem(60, &entries, &gaps, &weights, load);
        let s = solve_contact(&problem, &ContactSettings::default(), 0)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(s.residuals.max() < 1e-8, "{:?}", s.residuals);
        prop_assert!(s.force_n.iter().all(|&p| p >= 0.0));
    }
}

/// Hertz line contact on analytic plane-strain strips: two steel cylinders R₁ = 20 mm,
/// R₂ = 30 mm, P = 500 N/mm (a gear-like load). The strips are b/100 wide over ±1.6 b.
#[test]
fn hertz_cylinders_on_half_space_strips() {
    let hertz = HertzLineContact::same_material(0.020, 0.030, 206e9, 0.3, 5.0e5);
    let b = hertz.half_width_m();
    let width = b / 100.0;
    let n = 321;
    let centres: Vec<f64> = (0..n).map(|i| (i as f64 - 160.0) * width).collect();
    let c =
        plane_strain_strip_compliance(&centres, width / 2.0, hertz.contact_modulus_pa, 100.0 * b);
    let problem = ContactProblem {
        compliance_m_per_n: c,
        initial_gap_m: DVector::from_fn(n, |i, _| {
            centres[i].powi(2) / (2.0 * hertz.effective_radius_m)
        }),
        approach_per_unit: DVector::from_element(n, 1.0),
        load: hertz.load_per_length_n_per_m,
    };
    let s = solve(&problem);
    // Equilibrium and complementarity: the 1e-8.
    assert!(s.residuals.max() < 1e-8, "{:?}", s.residuals);
    let pressure: Vec<f64> = s.force_n.iter().map(|f| f / width).collect();
    let peak = pressure.iter().cloned().fold(0.0, f64::max);
    let first = s.active[0];
    let last = s.active[s.active.len() - 1];
    // Half-width: the active zone extends to the outer edges of the outermost loaded strips.
    let half_width = 0.5 * (centres[last] - centres[first] + width);
    // The 5 %; with strips b/100 wide both errors are ≈ 1 % (resolution of the edge).
    assert_relative_eq!(half_width, b, max_relative = 0.05);
    assert_relative_eq!(peak, hertz.peak_pressure_pa(), max_relative = 0.05);
    // Tighter, to catch regressions: the edge is resolved to one strip (1 %), the peak to 0.5 %.
    assert_relative_eq!(half_width, b, max_relative = 0.011);
    assert_relative_eq!(peak, hertz.peak_pressure_pa(), max_relative = 0.005);
    // The whole distribution: p(x) within 2 % of p₀ away from the edges.
    for (i, p) in pressure.iter().enumerate() {
        let x = centres[i];
        if x.abs() < 0.9 * b {
            assert!((p - hertz.pressure_pa(x)).abs() < 0.02 * hertz.peak_pressure_pa());
        }
    }
}
