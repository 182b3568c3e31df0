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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe_bodies::face_gear_fe_compliance;
    use geometry::Design;

    fn drive(float_m: f64) -> FaceGearDrive {
        let text = include_str!("../../../examples/seed-helicopter.toml");
        match Design::from_toml_str(text, "seed-helicopter.toml") {
            Ok(Design::FaceGear(mut d)) => {
                d.misalignment.float_offset_m = float_m;
                d
            }
            other => panic!("seed-helicopter.toml is not a face-gear drive: {other:?}"),
        }
    }

    /// The seed drive with the FE compliance of both bodies (computed once, reused for both
    /// floats and both torques): every position in equilibrium and complementary to 1e-8; at
    /// zero float no unloaded TE. Near zero load (10 N·m) the load centre sits at the TCA
    /// contact radius within one axial strip, at zero float and at 0.1 mm (the contact moves the
    /// way the TCA says). At 400 N·m the loaded band is wider than the TCA point (the gap opens
    /// more slowly outward than inward: measured g_min = 3.9 µm at 6 mm inward, 2.9 µm at 6 mm
    /// outward, and the annulus ends 10 mm inward of L), so the load centre sits outward of the
    /// TCA point; the 0.1 mm float still moves it outward by most of the TCA's shift.
    #[test]
    fn fe_face_gear_cycle_standard_and_floated() {
        // The contact cycle is the subject, on the held-base sector its figures were measured on
        // (the whole face gear is tested in fem/tests/face_gear_whole_body.rs).
        let mesh = crate::mesh::settings::MeshSettings {
            face_gear_model: crate::mesh::settings::BodyModel::Sector,
            ..crate::mesh::settings::MeshSettings::default()
        };
        let t0 = std::time::Instant::now();
        let (pc, fc, stats) = match face_gear_fe_compliance(&drive(0.0), &mesh, 1) {
            Ok(v) => v,
            Err(e) => panic!("{e}"),
        };
        eprintln!(
            "compliance in {:.1} s: patches {:?}, pinion {} dofs, face {} dofs",
            t0.elapsed().as_secs_f64(),
            stats.patches,
            stats.pinion.n_free_dofs,
            stats.gear.n_free_dofs
        );
        let mut centres = Vec::new();
        for torque in [400.0, 10.0] {
            let settings = CycleSettings {
                positions: 4,
                pinion_torque_n_m: torque,
                ..CycleSettings::face_gear_defaults()
            };
            for float in [0.0, 1e-4] {
                let d = drive(float);
                let res = match face_gear_mesh_cycle(&d, &pc, &fc, &settings, &|| {}) {
                    Ok(r) => r,
                    Err(e) => panic!("{e}"),
                };
                let mut lc = 0.0;
                let mut tca = 0.0;
                for r in &res {
                    let b = &r.base;
                    eprintln!(
                        "T {torque} float {float:e}: phase {:.3} k {:.4e} TE0 {:.2e} pairs {} n {} pmax {:.0} MPa R_load {:.5} R_tca {:.5} forces {:?} res {:.1e}",
                        b.mesh_phase, b.k_mesh_n_per_m, b.unloaded_te_m, b.pairs_in_contact,
                        b.candidates, b.max_pressure_pa * 1e-6, r.load_centre_radius_m,
                        r.tca_radius_m, b.tooth_force_n, b.residuals.max()
                    );
                    // The issue's 1e-8 on equilibrium and complementarity.
                    assert!(b.residuals.max() < 1e-8, "{:?}", b.residuals);
                    lc += r.load_centre_radius_m / res.len() as f64;
                    tca += r.tca_radius_m / res.len() as f64;
                    if float == 0.0 {
                        // The aligned drive is conjugate at the TCA point: the first contact
                        // is at θ₀ = 0 up to Newton's tolerance of gap_m (1e-12 m).
                        assert!(b.unloaded_te_m.abs() < 1e-9, "TE0 {}", b.unloaded_te_m);
                    }
                    if torque < 100.0 {
                        // Near zero load the band shrinks onto the unloaded contact: the load
                        // centre within one axial strip (the grid spacing along the face).
                        assert!(
                            (r.load_centre_radius_m - r.tca_radius_m).abs() < r.strip_spacing_m,
                            "load centre {} vs TCA {}",
                            r.load_centre_radius_m,
                            r.tca_radius_m
                        );
                    }
                }
                centres.push((lc, tca));
            }
        }
        let ((lc0, tca0), (lc1, tca1)) = (centres[0], centres[1]);
        eprintln!("400 N·m: load centre {lc0:.5} -> {lc1:.5} m, TCA {tca0:.5} -> {tca1:.5} m");
        eprintln!(
            "10 N·m: load centre {:.5} -> {:.5} m",
            centres[2].0, centres[3].0
        );
        // The seed's TCA: L = 0.200 m aligned, 0.2053 m at 0.1 mm float (the example's comment,
        // L·(1 + float/(r_ps − r_p1))); 0.2 % = 0.4 mm, the TCA's variation over the cycle.
        approx::assert_relative_eq!(tca0, 0.200, max_relative = 2e-3);
        approx::assert_relative_eq!(tca1, 0.2053, max_relative = 2e-3);
        // The float moves the loaded centre outward by at least half the TCA's shift.
        assert!(lc1 - lc0 > 0.5 * (tca1 - tca0), "{lc0} -> {lc1}");
        // Edge contact (issue item 7): over the 32 positions at 400 N·m the leaving pair ends
        // on the face gear's top edge, so some loaded points are edge points (at the top-land
        // height, 1e-9 m), all of them at positions where another pair bears as well (two or,
        // since the entering pair is a candidate before its theoretical start, three pairs;
        // this asserted exactly two while the candidate window left the entering pair out), and
        // they carry a few per cent of the load there, not all of it.
        let settings = CycleSettings {
            pinion_torque_n_m: 400.0,
            ..CycleSettings::face_gear_defaults()
        };
        let d = drive(0.0);
        let res = match face_gear_mesh_cycle(&d, &pc, &fc, &settings, &|| {}) {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        };
        let z_top = d.top_land_z_m();
        let mut edge_positions = 0;
        for r in &res {
            let b = &r.base;
            let total: f64 = b.points.iter().map(|p| p.force_n).sum();
            let on_edge: f64 = b
                .points
                .iter()
                .filter(|p| (p.point_m.z - z_top).abs() < 1e-9)
                .map(|p| p.force_n)
                .sum();
            if on_edge > 0.0 {
                edge_positions += 1;
                assert!(
                    b.pairs_in_contact >= 2,
                    "edge load at phase {}",
                    b.mesh_phase
                );
                assert!(on_edge < 0.5 * total, "edge {on_edge} N of {total} N");
            }
        }
        eprintln!("edge contact at {edge_positions} of 32 positions");
        assert!(
            edge_positions >= 2,
            "edge contact at {edge_positions} positions"
        );
    }
}
