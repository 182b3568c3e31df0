//! The discrete contact problem of the influence-coefficient method and its solution.
//!
//! ```text
//! unknowns   p_i ≥ 0   contact force at candidate point i              [N]
//!            δ         rigid approach (pinion rotation θ_p, or a translation)
//! gap        g_i = h_i + Σ_j C_ij p_j − δ·a_i ≥ 0                        [m]
//! contact    p_i · g_i = 0                                              (complementarity)
//! balance    Σ_i a_i · p_i = L                                          (moment or force balance)
//! ```
//!
//! `h_i` is the initial (unloaded) separation along the contact normal at point i, `C` the summed
//! compliance of both bodies along the contact normals (C = C_pinion + C_gear, symmetric positive
//! definite), `a_i` the rigid approach of point i per unit δ. By virtual work the same `a_i` is the
//! lever arm of a unit normal force at i about the pinion axis when δ = θ_p (a_i in m/rad, L the
//! torque in N·m), or the direction cosine of the normal when δ is a translation (a_i
//! dimensionless, L a force in N). With `a` shared by the gap and the balance, the problem is the
//! strictly convex quadratic programme of Conry & Seireg (1971):
//!
//! ```text
//! minimise ½ pᵀ C p + hᵀ p   subject to p ≥ 0, aᵀ p = L
//! ```
//!
//! whose Karush–Kuhn–Tucker conditions are exactly the conditions above, δ being the multiplier of
//! the balance and g the multipliers of p ≥ 0. Its solution is unique.
//!
//! Sources: T. F. Conry, A. Seireg, J. Appl. Mech. 38 (1971) 387–392; S. Vijayakar, Int. J. Numer.
//! Methods Eng. 31 (1991) 525–545.

use nalgebra::{DMatrix, DVector};

/// One contact problem (one mesh position).
#[derive(Debug, Clone)]
pub struct ContactProblem {
    /// C: summed normal compliance of both bodies at the candidate points [m/N], n × n, symmetric
    /// positive definite.
    pub compliance_m_per_n: DMatrix<f64>,
    /// h: initial separation along the contact normal at each candidate point \[m\] (negative =
    /// rigid-body interference).
    pub initial_gap_m: DVector<f64>,
    /// a: rigid approach of each point per unit δ; also the weight of its force in the balance
    /// (lever arm in m/rad when δ is a rotation).
    pub approach_per_unit: DVector<f64>,
    /// L: the load the contact forces carry, Σ a_i p_i = L (torque in N·m or force in N); > 0.
    pub load: f64,
}

/// Residuals of the contact conditions, evaluated from scratch with the full matrix after the
/// solve: the proof that the returned solution solves the problem.
///
/// ```text
/// s_g                 = max_i |(C p)_i|                      (elastic deflection scale)
/// equilibrium_rel     = |Σ a_i p_i − L| / |L|
/// penetration_rel     = max(0, −min_i g_i) / s_g
/// complementarity_rel = max_i p_i |g_i| / (max_i p_i · s_g)
/// negative_force_rel  = max(0, −min_i p_i) / max_i p_i
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactResiduals {
    /// Relative error of the balance Σ a_i p_i = L.
    pub equilibrium_rel: f64,
    /// Largest penetration (negative gap) relative to the deflection scale.
    pub penetration_rel: f64,
    /// Largest p_i·|g_i| relative to max p · deflection scale.
    pub complementarity_rel: f64,
    /// Largest negative force relative to the largest force (0 by construction).
    pub negative_force_rel: f64,
}

impl ContactResiduals {
    /// The largest of the four residuals.
    pub fn max(&self) -> f64 {
        self.equilibrium_rel
            .max(self.penetration_rel)
            .max(self.complementarity_rel)
            .max(self.negative_force_rel)
    }
}

/// The solution of a [`ContactProblem`].
#[derive(Debug, Clone)]
pub struct ContactSolution {
    /// p: contact force at each candidate point \[N\] (0 off contact).
    pub force_n: DVector<f64>,
    /// δ: the rigid approach (pinion rotation in rad when `a` are lever arms).
    pub approach: f64,
    /// g: gap after deformation \[m\] (0 in contact, ≥ 0 elsewhere).
    pub gap_m: DVector<f64>,
    /// Indices of the points in contact (p_i > 0), ascending.
    pub active: Vec<usize>,
    /// Number of active-set changes (subproblem solves).
    pub iterations: usize,
    /// The residuals that prove the solution.
    pub residuals: ContactResiduals,
}

impl ContactProblem {
    /// Number of candidate points.
    pub fn len(&self) -> usize {
        self.initial_gap_m.len()
    }

    /// True if there are no candidate points.
    pub fn is_empty(&self) -> bool {
        self.initial_gap_m.is_empty()
    }

    /// Evaluate the residuals of a candidate solution (p, δ) with the full matrix.
    pub fn residuals(
        &self,
        force_n: &DVector<f64>,
        approach: f64,
    ) -> (DVector<f64>, ContactResiduals) {
        let cp = &self.compliance_m_per_n * force_n;
        let gap = &self.initial_gap_m + &cp - &self.approach_per_unit * approach;
        let s_g = cp.amax().max(f64::MIN_POSITIVE);
        let p_max = force_n.max().max(f64::MIN_POSITIVE);
        let balance = self.approach_per_unit.dot(force_n);
        let equilibrium_rel = (balance - self.load).abs() / self.load.abs();
        let penetration_rel = (-gap.min()).max(0.0) / s_g;
        let complementarity_rel = force_n
            .iter()
            .zip(gap.iter())
            .map(|(p, g)| p.abs() * g.abs())
            .fold(0.0, f64::max)
            / (p_max * s_g);
        let negative_force_rel = (-force_n.min()).max(0.0) / p_max;
        (
            gap,
            ContactResiduals {
                equilibrium_rel,
                penetration_rel,
                complementarity_rel,
                negative_force_rel,
            },
        )
    }
}
