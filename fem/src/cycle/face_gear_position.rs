//! One position of the face-gear FE cycle ([`super::face_gear`]): the tooth pairs that
//! can bear, their candidate points, the exact contact solution and the check that nothing left
//! out could have touched.
//!
//! Pair k is pinion tooth k with face tooth k at φ₁ + k·2π/N₁ (k = 0 enters at phase 0, k = −1
//! is the next to enter, k = 1 the one before it). Each pair is cut into units
//! ([`crate::contact::candidate_window`]): axial strips at spacing Δz through the pair's TCA
//! point z* (or the closed-form contact where the TCA has no solution), each with its smallest
//! unloaded gap over the whole active profile (pinion form to tip, so the pinion's tip edge is
//! seen), and the face gear's top edge every ≈ Δz of radius against the pair's pinion flank. Which
//! units are candidates is decided by the loaded deflection, never by the theoretical engagement
//! interval:
//!
//! ```text
//! strips and edges:  c_u = r_b1·(h_u/a_u − θ₀) < w, the window widened until c_u > Δ for all
//!                    units left out (candidate_window::solve_in_window), Δ = r_b1·(θ − θ₀)
//! pairs:             the pairs inside the engagement interval and one more on each side; while
//!                    the outermost pair on a side has a unit with c_u ≤ Δ, the next pair on that
//!                    side joins (and the position is solved again if one of its units can touch)
//! ```
//!
//! so the considered pairs end on each side with a pair that cannot touch. A pair further out is
//! a further pitch from its engagement; the tests check on the seed drive that its clearance is
//! above Δ as well (`fem/tests/face_gear_contact_window.rs`). The face gear is held at the TCA
//! angle φ₂ of the first pair to touch among the pairs inside the engagement interval
//! (`geometry`'s rule, as in [`crate::reference::analytic::face_gear`]).

use nalgebra::{DMatrix, Point3, Vector3};
use std::collections::BTreeMap;
use std::f64::consts::PI;

use super::face_gear::FacePositionResult;
use super::modified_gaps::{edge_shaper_removal_m, modified_edge_gap, nominal_offset_m};
use super::CycleSettings;
use super::{position_result, solve_included, Candidate, CycleGrids, Placement};
use crate::contact::candidate_window::{clearance_m, solve_in_window, WindowUnit};
use crate::contact::{CandidateOnGrids, FaceFlankCompliance, FlankCompliance};
use crate::error::FemError;
use crate::fe_bodies::FACE_GEAR_LOADED_SIDE;
use crate::minimum::scan_minimum;
use geometry::{FaceGearDrive, GapRoot, ToothSide, TopEdgeGap};

mod units;

/// A flank candidate's foot within this height of the top land is on the top edge \[m\]:
/// far above Newton's 1e-12 m, far below a profile patch (≈ 0.1 mm).
const EDGE_TOLERANCE_M: f64 = 1e-9;

/// φ₁ step of the top-edge candidates' central difference \[rad\] (the flank candidates take
/// the geometry's closed-form rate dg/dφ₁).
const EDGE_RATE_STEP_RAD: f64 = 1e-6;

/// The face gear's top edge of tooth 0 in S_2 at the sampled radii (radius, point), and their
/// spacing, the same at every position.
pub(crate) struct TopEdge<'a> {
    pub(crate) points: &'a [(f64, Vector3<f64>)],
    pub(crate) spacing_m: f64,
}

/// The data of a position that do not change with the pairs considered.
pub(crate) struct PositionInputs<'a> {
    pub(crate) drive: &'a FaceGearDrive,
    pub(crate) pinion: &'a FlankCompliance,
    pub(crate) face: &'a FaceFlankCompliance,
    pub(crate) lc_p: &'a DMatrix<f64>,
    pub(crate) lc_g: &'a DMatrix<f64>,
    pub(crate) engagement: (f64, f64),
    pub(crate) edges: &'a TopEdge<'a>,
    pub(crate) settings: &'a CycleSettings,
}

/// What a unit is: an axial strip through z with its smallest gap at roll t, or a top-edge point.
#[derive(Debug, Clone, Copy)]
enum UnitKind {
    Strip { axial_m: f64, roll_rad: f64 },
    Edge { radius_m: f64, edge: TopEdgeGap },
}

