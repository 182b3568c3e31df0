//! The FE mesh stiffness k_m(t) of a face-gear drive (spur pinion on a shaper-generated face
//! gear) by contact analysis at N positions over one mesh cycle, for any float.
//!
//! The method of [`super::spur`] (the spur pair), with the face gear's localized
//! contact:
//!
//! 1. positions φ₁ = a + (m/N)·2π/N₁ (a: the start of the geometry's engagement interval, so
//!    phase 0 is where a new pair enters); the face gear at the TCA's φ₂ of the first pair to
//!    touch (`geometry`'s rule, as in [`crate::reference::analytic::face_gear`]), then held;
//! 2. pairs: pair k (pinion tooth k, face tooth k, at φ₁ + k·2π/N₁) is considered when it lies
//!    inside the engagement interval, or is the next on either side, and further out for as
//!    long as the outermost pair considered could touch under the load
//!    (`cycle/face_gear_position.rs`): loaded teeth enter early at the pinion tip and leave late
//!    over the face gear's top edge;
//! 3. candidate points on the pinion flank (roll t, axial z): axial strips at spacing
//!    Δz = b/`axial_points` through the pair's TCA contact z* (the grid follows the contact
//!    across the face width); in each strip the roll t_min(z) of the smallest gap (scan +
//!    Brent's method), and the strip is a candidate when its clearance beyond the first contact
//!    is inside the window that the loaded approach sizes
//!    ([`crate::contact::candidate_window`], starting from `initial_window_m`); in a kept strip
//!    `profile_points` points evenly in arc length s = r_b t²/2 over ± `window_half_widths`
//!    Hertz half-widths about t_min (clipped at the form point; the pinion's tip edge is a
//!    candidate when the window reaches it); a point whose foot lies on the face gear's top
//!    edge is left to the edge candidates of 4;
//! 4. the gap h_i = [`FaceGearDrive::gap_root`] (along the pinion normal; none above the top
//!    land) and the rigid approach a_i = −σ·∂h_i/∂φ₁ in closed form (face gear held), σ = ±1
//!    the sense of pinion rotation that closes the loaded flank (θ below is measured in that
//!    sense: σ = +1 when ∂h/∂φ₁ < 0); and the face gear's top edge every ≈ Δz of radius against each pinion flank
//!    ([`FaceGearDrive::face_top_edge_gap_at`] from edge points found once per cycle, its a_i
//!    by central difference, ε = 1e-6 rad), a near-field group of its own;
//! 5. compliance: the pinion's coarse FE flank compliance ([`crate::contact::flank_fe`], the
//!    pinion is a spur gear) at (k, t, z); the face-gear sector's FE compliance at its flank
//!    facets ([`FaceFlankCompliance`], [`crate::contact::face_flank_fe`]) at the mating point P₁ + h·n₁ taken into S₂ (radius and
//!    height, which do not depend on the tooth's turn); both computed once, reused for every
//!    position and every float, and interpolated with the half-space near field by
//!    [`crate::contact::candidate_compliance`];
//! 6. the exact contact solution ([`crate::contact::solve_contact`]) with Σ a_i p_i = T_p,
//!    checked: no unit left out has a clearance below the loaded approach r_b1·(θ − θ₀)
//!    ([`super::PositionResult::window`]), and
//!
//! ```text
//! k_m = T_p / (r_b1² · (θ − θ₀)),   θ₀ = min_i h_i / a_i      (dynamics.md; face gear held)
//! R_load = Σ p_i R_i / Σ p_i                                   (face-gear radius of the load centre)
//! ```
//!
//! Sources: Conry & Seireg (1971); Vijayakar (1991); Litvin & Fuentes (2004) ch. 18–19 (face
//! gears, TCA).

use nalgebra::Vector3;
use rayon::prelude::*;

use super::face_gear_position::{solve_position, PositionInputs, TopEdge};
use super::{CycleSettings, PositionResult};
use crate::contact::{FaceFlankCompliance, FlankCompliance};
use crate::error::FemError;
use crate::fe_bodies::FACE_GEAR_LOADED_SIDE;
use geometry::FaceGearDrive;

