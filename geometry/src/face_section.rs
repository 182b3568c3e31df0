//! Sections and surfaces of a face-gear tooth at a given radius: the flank and fillet points at
//! face-gear radius R (Newton on the shaper parameter u_s), the top roll θ_top(R) where the flank
//! meets the top land, a whole section (root, fillet, flank, top land, mirrored), and the tooth
//! surface as rows of sections for the mesher and the exports.

use nalgebra::Vector3;
use std::f64::consts::PI;

use crate::error::{GeometryError, Result};
use crate::face_gear::{mirror_y, FaceFilletPoint, FaceFlankPoint, FaceGearDrive, FACE_GEAR_FRAME};
use crate::spur::ToothSide;
use crate::surface::{SurfaceRegion, ToothSurface};

/// One point of a face-gear section (a row of the tooth surface), in S_2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionPoint {
    /// Position, metres.
    pub point_m: Vector3<f64>,
    /// Unit normal out of the material.
    pub normal: Vector3<f64>,
    /// Region.
    pub region: SurfaceRegion,
    /// Side of the tooth.
    pub side: ToothSide,
    /// The region's parameter: θ_s (flank), φ_s (fillet), polar angle about z_2 (root, top
    /// land), rad.
    pub parameter: f64,
}

impl FaceGearDrive {
    /// The flank point of `side` at face-gear radius √(x_2² + y_2²) = `radius_m` and shaper roll
    /// θ_s: Newton's method on u_s (∂R/∂u_s ≈ 1).
    ///
    /// # Errors
    /// [`GeometryError::NotConverged`] if no such point is generated (radius below r_bs/m_s2).
    pub fn flank_point_at_radius(
        &self,
        side: ToothSide,
        radius_m: f64,
        theta_s_rad: f64,
    ) -> Result<FaceFlankPoint> {
        let umin = self.min_u_s_m();
        let mut u = radius_m.max(umin * (1.0 + 1e-9));
        let mut residual = f64::INFINITY;
        for _ in 0..60 {
            let p = self
                .flank_point(side, u, theta_s_rad)
                .ok_or_else(|| not_converged("flank point at radius", residual))?;
            let xy = p.point_m.xy();
            let r = xy.norm();
            residual = r - radius_m;
            if residual.abs() <= 1e-14 * radius_m {
                return Ok(p);
            }
            let dr = xy.dot(&p.d_u.xy()) / r;
            let mut next = u - residual / dr;
            if next <= umin {
                next = 0.5 * (u + umin);
            }
            u = next;
        }
        Err(not_converged("flank point at radius", residual))
    }

