//! The separation (gap) between the pinion's and the face gear's flanks: along the pinion's
//! normal to the face-gear flank ([`FaceGearDrive::gap_root`]), from the face gear's top edge
//! ([`FaceGearDrive::face_top_edge_gap`]), and its field around a contact
//! ([`FaceGearDrive::gap_field`]). The unloaded contact itself is [`crate::tca`]'s.

use nalgebra::{Matrix3, Point3, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::error::Result;
use crate::face_gear::{rot_z, FaceGearDrive};
use crate::spur::ToothSide;
use crate::tca::ContactPoint;

/// The face-gear top edge against the pinion flank ([`FaceGearDrive::face_top_edge_gap`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopEdgeGap {
    /// Distance from the pinion flank to the edge along the pinion normal \[m\], positive apart.
    pub gap_m: f64,
    /// Pinion axial coordinate z_1 of the foot on the pinion flank \[m\].
    pub pinion_axial_m: f64,
    /// Pinion roll t_1 of the foot \[rad\].
    pub pinion_roll_rad: f64,
    /// The edge point in the fixed frame S_f \[m\].
    pub edge_point_m: Vector3<f64>,
}

/// A solved [`FaceGearDrive::gap_root`]: the gap and the face-gear flank point it lands on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapRoot {
    /// The gap g along the pinion normal \[m\], positive apart.
    pub gap_m: f64,
    /// Shaper parameter u_s of the face-gear point \[m\].
    pub u_s_m: f64,
    /// Shaper roll θ_s of the face-gear point \[rad\].
    pub theta_s_rad: f64,
    /// dg/dφ₁: how fast the gap changes as the pinion turns with the face gear held
    /// \[m/rad\], from differentiating P₁ + g·n₁ = r₂ along the face-gear flank (N its
    /// normal, ω the pinion axis through c):
    ///
    /// ```text
    /// dg/dφ₁ = −[N·(ω × (P₁ − c)) + g·N·(ω × n₁)] / (N·n₁)
    /// ```
    pub gap_rate_m_per_rad: f64,
}

/// One sample of the separation field around a contact point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GapSample {
    /// Pinion axial coordinate z_1, metres.
    pub pinion_axial_m: f64,
    /// Pinion roll angle t_1, rad.
    pub pinion_roll_rad: f64,
    /// Separation along the pinion's outward normal to the face-gear flank, metres (positive:
    /// apart; negative: interpenetrating); `None` where the normal misses the flank.
    pub gap_m: Option<f64>,
}

impl FaceGearDrive {
    /// The separation between the pinion's flank point (z_1, t_1) of pinion tooth
    /// `pinion_tooth` (counted from face tooth 0's mate on `side`, so pair k is pinion tooth −k
    /// with face tooth k) and the flank of face-gear tooth `face_tooth` (same `side`), with the
    /// pinion at `phi1_rad` and the face gear at `phi2_rad`: the distance g along the pinion's
    /// outward normal n_1 to the face-gear flank, P_1 + g·n_1 = M_f2·r_2(u_s, θ_s), solved by
    /// Newton's method in (u_s, θ_s, g) with the analytic tangents. Positive: apart.
    /// `Ok(None)` if the normal line does not meet the generated flank (θ_s outside [0, θ_as], or
    /// the point above the top land, where the shaper's involute sweeps no material).
    ///
    /// # Errors
    /// None in practice; solver failures return `Ok(None)`.
    #[allow(clippy::too_many_arguments)]
    pub fn gap_m(
        &self,
        side: ToothSide,
        pinion_tooth: i32,
        face_tooth: i32,
        phi1_rad: f64,
        phi2_rad: f64,
        pinion_axial_m: f64,
        pinion_roll_rad: f64,
    ) -> Result<Option<f64>> {
        Ok(self
            .gap_root(
                side,
                pinion_tooth,
                face_tooth,
                phi1_rad,
                phi2_rad,
                pinion_axial_m,
                pinion_roll_rad,
                None,
            )?
            .map(|root| root.gap_m))
    }

