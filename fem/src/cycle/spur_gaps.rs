//! The spur cycle's kinematics and initial gaps ([`super::spur`]): the pair's frames
//! at a mesh position, the pinion's drive-flank points with its tooth modification applied, the
//! gear's tip edge, and the closed-form normal distances between them.
//!
//! # Gaps of the modified pinion (`geometry::modification`)
//!
//! The pinion's flank point at roll t and axial z (from the middle of its face width) moves by
//! −δ(t, z)·n along its outward unit normal n. Its gap to the gear's involute is the exact closed
//! form of `involute_normal_distance` applied to the moved point, and its closing rate
//! a = −∂h/∂φ₁ the central difference of that gap (the point moves rigidly with the pinion), so
//! flank candidates carry the modification exactly, as `geometry`'s unloaded TCA
//! (`SpurPair::modified_gap_m`) does. The gear's tip edge meets the pinion flank at the foot roll
//! t₁ of its normal; the modified flank lies δ(t₁, z) further away along that normal, so
//!
//! ```text
//! h_edge(z) = h_0 + δ(t₁, z)          (first order in δ; the error is O(δ·h/ρ + h·δ'²), which
//!                                       vanishes as the edge closes, h → 0, where it bears)
//! ```
//!
//! with its rate from the central difference of h_0 + δ(t₁(φ₁), z). The removal splits into a
//! profile part and a lead part, δ(t, z) = δ_profile(t) + δ_lead(z), so the axial strip where a
//! unit's gap is smallest is the same at every roll (`Spur::closest_strip_axial_m`).
//!
//! An unmodified pinion (every δ exactly 0) takes the nominal path unchanged, so its tables are
//! bit for bit those of the nominal flanks.
//!
//! # Manufacturing errors (`geometry::errors`)
//!
//! A table with errors spans one pinion revolution, N₁ mesh cycles; each cycle c is solved in the
//! frame of the first (the compliance grids hold the teeth around tooth 0), so the pair frame's
//! pinion tooth k is the pinion's own tooth k − c and gear tooth j the gear's tooth j + c, at
//! the true angles Φ₁ = φ₁ + c·2π/N₁, Φ₂ = φ₂ + c·2π/N₂. Each gap of that tooth pair is taken
//! with the pinion turned by its tooth's error rotation δ₁ = (F_k + n·d₁)/r_b1 and the gear by
//! δ₂ = (F_j − n·d₂)/r_b2 (`ManufacturingErrors::pinion_rotation_rad`, `gear_rotation_rad`):
//! the rigid-body rotation each pitch deviation and each runout implies for that pair. Perfect
//! teeth add exactly 0.

use nalgebra::{Isometry3, Point3, Vector2};

use crate::error::FemError;
use crate::fe_bodies::{GEAR_LOADED_FLANK, PINION_LOADED_FLANK};
use geometry::spur::SpurPair;

pub(crate) fn rotate(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// The kinematics of the pair at one pinion angle.
pub(crate) struct PairFrames {
    pinion: Isometry3<f64>,
    gear_inv: Isometry3<f64>,
}

/// A spur pair with its pitch angles 2π/N₁, 2π/N₂ (rad), for the position loop: the closed-form
/// initial gaps of the spur cycle (module doc).
#[derive(Clone)]
pub struct Spur<'a> {
    pub(crate) pair: &'a SpurPair,
    pub(crate) pinion_pitch: f64,
    pub(crate) gear_pitch: f64,
    /// The mesh cycle c of the pinion revolution being solved (0 without errors; module doc).
    pub(crate) cycle: i64,
}

impl<'a> Spur<'a> {
    /// The pair with its pitch angles 2π/N.
    pub fn new(pair: &'a SpurPair) -> Self {
        Self {
            pair,
            pinion_pitch: 2.0 * std::f64::consts::PI / f64::from(pair.pinion.teeth),
            gear_pitch: 2.0 * std::f64::consts::PI / f64::from(pair.gear.teeth),
            cycle: 0,
        }
    }

    /// The same pair solving mesh cycle `cycle` of the revolution.
    pub(crate) fn at_cycle(&self, cycle: i64) -> Self {
        Self { cycle, ..*self }
    }

    /// The angles (φ₁, φ₂) of the pair frame's pinion tooth k and gear tooth j, turned by the
    /// rotations their manufacturing errors imply (module doc); `phi` itself without errors.
    fn errored(&self, phi: [f64; 2], k: i32, j: i32) -> [f64; 2] {
        let e = &self.pair.errors;
        if e.is_none() {
            return phi;
        }
        let c = self.cycle;
        let c_f = c as f64;
        [
            phi[0] + e.pinion_rotation_rad(i64::from(k) - c, phi[0] + c_f * self.pinion_pitch),
            phi[1] + e.gear_rotation_rad(i64::from(j) + c, phi[1] + c_f * self.gear_pitch),
        ]
    }

    /// Frames with the pinion at φ₁ and the gear at φ₂ (set apart: the rigid approach turns the
    /// pinion alone).
    pub(crate) fn frames(&self, phi1: f64, phi2: f64) -> Result<PairFrames, FemError> {
        let gear = self
            .pair
            .gear_pose(phi2)
            .map_err(|e| FemError::Geometry(e.to_string()))?;
        Ok(PairFrames {
            pinion: self.pair.pinion_pose(phi1),
            gear_inv: gear.inverse(),
        })
    }

    /// The pinion's removal δ(t, z) \[m\] (0 for an unmodified pinion).
    pub(crate) fn removal_m(&self, roll_rad: f64, axial_m: f64) -> f64 {
        let m = &self.pair.pinion_modification;
        if m.is_none() {
            0.0
        } else {
            m.removal_m(roll_rad, axial_m)
        }
    }

