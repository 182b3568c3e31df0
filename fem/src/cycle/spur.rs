//! The mesh stiffness k_m(t) of a spur pair by contact analysis at N positions over one mesh
//! cycle ([`super::table::cycle_table`] writes it as the stiffness table of
//! `docs/dynamics-model.md`).
//!
//! At each position φ₁ = m·(2π/N₁)/N (m = 0..N, pinion turned counter-clockwise, driving with
//! its left flank; the gear held at φ₂ = φ₁·N₁/N₂):
//!
//! 1. every pinion tooth k within ±(⌈ε_α⌉ + 1) pitches against its nearest gear tooth j is a
//!    unit, and so is every gear tooth's tip edge against it; the closest point t₁* of each
//!    flank unit is found on the pinion involute; a unit is a candidate when its clearance
//!    beyond the first contact lies inside the window that the loaded approach sizes
//!    ([`crate::contact::candidate_window`], starting from `initial_window_m`; checked after
//!    the solve: nothing left out can touch);
//! 2. candidate points: a fine grid on the pinion flank, ± `window_half_widths` Hertz half-widths
//!    around t₁* (clipped at the form point and at the tip edge, which is always a candidate) ×
//!    `axial_points` strips over the face width; plus the gear's tip edge against the pinion
//!    flank (loaded teeth touch outside the theoretical path: early entry at the gear tip, late
//!    exit at the pinion tip);
//! 3. initial gap h_i: the signed distance of the point to the mating involute along that
//!    involute's normal, in closed form
//!
//!    ```text
//!    d(Q) = √(|Q|² − r_b²) − r_b·(ψ_b − θ_Q + arccos(r_b/|Q|)),   foot roll t = ψ_b − θ_Q + arccos(r_b/|Q|)
//!    ```
//!
//!    (θ_Q the polar angle of Q from the tooth's axis, ψ_b the half base thickness angle; d = 0
//!    on the involute, > 0 outside the material), and the rigid approach per unit pinion
//!    rotation a_i = −∂h_i/∂φ₁ (central difference, ε = 1e-6 rad, error O(ε²));
//! 4. the compliance: each body's coarse flank compliance interpolated at the points, with the
//!    half-space near-field correction ([`crate::contact::FlankCompliance`]);
//! 5. the exact contact solution ([`crate::contact::solve_contact`]) with Σ a_i p_i = T_p, and
//!
//! ```text
//! k_m = T_p / (r_b1² · (θ − θ₀)),   θ₀ = min_i h_i / a_i      (dynamics.md; the gear held)
//! TE_loaded = r_b1·θ,  TE_unloaded = r_b1·θ₀                  (along the line of action, m)
//! ```
//!
//! Sources: Conry & Seireg (1971); Vijayakar (1991); Litvin & Fuentes (2004) §10.3 (involute).

use nalgebra::Point3;
use rayon::prelude::*;

use super::spur_gaps::Spur;
use super::{
    position_result, solve_included, Candidate, CycleGrids, CycleSettings, Placement,
    PositionResult,
};
use crate::contact::candidate_window::{solve_in_window, WindowUnit};
use crate::contact::{CandidateOnGrids, FlankCompliance};
use crate::error::FemError;
use crate::minimum::brent_minimum;
use geometry::spur::SpurPair;

/// A flank faces the point it is measured from when the signed distance along its normal is
/// above −0.1 module: far beyond any unloaded overlap of conjugate involutes (none), far short of
/// the −1.5 modules or so at which a point sits behind the next tooth's flank (the normal-distance
/// formula is signed over the whole plane, so the nearest gear tooth is the one with the smallest
/// distance that is not behind it).
const FACING_OVERLAP_MODULES: f64 = 0.1;

/// A unit of the candidate window: pinion tooth k's flank against gear tooth j (closest point
/// t*), or gear tooth j's tip edge against pinion tooth k (foot roll t₁).
struct SpurUnit {
    pinion_tooth: i32,
    gear_tooth: i32,
    gap_m: f64,
    approach_m_per_rad: f64,
    tip_edge_roll_rad: Option<f64>,
    closest_roll_rad: f64,
}

/// Hertz half-width estimate [m] for the whole torque on one pair at the pitch point.
fn hertz_half_width_estimate(
    pair: &SpurPair,
    torque_n_m: f64,
    youngs_pa: f64,
    poisson: f64,
) -> f64 {
    let rb1 = pair.pinion.base_radius_m();
    let alpha = pair.pinion.pressure_angle_rad;
    let rho1 = pair.pinion.pitch_radius_m() * alpha.sin();
    let rho2 = pair.gear.pitch_radius_m() * alpha.sin();
    let r_star = rho1 * rho2 / (rho1 + rho2);
    let e_star = youngs_pa / (2.0 * (1.0 - poisson * poisson));
    let p = torque_n_m / rb1 / pair.pinion.face_width_m;
    (4.0 * p * r_star / (std::f64::consts::PI * e_star)).sqrt()
}

