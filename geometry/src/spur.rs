//! Spur gears cut by a rack: the involute flank, the trochoidal fillet and the tooth profile
//! (the external pair of two of them is [`crate::spur_pair`]'s).
//!
//! # The gear's frame
//!
//! z along the gear axis, the reference tooth centred on +y, angles about z counter-clockwise
//! positive. Polar angles of profile points are measured from +y. A pinion that turns
//! counter-clockwise (φ1 > 0) and drives loads the left flank (x < 0) of its teeth; the gear's
//! loaded flank is then its right flank in its own frame.
//!
//! # Involute (Litvin & Fuentes 2004, §10.3)
//!
//! With base radius r_b, half angular tooth thickness on the base circle
//! ψ_b = π/(2N) + 2x·tan α/N + inv α and roll angle t (the involute's pressure-angle tangent,
//! t = tan α_k), the right flank is
//!
//! ```text
//! p(t) = r_b·e_r(ψ_b − t) + r_b·t·e_θ(ψ_b − t),   n(t) = e_θ(ψ_b − t)
//! e_r(θ) = (sin θ, cos θ),   e_θ(θ) = (cos θ, −sin θ)
//! ```
//!
//! whose radius is r_b·√(1+t²) and polar angle ψ_b − inv α_k; the normal n is tangent to the base
//! circle (the generating line) and points out of the material.
//!
//! # Trochoidal fillet (Litvin & Fuentes 2004, §10.7, generation by a rack)
//!
//! The rack (reference line at r + x·m, teeth toward the gear) has straight flanks at α and tip
//! circles of radius ρ = ρ*·m with centres at
//!
//! ```text
//! Y_c = −h_f·m + ρ,   X_c = π·m/4 + ρ/cos α − Y_c·tan α       (rack frame, Y up)
//! ```
//!
//! While the gear turns φ, the rack translates −r·φ. The generated fillet is the envelope of the
//! tip circle: by the Willis theorem its contact normal passes through the pitch point P, so with
//! h = h_f·m − ρ − x·m (height of P above the circle centre) and γ the angle of the normal from
//! the radial direction (0 at the root, π/2 − α where the fillet meets the involute):
//!
//! ```text
//! r·φ = X_c + h·tan γ,   c = (−h·tan γ, r + x·m + Y_c),   d = (sin γ, cos γ)
//! q = c − ρ·d  (fixed frame),   n = d,   then both rotated by −φ into the gear's frame
//! ```
//!
//! The root circle r_f = r − (h_f − x)·m is cut by the rack's tip land.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::error::{GeometryError, Result};
use crate::involute::inv;
use crate::params::{in_closed, in_open, positive, SpurGearConfig, ToothConfig};
use crate::surface::{SurfaceRegion, ToothSurface};

pub use crate::spur_pair::SpurPair;

/// Which region of the tooth profile a point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "snake_case")]
pub enum ProfileRegion {
    /// The root circle (cut by the rack's tip land). Parameter: polar angle from +y, rad.
    Root,
    /// The trochoidal fillet (cut by the rack's tip circle). Parameter: generating rotation φ, rad.
    Fillet,
    /// The involute flank. Parameter: roll angle t = tan α_k, rad.
    Involute,
    /// The tip circle. Parameter: polar angle from +y, rad.
    TopLand,
}

/// Which side of the tooth a point lies on (seen from outside, tooth pointing up).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "snake_case")]
pub enum ToothSide {
    /// x < 0.
    Left,
    /// x > 0.
    Right,
}

/// One point of a transverse tooth profile, in the gear's frame (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProfilePoint {
    /// Position (x, y), metres.
    pub point_m: Vector2<f64>,
    /// Unit normal pointing out of the material.
    pub normal: Vector2<f64>,
    /// Region of the profile.
    pub region: ProfileRegion,
    /// Side of the tooth.
    pub side: ToothSide,
    /// The region's parameter (see [`ProfileRegion`]), radians.
    pub parameter: f64,
}

