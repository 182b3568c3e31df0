//! Unloaded tooth contact analysis (TCA) of the pinion with the face gear, misalignments
//! included. The separation (gap) between their flanks is [`crate::flank_gap`]'s.
//!
//! # The contact conditions (Litvin & Fuentes 2004, §9 and the face-gear chapter)
//!
//! For a pinion angle φ1 the unknowns are the pinion's surface parameters (z_1 axial, t_1 roll),
//! the face gear's (u_s, θ_s) and φ2; the conditions are continuity of position and of normals
//! in S_f,
//!
//! ```text
//! M_f1(φ1)·r_1(z_1, t_1) = M_f2(φ2)·r_2(u_s, θ_s)                    (3 equations)
//! n_1 · ∂r_2/∂u_s = 0,   n_1 · ∂r_2/∂θ_s = 0                         (2 equations)
//! ```
//!
//! solved by Newton's method (finite-difference Jacobian, SVD pseudo-inverse so that the
//! rank-deficient line contact of Ns = N1 is handled as well). The transmission error is
//! Δφ2(φ1) = φ2(φ1) − (N1/N2)·φ1.
//!
//! # The closed form used to start Newton (exact when Δγ = 0)
//!
//! With Δγ = 0 the pinion's and the shaper's axes are parallel, both are involutes of the same
//! base pitch, and the face gear is the shaper's envelope. The pinion touches the shaper along a
//! line on their common line of action, the shaper touches the face gear along its contact
//! line, and the three surfaces share point and normal where those lines cross. In the
//! transverse plane (y_f, z_f), with the pinion's centre C = (ΔE, −(r_ps − r_p1) − δ_float):
//!
//! ```text
//! C_y·sin ψ − C_z·cos ψ = r_bs − r_b1          (the common tangent of the base circles)
//! d = (−cos ψ, −sin ψ)                          (the contact normal, out of the pinion)
//! t_1 = ψ + ψ_b1 − π/N1 − φ1,    θ_s = (r_b1·t_1 + C·d)/r_bs,    φ_s = ψ − θ_os − θ_s
//! u_s = r_bs/(m_s2·cos ψ),       φ2 = m_s2·φ_s,   z_1 = u_s − x_mid − a_x
//! ```
//!
//! so dφ2/dφ1 = N1/N2 exactly: a float, ΔE or axial shift leave the transmission error
//! constant and move the contact across the face instead. Aligned, ψ = α and u_s = L; a float δ
//! alone gives cos ψ = (r_ps − r_p1)·cos α/(r_ps − r_p1 + δ), i.e. u_s = L·(1 + δ/(r_ps − r_p1)).

use nalgebra::{Matrix5, Point3, Vector3, Vector5};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::error::{GeometryError, Result};
use crate::face_gear::{rot_z, FaceGearDrive};
use crate::spur::ToothSide;

/// The five TCA unknowns: pinion axial position z_1 (m), pinion roll t_1 (rad), shaper axial
/// parameter u_s (m), shaper roll θ_s (rad), face-gear angle φ2 (rad).
pub type TcaUnknowns = [f64; 5];

/// One solved contact on `side` of tooth pair `pair`: face-gear tooth k = `pair` with the
/// pinion tooth −k from face tooth 0's mate (see [`FaceGearDrive::pinion_point_f`]). The
/// surface coordinates are those of the pair's own teeth (as for pair 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Flank side (the same on both members).
    pub side: ToothSide,
    /// The tooth pair k.
    pub pair: i32,
    /// Pinion angle φ1, rad.
    pub phi1_rad: f64,
    /// Face-gear angle φ2, rad.
    pub phi2_rad: f64,
    /// Δφ2 = φ2 − (N1/N2)·φ1, rad.
    pub transmission_error_rad: f64,
    /// Contact point in S_f, metres.
    pub point_f_m: [f64; 3],
    /// Contact normal in S_f, out of the pinion's material.
    pub normal_f: [f64; 3],
    /// Contact point in the face gear's frame S_2 (tooth 0), metres.
    pub point_face_m: [f64; 3],
    /// Face-gear radius of the contact point, metres.
    pub face_radius_m: f64,
    /// Pinion axial coordinate z_1, metres.
    pub pinion_axial_m: f64,
    /// Pinion roll angle t_1, rad.
    pub pinion_roll_rad: f64,
    /// Shaper axial parameter u_s of the face-gear point, metres.
    pub face_u_s_m: f64,
    /// Shaper roll θ_s of the face-gear point, rad.
    pub face_theta_s_rad: f64,
    /// Final residual (dimensionless: positions over the module).
    pub residual: f64,
    /// Smallest singular value of the scaled Jacobian over the largest (≈ 0 for line contact).
    pub jacobian_conditioning: f64,
    /// Whether the point lies on both active flanks (pinion involute within its face width,
    /// face-gear flank between its fillet and top land within its radii).
    pub active: bool,
}

