//! The springs of the sliced face-gear model ([`super::face_gear`]): each slice of each tooth
//! pair is one piecewise-linear spring, a stiffness k′ behind an unloaded gap g, and the pinion
//! turns until Σ k′·max(0, δ − g) = F.
//!
//! # Where a slice of a pair touches
//!
//! The slice's gap is the smaller of two clearances, both along the pinion's involute normal:
//!
//! ```text
//! flank:     g_f = min over the active profile t ∈ [t_form, t_tip] of gap(z_j, t)
//! top edge:  g_e = the face gear's top edge at radius u_j against the pinion flank
//!                  (geometry's face_top_edge_gap), if its foot lies on the active profile
//!                  and on the pinion's face
//! g_j = min(g_f, g_e)
//! ```
//!
//! The minimum over the whole active profile reaches the pinion's tip edge (t = t_tip), so a pair
//! before its theoretical start, whose pinion tip already approaches the face-gear flank, has a
//! small finite gap there; the top edge does the same for a pair after its theoretical end, which
//! still bears where the face gear's top land meets its flank. This is the extended tooth contact
//! of the TVMS literature (the contact reaches outside the theoretical path by the loaded
//! deflection): with the gaps measured on the real flanks and their edges, the spring solve
//! decides which of them bear, so the extension scales with the load by itself.
//!
//! # The compliance of a spring
//!
//! In series: the Yang & Lin line Hertz compliance of width w, the pinion tooth of
//! [`super::spur::SpurTooth`] loaded at its contact radius r₁ = r_b1·√(1 + t²) (bending, shear,
//! compression and Sainsot's fillet foundation), and the face-gear slice as a straight-flanked
//! rack tooth of the local pressure angle loaded at the contact height (at its top for the edge).
//! The edge contact takes the same Hertz term as the flank (the edge is not rounded in the
//! geometry; a sharp edge is more compliant than a line contact, so edge springs are somewhat too
//! stiff and the pressure reported there too low).

use super::spur::SpurTooth;
use super::tooth_beam::{hertz_compliance_m_per_n, BeamLoad, Elastic, ToothBeam};
use crate::error::FemError;
use geometry::{FaceGearDrive, ToothSide};
use nalgebra::Vector3;

/// One slice of the face width: where it lies and its rack tooth.
pub(super) struct Slice {
    /// Pinion axial coordinate of the slice centre, m.
    pub(super) pinion_axial_m: f64,
    /// Face-gear radius of the slice centre, m.
    pub(super) face_radius_m: f64,
    /// The face-gear tooth of this slice as a rack tooth (x from its root).
    pub(super) rack_beam: ToothBeam,
    /// Axial coordinate z of the face-gear root, m.
    pub(super) rack_root_z_m: f64,
    /// Local pressure angle α_u = acos(u_min/u), rad.
    pub(super) rack_pressure_angle_rad: f64,
    /// The face gear's top edge of tooth 0 at this radius in S_2 (None outside the flank).
    pub(super) top_edge_s2_m: Option<Vector3<f64>>,
}

/// Where on the pinion a spring touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Touch {
    /// The flanks (or the pinion's tip edge against the face-gear flank).
    Flank,
    /// The face gear's top edge against the pinion flank.
    FaceTopEdge,
}

/// One slice of one tooth pair.
#[derive(Debug, Clone, Copy)]
pub struct Spring {
    /// Unloaded gap g ≥ 0, m.
    pub gap_m: f64,
    /// k′ = 1/(Σ compliances), N/m.
    pub stiffness_n_per_m: f64,
    /// The pair: pinion tooth k at φ₁ + k·2π/N₁.
    pub pair: i32,
    /// The slice index.
    pub slice: usize,
    /// Pinion roll t of the contact point, rad.
    pub roll_rad: f64,
    /// Flank or edge.
    pub touch: Touch,
}

/// What every spring of a cycle shares.
pub(super) struct SliceModel<'a> {
    pub(super) drive: &'a FaceGearDrive,
    pub(super) side: ToothSide,
    pub(super) slices: &'a [Slice],
    pub(super) tooth: &'a SpurTooth,
    pub(super) elastic: Elastic,
    /// The pinion's active profile [t_form, t_tip], rad.
    pub(super) roll_range_rad: (f64, f64),
    /// Half the pinion face width, m.
    pub(super) half_face_m: f64,
}