/// A validated spur gear cut by a rack (no undercut, not pointed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpurGearDesign {
    /// Number of teeth N.
    pub teeth: u32,
    /// Module m, metres.
    pub module_m: f64,
    /// Pressure angle α, radians.
    pub pressure_angle_rad: f64,
    /// Face width b, metres.
    pub face_width_m: f64,
    /// Addendum over module (dimensionless).
    pub addendum_coefficient: f64,
    /// Dedendum over module (dimensionless), the rack's addendum.
    pub dedendum_coefficient: f64,
    /// Rack tip radius over module (dimensionless).
    pub rack_tip_radius_coefficient: f64,
    /// Profile shift over module (dimensionless).
    pub profile_shift_coefficient: f64,
}

impl SpurGearDesign {
    /// Builds and validates a gear from the file's `[tooth]` and `[pinion]`/`[gear]` sections;
    /// `section` names the keys in errors.
    ///
    /// # Errors
    /// See [`SpurGearDesign::validate`].
    pub fn from_config(tooth: &ToothConfig, gear: &SpurGearConfig, section: &str) -> Result<Self> {
        positive("tooth.module_m", tooth.module_m)?;
        in_open(
            "tooth.pressure_angle_deg",
            tooth.pressure_angle_deg,
            0.0,
            45.0,
        )?;
        let design = Self {
            teeth: gear.teeth,
            module_m: tooth.module_m,
            pressure_angle_rad: tooth.pressure_angle_deg.to_radians(),
            face_width_m: gear.face_width_m,
            addendum_coefficient: gear.addendum_coefficient,
            dedendum_coefficient: gear.dedendum_coefficient,
            rack_tip_radius_coefficient: gear.rack_tip_radius_coefficient,
            profile_shift_coefficient: gear.profile_shift_coefficient,
        };
        design.validate(section)?;
        Ok(design)
    }