/// A TCA over one or more mesh cycles for one flank side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TcaResult {
    /// Flank side.
    pub side: ToothSide,
    /// The contact carrying the mesh at each position (the pair that touches first).
    pub points: Vec<ContactPoint>,
    /// Mean of Δφ2 = φ2 − (N1/N2)·φ1 over the positions, rad: the constant rotation of the
    /// face gear that the float and the misalignments put on the unloaded mesh. It moves the
    /// mesh's phase, not its motion: no excitation (a backlash change, in angle).
    pub unloaded_te_mean_offset_rad: f64,
    /// max |Δφ2 − mean Δφ2| over the positions, rad: the unloaded transmission error proper,
    /// the geometric excitation (zero for conjugate flanks, whatever the float).
    pub unloaded_te_amplitude_rad: f64,
    /// The path of one tooth pair's contact over its whole engagement, on the face gear.
    pub path: Vec<ContactPoint>,
    /// Summary of `path`.
    pub path_summary: ContactPathSummary,
    /// Contact ratio: the engagement of one tooth pair over the angular pitch 2π/N1.
    pub contact_ratio: f64,
}

/// Where the contact runs on the face-gear tooth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactPathSummary {
    /// Smallest face-gear radius on the path, metres.
    pub radius_min_m: f64,
    /// Largest face-gear radius on the path, metres.
    pub radius_max_m: f64,
    /// Mean face-gear radius on the path, metres.
    pub radius_mean_m: f64,
    /// Lowest z_2 on the path, metres.
    pub z_min_m: f64,
    /// Highest z_2 on the path, metres.
    pub z_max_m: f64,
    /// Length of the path on the face-gear flank, metres.
    pub length_m: f64,
    /// Mean shaper parameter u_s on the path, metres.
    pub u_s_mean_m: f64,
}

impl FaceGearDrive {
    /// The closed-form contact of face-gear tooth 0 with its pinion mate on `side` at
    /// `phi1_rad`, exact when Δγ = 0 (see the module doc; the left side by the mirror
    /// y_f → −y_f, which maps φ1 to −φ1, ΔE to −ΔE and φ2 to −φ2). `None` when the pinion and shaper
    /// axes coincide (Ns = N1 aligned: line contact, no unique point).
    pub fn parallel_axis_contact(&self, side: ToothSide, phi1_rad: f64) -> Option<TcaUnknowns> {
        let n1 = f64::from(self.pinion.teeth);
        let (phi1, de) = match side {
            ToothSide::Right => (phi1_rad, self.misalignment.offset_error_m),
            ToothSide::Left => (-phi1_rad, -self.misalignment.offset_error_m),
        };
        let cy = de;
        let cz = -(self.shaper_pinion_axis_distance_m() + self.misalignment.float_offset_m);
        let rb1 = self.pinion.base_radius_m();
        let rbs = self.shaper.base_radius_m();
        let rho = cy.hypot(cz);
        if rho < 1e-12 * self.shaper.pitch_radius_m() {
            return None;
        }
        let chi = cy.atan2(-cz);
        let psi = chi + ((rbs - rb1) / rho).clamp(-1.0, 1.0).acos();
        let d = (-psi.cos(), -psi.sin());
        let c_dot_d = cy * d.0 + cz * d.1;
        let t1 = psi + self.pinion.half_thickness_angle_base_rad() - PI / n1 - phi1;
        let theta = (rb1 * t1 + c_dot_d) / rbs;
        let phis = psi - self.shaper.theta_os_rad() - theta;
        let u = rbs / (self.ratio_shaper_to_face() * psi.cos());
        let phi2 = self.ratio_shaper_to_face() * phis;
        let z1 = u - self.mid_face_m() - self.misalignment.pinion_axial_shift_m;
        Some(match side {
            ToothSide::Right => [z1, t1, u, theta, phi2],
            ToothSide::Left => [z1, t1, u, theta, -phi2],
        })
    }

