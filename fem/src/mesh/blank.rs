//! The face-gear blank: the ring that carries the teeth, the web that carries the ring and the
//! hub where the blank is held, as the config's `[face_gear_blank]` section.
//!
//! ```text
//!   z_2 ↑        teeth (root plane z_root)
//!       │   ┌──────────────────┐            ring: r ∈ [R_i, R_o] (the toothed annulus),
//!       │   │      ring        │ t_rim          z ∈ [z_root − t_rim, z_root]
//!  ┌────┴───┤                  │            web:  r ∈ [R_w, R_i], its mid-plane web_offset_m
//!  │ hub ═══╪═══ web ══════════│ t_web          above the ring's back face z_b = z_root − t_rim
//!  └────────┘──────────────────┘ z_b        hub:  r ∈ [R_h, R_w], z ∈ [z_b, z_root − m]
//!  R_h      R_w               R_i   R_o     held: the hub's bore r = R_h (the shaft, rigid)
//! ```
//!
//! ```toml
//! [face_gear_blank]
//! rim_thickness_m = 0.015    # t_rim: the ring from the root plane to its back face
//! web_thickness_m = 0.012    # t_web: axial thickness of the web
//! web_offset_m = 0.006       # the web's mid-plane above the ring's back face
//! web_hub_radius_m = 0.170   # R_w: where the web meets the hub
//! held_radius_m = 0.160      # R_h: the bore (or bolt flange) where the blank is held
//! ```
//!
//! The ring's top module below the root is the tooth-root block of the mesh
//! ([`crate::mesh::face_gear_whole`]); the web and the hub attach to the ring below it, so the
//! web lies in [z_b, z_root − m]: t_web/2 ≤ web_offset_m ≤ t_rim − m − t_web/2. The defaults are
//! the proportions of a helicopter face gear (a ring six modules deep with its teeth on one
//! face, carried by a short web to a hub on a large-diameter shaft): for the seed design (m =
//! 2.5 mm, annulus 0.190–0.222 m) a ring 15 mm deep, a 12 mm web flush with the ring's back face
//! reaching in 20 mm to a hub at 170 mm, held at a 160 mm flange. A thinner, longer web is far
//! softer (a 5 mm web to a hub at 90 mm moves the ring ~1 mm under the seed's 400 N·m, more
//! some forty times the teeth's approach): the README's stiffness section gives k_m against the
//! web and the ring. Every length is in metres.

use crate::error::FemError;
use geometry::FaceGearDrive;
use serde::{Deserialize, Serialize};

/// `[face_gear_blank]`: the ring, web and hub of the whole face-gear body (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaceGearBlank {
    /// Axial thickness of the ring below the root plane \[m\].
    pub rim_thickness_m: f64,
    /// Axial thickness of the web \[m\].
    pub web_thickness_m: f64,
    /// Axial position of the web's mid-plane above the ring's back face \[m\].
    pub web_offset_m: f64,
    /// Radius where the web meets the hub \[m\], below the annulus' inner radius.
    pub web_hub_radius_m: f64,
    /// Radius of the bore (or flange) where the blank is held \[m\], at most `web_hub_radius_m`
    /// (equal: the web's inner edge is held, no hub).
    pub held_radius_m: f64,
}

impl Default for FaceGearBlank {
    fn default() -> Self {
        Self {
            rim_thickness_m: 0.015,
            web_thickness_m: 0.012,
            web_offset_m: 0.006,
            web_hub_radius_m: 0.170,
            held_radius_m: 0.160,
        }
    }
}

impl FaceGearBlank {
    /// Every key, in the order of the fields.
    pub const KEYS: [&'static str; 5] = [
        "rim_thickness_m",
        "web_thickness_m",
        "web_offset_m",
        "web_hub_radius_m",
        "held_radius_m",
    ];

    /// The ring's back face z_b = z_root − t_rim in S_2 \[m\].
    pub fn back_face_z_m(&self, drive: &FaceGearDrive) -> f64 {
        drive.root_z_m() - self.rim_thickness_m
    }

    /// Checks every key against the drive it carries (module m, annulus inner radius R_i).
    ///
    /// ```text
    /// 1.5 m ≤ t_rim ≤ 20 m          (the tooth-root block is 1 m deep, the web and hub below it)
    /// 0 < t_web ≤ t_rim − m
    /// t_web/2 ≤ web_offset_m ≤ t_rim − m − t_web/2
    /// 0 < R_w < R_i,   0 < R_h ≤ R_w
    /// ```
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] naming the key `face_gear_blank.<key>`, its value and the
    /// valid range.
    pub fn validate(&self, drive: &FaceGearDrive) -> Result<(), FemError> {
        let m = drive.shaper.module_m;
        let check = |key: &'static str, v: f64, ok: bool, valid: &'static str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(FemError::InvalidSetting {
                    key,
                    value: v,
                    valid,
                })
            }
        };
        let t = self.rim_thickness_m;
        check(
            "face_gear_blank.rim_thickness_m",
            t,
            t >= 1.5 * m && t <= 20.0 * m,
            "[1.5, 20] modules (m): the tooth-root block is one module deep",
        )?;
        let w = self.web_thickness_m;
        check(
            "face_gear_blank.web_thickness_m",
            w,
            w > 0.0 && w <= t - m + 1e-12 * m,
            "(0, rim_thickness_m − module]: the web joins the ring below its tooth-root block",
        )?;
        let o = self.web_offset_m;
        check(
            "face_gear_blank.web_offset_m",
            o,
            o >= 0.5 * w - 1e-12 * m && o <= t - m - 0.5 * w + 1e-12 * m,
            "[web_thickness_m/2, rim_thickness_m − module − web_thickness_m/2] above the ring's back face",
        )?;
        let rw = self.web_hub_radius_m;
        check(
            "face_gear_blank.web_hub_radius_m",
            rw,
            rw > 0.0 && rw < drive.face_gear.inner_radius_m,
            "(0, face_gear.inner_radius_m): the web runs in from the ring's inner radius",
        )?;
        let rh = self.held_radius_m;
        check(
            "face_gear_blank.held_radius_m",
            rh,
            rh > 0.0 && rh <= rw,
            "(0, web_hub_radius_m]: the bore lies inside the hub",
        )?;
        Ok(())
    }
}