    /// Checks ranges and the rack-generation limits: the rack's tip circles fit on its tooth,
    /// their centres lie below the pitch line, the involute is not undercut (its form point lies
    /// above the interference point of the line of action), and the tooth is not pointed.
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] naming `section.key`, the value and the valid range.
    pub fn validate(&self, section: &str) -> Result<()> {
        let key = |k: &str| format!("{section}.{k}");
        positive("tooth.module_m", self.module_m)?;
        in_open(
            "tooth.pressure_angle_deg",
            self.pressure_angle_rad.to_degrees(),
            0.0,
            45.0,
        )?;
        in_closed(&key("teeth"), f64::from(self.teeth), 3.0, 10000.0)?;
        positive(&key("face_width_m"), self.face_width_m)?;
        in_closed(
            &key("addendum_coefficient"),
            self.addendum_coefficient,
            0.0,
            3.0,
        )?;
        in_open(
            &key("dedendum_coefficient"),
            self.dedendum_coefficient,
            0.0,
            3.0,
        )?;
        in_closed(
            &key("profile_shift_coefficient"),
            self.profile_shift_coefficient,
            -1.0,
            1.0,
        )?;
        let rho_max = self.rack_tip_radius_max_coefficient();
        in_closed(
            &key("rack_tip_radius_coefficient"),
            self.rack_tip_radius_coefficient,
            0.0,
            rho_max,
        )?;
        let m = self.module_m;
        let h = self.rack_centre_height_m();
        if h <= 0.0 {
            let limit = self.dedendum_coefficient - self.profile_shift_coefficient;
            return Err(GeometryError::OutOfRange {
                key: key("rack_tip_radius_coefficient"),
                value: self.rack_tip_radius_coefficient,
                valid: format!(
                    "< dedendum − shift = {limit} (tip-circle centre below the pitch line)"
                ),
            });
        }
        // Undercut: the lowest point of the rack's straight flank must not go deeper below the
        // pitch line than the interference point, r·sin²α (Litvin & Fuentes 2004, §10.6).
        let alpha = self.pressure_angle_rad;
        let rho = self.rack_tip_radius_m();
        let depth = self.dedendum_coefficient * m
            - rho * (1.0 - alpha.sin())
            - self.profile_shift_coefficient * m;
        let depth_limit = self.pitch_radius_m() * alpha.sin().powi(2);
        if depth > depth_limit * (1.0 + 1e-12) {
            let min_teeth = 2.0 * depth / (m * alpha.sin().powi(2));
            return Err(GeometryError::OutOfRange {
                key: key("teeth"),
                value: f64::from(self.teeth),
                valid: format!(
                    ">= {min_teeth:.3} to avoid undercut by the rack (form depth {depth:e} m > r·sin²α = {depth_limit:e} m)"
                ),
            });
        }
        let ra = self.tip_radius_m();
        if ra <= self.form_radius_m() {
            return Err(GeometryError::OutOfRange {
                key: key("addendum_coefficient"),
                value: self.addendum_coefficient,
                valid: format!(
                    "tip radius above the form radius {} m",
                    self.form_radius_m()
                ),
            });
        }
        let half = self.half_thickness_angle_at(ra);
        if half <= 0.0 {
            return Err(GeometryError::OutOfRange {
                key: key("addendum_coefficient"),
                value: self.addendum_coefficient,
                valid: "small enough that the tooth is not pointed at its tip".to_string(),
            });
        }
        Ok(())
    }

    /// Pitch radius r = m·N/2, metres.
    pub fn pitch_radius_m(&self) -> f64 {
        0.5 * self.module_m * f64::from(self.teeth)
    }
    /// Base radius r_b = r·cos α, metres.
    pub fn base_radius_m(&self) -> f64 {
        self.pitch_radius_m() * self.pressure_angle_rad.cos()
    }
    /// Tip radius r_a = r + (h_a + x)·m, metres.
    pub fn tip_radius_m(&self) -> f64 {
        self.pitch_radius_m()
            + (self.addendum_coefficient + self.profile_shift_coefficient) * self.module_m
    }
    /// Root radius r_f = r − (h_f − x)·m, metres.
    pub fn root_radius_m(&self) -> f64 {
        self.pitch_radius_m()
            - (self.dedendum_coefficient - self.profile_shift_coefficient) * self.module_m
    }
    /// Rack tip radius ρ = ρ*·m, metres.
    pub fn rack_tip_radius_m(&self) -> f64 {
        self.rack_tip_radius_coefficient * self.module_m
    }
    /// Base pitch p_b = π·m·cos α, metres.
    pub fn base_pitch_m(&self) -> f64 {
        PI * self.module_m * self.pressure_angle_rad.cos()
    }
    /// Half angular tooth thickness on the pitch circle, ψ_p = π/(2N) + 2x·tan α/N, rad.
    pub fn half_thickness_angle_pitch_rad(&self) -> f64 {
        let n = f64::from(self.teeth);
        PI / (2.0 * n) + 2.0 * self.profile_shift_coefficient * self.pressure_angle_rad.tan() / n
    }
    /// Half angular tooth thickness on the base circle, ψ_b = ψ_p + inv α, rad.
    pub fn half_thickness_angle_base_rad(&self) -> f64 {
        self.half_thickness_angle_pitch_rad() + inv(self.pressure_angle_rad)
    }
    /// Half angular tooth thickness at radius `radius_m` ≥ r_b: ψ_b − inv(acos(r_b/r)), rad.
    pub fn half_thickness_angle_at(&self, radius_m: f64) -> f64 {
        let c = (self.base_radius_m() / radius_m).clamp(-1.0, 1.0);
        self.half_thickness_angle_base_rad() - inv(c.acos())
    }
    /// The largest rack tip radius coefficient for which the two tip circles of a rack tooth fit
    /// on its tip land: ρ*_max = (π/4 − h_f·tan α)·cos α/(1 − sin α) (dimensionless).
    pub fn rack_tip_radius_max_coefficient(&self) -> f64 {
        let a = self.pressure_angle_rad;
        (PI / 4.0 - self.dedendum_coefficient * a.tan()) * a.cos() / (1.0 - a.sin())
    }
    /// Rack tip-circle centre (X_c, Y_c) in the rack frame, metres.
    fn rack_centre_m(&self) -> (f64, f64) {
        let m = self.module_m;
        let rho = self.rack_tip_radius_m();
        let a = self.pressure_angle_rad;
        let yc = -self.dedendum_coefficient * m + rho;
        let xc = PI * m / 4.0 + rho / a.cos() - yc * a.tan();
        (xc, yc)
    }
    /// Height of the pitch point above the rack's tip-circle centre, h = h_f·m − ρ − x·m, metres.
    fn rack_centre_height_m(&self) -> f64 {
        (self.dedendum_coefficient - self.profile_shift_coefficient) * self.module_m
            - self.rack_tip_radius_m()
    }
    /// Roll angle t where the fillet meets the involute (the form point), rad.
    pub fn form_roll_rad(&self) -> f64 {
        let (p, _, _) = self.fillet_point(ToothSide::Right, PI / 2.0 - self.pressure_angle_rad);
        let rb = self.base_radius_m();
        ((p.norm_squared() / (rb * rb)) - 1.0).max(0.0).sqrt()
    }
    /// Form radius: where the fillet meets the involute, metres.
    pub fn form_radius_m(&self) -> f64 {
        let (p, _, _) = self.fillet_point(ToothSide::Right, PI / 2.0 - self.pressure_angle_rad);
        p.norm()
    }
    /// Roll angle at the tip circle, t_a = √((r_a/r_b)² − 1), rad.
    pub fn tip_roll_rad(&self) -> f64 {
        let q = self.tip_radius_m() / self.base_radius_m();
        (q * q - 1.0).sqrt()
    }

    /// Signed distance of a point q (gear frame, tooth on +y) to the involute of `side` along
    /// the involute's normal through q (> 0 outside the tooth), and the roll t of its foot:
    ///
    /// ```text
    /// t = θ_b − θ_q + acos(r_b/|q|),   d = √(|q|² − r_b²) − r_b·t
    /// ```
    ///
    /// θ_b the half-thickness angle at the base circle, θ_q the polar angle of q from +y toward
    /// the flank (every normal of an involute is tangent to the base circle, so the foot is
    /// found in closed form). `None` inside the base circle.
    pub fn involute_normal_distance(&self, side: ToothSide, q: Vector2<f64>) -> Option<(f64, f64)> {
        let rb = self.base_radius_m();
        let r = q.norm();
        if r <= rb {
            return None;
        }
        let x = match side {
            ToothSide::Right => q.x,
            ToothSide::Left => -q.x,
        };
        let theta_q = x.atan2(q.y);
        let roll = self.half_thickness_angle_base_rad() - theta_q + (rb / r).acos();
        let d = (r * r - rb * rb).sqrt() - rb * roll;
        Some((d, roll))
    }

    /// The involute point at roll angle `roll_rad` and its outward unit normal, gear frame.
    pub fn involute_point(&self, side: ToothSide, roll_rad: f64) -> (Vector2<f64>, Vector2<f64>) {
        let rb = self.base_radius_m();
        let th = self.half_thickness_angle_base_rad() - roll_rad;
        let er = Vector2::new(th.sin(), th.cos());
        let et = Vector2::new(th.cos(), -th.sin());
        let p = rb * er + rb * roll_rad * et;
        mirror(side, p, et)
    }

    /// The fillet point for normal angle `gamma_rad` ∈ [0, π/2 − α] (0 at the root), its
    /// outward unit normal, and the generating rotation φ (rad), gear frame.
    pub fn fillet_point(
        &self,
        side: ToothSide,
        gamma_rad: f64,
    ) -> (Vector2<f64>, Vector2<f64>, f64) {
        let r = self.pitch_radius_m();
        let (xc, yc) = self.rack_centre_m();
        let h = self.rack_centre_height_m();
        let rho = self.rack_tip_radius_m();
        let x = self.profile_shift_coefficient * self.module_m;
        let phi = (xc + h * gamma_rad.tan()) / r;
        let c = Vector2::new(-h * gamma_rad.tan(), r + x + yc);
        let d = Vector2::new(gamma_rad.sin(), gamma_rad.cos());
        let q = c - rho * d;
        let (p, n) = (rotate(q, -phi), rotate(d, -phi));
        let (p, n) = mirror(side, p, n);
        (p, n, phi)
    }

    /// One tooth's transverse profile as an ordered polyline: from the middle of the tooth space
    /// on the left (polar angle −π/N from +y) over the tooth to the middle of the space on the
    /// right (+π/N), i.e. clockwise seen from +z. The material lies to the right of the direction
    /// of travel; every normal is the outward unit normal.
    ///
    /// Seven segments, in order: left root, left fillet, left involute, top land, right involute,
    /// right fillet, right root. Each segment is sampled with `points_per_segment` points
    /// (≥ 2) including its ends; a point shared by two segments appears once (tagged with the
    /// earlier segment), and a root segment of zero length (a full-round rack tip) contributes no
    /// points. At the tip corner the point is tagged `Involute` with the flank's normal. The
    /// parameters are those of [`ProfileRegion`].
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] if `points_per_segment < 2`.
    pub fn tooth_profile(&self, points_per_segment: usize) -> Result<Vec<ProfilePoint>> {
        if points_per_segment < 2 {
            return Err(GeometryError::OutOfRange {
                key: "points_per_segment".to_string(),
                value: points_per_segment as f64,
                valid: ">= 2".to_string(),
            });
        }
        let right = self.half_profile_right(points_per_segment);
        // Left half: mirror of the right half, reversed so that the walk goes from the left space
        // middle up to the tooth centre.
        let mut out: Vec<ProfilePoint> = right
            .iter()
            .rev()
            .map(|p| ProfilePoint {
                point_m: Vector2::new(-p.point_m.x, p.point_m.y),
                normal: Vector2::new(-p.normal.x, p.normal.y),
                region: p.region,
                side: ToothSide::Left,
                parameter: if matches!(p.region, ProfileRegion::Root | ProfileRegion::TopLand) {
                    -p.parameter
                } else {
                    p.parameter
                },
            })
            .collect();
        // Drop the centre point of the top land from the left half (the right half starts there).
        out.pop();
        out.extend(right);
        Ok(out)
    }

    /// The tooth's surface: the profile of [`SpurGearDesign::tooth_profile`] swept along the
    /// axis, `rows` sections at z from −b/2 to +b/2, in the gear's own frame (z the axis, the
    /// tooth centred on +y). Parameters: z (m) and the profile parameter (rad).
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] for `rows < 2` or `points_per_segment < 2`.
    pub fn tooth_surface(&self, rows: usize, points_per_segment: usize) -> Result<ToothSurface> {
        if rows < 2 {
            return Err(GeometryError::OutOfRange {
                key: "rows".to_string(),
                value: rows as f64,
                valid: ">= 2".to_string(),
            });
        }
        let prof = self.tooth_profile(points_per_segment)?;
        let b = self.face_width_m;
        let mut s = ToothSurface {
            name: "spur_tooth".to_string(),
            frame: SPUR_GEAR_FRAME.to_string(),
            rows,
            cols: prof.len(),
            points_m: Vec::with_capacity(rows * prof.len()),
            normals: Vec::with_capacity(rows * prof.len()),
            params: Vec::with_capacity(rows * prof.len()),
            param_names: ["axial_z_m".to_string(), "profile_parameter_rad".to_string()],
            regions: Vec::with_capacity(rows * prof.len()),
            sides: Vec::with_capacity(rows * prof.len()),
        };
        for i in 0..rows {
            let z = -0.5 * b + b * i as f64 / (rows - 1) as f64;
            for q in &prof {
                s.points_m.push([q.point_m.x, q.point_m.y, z]);
                s.normals.push([q.normal.x, q.normal.y, 0.0]);
                s.params.push([z, q.parameter]);
                s.regions.push(match q.region {
                    ProfileRegion::Root => SurfaceRegion::Root,
                    ProfileRegion::Fillet => SurfaceRegion::Fillet,
                    ProfileRegion::Involute => SurfaceRegion::Flank,
                    ProfileRegion::TopLand => SurfaceRegion::TopLand,
                });
                s.sides.push(q.side);
            }
        }
        Ok(s)
    }

    /// The right half, from the tooth centre (top land, polar angle 0) to the space middle.
    fn half_profile_right(&self, n: usize) -> Vec<ProfilePoint> {
        let nn = (n - 1) as f64;
        let mut pts = Vec::with_capacity(4 * n);
        let ra = self.tip_radius_m();
        let tip_angle = self.half_thickness_angle_at(ra);
        let side = ToothSide::Right;
        // Top land, from the centre to the tip corner (half of the segment's points, at least 2).
        let n_top = n.div_ceil(2).max(2);
        for i in 0..n_top - 1 {
            let th = tip_angle * i as f64 / (n_top - 1) as f64;
            pts.push(ProfilePoint {
                point_m: Vector2::new(ra * th.sin(), ra * th.cos()),
                normal: Vector2::new(th.sin(), th.cos()),
                region: ProfileRegion::TopLand,
                side,
                parameter: th,
            });
        }
        // Involute from the tip down to the form point.
        let (t_tip, t_form) = (self.tip_roll_rad(), self.form_roll_rad());
        for i in 0..n - 1 {
            let t = t_tip + (t_form - t_tip) * i as f64 / nn;
            let (p, nrm) = self.involute_point(side, t);
            pts.push(ProfilePoint {
                point_m: p,
                normal: nrm,
                region: ProfileRegion::Involute,
                side,
                parameter: t,
            });
        }
        // Fillet from the form point (γ = π/2 − α) down to the root (γ = 0).
        let g0 = PI / 2.0 - self.pressure_angle_rad;
        for i in 0..n {
            let g = g0 * (1.0 - i as f64 / nn);
            let (p, nrm, phi) = self.fillet_point(side, g);
            pts.push(ProfilePoint {
                point_m: p,
                normal: nrm,
                region: ProfileRegion::Fillet,
                side,
                parameter: phi,
            });
        }
        // Root circle from the fillet's end to the space middle.
        let rf = self.root_radius_m();
        let th0 = self.rack_centre_m().0 / self.pitch_radius_m();
        let th1 = PI / f64::from(self.teeth);
        if th1 - th0 > 1e-12 {
            for i in 1..n {
                let th = th0 + (th1 - th0) * i as f64 / nn;
                pts.push(ProfilePoint {
                    point_m: Vector2::new(rf * th.sin(), rf * th.cos()),
                    normal: Vector2::new(th.sin(), th.cos()),
                    region: ProfileRegion::Root,
                    side,
                    parameter: th,
                });
            }
        }
        pts
    }
}

/// A spur gear's own frame, as written in file headers.
pub const SPUR_GEAR_FRAME: &str = "the gear's own frame: origin at the gear centre, z along the gear axis, the reference tooth centred on +y; metres";

/// Rotates a 2D vector by `angle` (counter-clockwise).
fn rotate(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Mirrors a right-side point and normal to `side`.
fn mirror(side: ToothSide, p: Vector2<f64>, n: Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
    match side {
        ToothSide::Right => (p, n),
        ToothSide::Left => (Vector2::new(-p.x, p.y), Vector2::new(-n.x, n.y)),
    }
}
