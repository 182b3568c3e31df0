//! Exact solution of the contact problem by a primal active-set method (Lawson–Hanson type,
//! extended with the balance constraint), with a dense Cholesky factorisation of the active block
//! kept up to date as points join and leave ([`super::active_factor`]).
//!
//! ```text
//! on an active set A (points in contact, g_A = 0):
//!     C_AA p_A − δ a_A = −h_A,   a_Aᵀ p_A = L
//! ⇒   u = C_AA⁻¹ a_A,  v = C_AA⁻¹ h_A,  δ = (L + a_Aᵀ v) / (a_Aᵀ u),  p_A = δ u − v
//! ```
//!
//! The iterate stays primal feasible (p ≥ 0, aᵀp = L) and optimal on its face. A point whose gap
//! after deformation is negative joins A (the most penetrated ones first); if the new face
//! optimum has a non-positive force, the step is cut back to the first force that reaches zero
//! and that point leaves A. The objective ½pᵀCp + hᵀp decreases strictly at every change of A, so
//! no set repeats and the method ends after finitely many steps with the exact solution (Lawson &
//! Hanson, *Solving Least Squares Problems*, 1974, ch. 23; Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., §16.5). At the end every condition is re-evaluated with the full
//! matrix ([`ContactProblem::residuals`]).

use nalgebra::DVector;

use super::active_factor::ActiveFactor;
use super::problem::{ContactProblem, ContactSolution};
use crate::error::FemError;

/// Settings of the active-set solver.
#[derive(Debug, Clone, Copy)]
pub struct ContactSettings {
    /// A gap counts as penetrating when g_i < −gap_tolerance_rel · max|C p|. Dimensionless.
    pub gap_tolerance_rel: f64,
    /// The solution is accepted when every residual of [`ContactProblem::residuals`] is below
    /// this. Dimensionless.
    pub residual_tolerance: f64,
    /// Upper bound on active-set changes; `None` means 20 n + 100.
    pub max_iterations: Option<usize>,
    /// How many penetrating points may join the active set at once (≥ 1).
    pub max_additions_per_step: usize,
}

impl Default for ContactSettings {
    fn default() -> Self {
        Self {
            // 1e-11: far below the 1e-8 acceptance, far above the round-off of a Cholesky solve
            // of a well-scaled n ≤ 10⁴ system (≈ n·1e-16·cond).
            gap_tolerance_rel: 1e-11,
            residual_tolerance: 1e-8,
            max_iterations: None,
            max_additions_per_step: 16,
        }
    }
}

/// Optimum (p_A, δ) on the face A of `factor` (C_AA = L·Lᵀ), or `None` if aᵀ·C_AA⁻¹·a is not
/// positive.
fn face_optimum(problem: &ContactProblem, factor: &ActiveFactor) -> Option<(DVector<f64>, f64)> {
    let active = &factor.active;
    let a_a: Vec<f64> = active
        .iter()
        .map(|&i| problem.approach_per_unit[i])
        .collect();
    let h_a: Vec<f64> = active.iter().map(|&i| problem.initial_gap_m[i]).collect();
    let u = factor.solve(&a_a);
    let v = factor.solve(&h_a);
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let au = dot(&a_a, &u);
    if au.is_nan() || au <= 0.0 {
        return None;
    }
    let delta = (problem.load + dot(&a_a, &v)) / au;
    Some((
        DVector::from_iterator(u.len(), u.iter().zip(&v).map(|(u, v)| u * delta - v)),
        delta,
    ))
}

fn validate(problem: &ContactProblem, position: usize) -> Result<(), FemError> {
    let n = problem.len();
    let bad = |reason: String| Err(FemError::InvalidContactProblem { position, reason });
    if n == 0 {
        return bad("no candidate points".into());
    }
    let (r, c) = problem.compliance_m_per_n.shape();
    if r != n || c != n || problem.approach_per_unit.len() != n {
        return bad(format!(
            "sizes disagree: compliance {r}×{c}, gaps {n}, approach weights {}",
            problem.approach_per_unit.len()
        ));
    }
    if !(problem.load.is_finite() && problem.load > 0.0) {
        return bad(format!("load must be finite and > 0, got {}", problem.load));
    }
    if let Some(i) = problem.initial_gap_m.iter().position(|x| !x.is_finite()) {
        return bad(format!("initial gap {i} is {}", problem.initial_gap_m[i]));
    }
    if let Some(i) = problem
        .approach_per_unit
        .iter()
        .position(|x| !x.is_finite())
    {
        return bad(format!(
            "approach weight {i} is {}",
            problem.approach_per_unit[i]
        ));
    }
    if problem.compliance_m_per_n.iter().any(|x| !x.is_finite()) {
        return bad("compliance matrix has a non-finite entry".into());
    }
    Ok(())
}