/// One unit of a pair: its smallest gap, its closing rate (sign of the geometry's dg/dφ₁, before
/// the loaded sense σ is applied) and where it is.
#[derive(Debug, Clone, Copy)]
struct Unit {
    pair: i32,
    gap_m: f64,
    rate_m_per_rad: f64,
    kind: UnitKind,
    eligible: bool,
}

/// The position's fixed quantities, derived once.
struct Frame<'a> {
    inp: &'a PositionInputs<'a>,
    m: usize,
    side: ToothSide,
    phi1: f64,
    phi2: f64,
    pitch1: f64,
    rb1: f64,
    tf: f64,
    ta: f64,
    dz: f64,
    du: f64,
    window_half_m: f64,
    last: std::cell::Cell<Option<GapRoot>>,
    /// The mesh cycle c of the pinion revolution (0 without errors): pair k is then the
    /// pinion's tooth k − c with the face gear's tooth k − c (see [`Frame::errored`]).
    cycle: i64,
}

impl Frame<'_> {
    fn bad(&self, reason: String) -> FemError {
        FemError::InvalidContactProblem {
            position: self.m,
            reason,
        }
    }

    /// The angles (φ₁, φ₂) at which pair k's gaps are taken: the position's, each member turned
    /// by the rigid rotation its tooth's manufacturing errors imply
    /// (`geometry::ManufacturingErrors`). Cycle c of a revolution is solved in the first cycle's
    /// frame (the compliance grids hold the teeth around pair 0), at the true angles
    /// Φ = φ + c·2π/N, where pair k holds the pinion's tooth k − c and the face gear's tooth
    /// k − c. Perfect teeth: the position's angles, exactly.
    fn errored(&self, k: i32, phi1: f64) -> (f64, f64) {
        let e = &self.inp.drive.errors;
        if e.is_none() {
            return (phi1, self.phi2);
        }
        let c = self.cycle;
        let tooth = i64::from(k) - c;
        let pitch2 = 2.0 * PI / f64::from(self.inp.drive.face_gear.teeth);
        (
            phi1 + e.pinion_rotation_rad(tooth, phi1 + c as f64 * self.pitch1),
            self.phi2 + e.gear_rotation_rad(tooth, self.phi2 + c as f64 * pitch2),
        )
    }

    /// The gap root of pinion point (z, t) of pair k at the position, between the modified
    /// flanks (`geometry`'s `modified_gap_root`: the nominal root with δ_p − δ_s added; the
    /// nominal one when no flank is modified); each query starts Newton from the root of the one
    /// before (the root does not depend on it).
    fn root_at(&self, k: i32, z: f64, t: f64) -> Option<GapRoot> {
        let (phi1, phi2) = self.errored(k, self.phi1);
        let root = self
            .inp
            .drive
            .modified_gap_root(self.side, -k, k, phi1, phi2, z, t, self.last.get())
            .ok()
            .flatten()
            .filter(|r| r.gap_m.is_finite() && r.gap_rate_m_per_rad.is_finite());
        if root.is_some() {
            self.last.set(root);
        }
        root
    }

    fn in_grids(&self, k: i32) -> bool {
        let n2 = self.inp.drive.face_gear.teeth as i32;
        self.inp.pinion.teeth.contains(&k)
            && self
                .inp
                .face
                .teeth
                .iter()
                .any(|t| t.rem_euclid(n2) == k.rem_euclid(n2))
    }

    /// The strip reference z* of pair k: its TCA contact, else the closed form (exact aligned),
    /// else mid face; and the TCA contact's face radius when it has one.
    fn pair_reference(&self, k: i32) -> (f64, Option<f64>) {
        let drive = self.inp.drive;
        let phi1k = self.phi1 + self.pitch1 * f64::from(k);
        let half = 0.5 * drive.pinion.face_width_m;
        match drive.solve_contact(self.side, phi1k, None, None) {
            Ok(c) => (c.pinion_axial_m.clamp(-half, half), Some(c.face_radius_m)),
            Err(_) => (
                drive
                    .parallel_axis_contact(self.side, phi1k)
                    .map_or(0.0, |x| x[0])
                    .clamp(-half, half),
                None,
            ),
        }
    }
}