    /// Scales of the unknowns (to module-sized numbers).
    fn tca_scales(&self) -> [f64; 5] {
        let m = self.pinion.module_m;
        [
            1.0 / m,
            self.pinion.base_radius_m() / m,
            1.0 / m,
            self.shaper.base_radius_m() / m,
            self.face_pitch_radius_m() / m,
        ]
    }

    /// The contact residual (dimensionless) of pinion tooth 0 and face tooth 0; `None` where the
    /// face-gear point is not generated.
    fn tca_residual(&self, side: ToothSide, phi1: f64, x: &TcaUnknowns) -> Option<Vector5<f64>> {
        let (p1, n1) = self.pinion_point_f(side, phi1, x[0], x[1]);
        let fp = self.flank_point(side, x[2], x[3])?;
        let p2 = rot_z(x[4], fp.point_m);
        let ta = rot_z(x[4], fp.d_u).normalize();
        let tb = rot_z(x[4], fp.d_theta_m).normalize();
        let m = self.pinion.module_m;
        let d = (p1 - p2) / m;
        Some(Vector5::new(d.x, d.y, d.z, n1.dot(&ta), n1.dot(&tb)))
    }

    /// The pinion's flank point (z_1, t_1) and outward normal in S_f, on the mate of face
    /// tooth 0 on `side` (pinion tooth 0 on the right flank, tooth 1 on the left: the two teeth
    /// beside the pinion's space that face tooth 0 occupies at φ1 = 0), pinion at `phi1_rad`.
    pub fn pinion_point_f(
        &self,
        side: ToothSide,
        phi1_rad: f64,
        axial_m: f64,
        roll_rad: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let mate = match side {
            ToothSide::Right => 0.0,
            ToothSide::Left => 1.0,
        };
        let pose = self.pinion_pose(phi1_rad - 2.0 * PI * mate / f64::from(self.pinion.teeth));
        let (q, n) = self.pinion.involute_point(side, roll_rad);
        let p = pose * Point3::new(q.x, q.y, axial_m);
        let n = pose.rotation * Vector3::new(n.x, n.y, 0.0);
        (p.coords, n)
    }

