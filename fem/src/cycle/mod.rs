//! The mesh cycles: the mesh stiffness k_m(t) of a gear pair by contact analysis at N positions
//! over one mesh cycle, from the flank compliances of both FE bodies ([`crate::fe_bodies`]),
//! computed once and reused at every position, float and torque.
//!
//! | module | what it is |
//! |---|---|
//! | [`spur`] | the spur pair's cycle: candidates on the whole active flank and both tip edges, gaps in closed form |
//! | [`face_gear`] | the face-gear drive's cycle: axial strips through the TCA point, the pinion's tip edge and the face gear's top edge, gaps from `geometry` |
//! | [`table`] | the stiffness table of a solved cycle (`docs/dynamics-model.md`) |
//! | [`grid_forces`] | a solved position's contact forces on a body's compliance-grid loads (for the stresses and the fields) |
//! | [`spur_gaps`] | the spur pair's frames at a position and its closed-form initial gaps, with tooth modifications and manufacturing errors |
//! | [`settings`] | [`CycleSettings`]: the position loop's settings, the same type for both cycles, each with its defaults |
//! | [`PositionResult`] | one solved position, the same for both cycles |
//!
//! Both cycles solve each position the same way once their candidate points are known (this
//! module): the contact problem of the candidates ([`crate::contact::candidate_compliance`] on
//! both bodies' grids), its exact solution ([`crate::contact::solve_contact`]) inside the
//! candidate window ([`crate::contact::candidate_window`]), and
//!
//! ```text
//! k_m = T_p / (r_b1² · (θ − θ₀)),   θ₀ = min_i h_i / a_i      (dynamics.md; the gear held)
//! TE_loaded = r_b1·θ,  TE_unloaded = r_b1·θ₀                  (along the line of action, m)
//! ```
//!
//! Sources: Conry & Seireg (1971); Vijayakar (1991).

use nalgebra::{DVector, Point3};

use crate::contact::candidate_window::{WindowCheck, WindowSolve};
use crate::contact::{
    candidate_compliance, solve_contact, BodyGridCompliance, CandidateOnGrids, ContactProblem,
    ContactResiduals, ContactSettings, ContactSolution,
};
use crate::error::FemError;

pub mod face_gear;
mod face_gear_position;
pub mod grid_forces;
mod modified_gaps;
pub mod settings;
pub mod spur;
pub mod spur_gaps;
pub mod table;

pub use settings::CycleSettings;

/// One loaded contact point of a solved position (for export).
#[derive(Debug, Clone)]
pub struct ContactPointResult {
    /// Position in the pair's frame \[m\].
    pub point_m: Point3<f64>,
    /// Contact force \[N\].
    pub force_n: f64,
    /// Mean pressure on the point's patch \[Pa\].
    pub pressure_pa: f64,
    /// Pinion tooth index.
    pub pinion_tooth: i32,
    /// Where the point sits on both bodies' coarse flank grids (its force on grid point a of a
    /// body is force_n · w_a): what maps the contact back onto the FE bodies.
    pub grid: CandidateOnGrids,
}

/// The solution at one mesh position.
#[derive(Debug, Clone)]
pub struct PositionResult {
    /// Position index m.
    pub position: usize,
    /// Mesh phase m/N, dimensionless.
    pub mesh_phase: f64,
    /// Pinion rotation φ₁ \[rad\] (with manufacturing errors, in the first mesh cycle's frame:
    /// the true angle is φ₁ + ⌊mesh_phase⌋·2π/N₁).
    pub pinion_angle_rad: f64,
    /// k_m [N/m].
    pub k_mesh_n_per_m: f64,
    /// Unloaded transmission error r_b1·θ₀ \[m\].
    pub unloaded_te_m: f64,
    /// Loaded transmission error r_b1·θ \[m\].
    pub loaded_te_m: f64,
    /// Normal force carried by each pinion tooth (k, N), for every candidate pair.
    pub tooth_force_n: Vec<(i32, f64)>,
    /// Tooth pairs carrying load.
    pub pairs_in_contact: usize,
    /// Largest contact pressure \[Pa\].
    pub max_pressure_pa: f64,
    /// Candidate points.
    pub candidates: usize,
    /// Active-set iterations.
    pub iterations: usize,
    /// Residuals of the contact conditions.
    pub residuals: ContactResiduals,
    /// The loaded points.
    pub points: Vec<ContactPointResult>,
    /// The candidate window and its check: no unit left out could touch.
    pub window: WindowCheck,
    /// The first and last pair (pinion tooth) considered.
    pub pairs_considered: [i32; 2],
}

/// One candidate contact point of either cycle: its initial gap, its rigid approach per unit
/// pinion rotation, where it sits on both bodies' grids and in the pair's frame, and the pinion
/// tooth (the face gear's pair k) it belongs to.
#[derive(Debug, Clone)]
pub(crate) struct Candidate {
    /// Initial gap h_i \[m\], > 0 open.
    pub(crate) gap_m: f64,
    /// Rigid approach a_i per unit pinion rotation \[m/rad\].
    pub(crate) approach_m_per_rad: f64,
    /// The point on both bodies' coarse flank grids.
    pub(crate) grid: CandidateOnGrids,
    /// The point in the pair's frame \[m\].
    pub(crate) point_m: Point3<f64>,
    /// Pinion tooth k (the face-gear cycle's pair k).
    pub(crate) pinion_tooth: i32,
    /// The face-gear radius of the point \[m\] (face-gear cycle; `None` for a spur pair).
    pub(crate) face_radius_m: Option<f64>,
}