/// Solve the contact problem exactly. `position` only labels errors (the mesh-position index).
///
/// # Errors
/// - [`FemError::InvalidContactProblem`] for inconsistent sizes, a non-positive load, non-finite
///   input, or no point with a positive approach weight (no point can carry the load);
/// - [`FemError::ContactNotPositiveDefinite`] if an active block of C is not positive definite;
/// - [`FemError::ContactNotConverged`] if the iteration limit is reached or the final residuals
///   exceed `settings.residual_tolerance`.
pub fn solve_contact(
    problem: &ContactProblem,
    settings: &ContactSettings,
    position: usize,
) -> Result<ContactSolution, FemError> {
    validate(problem, position)?;
    let n = problem.len();
    let h = &problem.initial_gap_m;
    let a = &problem.approach_per_unit;
    let c = &problem.compliance_m_per_n;
    let max_iterations = settings.max_iterations.unwrap_or(20 * n + 100);

    // Start: the point that closes first under the rigid approach carries all the load.
    let first = (0..n)
        .filter(|&i| a[i] > 0.0)
        .min_by(|&i, &j| (h[i] / a[i]).total_cmp(&(h[j] / a[j])))
        .ok_or_else(|| FemError::InvalidContactProblem {
            position,
            reason: "no candidate point has a positive approach weight".into(),
        })?;
    let not_pd = |factor: &ActiveFactor| FemError::ContactNotPositiveDefinite {
        position,
        active_points: factor.active.len() + 1,
    };
    // The active set A, in the order of its Cholesky factor (kept up to date as points join
    // and leave: super::active_factor).
    let mut factor = ActiveFactor::default();
    if !factor.join(c, first) {
        return Err(not_pd(&factor));
    }
    let mut force = DVector::zeros(n);
    force[first] = problem.load / a[first];
    let mut in_set = vec![false; n];
    in_set[first] = true;
    let mut approach = (h[first] + c[(first, first)] * force[first]) / a[first];
    let mut iterations = 0usize;

    loop {
        // Gaps with the full matrix (C p only over the active columns).
        let mut cp = DVector::zeros(n);
        for &j in &factor.active {
            cp.axpy(force[j], &c.column(j), 1.0);
        }
        let gap = h + &cp - a * approach;
        let tol = settings.gap_tolerance_rel * cp.amax().max(f64::MIN_POSITIVE);
        let mut violators: Vec<usize> = (0..n).filter(|&i| !in_set[i] && gap[i] < -tol).collect();
        if violators.is_empty() {
            break;
        }
        violators.sort_by(|&i, &j| gap[i].total_cmp(&gap[j]));
        let mut batch = settings.max_additions_per_step.max(1).min(violators.len());
        loop {
            let old_factor = factor.clone();
            let old_force = force.clone();
            let old_approach = approach;
            if !factor.join_many(c, &violators[..batch]) {
                return Err(not_pd(&factor));
            }
            for &j in &violators[..batch] {
                in_set[j] = true;
            }
            // Inner loop: move toward the face optimum, dropping forces that reach zero.
            loop {
                iterations += 1;
                if iterations > max_iterations {
                    let (_, res) = problem.residuals(&force, approach);
                    return Err(FemError::ContactNotConverged {
                        position,
                        iterations,
                        residual: res.max(),
                    });
                }
                let (z, delta) =
                    face_optimum(problem, &factor).ok_or(FemError::ContactNotPositiveDefinite {
                        position,
                        active_points: factor.active.len(),
                    })?;
                if z.iter().all(|&zi| zi > 0.0) {
                    for (k, &i) in factor.active.iter().enumerate() {
                        force[i] = z[k];
                    }
                    approach = delta;
                    break;
                }
                // Step length to the first force that reaches zero.
                let mut alpha = 1.0f64;
                for (k, &i) in factor.active.iter().enumerate() {
                    if z[k] <= 0.0 {
                        let pi = force[i];
                        let t = if pi - z[k] > 0.0 {
                            pi / (pi - z[k])
                        } else {
                            0.0
                        };
                        alpha = alpha.min(t);
                    }
                }
                for (k, &i) in factor.active.iter().enumerate() {
                    force[i] += alpha * (z[k] - force[i]);
                }
                approach += alpha * (delta - approach);
                // Leave: every point whose force reached zero (within round-off of the step),
                // the last first so that the positions of the others stay valid.
                let p_scale = force.amax();
                for k in (0..factor.active.len()).rev() {
                    let i = factor.active[k];
                    let keep = force[i] > 1e-14 * p_scale;
                    if !keep {
                        force[i] = 0.0;
                        in_set[i] = false;
                        factor.leave(k);
                    }
                }
            }
            let mut sorted_new = factor.active.clone();
            sorted_new.sort_unstable();
            let mut sorted_old = old_factor.active.clone();
            sorted_old.sort_unstable();
            if sorted_new != sorted_old || batch == 1 {
                break;
            }
            // The batch made no progress (every new point left at once): restore and add only
            // the most penetrated point, which Lawson–Hanson guarantees to enter.
            factor = old_factor;
            force = old_force;
            approach = old_approach;
            in_set.iter_mut().for_each(|x| *x = false);
            for &i in &factor.active {
                in_set[i] = true;
            }
            batch = 1;
        }
    }

    let (gap_m, residuals) = problem.residuals(&force, approach);
    if residuals.max().is_nan() || residuals.max() > settings.residual_tolerance {
        return Err(FemError::ContactNotConverged {
            position,
            iterations,
            residual: residuals.max(),
        });
    }
    let mut active = factor.active;
    active.sort_unstable();
    Ok(ContactSolution {
        force_n: force,
        approach,
        gap_m,
        active,
        iterations,
        residuals,
    })
}