    /// [`FaceGearDrive::gap_m`] with the face-gear flank point it reached. With `near` (the root
    /// of a nearby query: the same pinion point at a slightly different φ₁, or a neighbouring
    /// point) Newton starts there and skips the search for a start, which is most of the cost;
    /// if that Newton fails it falls back to the cold start, so the root is the same either way
    /// (to Newton's 1e-15 m).
    ///
    /// # Errors
    /// None in practice; solver failures return `Ok(None)`.
    #[allow(clippy::too_many_arguments)]
    pub fn gap_root(
        &self,
        side: ToothSide,
        pinion_tooth: i32,
        face_tooth: i32,
        phi1_rad: f64,
        phi2_rad: f64,
        pinion_axial_m: f64,
        pinion_roll_rad: f64,
        near: Option<GapRoot>,
    ) -> Result<Option<GapRoot>> {
        let n1 = f64::from(self.pinion.teeth);
        let n2 = f64::from(self.face_gear.teeth);
        let phi1 = phi1_rad - 2.0 * PI * f64::from(pinion_tooth) / n1;
        let phi2 = phi2_rad + 2.0 * PI * f64::from(face_tooth) / n2;
        let (p1, nrm) = self.pinion_point_f(side, phi1, pinion_axial_m, pinion_roll_rad);
        let mate = match side {
            ToothSide::Right => 0.0,
            ToothSide::Left => 1.0,
        };
        let pose = self.pinion_pose(phi1 - 2.0 * PI * mate / n1);
        let axis = (pose.rotation * Vector3::z(), pose.translation.vector);
        if let Some(near) = near {
            if let Some(root) =
                self.gap_newton(side, p1, nrm, phi2, axis, near.u_s_m, near.theta_s_rad)
            {
                return Ok(Some(root));
            }
        }
        // Start: the face point at the pinion point's radius and height in S_2.
        let q = rot_z(-phi2, p1);
        let r = q.xy().norm();
        let tas = self.shaper.tip_roll_rad();
        let z_at = |t: f64| self.flank_point_at_radius(side, r, t).map(|p| p.point_m.z);
        let (mut lo, mut hi) = (0.0, tas);
        let (Ok(z_lo), Ok(z_hi)) = (z_at(lo), z_at(hi)) else {
            return Ok(None);
        };
        // The start θ_s where the flank's height at radius r is q_z: z_2(θ_s) falls
        // monotonically, so the Illinois variant of regula falsi brackets it and converges
        // superlinearly (about 6 evaluations to 1e-10 m, where bisection took 60); Newton
        // below finishes to 1e-15 m.
        let theta = if q.z >= z_lo {
            0.0
        } else if q.z <= z_hi {
            tas
        } else {
            let (mut f_lo, mut f_hi) = (z_lo - q.z, z_hi - q.z);
            let mut t = 0.5 * (lo + hi);
            for _ in 0..60 {
                t = hi - f_hi * (hi - lo) / (f_hi - f_lo);
                let Ok(z) = z_at(t) else {
                    return Ok(None);
                };
                let f = z - q.z;
                if f.abs() <= 1e-10 || (hi - lo).abs() <= 1e-14 * tas {
                    break;
                }
                if f * f_hi < 0.0 {
                    (lo, f_lo) = (hi, f_hi);
                } else {
                    f_lo *= 0.5;
                }
                (hi, f_hi) = (t, f);
            }
            t
        };
        let Ok(start) = self.flank_point_at_radius(side, r, theta) else {
            return Ok(None);
        };
        Ok(self.gap_newton(side, p1, nrm, phi2, axis, start.u_s_m, theta))
    }

    /// Newton's method on P_1 + g·n_1 = R_z(φ₂)·r_2(u_s, θ_s) from (u_s, θ_s), g from the start's
    /// projection on n_1, and the gap's rate dg/dφ₁ about the pinion axis (ω through c); `None`
    /// if it leaves the flank or does not reach 1e-12 m.
    #[allow(clippy::too_many_arguments)]
    fn gap_newton(
        &self,
        side: ToothSide,
        p1: Vector3<f64>,
        nrm: Vector3<f64>,
        phi2: f64,
        (omega, centre): (Vector3<f64>, Vector3<f64>),
        u_s_m: f64,
        theta_s_rad: f64,
    ) -> Option<GapRoot> {
        let tas = self.shaper.tip_roll_rad();
        let (mut u, mut theta) = (u_s_m, theta_s_rad);
        let mut g = (rot_z(phi2, self.flank_point(side, u, theta)?.point_m) - p1).dot(&nrm);
        for _ in 0..50 {
            let fp = self.flank_point(side, u, theta)?;
            let p2 = rot_z(phi2, fp.point_m);
            let f = p1 + g * nrm - p2;
            if f.amax() < 1e-15 {
                break;
            }
            let ta = rot_z(phi2, fp.d_u);
            let tb = rot_z(phi2, fp.d_theta_m);
            let j = Matrix3::from_columns(&[-ta, -tb, nrm]);
            let step = j.lu().solve(&(-f))?;
            u += step.x;
            theta += step.y;
            g += step.z;
        }
        let fp = self.flank_point(side, u, theta)?;
        let f = p1 + g * nrm - rot_z(phi2, fp.point_m);
        // The shaper's involute also sweeps a surface above the top land (θ_s < θ_top(R)); only
        // the flank below it is material.
        if f.amax() > 1e-12
            || !(0.0..=tas).contains(&theta)
            || fp.point_m.z > self.top_land_z_m() + 1e-12
        {
            return None;
        }
        let n_face = rot_z(phi2, fp.normal);
        let rate = -(n_face.dot(&omega.cross(&(p1 - centre))) + g * n_face.dot(&omega.cross(&nrm)))
            / n_face.dot(&nrm);
        Some(GapRoot {
            gap_m: g,
            u_s_m: u,
            theta_s_rad: theta,
            gap_rate_m_per_rad: rate,
        })
    }