/// One solved face-gear position.
#[derive(Debug, Clone)]
pub struct FacePositionResult {
    /// The position as the spur table has it (pinion teeth = pair indices k).
    pub base: PositionResult,
    /// Face-gear radius of the load centre, Σ p_i R_i / Σ p_i \[m\].
    pub load_centre_radius_m: f64,
    /// Face-gear radius of the TCA contact of the loaded pairs, weighted by their loads \[m\].
    pub tca_radius_m: f64,
    /// Axial strip spacing Δz \[m\].
    pub strip_spacing_m: f64,
    /// The face-gear angle φ₂ at which the position holds the face gear \[rad\]: the TCA angle of
    /// the first pair to touch (what places the face gear in S_f, e.g. for the VTK fields).
    pub face_gear_angle_rad: f64,
}

/// Solves the contact at every position (in parallel) of a face-gear drive with the FE
/// compliances of [`crate::fe_bodies::face_gear_fe_compliance`] (any float: the bodies do not depend on it).
///
/// # Errors
/// [`FemError::InvalidSetting`] for settings out of range, [`FemError::Geometry`] when the
/// geometry finds no engagement, [`FemError::InvalidContactProblem`] for a pair outside the
/// compliance grids or a position without candidates, and the contact solver's errors.
pub fn face_gear_mesh_cycle(
    drive: &FaceGearDrive,
    pinion: &FlankCompliance,
    face: &FaceFlankCompliance,
    settings: &CycleSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<FacePositionResult>, FemError> {
    // A drive with manufacturing errors is solved over one pinion revolution.
    let all: Vec<usize> = (0..settings.positions * drive.errors.table_cycles()).collect();
    face_gear_positions(drive, pinion, face, settings, &all, progress)
}

/// The positions `indices` (m at phase m/N, N = `settings.positions`; past N they run into the
/// following mesh cycles of a revolution) of [`face_gear_mesh_cycle`] alone, in parallel: what
/// refines the loaded TE's extremes between a cycle's positions ([`crate::lte_extrema`]).
///
/// # Errors
/// As [`face_gear_mesh_cycle`].
pub fn face_gear_positions(
    drive: &FaceGearDrive,
    pinion: &FlankCompliance,
    face: &FaceFlankCompliance,
    settings: &CycleSettings,
    indices: &[usize],
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<FacePositionResult>, FemError> {
    settings.check(2)?;
    let geo = |e: geometry::GeometryError| FemError::Geometry(e.to_string());
    let (a, b) = drive
        .engagement_interval(FACE_GEAR_LOADED_SIDE)
        .map_err(geo)?;
    let lc_p = pinion.coarse_half_space();
    let lc_g = face.coarse_half_space();
    // The face gear's top edge at radii every ≈ Δz across the annulus (the pinion axis runs
    // along the face-gear radius), in S_2: the same at every position, so found once.
    let (r_in, r_out) = (
        drive.face_gear.inner_radius_m,
        drive.face_gear.outer_radius_m,
    );
    let dz = drive.pinion.face_width_m / settings.axial_points as f64;
    let n_r = ((r_out - r_in) / dz).ceil().max(1.0) as usize;
    let dr = (r_out - r_in) / n_r as f64;
    let edge_points: Vec<(f64, Vector3<f64>)> = (0..=n_r)
        .map(|ir| r_in + dr * ir as f64)
        .filter_map(|r| {
            Some((
                r,
                drive.face_top_edge_point_m(FACE_GEAR_LOADED_SIDE, r).ok()?,
            ))
        })
        .collect();
    let edges = TopEdge {
        points: &edge_points,
        spacing_m: dr,
    };
    let inputs = PositionInputs {
        drive,
        pinion,
        face,
        lc_p: &lc_p,
        lc_g: &lc_g,
        engagement: (a, b),
        edges: &edges,
        settings,
    };
    indices
        .par_iter()
        .map(|&m| {
            let r = solve_position(&inputs, m);
            progress();
            r
        })
        .collect()
}