    /// The shaper roll θ_s at which the flank at radius `radius_m` reaches the top land
    /// z_2 = −r_ps + h_a2·m (bisection: z_2 falls as θ_s grows).
    ///
    /// # Errors
    /// [`GeometryError::DesignLimit`] if the shaper's involute (from its base circle to its tip)
    /// does not span the flank from the top land down at this radius.
    pub fn top_roll_at_radius(&self, radius_m: f64) -> Result<f64> {
        let zt = self.top_land_z_m();
        let f = |t: f64| -> Result<f64> {
            Ok(self
                .flank_point_at_radius(ToothSide::Right, radius_m, t)?
                .point_m
                .z
                - zt)
        };
        let (mut lo, mut hi) = (0.0, self.shaper.tip_roll_rad());
        let (flo, fhi) = (f(lo)?, f(hi)?);
        if flo < 0.0 || fhi > 0.0 {
            return Err(GeometryError::DesignLimit {
                key: "face_gear.addendum_coefficient".to_string(),
                value_m: self.face_gear.addendum_coefficient * self.shaper.module_m,
                limit: "shaper involute reaches the top land".to_string(),
                limit_value_m: radius_m,
                valid: format!("a top land the shaper's involute generates at radius {radius_m} m"),
            });
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid)? > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Half the angular width of the top land at radius `radius_m` (polar angle of the right
    /// flank's top edge), rad; ≤ 0 where the tooth is pointed.
    ///
    /// # Errors
    /// From [`FaceGearDrive::top_roll_at_radius`].
    pub fn top_land_half_angle_rad(&self, radius_m: f64) -> Result<f64> {
        let t = self.top_roll_at_radius(radius_m)?;
        let p = self.flank_point_at_radius(ToothSide::Right, radius_m, t)?;
        Ok(p.point_m.y.atan2(p.point_m.x))
    }

    /// The fillet point at radius `radius_m`, a fraction `lambda` ∈ [0, 1] of the way from the
    /// flank's lower edge (0) to the root (1): φ_s = φ_c(u_s) + λ·(φ_b − φ_c(u_s)), solved for u_s
    /// by Newton's method with a difference quotient.
    ///
    /// # Errors
    /// [`GeometryError::NotConverged`] if no such point exists.
    pub fn fillet_point_at_radius(
        &self,
        side: ToothSide,
        radius_m: f64,
        lambda: f64,
    ) -> Result<FaceFilletPoint> {
        let phib = self.fillet_end_angle_rad();
        let eval = |u: f64| -> Option<FaceFilletPoint> {
            let phic = self.fillet_start_angle_rad(u)?;
            Some(self.fillet_point(side, u, phic + lambda * (phib - phic)))
        };
        let umin = self.min_u_s_m();
        let mut u = radius_m.max(umin * (1.0 + 1e-6));
        let mut residual = f64::INFINITY;
        for _ in 0..60 {
            let p = eval(u).ok_or_else(|| not_converged("fillet point at radius", residual))?;
            residual = p.point_m.xy().norm() - radius_m;
            if residual.abs() <= 1e-14 * radius_m {
                return Ok(p);
            }
            let h = 1e-7 * radius_m;
            let p2 =
                eval(u + h).ok_or_else(|| not_converged("fillet point at radius", residual))?;
            let dr = (p2.point_m.xy().norm() - p.point_m.xy().norm()) / h;
            let mut next = u - residual / dr;
            if next <= umin {
                next = 0.5 * (u + umin);
            }
            u = next;
        }
        Err(not_converged("fillet point at radius", residual))
    }

    /// One section of the face-gear tooth at radius `radius_m` (a cylinder about z_2), ordered
    /// by polar angle from the middle of the space on the left (−π/N2) to the middle of the space
    /// on the right (+π/N2): root, fillet, flank, top land, flank, fillet, root, each with
    /// `points_per_segment` points (the top land with that many in all); shared junction points
    /// appear once. Normals point out of the material.
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] for `points_per_segment < 2`; [`GeometryError::DesignLimit`]
    /// if the tooth is pointed at this radius; solver errors from the row solvers.
    pub fn face_section(
        &self,
        radius_m: f64,
        points_per_segment: usize,
    ) -> Result<Vec<SectionPoint>> {
        if points_per_segment < 2 {
            return Err(GeometryError::OutOfRange {
                key: "points_per_segment".to_string(),
                value: points_per_segment as f64,
                valid: ">= 2".to_string(),
            });
        }
        let n = points_per_segment;
        let nn = (n - 1) as f64;
        let side = ToothSide::Right;
        let t_top = self.top_roll_at_radius(radius_m)?;
        let top = self.flank_point_at_radius(side, radius_m, t_top)?;
        let psi_top = top.point_m.y.atan2(top.point_m.x);
        if psi_top <= 0.0 {
            return Err(GeometryError::DesignLimit {
                key: "face_gear.outer_radius_m".to_string(),
                value_m: radius_m,
                limit: "pointed tooth".to_string(),
                limit_value_m: radius_m,
                valid: "a radius where the flanks do not meet below the top land".to_string(),
            });
        }
        let mut right = Vec::with_capacity(4 * n);
        let zt = self.top_land_z_m();
        let n_top = n.div_ceil(2).max(2);
        for i in 0..n_top - 1 {
            let a = psi_top * i as f64 / (n_top - 1) as f64;
            right.push(SectionPoint {
                point_m: Vector3::new(radius_m * a.cos(), radius_m * a.sin(), zt),
                normal: Vector3::z(),
                region: SurfaceRegion::TopLand,
                side,
                parameter: a,
            });
        }
        let tas = self.shaper.tip_roll_rad();
        for i in 0..n - 1 {
            let t = t_top + (tas - t_top) * i as f64 / nn;
            let p = self.flank_point_at_radius(side, radius_m, t)?;
            right.push(SectionPoint {
                point_m: p.point_m,
                normal: p.normal,
                region: SurfaceRegion::Flank,
                side,
                parameter: t,
            });
        }
        for i in 0..n {
            let p = self.fillet_point_at_radius(side, radius_m, i as f64 / nn)?;
            right.push(SectionPoint {
                point_m: p.point_m,
                normal: p.normal,
                region: SurfaceRegion::Fillet,
                side,
                parameter: p.phi_s_rad,
            });
        }
        let a0 = self.ratio_shaper_to_face() * self.shaper.tip_edge_angle_rad();
        let a1 = PI / f64::from(self.face_gear.teeth);
        let zr = self.root_z_m();
        if a1 - a0 > 1e-12 {
            for i in 1..n {
                let a = a0 + (a1 - a0) * i as f64 / nn;
                right.push(SectionPoint {
                    point_m: Vector3::new(radius_m * a.cos(), radius_m * a.sin(), zr),
                    normal: Vector3::z(),
                    region: SurfaceRegion::Root,
                    side,
                    parameter: a,
                });
            }
        }
        let mut out: Vec<SectionPoint> = right
            .iter()
            .rev()
            .map(|p| SectionPoint {
                point_m: mirror_y(p.point_m),
                normal: mirror_y(p.normal),
                side: ToothSide::Left,
                parameter: if matches!(p.region, SurfaceRegion::Root | SurfaceRegion::TopLand) {
                    -p.parameter
                } else {
                    p.parameter
                },
                ..*p
            })
            .collect();
        out.pop();
        out.extend(right);
        Ok(out)
    }

    /// The face-gear tooth surface: `rows` sections at radii from the inner to the outer radius
    /// (see [`FaceGearDrive::face_section`]), in S_2.
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] for `rows < 2`; errors of [`FaceGearDrive::face_section`].
    pub fn face_tooth_surface(
        &self,
        rows: usize,
        points_per_segment: usize,
    ) -> Result<ToothSurface> {
        if rows < 2 {
            return Err(GeometryError::OutOfRange {
                key: "rows".to_string(),
                value: rows as f64,
                valid: ">= 2".to_string(),
            });
        }
        let (r1, r2) = (self.face_gear.inner_radius_m, self.face_gear.outer_radius_m);
        let mut surf = ToothSurface {
            name: "face_gear_tooth".to_string(),
            frame: FACE_GEAR_FRAME.to_string(),
            rows,
            cols: 0,
            points_m: Vec::new(),
            normals: Vec::new(),
            params: Vec::new(),
            param_names: ["radius_m".to_string(), "section_parameter_rad".to_string()],
            regions: Vec::new(),
            sides: Vec::new(),
        };
        for i in 0..rows {
            let r = r1 + (r2 - r1) * i as f64 / (rows - 1) as f64;
            let sec = self.face_section(r, points_per_segment)?;
            surf.cols = sec.len();
            for p in sec {
                surf.points_m.push(p.point_m.into());
                surf.normals.push(p.normal.into());
                surf.params.push([r, p.parameter]);
                surf.regions.push(p.region);
                surf.sides.push(p.side);
            }
        }
        Ok(surf)
    }
}

fn not_converged(what: &str, residual: f64) -> GeometryError {
    GeometryError::NotConverged {
        what: what.to_string(),
        iterations: 60,
        residual,
    }
}