    /// The strip among `zs` \[m\] where the lead part of the removal is smallest (the first one
    /// when the pinion has no lead modification): a unit's smallest gap lies on it.
    pub(crate) fn closest_strip_axial_m(&self, zs: &[f64]) -> f64 {
        let t = self.pair.pinion.form_roll_rad();
        zs.iter()
            .copied()
            .fold((f64::INFINITY, 0.0), |best, z| {
                let d = self.removal_m(t, z);
                if d < best.0 {
                    (d, z)
                } else {
                    best
                }
            })
            .1
    }

    /// The modified pinion flank point (tooth k, roll t, axial z) in the pair frame: the nominal
    /// point moved by −δ(t, z)·n.
    pub(crate) fn pinion_point(
        &self,
        f: &PairFrames,
        k: i32,
        roll: f64,
        axial_m: f64,
    ) -> Point3<f64> {
        let (mut p, n) = self.pair.pinion.involute_point(PINION_LOADED_FLANK, roll);
        let delta = self.removal_m(roll, axial_m);
        if delta != 0.0 {
            p -= delta * n;
        }
        let p = rotate(p, f64::from(k) * self.pinion_pitch);
        let x = f.pinion * Point3::new(p.x, p.y, 0.0);
        Point3::new(x.x, x.y, axial_m)
    }

    /// Gear tip-edge point (tooth j) in the pair frame (z = 0).
    pub(crate) fn gear_tip_point(&self, f: &PairFrames, j: i32) -> Point3<f64> {
        let g = &self.pair.gear;
        let (p, _) = g.involute_point(GEAR_LOADED_FLANK, g.tip_roll_rad());
        let p = rotate(p, f64::from(j) * self.gear_pitch);
        f.gear_inv.inverse() * Point3::new(p.x, p.y, 0.0)
    }

    /// Distance of a pair-frame point to gear tooth j's loaded flank, with the foot roll.
    fn to_gear_flank(&self, f: &PairFrames, j: i32, x: &Point3<f64>) -> Option<(f64, f64)> {
        let q = f.gear_inv * x;
        let q = rotate(Vector2::new(q.x, q.y), -f64::from(j) * self.gear_pitch);
        self.pair
            .gear
            .involute_normal_distance(GEAR_LOADED_FLANK, q)
    }

    /// Distance of a pair-frame point to pinion tooth k's nominal loaded (left) flank.
    fn to_pinion_flank(&self, f: &PairFrames, k: i32, x: &Point3<f64>) -> Option<(f64, f64)> {
        let q = f.pinion.inverse() * x;
        let q = rotate(Vector2::new(q.x, q.y), -f64::from(k) * self.pinion_pitch);
        self.pair
            .pinion
            .involute_normal_distance(PINION_LOADED_FLANK, q)
    }

    /// Gap of the modified pinion point (k, t, z) against gear tooth j, with the gear foot roll,
    /// at angles φ = (φ₁, φ₂).
    ///
    /// `phi` = (φ₁, φ₂) the pinion and gear angles (rad), `k` the pinion tooth, `t` the pinion's
    /// roll (rad), `axial_m` the axial position from the middle of the face width (m), `j` the
    /// gear tooth. Returns `Some((h, t₂))`: the normal distance h (m, positive open) of the
    /// pinion's point, moved by its modification −δ(t, z)·n, to gear tooth j's loaded involute,
    /// and the gear roll t₂ (rad) of the foot of that normal; `None` when the normal's foot is
    /// off the gear's involute.
    pub fn pinion_gap(
        &self,
        phi: [f64; 2],
        k: i32,
        t: f64,
        axial_m: f64,
        j: i32,
    ) -> Result<Option<(f64, f64)>, FemError> {
        let phi = self.errored(phi, k, j);
        let f = self.frames(phi[0], phi[1])?;
        let x = self.pinion_point(&f, k, t, axial_m);
        Ok(self.to_gear_flank(&f, j, &x))
    }

    /// Gap of the gear tip edge (tooth j) against pinion tooth k's nominal flank, with the
    /// pinion foot roll. The gear is held: only the pinion frame moves with φ₁.
    pub(crate) fn gear_tip_gap(
        &self,
        phi: [f64; 2],
        k: i32,
        j: i32,
    ) -> Result<Option<(f64, f64)>, FemError> {
        let phi = self.errored(phi, k, j);
        let f = self.frames(phi[0], phi[1])?;
        let x = self.gear_tip_point(&f, j);
        Ok(self.to_pinion_flank(&f, k, &x))
    }

    /// The gear tip edge's gap to the modified flank of pinion tooth k at strip z, and its
    /// closing rate −∂h/∂φ₁ by the central difference of step `eps` \[rad\] (module doc):
    /// (gap \[m\], rate \[m/rad\], foot roll \[rad\]); `None` where the edge has no foot on the
    /// pinion's involute at one of the three angles.
    pub(crate) fn gear_tip_gap_modified(
        &self,
        phi: [f64; 2],
        k: i32,
        j: i32,
        axial_m: f64,
        eps: f64,
    ) -> Result<Option<(f64, f64, f64)>, FemError> {
        let at = |dphi: f64| -> Result<Option<(f64, f64)>, FemError> {
            Ok(self
                .gear_tip_gap([phi[0] + dphi, phi[1]], k, j)?
                .map(|(h, t1)| (h + self.removal_m(t1, axial_m), t1)))
        };
        let (Some((h, t1)), Some((hp, _)), Some((hm, _))) = (at(0.0)?, at(eps)?, at(-eps)?) else {
            return Ok(None);
        };
        Ok(Some((h, (hm - hp) / (2.0 * eps), t1)))
    }
}