/// The face-gear angle φ₂ of the position: the TCA angle of the first pair to touch among the
/// pairs in active contact inside the engagement interval.
fn held_face_angle(inp: &PositionInputs<'_>, phi1: f64, pitch1: f64) -> Option<(f64, Vec<i32>)> {
    let drive = inp.drive;
    let side = FACE_GEAR_LOADED_SIDE;
    let (ea, eb) = inp.engagement;
    let n2 = f64::from(drive.face_gear.teeth);
    let span = ((eb - ea) / pitch1).ceil() as i32 + 1;
    let mut phi2: Option<f64> = None;
    let mut inside = Vec::new();
    for k in -span..=span {
        let phi1k = phi1 + pitch1 * f64::from(k);
        if phi1k < ea - 1e-12 || phi1k > eb + 1e-12 {
            continue;
        }
        inside.push(k);
        let Ok(c) = drive.solve_contact(side, phi1k, None, None) else {
            continue;
        };
        if !c.active {
            continue;
        }
        let v = c.phi2_rad - 2.0 * PI * f64::from(k) / n2;
        phi2 = Some(match (phi2, side) {
            (None, _) => v,
            (Some(p), ToothSide::Right) => p.min(v),
            (Some(p), ToothSide::Left) => p.max(v),
        });
    }
    phi2.map(|p| (p, inside))
}