    /// The face-gear tooth's top edge against the pinion flank: the edge point at face-gear
    /// radius R (where the flank of `face_tooth` meets the top land, θ_s = θ_top(R) of
    /// [`FaceGearDrive::top_roll_at_radius`]) with the face gear at `phi2_rad`, and its distance
    /// along the pinion's involute normal to the flank of `pinion_tooth` at `phi1_rad` (teeth
    /// counted as in [`FaceGearDrive::gap_m`]):
    ///
    /// ```text
    /// E = R_z(φ₂ + 2πj/N₂)·r_2(u_s, θ_top(R)),   q = M_f1⁻¹·E,
    /// E = P_1(q_z, t) + g·n_1(t)                 (t, g from the involute's normal through q)
    /// ```
    ///
    /// Loaded teeth touch there outside the theoretical path (the face gear's tip against the
    /// pinion's lower flank), as a spur gear's tip edge does. Positive g: apart. `Ok(None)`
    /// where q lies inside the pinion's base cylinder.
    ///
    /// # Errors
    /// From [`FaceGearDrive::top_roll_at_radius`] and [`FaceGearDrive::flank_point_at_radius`]
    /// (a radius outside the generated flank).
    pub fn face_top_edge_gap(
        &self,
        side: ToothSide,
        pinion_tooth: i32,
        face_tooth: i32,
        phi1_rad: f64,
        phi2_rad: f64,
        radius_m: f64,
    ) -> Result<Option<TopEdgeGap>> {
        let edge = self.face_top_edge_point_m(side, radius_m)?;
        Ok(self.face_top_edge_gap_at(side, pinion_tooth, face_tooth, phi1_rad, phi2_rad, edge))
    }

    /// The top edge of face tooth 0 on `side` at face-gear radius R, in S_2: the flank point at
    /// θ_s = θ_top(R). It does not depend on the mesh position, so a position loop computes it
    /// once per radius.
    ///
    /// # Errors
    /// As [`FaceGearDrive::face_top_edge_gap`].
    pub fn face_top_edge_point_m(&self, side: ToothSide, radius_m: f64) -> Result<Vector3<f64>> {
        let theta = self.top_roll_at_radius(radius_m)?;
        Ok(self.flank_point_at_radius(side, radius_m, theta)?.point_m)
    }

    /// [`FaceGearDrive::face_top_edge_gap`] from the edge point `edge_s2_m` of
    /// [`FaceGearDrive::face_top_edge_point_m`]; `None` where the edge lies inside the pinion's
    /// base cylinder.
    pub fn face_top_edge_gap_at(
        &self,
        side: ToothSide,
        pinion_tooth: i32,
        face_tooth: i32,
        phi1_rad: f64,
        phi2_rad: f64,
        edge_s2_m: Vector3<f64>,
    ) -> Option<TopEdgeGap> {
        let n1 = f64::from(self.pinion.teeth);
        let n2 = f64::from(self.face_gear.teeth);
        let phi2 = phi2_rad + 2.0 * PI * f64::from(face_tooth) / n2;
        let edge = rot_z(phi2, edge_s2_m);
        let mate = match side {
            ToothSide::Right => 0.0,
            ToothSide::Left => 1.0,
        };
        let phi1 = phi1_rad - 2.0 * PI * f64::from(pinion_tooth) / n1;
        let pose = self.pinion_pose(phi1 - 2.0 * PI * mate / n1);
        let q = pose.inverse() * Point3::from(edge);
        let (g, roll) = self
            .pinion
            .involute_normal_distance(side, Vector2::new(q.x, q.y))?;
        Some(TopEdgeGap {
            gap_m: g,
            pinion_axial_m: q.z,
            pinion_roll_rad: roll,
            edge_point_m: edge,
        })
    }

    /// The separation field around a contact point: [`FaceGearDrive::gap_m`] at the pinion
    /// points (z_1 + Δz, t_1 + Δt) for the given offsets, on the contact's own tooth pair, with
    /// the mesh at (`phi1_rad`, `phi2_rad`).
    ///
    /// # Errors
    /// From [`FaceGearDrive::gap_m`].
    pub fn gap_field(
        &self,
        contact: &ContactPoint,
        phi1_rad: f64,
        phi2_rad: f64,
        axial_offsets_m: &[f64],
        roll_offsets_rad: &[f64],
    ) -> Result<Vec<GapSample>> {
        let mut out = Vec::with_capacity(axial_offsets_m.len() * roll_offsets_rad.len());
        for &dz in axial_offsets_m {
            for &dt in roll_offsets_rad {
                let z = contact.pinion_axial_m + dz;
                let t = contact.pinion_roll_rad + dt;
                out.push(GapSample {
                    pinion_axial_m: z,
                    pinion_roll_rad: t,
                    gap_m: self.gap_m(
                        contact.side,
                        -contact.pair,
                        contact.pair,
                        phi1_rad,
                        phi2_rad,
                        z,
                        t,
                    )?,
                });
            }
        }
        Ok(out)
    }
}