impl SliceModel<'_> {
    /// The springs of pair k with the pinion at `phi1k_rad` and the face gear at `phi2k_rad`
    /// (the pair's own angles): one per slice where a gap is defined.
    ///
    /// # Errors
    /// [`FemError::Minimum`] for an empty roll range (from [`crate::minimum`]).
    pub(super) fn pair_springs(
        &self,
        pair: i32,
        phi1k_rad: f64,
        phi2k_rad: f64,
    ) -> Result<Vec<Spring>, FemError> {
        let (t_lo, t_hi) = self.roll_range_rad;
        let rb1 = self.drive.pinion.base_radius_m();
        let mut out = Vec::with_capacity(self.slices.len());
        for (j, s) in self.slices.iter().enumerate() {
            let gap = |t: f64| -> Option<f64> {
                self.drive
                    .gap_m(self.side, 0, 0, phi1k_rad, phi2k_rad, s.pinion_axial_m, t)
                    .ok()
                    .flatten()
            };
            let flank = minimise(gap, t_lo, t_hi)?;
            let edge = s
                .top_edge_s2_m
                .and_then(|e| {
                    self.drive
                        .face_top_edge_gap_at(self.side, 0, 0, phi1k_rad, phi2k_rad, e)
                })
                .filter(|e| {
                    (t_lo..=t_hi).contains(&e.pinion_roll_rad)
                        && e.pinion_axial_m.abs() <= self.half_face_m
                });
            let (roll, g, touch) = match (flank, edge) {
                (Some((_, g)), Some(e)) if e.gap_m < g => {
                    (e.pinion_roll_rad, e.gap_m, Touch::FaceTopEdge)
                }
                (None, Some(e)) => (e.pinion_roll_rad, e.gap_m, Touch::FaceTopEdge),
                (Some((t, g)), _) => (t, g, Touch::Flank),
                (None, None) => continue,
            };
            let r1 = rb1 * (1.0 + roll * roll).sqrt();
            let (p_beam, p_fillet) = self
                .tooth
                .compliance(r1, &self.elastic, &self.elastic, true);
            let x_top = s.rack_beam.x_m[s.rack_beam.x_m.len() - 1];
            let xc = match touch {
                Touch::FaceTopEdge => x_top,
                Touch::Flank => {
                    let (p, _) =
                        self.drive
                            .pinion_point_f(self.side, phi1k_rad, s.pinion_axial_m, roll);
                    (p.z - s.rack_root_z_m).clamp(0.0, x_top)
                }
            };
            let rack = s.rack_beam.compliance(
                &BeamLoad {
                    x_contact_m: xc,
                    half_thickness_contact_m: s.rack_beam.half_thickness_at(xc),
                    load_angle_rad: s.rack_pressure_angle_rad,
                },
                &self.elastic,
            );
            let c = hertz_compliance_m_per_n(&self.elastic)
                + p_beam.total_m_per_n()
                + p_fillet
                + rack.total_m_per_n();
            out.push(Spring {
                gap_m: g.max(0.0),
                stiffness_n_per_m: 1.0 / c,
                pair,
                slice: j,
                roll_rad: roll,
                touch,
            });
        }
        Ok(out)
    }
}

/// Smallest gap over the pinion roll [t_lo, t_hi]: [`crate::minimum::scan_minimum`] (16
/// intervals, then Brent's method to 1e-8 of the range), the gap infinite where it is
/// undefined. `Ok(None)` when it is undefined at every sample.
///
/// # Errors
/// [`FemError::Minimum`] when t_lo < t_hi are not finite.
pub fn minimise(
    f: impl Fn(f64) -> Option<f64>,
    t_lo: f64,
    t_hi: f64,
) -> Result<Option<(f64, f64)>, FemError> {
    let mut gap = |t: f64| Ok::<f64, FemError>(f(t).unwrap_or(f64::INFINITY));
    Ok(crate::minimum::scan_minimum(&mut gap, t_lo, t_hi, 16, 1e-8)?.map(|m| (m.x, m.value)))
}

/// The approach δ with Σ k_j·max(0, δ − g_j) = F, exact for the piecewise-linear springs
/// (gaps sorted; on each interval the sum is linear in δ). Sorts `springs` by gap.
pub fn solve_approach(springs: &mut [Spring], force_n: f64) -> f64 {
    springs.sort_by(|a, b| a.gap_m.total_cmp(&b.gap_m));
    let (mut ksum, mut kg) = (0.0, 0.0);
    for i in 0..springs.len() {
        ksum += springs[i].stiffness_n_per_m;
        kg += springs[i].stiffness_n_per_m * springs[i].gap_m;
        let delta = (force_n + kg) / ksum;
        let next = springs.get(i + 1).map_or(f64::INFINITY, |s| s.gap_m);
        if delta <= next {
            return delta;
        }
    }
    (force_n + kg) / ksum
}
