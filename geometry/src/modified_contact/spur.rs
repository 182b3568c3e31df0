//! The modified spur pair: its pinion's relieved tooth surface, the gap between the modified
//! flanks and the unloaded TE from the point of least separation (see [`super`]).

use nalgebra::{Point3, Vector2};
use std::f64::consts::PI;

use super::{apply_to_involute_surface, least_gap_over_flank, UnloadedContact, UnloadedTe};
use crate::error::{GeometryError, Result};
use crate::spur::{SpurPair, ToothSide};
use crate::surface::ToothSurface;

impl SpurPair {
    /// The pinion's tooth surface with its modification applied (the nominal one when there
    /// is none), as [`crate::spur::SpurGearDesign::tooth_surface`].
    ///
    /// # Errors
    /// As [`crate::spur::SpurGearDesign::tooth_surface`].
    pub fn modified_pinion_tooth_surface(
        &self,
        rows: usize,
        points_per_segment: usize,
    ) -> Result<ToothSurface> {
        let mut s = self.pinion.tooth_surface(rows, points_per_segment)?;
        apply_to_involute_surface(
            &mut s,
            &self.pinion_modification,
            self.pinion.base_radius_m(),
        );
        Ok(s)
    }

    /// The gap along the gear's involute normal from the modified drive flank (left) of pinion
    /// tooth `pinion_tooth` at (z, t) to the loaded flank of the gear tooth facing it (its left
    /// flank in its own frame, which the pair's pose turns by π),
    /// pinion at `phi1_rad`, gear at `phi2_rad`: the exact closed form of
    /// [`crate::spur::SpurGearDesign::involute_normal_distance`] (positive: apart). `None`
    /// where the foot of that normal lies off the gear's involute (below its form point or
    /// above its tip).
    /// Returns (gap, gear radius of the foot).
    pub fn modified_gap_m(
        &self,
        pinion_tooth: i32,
        phi1_rad: f64,
        phi2_rad: f64,
        axial_m: f64,
        roll_rad: f64,
    ) -> Result<Option<(f64, f64)>> {
        let n1 = f64::from(self.pinion.teeth);
        let n2 = f64::from(self.gear.teeth);
        let side = ToothSide::Left;
        let (p, n) = self.pinion.involute_point(side, roll_rad);
        let delta = self.pinion_modification.removal_m(roll_rad, axial_m);
        let q1 = p - delta * n;
        // The pinion tooth turned by its errors' rotation (module doc).
        let dphi1 = self
            .errors
            .pinion_rotation_rad(i64::from(pinion_tooth), phi1_rad);
        let pose = self.pinion_pose(phi1_rad + dphi1 + 2.0 * PI * f64::from(pinion_tooth) / n1);
        let q_pair = pose * Point3::new(q1.x, q1.y, 0.0);
        let mut q = self.gear_pose(phi2_rad)?.inverse() * q_pair;
        // The gear tooth whose left (loaded) flank faces q: polar angle from +y toward +x in
        // (2π(i−1)/N2, 2πi/N2] (the space to the left of tooth i).
        let pitch2 = 2.0 * PI / n2;
        let i = (q.x.atan2(q.y) / pitch2).ceil();
        if !self.errors.is_none() {
            // That tooth (the gear's tooth −i, counted counter-clockwise) turned by its errors'
            // rotation in the gear's sense of rotation.
            let dphi2 = self.errors.gear_rotation_rad(-(i as i64), phi2_rad);
            q = self.gear_pose(phi2_rad + dphi2)?.inverse() * q_pair;
        }
        let (s, c) = (i * pitch2).sin_cos();
        // Rotating counter-clockwise by 2πi/N2 lowers the polar angle (measured clockwise from
        // +y) by as much.
        let qr = Vector2::new(c * q.x - s * q.y, s * q.x + c * q.y);
        let Some((g, foot)) = self.gear.involute_normal_distance(ToothSide::Left, qr) else {
            return Ok(None);
        };
        if foot < self.gear.form_roll_rad() || foot > self.gear.tip_roll_rad() {
            return Ok(None);
        }
        let rb = self.gear.base_radius_m();
        Ok(Some((g, rb * (1.0 + foot * foot).sqrt())))
    }

    /// Unloaded TE of the modified drive flanks over `cycles` mesh cycles at
    /// `positions_per_cycle` positions from φ1 = 0 (module doc): the gear at the conjugate
    /// φ2 = (N1/N2)·φ1, the separation minimised over pinion teeth −3..3 and their active flank.
    ///
    /// # Errors
    /// [`GeometryError::NotConverged`] if a position has no pinion point facing the gear's
    /// involute.
    pub fn unloaded_te(&self, positions_per_cycle: usize, cycles: usize) -> Result<UnloadedTe> {
        let n1 = f64::from(self.pinion.teeth);
        let n2 = f64::from(self.gear.teeth);
        let pitch1 = 2.0 * PI / n1;
        let (tf, ta) = (self.pinion.form_roll_rad(), self.pinion.tip_roll_rad());
        let b = self.pinion.face_width_m;
        let total = positions_per_cycle.max(1) * cycles.max(1);
        let mut points = Vec::with_capacity(total);
        for j in 0..total {
            let phi1 = pitch1 * j as f64 / positions_per_cycle.max(1) as f64;
            let phi2 = phi1 * n1 / n2;
            let mut best: Option<UnloadedContact> = None;
            // In cycle c the teeth −c − 3..−c + 3 face the gear.
            let c = (j / positions_per_cycle.max(1)) as i32;
            for k in -c - 3..=-c + 3 {
                let gap = |z: f64, t: f64| -> f64 {
                    match self.modified_gap_m(k, phi1, phi2, z, t) {
                        Ok(Some((g, _))) => g,
                        _ => f64::INFINITY,
                    }
                };
                let (z, t, g) = least_gap_over_flank(gap, (tf, ta), 0.5 * b)?;
                if !g.is_finite() {
                    continue;
                }
                if best.as_ref().is_some_and(|c| c.unloaded_te_m <= g) {
                    continue;
                }
                let radius = self
                    .modified_gap_m(k, phi1, phi2, z, t)?
                    .map_or(f64::NAN, |(_, r)| r);
                let delta = self.pinion_modification.removal_m(t, z);
                best = Some(UnloadedContact {
                    phi1_rad: phi1,
                    pair: k,
                    unloaded_te_m: g,
                    transmission_error_rad: -g / self.gear.base_radius_m(),
                    pinion_axial_m: z,
                    pinion_roll_rad: t,
                    mate_radius_m: radius,
                    nominal_gap_m: g - delta,
                    modification_gap_m: delta,
                });
            }
            points.push(best.ok_or_else(|| GeometryError::NotConverged {
                what: format!("unloaded TE at phi1 = {phi1} rad: no pinion point faces the gear"),
                iterations: 0,
                residual: f64::NAN,
            })?);
        }
        Ok(UnloadedTe::from_points(ToothSide::Left, points))
    }
}