    /// Solves the contact conditions for pinion tooth 0 and face-gear tooth 0 on `side` at
    /// `phi1_rad` by Newton's method from `guess` (the closed form of
    /// [`FaceGearDrive::parallel_axis_contact`] when `None`). `fixed_u_s_m` holds u_s fixed
    /// (a least-squares solve in the other four unknowns), to probe line contact.
    ///
    /// # Errors
    /// [`GeometryError::NotConverged`] with the residual if Newton does not reach 1e-12.
    pub fn solve_contact(
        &self,
        side: ToothSide,
        phi1_rad: f64,
        guess: Option<TcaUnknowns>,
        fixed_u_s_m: Option<f64>,
    ) -> Result<ContactPoint> {
        let mut x = match guess.or_else(|| self.parallel_axis_contact(side, phi1_rad)) {
            Some(g) => g,
            None => {
                // Line contact (Ns = N1, aligned): start on the shaper's contact line at mid face.
                let mut g = self.aligned_line_contact_guess(side, phi1_rad);
                if let Some(u) = fixed_u_s_m {
                    g[2] = u;
                }
                g
            }
        };
        if let Some(u) = fixed_u_s_m {
            x[2] = u;
        }
        let sc = self.tca_scales();
        let free: Vec<usize> = (0..5)
            .filter(|&i| fixed_u_s_m.is_none() || i != 2)
            .collect();
        let mut f = self
            .tca_residual(side, phi1_rad, &x)
            .ok_or_else(|| not_converged(0, f64::NAN))?;
        let mut cond = 1.0;
        for it in 0..40 {
            // Finite-difference Jacobian in scaled unknowns (h = 1e-6 of a module).
            let mut j = Matrix5::zeros();
            for &k in &free {
                let h = 1e-6 / sc[k];
                let mut xp = x;
                let mut xm = x;
                xp[k] += h;
                xm[k] -= h;
                let fp = self
                    .tca_residual(side, phi1_rad, &xp)
                    .ok_or_else(|| not_converged(it, f.norm()))?;
                let fm = self
                    .tca_residual(side, phi1_rad, &xm)
                    .ok_or_else(|| not_converged(it, f.norm()))?;
                j.set_column(k, &((fp - fm) / (2.0 * h * sc[k])));
            }
            let svd = j.svd(true, true);
            let smax = svd.singular_values.max();
            let mut sorted: Vec<f64> = svd.singular_values.iter().copied().collect();
            sorted.sort_by(|a, b| b.total_cmp(a));
            cond = sorted[free.len() - 1] / smax;
            if f.amax() < 1e-13 {
                break;
            }
            let step = svd
                .solve(&(-f), 1e-9 * smax)
                .map_err(|_| not_converged(it, f.norm()))?;
            // Damped update: halve until the residual falls.
            let mut lambda = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                let mut xn = x;
                for &k in &free {
                    xn[k] += lambda * step[k] / sc[k];
                }
                if let Some(fnew) = self.tca_residual(side, phi1_rad, &xn) {
                    if fnew.norm() < f.norm() || fnew.amax() < 1e-13 {
                        x = xn;
                        f = fnew;
                        accepted = true;
                        break;
                    }
                }
                lambda *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        let residual = f.amax();
        // A consistent system converges to rounding; a fixed-u_s probe off the contact line
        // stalls at its least-squares residual, which is reported, not refused.
        if fixed_u_s_m.is_none() && residual > 1e-12 {
            return Err(not_converged(40, residual));
        }
        Ok(self.contact_from(side, phi1_rad, &x, residual, cond))
    }

    /// A start for the line contact of Ns = N1: the shaper's contact line at mid face.
    fn aligned_line_contact_guess(&self, side: ToothSide, phi1_rad: f64) -> TcaUnknowns {
        let n1 = f64::from(self.pinion.teeth);
        let u = self.mid_face_m();
        let psi = (self.shaper.base_radius_m() / (self.ratio_shaper_to_face() * u)).acos();
        let phi1 = match side {
            ToothSide::Right => phi1_rad,
            ToothSide::Left => -phi1_rad,
        };
        let t1 = psi + self.pinion.half_thickness_angle_base_rad() - PI / n1 - phi1;
        let theta = t1 * self.pinion.base_radius_m() / self.shaper.base_radius_m();
        let phis = psi - self.shaper.theta_os_rad() - theta;
        let phi2 = self.ratio_shaper_to_face() * phis;
        let z1 = u - self.mid_face_m() - self.misalignment.pinion_axial_shift_m;
        match side {
            ToothSide::Right => [z1, t1, u, theta, phi2],
            ToothSide::Left => [z1, t1, u, theta, -phi2],
        }
    }

    fn contact_from(
        &self,
        side: ToothSide,
        phi1: f64,
        x: &TcaUnknowns,
        residual: f64,
        cond: f64,
    ) -> ContactPoint {
        let (p1, n1) = self.pinion_point_f(side, phi1, x[0], x[1]);
        let face = self
            .flank_point(side, x[2], x[3])
            .map(|p| p.point_m)
            .unwrap_or_else(|| rot_z(-x[4], p1));
        let r = face.xy().norm();
        let active = self.is_active(x, face);
        ContactPoint {
            side,
            pair: 0,
            phi1_rad: phi1,
            phi2_rad: x[4],
            transmission_error_rad: x[4]
                - phi1 * f64::from(self.pinion.teeth) / f64::from(self.face_gear.teeth),
            point_f_m: p1.into(),
            normal_f: n1.into(),
            point_face_m: face.into(),
            face_radius_m: r,
            pinion_axial_m: x[0],
            pinion_roll_rad: x[1],
            face_u_s_m: x[2],
            face_theta_s_rad: x[3],
            residual,
            jacobian_conditioning: cond,
            active,
        }
    }

    fn is_active(&self, x: &TcaUnknowns, face: Vector3<f64>) -> bool {
        let b = self.pinion.face_width_m;
        let r = face.xy().norm();
        x[0].abs() <= 0.5 * b
            && x[1] >= self.pinion.form_roll_rad()
            && x[1] <= self.pinion.tip_roll_rad()
            && x[3] >= 0.0
            && x[3] <= self.shaper.tip_roll_rad()
            && face.z <= self.top_land_z_m()
            && r >= self.face_gear.inner_radius_m
            && r <= self.face_gear.outer_radius_m
    }

    /// The engagement interval of pinion tooth 0 with face tooth 0 on `side`: the φ1 range over
    /// which their contact is active (scan, then bisection of both ends), rad.
    ///
    /// # Errors
    /// [`GeometryError::NotConverged`] if no active contact is found within ±4 pitches.
    pub fn engagement_interval(&self, side: ToothSide) -> Result<(f64, f64)> {
        let pitch = 2.0 * PI / f64::from(self.pinion.teeth);
        let centre = 0.0;
        let active =
            |phi: f64| matches!(self.solve_contact(side, phi, None, None), Ok(c) if c.active);
        let n = 321;
        let (lo_scan, hi_scan) = (centre - 4.0 * pitch, centre + 4.0 * pitch);
        let grid: Vec<f64> = (0..n)
            .map(|i| lo_scan + (hi_scan - lo_scan) * i as f64 / (n - 1) as f64)
            .collect();
        let flags: Vec<bool> = grid.iter().map(|&p| active(p)).collect();
        let first = flags.iter().position(|&a| a);
        let last = flags.iter().rposition(|&a| a);
        let (Some(i0), Some(i1)) = (first, last) else {
            // Most often the float (or another misalignment) has moved the localized contact
            // off the face width: say so with the radius, rather than "no contact".
            let (r_in, r_out) = (self.face_gear.inner_radius_m, self.face_gear.outer_radius_m);
            if let Ok(c) = self.solve_contact(side, centre, None, None) {
                if c.face_radius_m < r_in || c.face_radius_m > r_out {
                    return Err(GeometryError::DesignLimit {
                        key: "misalignment.float_offset_m".to_string(),
                        value_m: self.misalignment.float_offset_m,
                        limit: "contact on the face width".to_string(),
                        limit_value_m: if c.face_radius_m < r_in { r_in } else { r_out },
                        valid: format!(
                            "a float (and misalignment) that keeps the unloaded contact inside the face width [{r_in}, {r_out}] m; at this one it lies at R = {:.5} m",
                            c.face_radius_m
                        ),
                    });
                }
            }
            return Err(GeometryError::NotConverged {
                what: format!(
                    "engagement of one tooth pair on the {side:?} flank (no active contact found)"
                ),
                iterations: n,
                residual: f64::NAN,
            });
        };
        let refine = |mut inside: f64, mut outside: f64| {
            for _ in 0..60 {
                let mid = 0.5 * (inside + outside);
                if active(mid) {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            inside
        };
        let a = if i0 == 0 {
            grid[0]
        } else {
            refine(grid[i0], grid[i0 - 1])
        };
        let b = if i1 == n - 1 {
            grid[n - 1]
        } else {
            refine(grid[i1], grid[i1 + 1])
        };
        Ok((a, b))
    }

    /// Unloaded TCA on `side` over `cycles` mesh cycles (each 2π/N1 of pinion rotation) at
    /// `positions_per_cycle` positions, starting at φ1 = 0; plus the path of one pair over its
    /// engagement at `path_points` points.
    ///
    /// At each position every tooth pair k (pinion tooth −k with face tooth k, equivalent to
    /// pair 0 at φ1 + 2πk/N1 and φ2 + 2πk/N2) is solved; among the active pairs the one that
    /// touches first carries the mesh: the largest φ2 on the left flank (which a pinion turning
    /// +φ1 drives), the smallest on the right.
    ///
    /// # Errors
    /// From [`FaceGearDrive::engagement_interval`]; [`GeometryError::NotConverged`] if a
    /// position has no active pair.
    pub fn tca(
        &self,
        side: ToothSide,
        positions_per_cycle: usize,
        cycles: usize,
        path_points: usize,
    ) -> Result<TcaResult> {
        let n1 = f64::from(self.pinion.teeth);
        let n2 = f64::from(self.face_gear.teeth);
        let pitch1 = 2.0 * PI / n1;
        let (a, b) = self.engagement_interval(side)?;
        let contact_ratio = (b - a) / pitch1;
        let kmax = contact_ratio.ceil() as i32 + 2;
        let total = positions_per_cycle.max(1) * cycles.max(1);
        let mut points = Vec::with_capacity(total);
        for j in 0..total {
            let phi1 = pitch1 * j as f64 / positions_per_cycle.max(1) as f64;
            let mut best: Option<ContactPoint> = None;
            for k in -kmax..=kmax {
                let phi1k = phi1 + pitch1 * f64::from(k);
                if phi1k < a - 1e-12 || phi1k > b + 1e-12 {
                    continue;
                }
                let Ok(c) = self.solve_contact(side, phi1k, None, None) else {
                    continue;
                };
                if !c.active {
                    continue;
                }
                let phi2 = c.phi2_rad - 2.0 * PI * f64::from(k) / n2;
                let better = match &best {
                    None => true,
                    Some(bc) => match side {
                        ToothSide::Left => phi2 > bc.phi2_rad,
                        ToothSide::Right => phi2 < bc.phi2_rad,
                    },
                };
                if better {
                    let mut c2 = c;
                    c2.pair = k;
                    c2.phi1_rad = phi1;
                    c2.phi2_rad = phi2;
                    c2.transmission_error_rad = phi2 - phi1 * n1 / n2;
                    best = Some(c2);
                }
            }
            let c = best.ok_or_else(|| GeometryError::NotConverged {
                what: format!("TCA at phi1 = {phi1} rad: no active tooth pair"),
                iterations: 0,
                residual: f64::NAN,
            })?;
            points.push(c);
        }
        let mean =
            points.iter().map(|c| c.transmission_error_rad).sum::<f64>() / points.len() as f64;
        let max_te = points
            .iter()
            .map(|c| (c.transmission_error_rad - mean).abs())
            .fold(0.0, f64::max);
        let np = path_points.max(2);
        let mut path = Vec::with_capacity(np);
        for i in 0..np {
            let phi = a + (b - a) * i as f64 / (np - 1) as f64;
            path.push(self.solve_contact(side, phi, None, None)?);
        }
        let path_summary = summarize(&path);
        Ok(TcaResult {
            side,
            points,
            unloaded_te_mean_offset_rad: mean,
            unloaded_te_amplitude_rad: max_te,
            path,
            path_summary,
            contact_ratio,
        })
    }
}

fn summarize(path: &[ContactPoint]) -> ContactPathSummary {
    let rs: Vec<f64> = path.iter().map(|c| c.face_radius_m).collect();
    let zs: Vec<f64> = path.iter().map(|c| c.point_face_m[2]).collect();
    let mut length = 0.0;
    for w in path.windows(2) {
        let a = Vector3::from(w[0].point_face_m);
        let b = Vector3::from(w[1].point_face_m);
        length += (b - a).norm();
    }
    let n = path.len().max(1) as f64;
    ContactPathSummary {
        radius_min_m: rs.iter().copied().fold(f64::INFINITY, f64::min),
        radius_max_m: rs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        radius_mean_m: rs.iter().sum::<f64>() / n,
        z_min_m: zs.iter().copied().fold(f64::INFINITY, f64::min),
        z_max_m: zs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        length_m: length,
        u_s_mean_m: path.iter().map(|c| c.face_u_s_m).sum::<f64>() / n,
    }
}

fn not_converged(iterations: usize, residual: f64) -> GeometryError {
    GeometryError::NotConverged {
        what: "TCA contact (position and normal continuity)".to_string(),
        iterations,
        residual,
    }
}