/// Solves the contact at every position (in parallel) for a spur pair with the coarse flank
/// compliances of the pinion and the gear. The pinion grid's teeth must cover every pinion tooth
/// that comes within the gap window over the cycle, the gear's likewise (tooth indices as in the
/// geometry's frames: tooth k turned by k·2π/N counter-clockwise).
///
/// # Errors
/// [`FemError::InvalidSetting`] for settings out of range, [`FemError::InvalidContactProblem`]
/// when a needed tooth is not in a grid or no pair is within the gap window, and the contact
/// solver's errors with the position index.
pub fn spur_mesh_cycle(
    pair: &SpurPair,
    pinion: &FlankCompliance,
    gear: &FlankCompliance,
    youngs_pa: f64,
    poisson: f64,
    settings: &CycleSettings,
) -> Result<Vec<PositionResult>, FemError> {
    spur_mesh_cycle_with_progress(pair, pinion, gear, youngs_pa, poisson, settings, &|| {})
}

/// [`spur_mesh_cycle`] calling `progress` once after each solved position (from rayon's
/// threads).
///
/// # Errors
/// As [`spur_mesh_cycle`].
pub fn spur_mesh_cycle_with_progress(
    pair: &SpurPair,
    pinion: &FlankCompliance,
    gear: &FlankCompliance,
    youngs_pa: f64,
    poisson: f64,
    settings: &CycleSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<PositionResult>, FemError> {
    // A pair with manufacturing errors is solved over one pinion revolution (super::spur_gaps).
    let all: Vec<usize> = (0..settings.positions * pair.errors.table_cycles()).collect();
    spur_positions(
        pair, pinion, gear, youngs_pa, poisson, settings, &all, progress,
    )
}

/// The positions `indices` (m at φ₁ = m·(2π/N₁)/N, N = `settings.positions`; past N they run
/// into the following mesh cycles of a revolution) of [`spur_mesh_cycle`] alone, in parallel:
/// what refines the loaded TE's extremes between a cycle's positions
/// ([`crate::lte_extrema`]).
///
/// # Errors
/// As [`spur_mesh_cycle`].
#[allow(clippy::too_many_arguments)]
pub fn spur_positions(
    pair: &SpurPair,
    pinion: &FlankCompliance,
    gear: &FlankCompliance,
    youngs_pa: f64,
    poisson: f64,
    settings: &CycleSettings,
    indices: &[usize],
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<PositionResult>, FemError> {
    settings.check(1)?;
    let spur = Spur::new(pair);
    let b = hertz_half_width_estimate(pair, settings.pinion_torque_n_m, youngs_pa, poisson);
    let lc_p = pinion.coarse_half_space();
    let lc_g = gear.coarse_half_space();
    indices
        .par_iter()
        .map(|&m| {
            let r = solve_position(&spur, pinion, gear, &lc_p, &lc_g, b, settings, m);
            progress();
            r
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn solve_position(
    spur: &Spur<'_>,
    pinion: &FlankCompliance,
    gear: &FlankCompliance,
    lc_p: &nalgebra::DMatrix<f64>,
    lc_g: &nalgebra::DMatrix<f64>,
    hertz_b: f64,
    settings: &CycleSettings,
    m: usize,
) -> Result<PositionResult, FemError> {
    let pair = spur.pair;
    let p1 = &pair.pinion;
    let g2 = &pair.gear;
    // Cycle c of a revolution is solved in the first cycle's frame (super::spur_gaps).
    let cycle = m / settings.positions;
    let spur = &spur.at_cycle(cycle as i64);
    let phi1 = (m % settings.positions) as f64 * spur.pinion_pitch / settings.positions as f64;
    let phi2 = phi1 / pair.ratio();
    let eps = 1e-6;
    let at = [phi1, phi2];
    let plus = [phi1 + eps, phi2];
    let minus = [phi1 - eps, phi2];
    let (tf1, ta1) = (p1.form_roll_rad(), p1.tip_roll_rad());
    let (tf2, ta2) = (g2.form_roll_rad(), g2.tip_roll_rad());
    let rb1 = p1.base_radius_m();
    let face = p1.face_width_m.min(g2.face_width_m);
    let nz = settings.axial_points;
    let dz = face / nz as f64;
    let zs: Vec<f64> = (0..nz)
        .map(|l| -0.5 * face + (l as f64 + 0.5) * dz)
        .collect();
    // The strip where a unit's gap is smallest (the modification's lead part is least there;
    // super::spur_gaps).
    let z_unit = spur.closest_strip_axial_m(&zs);
    let bad = |reason: String| FemError::InvalidContactProblem {
        position: m,
        reason,
    };
    let kmax = pair
        .contact_ratio()
        .map_err(|e| FemError::Geometry(e.to_string()))?
        .ceil() as i32
        + 1;
    let weights = |body: &FlankCompliance, tooth: i32, t: f64, z: f64, who: &str| {
        body.weights(tooth, t, z).ok_or_else(|| {
            bad(format!(
                "{who} tooth {tooth} is not in the compliance grid {:?}",
                body.teeth
            ))
        })
    };
    let on_grids = |k: i32, j: i32| {
        pinion.weights(k, tf1, 0.0).is_some() && gear.weights(j, tf2, 0.0).is_some()
    };
    // The units of the candidate window (crate::contact::candidate_window): each pinion tooth's
    // flank against its nearest gear tooth, and each gear tooth's tip edge against each pinion
    // flank, with their smallest gap and closing rate.
    let mut units: Vec<SpurUnit> = Vec::new();
    for k in -kmax..=kmax {
        // (A) the pinion flank against the nearest gear tooth: coarse scan, then Brent.
        let samples = 60;
        let mut best: Option<(f64, f64, i32)> = None; // (gap, t1, j)
        for s in 0..=samples {
            let t = tf1 + (ta1 - tf1) * s as f64 / samples as f64;
            for j in -kmax - 2..=kmax + 2 {
                if let Some((d, t2)) = spur.pinion_gap(at, k, t, z_unit, j)? {
                    let facing = d > -FACING_OVERLAP_MODULES * p1.module_m;
                    if facing && t2 >= tf2 && t2 <= ta2 && best.is_none_or(|b| d < b.0) {
                        best = Some((d, t, j));
                    }
                }
            }
        }
        if let Some((_, t0, j)) = best {
            // Brent's method (crate::minimum) on the two scan intervals about the best sample,
            // to 1e-8 of the roll range.
            let step = (ta1 - tf1) / samples as f64;
            let (lo, hi) = ((t0 - step).max(tf1), (t0 + step).min(ta1));
            let mut gap_at = |t: f64| -> Result<f64, FemError> {
                Ok(match spur.pinion_gap(at, k, t, z_unit, j)? {
                    Some((d, t2)) if t2 >= tf2 && t2 <= ta2 => d,
                    _ => f64::INFINITY,
                })
            };
            let g0 = gap_at(t0)?;
            let tstar = brent_minimum(&mut gap_at, lo, hi, (t0, g0), 1e-8 * (ta1 - tf1))?.x;
            let h = spur.pinion_gap(at, k, tstar, z_unit, j)?.map(|v| v.0);
            let hp = spur.pinion_gap(plus, k, tstar, z_unit, j)?.map(|v| v.0);
            let hm = spur.pinion_gap(minus, k, tstar, z_unit, j)?.map(|v| v.0);
            if let (Some(h), Some(hp), Some(hm)) = (h, hp, hm) {
                units.push(SpurUnit {
                    pinion_tooth: k,
                    gear_tooth: j,
                    gap_m: h,
                    approach_m_per_rad: (hm - hp) / (2.0 * eps),
                    tip_edge_roll_rad: None,
                    closest_roll_rad: tstar,
                });
            }
        }
        // (C) the gear tip edge against this pinion tooth.
        for j in -kmax - 2..=kmax + 2 {
            let Some((h, t1)) = spur.gear_tip_gap(at, k, j)? else {
                continue;
            };
            if t1 < tf1 || t1 > ta1 || h <= -FACING_OVERLAP_MODULES * p1.module_m {
                continue;
            }
            let Some((h, a, _)) = spur.gear_tip_gap_modified(at, k, j, z_unit, eps)? else {
                continue;
            };
            units.push(SpurUnit {
                pinion_tooth: k,
                gear_tooth: j,
                gap_m: h,
                approach_m_per_rad: a,
                tip_edge_roll_rad: Some(t1),
                closest_roll_rad: t1,
            });
        }
    }
    // The candidate points of unit u (one near-field group per unit).
    let w = settings.window_half_widths * hertz_b;
    let du = 2.0 * w / (settings.profile_points - 1) as f64;
    let unit_candidates = |group: usize, u: &SpurUnit| -> Result<Vec<Candidate>, FemError> {
        let (k, j) = (u.pinion_tooth, u.gear_tooth);
        let mut cands = Vec::new();
        let f = spur.frames(phi1, phi2)?;
        if let Some(t1) = u.tip_edge_roll_rad {
            let x = spur.gear_tip_point(&f, j);
            for &z in &zs {
                // The modified pinion flank's gap and rate at this strip (super::spur_gaps).
                let Some((gap_m, approach_m_per_rad, _)) =
                    spur.gear_tip_gap_modified(at, k, j, z, eps)?
                else {
                    continue;
                };
                cands.push(Candidate {
                    gap_m,
                    approach_m_per_rad,
                    grid: CandidateOnGrids {
                        pinion_weights: weights(pinion, k, t1, z, "pinion")?,
                        gear_weights: weights(gear, j, ta2, z, "gear")?,
                        group,
                        local_m: [0.5 * rb1 * t1 * t1, z],
                        patch_m: [du, dz],
                        profile_row: None,
                    },
                    point_m: Point3::new(x.x, x.y, z),
                    pinion_tooth: k,
                    face_radius_m: None,
                });
            }
            return Ok(cands);
        }
        // A fine grid about the closest point ± the profile window (clipped at the form point;
        // the pinion tip edge when the window reaches it).
        let tstar = u.closest_roll_rad;
        let s_star = 0.5 * rb1 * tstar * tstar;
        let s_tip = 0.5 * rb1 * ta1 * ta1;
        let s_form = 0.5 * rb1 * tf1 * tf1;
        // Each point of the fine grid keeps its index i on the profile (s = s_star − w + i·du):
        // the strips are rows of one lattice, whose near-field terms are evaluated once per
        // row pair and index difference (crate::contact::candidate_compliance). The tip edge is
        // off the lattice.
        let mut svals: Vec<(f64, Option<i64>)> = (0..settings.profile_points)
            .map(|i| (s_star - w + i as f64 * du, Some(i as i64)))
            .filter(|&(s, _)| s >= s_form && s < s_tip - 0.25 * du)
            .collect();
        if s_star + w >= s_tip - 0.25 * du {
            svals.push((s_tip, None)); // the tip edge
        }
        for &(s, lattice_index) in &svals {
            let t = (2.0 * s / rb1).sqrt();
            // Each strip's own modified point (super::spur_gaps): its gap, foot and rate.
            for (row, &z) in zs.iter().enumerate() {
                let Some((h, t2)) = spur.pinion_gap(at, k, t, z, j)? else {
                    continue;
                };
                if t2 < tf2 || t2 > ta2 {
                    continue;
                }
                let hp = spur.pinion_gap(plus, k, t, z, j)?.map(|v| v.0);
                let hm = spur.pinion_gap(minus, k, t, z, j)?.map(|v| v.0);
                let (Some(hp), Some(hm)) = (hp, hm) else {
                    continue;
                };
                let a = (hm - hp) / (2.0 * eps);
                cands.push(Candidate {
                    gap_m: h,
                    approach_m_per_rad: a,
                    grid: CandidateOnGrids {
                        pinion_weights: weights(pinion, k, t, z, "pinion")?,
                        gear_weights: weights(gear, j, t2, z, "gear")?,
                        group,
                        local_m: [s, z],
                        patch_m: [du, dz],
                        profile_row: lattice_index.map(|i| (row, i)),
                    },
                    point_m: spur.pinion_point(&f, k, t, z),
                    pinion_tooth: k,
                    face_radius_m: None,
                });
            }
        }
        Ok(cands)
    };
    let window_units: Vec<WindowUnit> = units
        .iter()
        .map(|u| WindowUnit {
            gap_m: u.gap_m,
            approach_m_per_rad: u.approach_m_per_rad,
            eligible: on_grids(u.pinion_tooth, u.gear_tooth),
        })
        .collect();
    let mut unit_cands: Vec<Option<Vec<Candidate>>> = vec![None; units.len()];
    let grids = CycleGrids {
        pinion: pinion.on_grid(lc_p),
        gear: gear.on_grid(lc_g),
        near_field: settings.near_field_correction,
    };
    let build = |i: usize| unit_candidates(i, &units[i]);
    let empty = || {
        bad(format!(
            "no tooth pair within the window at φ₁ = {phi1} rad"
        ))
    };
    let solve = |included: &[bool]| {
        solve_included(
            included,
            &mut unit_cands,
            &build,
            &empty,
            &grids,
            settings.pinion_torque_n_m,
            &settings.contact,
            m,
        )
    };
    let ((sol, cands), window) =
        solve_in_window(&window_units, rb1, settings.initial_window_m, m, solve)?;
    position_result(
        &cands,
        &sol,
        window,
        settings.pinion_torque_n_m,
        rb1,
        Placement {
            position: m,
            mesh_phase: m as f64 / settings.positions as f64,
            pinion_angle_rad: phi1,
            pairs_considered: [-kmax, kmax],
        },
    )
}