/// Solves position m of the cycle (see the module doc).
pub(crate) fn solve_position(
    inp: &PositionInputs<'_>,
    m: usize,
) -> Result<FacePositionResult, FemError> {
    let drive = inp.drive;
    let settings = inp.settings;
    let side = FACE_GEAR_LOADED_SIDE;
    let p1 = &drive.pinion;
    let pitch1 = 2.0 * PI / f64::from(p1.teeth);
    let rb1 = p1.base_radius_m();
    let face_b = p1.face_width_m;
    let phase = m as f64 / settings.positions as f64;
    // Cycle c of a revolution (a drive with manufacturing errors) is solved in the first
    // cycle's frame (Frame::errored).
    let cycle = m / settings.positions;
    let phi1 = inp.engagement.0 + (phase - cycle as f64) * pitch1;
    let Some((phi2, inside)) = held_face_angle(inp, phi1, pitch1) else {
        return Err(FemError::InvalidContactProblem {
            position: m,
            reason: format!("no tooth pair in active contact at φ₁ = {phi1} rad"),
        });
    };
    // Hertz half-width estimate: the pinion (ρ = r_p sin α) on a flat flank, the whole normal
    // load on a quarter of the face width (the profile window only needs its order).
    let e = drive.material.youngs_modulus_pa;
    let nu = drive.material.poisson_ratio;
    let e_star = e / (2.0 * (1.0 - nu * nu));
    let force = settings.pinion_torque_n_m / rb1;
    let rho = p1.pitch_radius_m() * p1.pressure_angle_rad.sin();
    let hertz_b = (4.0 * force / (0.25 * face_b) * rho / (PI * e_star)).sqrt();
    let w = settings.window_half_widths * hertz_b;
    let fr = Frame {
        inp,
        m,
        side,
        phi1,
        phi2,
        pitch1,
        rb1,
        tf: p1.form_roll_rad(),
        ta: p1.tip_roll_rad(),
        dz: face_b / settings.axial_points as f64,
        du: 2.0 * w / (settings.profile_points - 1) as f64,
        window_half_m: w,
        last: std::cell::Cell::new(None),
        cycle: cycle as i64,
    };
    // The pairs inside the engagement interval and one more on each side.
    let (mut lo, mut hi) = match (inside.first(), inside.last()) {
        (Some(&a), Some(&b)) => (a - 1, b + 1),
        _ => return Err(fr.bad("no pair inside the engagement interval".into())),
    };
    let mut units: Vec<Unit> = Vec::new();
    let mut pair_tca: BTreeMap<i32, f64> = BTreeMap::new();
    let mut add_pair = |k: i32, units: &mut Vec<Unit>| -> Result<(), FemError> {
        let (z_star, tca) = fr.pair_reference(k);
        if let Some(r) = tca {
            pair_tca.insert(k, r);
        }
        units.extend(fr.pair_units(k, z_star)?);
        Ok(())
    };
    for k in lo..=hi {
        add_pair(k, &mut units)?;
    }
    // The loaded sense σ (θ below is measured in it): −1 when +φ₁ closes the loaded flank, +1
    // when +φ₁ opens it (the right flank of the seed), taken at the unit of smallest gap so
    // that a = −σ·∂h/∂φ₁ > 0 there.
    let sigma = match units
        .iter()
        .filter(|u| inside.contains(&u.pair))
        .min_by(|x, y| x.gap_m.total_cmp(&y.gap_m))
    {
        Some(u) if u.rate_m_per_rad > 0.0 => -1.0,
        Some(_) => 1.0,
        None => return Err(fr.bad("no flank unit on the pairs in contact".into())),
    };
    // Candidates of each unit, built when the unit first joins the window.
    let mut unit_cands: Vec<Option<Vec<Candidate>>> = Vec::new();
    let grids = CycleGrids {
        pinion: inp.pinion.on_grid(inp.lc_p),
        gear: inp.face.on_grid(inp.lc_g),
        near_field: inp.settings.near_field_correction,
    };
    let empty = || {
        fr.bad(format!(
            "no candidate point within the window at φ₁ = {phi1} rad"
        ))
    };
    let mut solved = None;
    for _ in 0..=p1.teeth {
        unit_cands.resize(units.len(), None);
        let window_units: Vec<WindowUnit> = units
            .iter()
            .map(|u| WindowUnit {
                gap_m: u.gap_m,
                approach_m_per_rad: -sigma * u.rate_m_per_rad,
                eligible: u.eligible,
            })
            .collect();
        let build = |i: usize| fr.unit_candidates(&units[i], i, sigma);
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
        let ((sol, cands), check) =
            solve_in_window(&window_units, rb1, settings.initial_window_m, m, solve)?;
        // The outermost pair on each side must be one that cannot touch; else the next pair
        // joins, and the position is solved again if one of its units can touch.
        let pair_clearance = |units: &[Unit], k: i32| {
            units
                .iter()
                .filter(|u| u.pair == k)
                .map(|u| {
                    clearance_m(
                        u.gap_m,
                        -sigma * u.rate_m_per_rad,
                        check.first_contact_rad,
                        rb1,
                    )
                })
                .fold(f64::INFINITY, f64::min)
        };
        let mut resolve = false;
        while pair_clearance(&units, lo) <= check.loaded_approach_m {
            lo -= 1;
            add_pair(lo, &mut units)?;
            if pair_clearance(&units, lo) <= check.loaded_approach_m {
                resolve = true;
                break;
            }
        }
        while pair_clearance(&units, hi) <= check.loaded_approach_m {
            hi += 1;
            add_pair(hi, &mut units)?;
            if pair_clearance(&units, hi) <= check.loaded_approach_m {
                resolve = true;
                break;
            }
        }
        if !resolve {
            solved = Some((sol, cands, check));
            break;
        }
    }
    let Some((sol, cands, check)) = solved else {
        return Err(fr.bad(format!(
            "the pairs that can touch did not close within {} pairs",
            p1.teeth
        )));
    };
    let base = position_result(
        &cands,
        &sol,
        check,
        settings.pinion_torque_n_m,
        rb1,
        Placement {
            position: m,
            mesh_phase: phase,
            pinion_angle_rad: phi1,
            pairs_considered: [lo, hi],
        },
    )?;
    // The face-gear radius of the load centre, Σ f_i R_i / Σ f_i over the loaded points.
    let (mut fsum, mut frad): (f64, f64) = (0.0, 0.0);
    for (i, c) in cands.iter().enumerate() {
        let f = sol.force_n[i];
        if f > 0.0 {
            fsum += f;
            frad += f * c.face_radius_m.unwrap_or(0.0);
        }
    }
    let tca = base
        .tooth_force_n
        .iter()
        .filter_map(|&(k, f)| pair_tca.get(&k).map(|&r| (f, r)))
        .fold((0.0, 0.0), |acc, (f, r)| (acc.0 + f, acc.1 + f * r));
    Ok(FacePositionResult {
        base,
        load_centre_radius_m: frad / fsum,
        tca_radius_m: tca.1 / tca.0,
        strip_spacing_m: fr.dz,
        face_gear_angle_rad: phi2,
    })
}