/// Both bodies' grids for [`candidate_compliance`] and whether the near field is added.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CycleGrids<'a> {
    /// The pinion's share.
    pub(crate) pinion: BodyGridCompliance<'a>,
    /// The gear's (face gear's) share.
    pub(crate) gear: BodyGridCompliance<'a>,
    /// Add the half-space near-field correction.
    pub(crate) near_field: bool,
}

/// The contact problem of the candidates: [`candidate_compliance`] on both bodies' grids, the
/// initial gaps, the approaches and the pinion torque as the load.
fn assemble(cands: &[Candidate], grids: &CycleGrids<'_>, torque_n_m: f64) -> ContactProblem {
    let n = cands.len();
    let on_grids: Vec<CandidateOnGrids> = cands.iter().map(|c| c.grid.clone()).collect();
    let c = candidate_compliance(&on_grids, grids.pinion, grids.gear, grids.near_field);
    ContactProblem {
        compliance_m_per_n: c,
        initial_gap_m: DVector::from_iterator(n, cands.iter().map(|c| c.gap_m)),
        approach_per_unit: DVector::from_iterator(n, cands.iter().map(|c| c.approach_m_per_rad)),
        load: torque_n_m,
    }
}

/// One solve of [`crate::contact::candidate_window::solve_in_window`]: the candidates of the
/// included units (each unit's built once, by `build`, when it first joins), their contact
/// problem solved exactly, and the first contact θ₀ = min_i h_i/a_i over the closing ones.
///
/// # Errors
/// `empty()` when no included unit has a candidate, and the contact solver's errors with the
/// position index `m`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_included(
    included: &[bool],
    unit_cands: &mut [Option<Vec<Candidate>>],
    build: &dyn Fn(usize) -> Result<Vec<Candidate>, FemError>,
    empty: &dyn Fn() -> FemError,
    grids: &CycleGrids<'_>,
    torque_n_m: f64,
    contact: &ContactSettings,
    m: usize,
) -> Result<WindowSolve<(ContactSolution, Vec<Candidate>)>, FemError> {
    let mut cands = Vec::new();
    for (i, _) in included.iter().enumerate().filter(|(_, &inc)| inc) {
        if unit_cands[i].is_none() {
            unit_cands[i] = Some(build(i)?);
        }
        cands.extend(unit_cands[i].iter().flatten().cloned());
    }
    if cands.is_empty() {
        return Err(empty());
    }
    let problem = assemble(&cands, grids, torque_n_m);
    let sol = solve_contact(&problem, contact, m)?;
    let theta0 = (0..cands.len())
        .filter(|&i| problem.approach_per_unit[i] > 0.0)
        .map(|i| problem.initial_gap_m[i] / problem.approach_per_unit[i])
        .fold(f64::INFINITY, f64::min);
    Ok(WindowSolve {
        theta0_rad: theta0,
        theta_rad: sol.approach,
        solution: (sol, cands),
    })
}

/// Where a solved position sits in its cycle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placement {
    /// Position index m.
    pub(crate) position: usize,
    /// Mesh phase m/N.
    pub(crate) mesh_phase: f64,
    /// Pinion rotation φ₁ \[rad\].
    pub(crate) pinion_angle_rad: f64,
    /// The first and last pair considered.
    pub(crate) pairs_considered: [i32; 2],
}

/// The result of a solved position from its candidates, the contact solution and the window
/// check: k_m = T_p/(r_b1²·(θ − θ₀)), the TEs r_b1·θ₀ and r_b1·θ, the force on each pinion tooth,
/// the loaded points with their mean patch pressure f/(Δs·Δz).
///
/// # Errors
/// [`FemError::InvalidContactProblem`] when the loaded rotation beyond first contact θ − θ₀ is
/// not positive.
pub(crate) fn position_result(
    cands: &[Candidate],
    sol: &ContactSolution,
    window: WindowCheck,
    torque_n_m: f64,
    rb1: f64,
    at: Placement,
) -> Result<PositionResult, FemError> {
    let theta0 = window.first_contact_rad;
    let dtheta = sol.approach - theta0;
    if dtheta.is_nan() || dtheta <= 0.0 {
        return Err(FemError::InvalidContactProblem {
            position: at.position,
            reason: format!("loaded rotation {dtheta} rad beyond first contact is not positive"),
        });
    }
    let mut tooth_force: Vec<(i32, f64)> = Vec::new();
    let mut points = Vec::new();
    let mut max_p: f64 = 0.0;
    let mut loaded = std::collections::BTreeSet::new();
    for (i, c) in cands.iter().enumerate() {
        let f = sol.force_n[i];
        match tooth_force.iter_mut().find(|(t, _)| *t == c.pinion_tooth) {
            Some(e) => e.1 += f,
            None => tooth_force.push((c.pinion_tooth, f)),
        }
        if f > 0.0 {
            let p = f / (c.grid.patch_m[0] * c.grid.patch_m[1]);
            max_p = max_p.max(p);
            loaded.insert(c.pinion_tooth);
            points.push(ContactPointResult {
                point_m: c.point_m,
                force_n: f,
                pressure_pa: p,
                pinion_tooth: c.pinion_tooth,
                grid: c.grid.clone(),
            });
        }
    }
    tooth_force.sort_by_key(|t| t.0);
    Ok(PositionResult {
        position: at.position,
        mesh_phase: at.mesh_phase,
        pinion_angle_rad: at.pinion_angle_rad,
        k_mesh_n_per_m: torque_n_m / (rb1 * rb1 * dtheta),
        unloaded_te_m: rb1 * theta0,
        loaded_te_m: rb1 * sol.approach,
        tooth_force_n: tooth_force,
        pairs_in_contact: loaded.len(),
        max_pressure_pa: max_p,
        candidates: cands.len(),
        iterations: sol.iterations,
        residuals: sol.residuals,
        points,
        window,
        pairs_considered: at.pairs_considered,
    })
}
