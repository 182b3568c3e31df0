//! The face gear as slices of pinion–rack pairs: an analytic mesh stiffness for face-gear
//! drives, with the contact and the float taken from the geometry's TCA.
//!
//! # Model (assumptions stated)
//!
//! - The face width is cut into `slices` thin slices normal to the pinion axis (the pinion's
//!   transverse planes), of width w. In the section at face-gear radius u the face gear acts
//!   locally like a rack of pressure angle α_u = acos(r_bs·N2/(Ns·u)) = acos(u_min/u), with
//!   u_min = [`FaceGearDrive::min_u_s_m`] (`docs/geometry-conventions.md`).
//! - Each slice of a tooth pair is a spur pair of width w in series: the pinion tooth of
//!   [`super::spur::SpurTooth`] (bending, shear, compression on the involute, Sainsot's fillet
//!   foundation with the pinion's bore), the face-gear tooth as a straight-flanked rack tooth
//!   of the local pressure angle from its root (z = −r_as) to its top land, with the top-land
//!   width of the geometry at that radius, and Yang & Lin's Hertz compliance of width w. The
//!   face-gear body under the tooth (its foundation) is not modelled: there is no published
//!   closed form for it (Sainsot's formula is for a gear with a bore), so the face-gear side is
//!   somewhat too stiff.
//! - The slices are independent springs (no shear coupling between neighbours along the face
//!   width). For the localized (point) contact of a pinion with N1 < Ns teeth this is the
//!   classic slicing (Winkler) approximation: it ignores the spreading of a load band through
//!   the tooth along the face width, which makes a narrow band too compliant.
//! - Contact: the unloaded separation of each slice is the geometry's gap
//!   ([`FaceGearDrive::gap_m`], along the pinion's normal) minimised over the pinion's whole
//!   active profile in that slice (so the pinion's tip edge is seen), or the face gear's top
//!   edge against the pinion flank where that is closer (`slice_springs`), with the
//!   mesh held where the first pair inside the engagement interval touches (the geometry's TCA
//!   rule). The float and the other misalignments of the design move the contact through that
//!   gap field.
//! - The pairs that can bear are decided by the loaded approach, not by the theoretical
//!   engagement interval: the pairs of the interval and one more on each side are candidates,
//!   and while the outermost pair on a side has a slice whose gap is below the approach δ the
//!   next pair on that side joins (the extended tooth contact of loaded teeth: the pair entering
//!   early at the pinion tip, the pair leaving late at the face gear's top edge). The considered
//!   pairs end on each side with a pair that cannot touch, so the solve is exact for the model.
//! - Under the normal load F = T_p/r_b1 the pinion turns until the approach δ (along the
//!   normal, δ = r_b1·Δθ) satisfies Σ_slices w·k′_j·max(0, δ − g_j) = F (exact for the
//!   piecewise-linear springs); the mesh stiffness is the secant k_m = F/δ, the definition of
//!   `docs/dynamics-model.md`. It depends on the load: a point contact has no stiffness at
//!   zero load, so the torque must be positive.

use super::slice_springs::{solve_approach, Slice, SliceModel, Spring, Touch};
use super::spur::SpurTooth;
use super::tooth_beam::{Elastic, ToothBeam};
use crate::error::FemError;
use geometry::{FaceGearDrive, ToothSide};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Options of the sliced face-gear stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FaceGearOptions {
    /// Slices across the face width (≥ 4).
    pub slices: usize,
    /// Positions over one mesh cycle (≥ 4).
    pub positions: usize,
    /// Pinion torque T_p, N·m (> 0).
    pub pinion_torque_n_m: f64,
    /// Pinion bore radius over its root radius (Sainsot's r_int/r_f).
    pub pinion_bore_ratio: f64,
    /// The loaded flank.
    pub side: ToothSide,
}

impl Default for FaceGearOptions {
    fn default() -> Self {
        Self {
            slices: 32,
            positions: 32,
            pinion_torque_n_m: 400.0,
            pinion_bore_ratio: 0.5,
            side: ToothSide::Right,
        }
    }
}

/// k_m(φ) of a face-gear mesh by slicing, and where the load sits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaceMeshStiffness {
    /// Mesh phase, [0, 1); 0 where a new pair enters the engagement.
    pub mesh_phase: Vec<f64>,
    /// Secant mesh stiffness F/δ, N/m.
    pub k_mesh_n_per_m: Vec<f64>,
    /// Loaded approach δ beyond the unloaded contact, m.
    pub approach_m: Vec<f64>,
    /// Tooth pairs carrying load.
    pub pairs_in_contact: Vec<u32>,
    /// Load-weighted mean face-gear radius of the loaded slices, m.
    pub load_centre_radius_m: Vec<f64>,
    /// Radial extent of the loaded slices (outer − inner edge), m.
    pub loaded_width_m: Vec<f64>,
    /// Largest slice line-contact Hertz pressure, Pa.
    pub max_contact_pressure_pa: Vec<f64>,
    /// Per position, the fraction of the normal force on each bearing pair (pinion tooth k at
    /// φ₁ + k·2π/N₁: k = −1 is the next pair to enter, k = 0 entered at phase 0).
    pub load_share: Vec<Vec<(i32, f64)>>,
    /// Per position, the fraction of the normal force carried at the face gear's top edge.
    pub face_top_edge_share: Vec<f64>,
    /// Engagement of one pair over the angular pitch (the geometry's contact ratio).
    pub contact_ratio: f64,
    /// Mean of k_m over the cycle, N/m.
    pub mean_n_per_m: f64,
    /// The float offset of the design used, m.
    pub float_offset_m: f64,
    /// Slice width w, m.
    pub slice_width_m: f64,
}

/// The analytic mesh stiffness of a face-gear drive by slicing (the entry point of
/// `facegear stiffness --method analytic` for face gears). The design's float and
/// misalignments are used as they are.
///
/// # Errors
/// [`FemError::InvalidInput`] for bad options; [`FemError::Design`] when the
/// geometry cannot find the engagement; [`FemError::Degenerate`] when a position has no
/// contact.
pub fn face_gear_mesh_stiffness(
    drive: &FaceGearDrive,
    options: &FaceGearOptions,
) -> Result<FaceMeshStiffness, FemError> {
    if options.slices < 4 {
        return Err(FemError::InvalidInput {
            key: "slices",
            value: options.slices as f64,
            valid: ">= 4",
        });
    }
    if options.positions < 4 {
        return Err(FemError::InvalidInput {
            key: "positions",
            value: options.positions as f64,
            valid: ">= 4",
        });
    }
    if !(options.pinion_torque_n_m.is_finite() && options.pinion_torque_n_m > 0.0) {
        return Err(FemError::InvalidInput {
            key: "pinion_torque_n_m",
            value: options.pinion_torque_n_m,
            valid: "> 0 (a point contact has no stiffness at zero load)",
        });
    }
    let side = options.side;
    let pinion = &drive.pinion;
    let n1 = f64::from(pinion.teeth);
    let n2 = f64::from(drive.face_gear.teeth);
    let pitch1 = 2.0 * PI / n1;
    let rb1 = pinion.base_radius_m();
    let e = drive.material.youngs_modulus_pa;
    let nu = drive.material.poisson_ratio;

    // Slices: the face-gear radii covered by the pinion face.
    let mid = drive.mid_face_m();
    let shift = drive.misalignment.pinion_axial_shift_m;
    let half_b = 0.5 * pinion.face_width_m;
    let r_lo = drive.face_gear.inner_radius_m.max(mid + shift - half_b);
    let r_hi = drive.face_gear.outer_radius_m.min(mid + shift + half_b);
    if r_hi <= r_lo {
        return Err(FemError::Degenerate {
            what: "pinion face and face-gear annulus do not overlap".into(),
            value: r_hi - r_lo,
        });
    }
    let w = (r_hi - r_lo) / options.slices as f64;
    let elastic = Elastic {
        youngs_modulus_pa: e,
        poisson_ratio: nu,
        width_m: w,
    };
    let z_top = drive.top_land_z_m();
    let z_root = drive.root_z_m();
    let height = z_top - z_root;
    let mut slices = Vec::with_capacity(options.slices);
    for j in 0..options.slices {
        let u = r_lo + (j as f64 + 0.5) * w;
        let alpha_u = (drive.min_u_s_m() / u).clamp(-1.0, 1.0).acos();
        let top_half = u * drive.top_land_half_angle_rad(u)?;
        let top_half = top_half.max(1e-3 * drive.shaper.module_m);
        let stations = 16;
        let x: Vec<f64> = (0..=stations)
            .map(|i| height * i as f64 / stations as f64)
            .collect();
        let h: Vec<f64> = x
            .iter()
            .map(|&xi| top_half + (height - xi) * alpha_u.tan())
            .collect();
        slices.push(Slice {
            pinion_axial_m: u - mid - shift,
            face_radius_m: u,
            rack_beam: ToothBeam {
                x_m: x,
                half_thickness_m: h,
            },
            rack_root_z_m: z_root,
            rack_pressure_angle_rad: alpha_u,
            top_edge_s2_m: drive.face_top_edge_point_m(side, u).ok(),
        });
    }
    let tooth = SpurTooth::new(pinion, options.pinion_bore_ratio)?;
    let (a, b) = drive.engagement_interval(side)?;
    let contact_ratio = (b - a) / pitch1;
    let kmax = contact_ratio.ceil() as i32 + 1;
    let force = options.pinion_torque_n_m / rb1;
    let e_star = e / (2.0 * (1.0 - nu * nu));

    let mut out = FaceMeshStiffness {
        mesh_phase: Vec::new(),
        k_mesh_n_per_m: Vec::new(),
        approach_m: Vec::new(),
        pairs_in_contact: Vec::new(),
        load_centre_radius_m: Vec::new(),
        loaded_width_m: Vec::new(),
        max_contact_pressure_pa: Vec::new(),
        load_share: Vec::new(),
        face_top_edge_share: Vec::new(),
        contact_ratio,
        mean_n_per_m: 0.0,
        float_offset_m: drive.misalignment.float_offset_m,
        slice_width_m: w,
    };
    let model = SliceModel {
        drive,
        side,
        slices: &slices,
        tooth: &tooth,
        elastic,
        roll_range_rad: (pinion.form_roll_rad(), pinion.tip_roll_rad()),
        half_face_m: half_b,
    };
    // A pair further than this from the engagement interval, in pitches, bearing means the
    // gaps are wrong (no loaded deflection reaches a pitch): refuse rather than widen forever.
    let max_extra_pairs = 3;
    for i in 0..options.positions {
        let phase = i as f64 / options.positions as f64;
        let phi1 = a + phase * pitch1;
        // The mesh's face-gear angle: the first pair to touch among the pairs inside the
        // engagement interval (the geometry's TCA rule).
        let mut active = Vec::new();
        for k in 0..=kmax {
            let phi1k = phi1 + pitch1 * f64::from(k);
            if phi1k < a - 1e-12 || phi1k > b + 1e-12 {
                continue;
            }
            let Ok(c) = drive.solve_contact(side, phi1k, None, None) else {
                continue;
            };
            active.push((k, c.phi2_rad - 2.0 * PI * f64::from(k) / n2));
        }
        let phi2_mesh = match side {
            ToothSide::Right => active.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
            ToothSide::Left => active.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
        };
        if active.is_empty() || !phi2_mesh.is_finite() {
            return Err(FemError::Degenerate {
                what: format!("no tooth pair in contact at mesh phase {phase}"),
                value: phi1,
            });
        }
        // The candidate pairs: those of the engagement interval and one more on each side; while
        // the outermost pair on a side bears (gap below the loaded approach), the next one joins.
        let pair_springs = |k: i32| {
            let phi1k = phi1 + pitch1 * f64::from(k);
            let phi2k = phi2_mesh + 2.0 * PI * f64::from(k) / n2;
            model.pair_springs(k, phi1k, phi2k)
        };
        let k_first = active.iter().map(|p| p.0).min().unwrap_or(0);
        let k_last = active.iter().map(|p| p.0).max().unwrap_or(0);
        let (mut k_lo, mut k_hi) = (k_first - 1, k_last + 1);
        let mut springs: Vec<Spring> = Vec::new();
        for k in k_lo..=k_hi {
            springs.extend(pair_springs(k)?);
        }
        let delta = loop {
            if springs.is_empty() {
                return Err(FemError::Degenerate {
                    what: format!("no slice in contact at mesh phase {phase}"),
                    value: phi1,
                });
            }
            let delta = solve_approach(&mut springs, force);
            let bears = |k: i32| springs.iter().any(|s| s.pair == k && s.gap_m < delta);
            let (grow_lo, grow_hi) = (bears(k_lo), bears(k_hi));
            if !grow_lo && !grow_hi {
                break delta;
            }
            if k_first - k_lo >= max_extra_pairs || k_hi - k_last >= max_extra_pairs {
                return Err(FemError::Degenerate {
                    what: format!(
                        "at mesh phase {phase} a tooth pair {max_extra_pairs} pitches outside the \
                         engagement interval bears (the gaps do not open with the distance \
                         from the engagement)"
                    ),
                    value: delta,
                });
            }
            if grow_lo {
                k_lo -= 1;
                springs.extend(pair_springs(k_lo)?);
            }
            if grow_hi {
                k_hi += 1;
                springs.extend(pair_springs(k_hi)?);
            }
        };
        let mut pair_force: BTreeMap<i32, f64> = BTreeMap::new();
        let (mut fsum, mut frad, mut rmin, mut rmax, mut pmax) =
            (0.0, 0.0, f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        let mut edge_force = 0.0;
        for s in &springs {
            let fj = s.stiffness_n_per_m * (delta - s.gap_m).max(0.0);
            if fj <= 0.0 {
                continue;
            }
            *pair_force.entry(s.pair).or_insert(0.0) += fj;
            if s.touch == Touch::FaceTopEdge {
                edge_force += fj;
            }
            let u = slices[s.slice].face_radius_m;
            fsum += fj;
            frad += fj * u;
            rmin = rmin.min(u - 0.5 * w);
            rmax = rmax.max(u + 0.5 * w);
            // Line contact of the pinion (radius of curvature r_b1·t) on the flat rack flank.
            let rho = (rb1 * s.roll_rad).max(1e-6);
            pmax = pmax.max((fj / w * e_star / (PI * rho)).sqrt());
        }
        out.mesh_phase.push(phase);
        out.k_mesh_n_per_m.push(force / delta);
        out.approach_m.push(delta);
        out.pairs_in_contact.push(pair_force.len() as u32);
        out.load_share
            .push(pair_force.iter().map(|(&k, &f)| (k, f / fsum)).collect());
        out.face_top_edge_share.push(edge_force / fsum);
        out.load_centre_radius_m.push(frad / fsum);
        out.loaded_width_m.push(rmax - rmin);
        out.max_contact_pressure_pa.push(pmax);
    }
    out.mean_n_per_m = out.k_mesh_n_per_m.iter().sum::<f64>() / out.k_mesh_n_per_m.len() as f64;
    Ok(out)
}

impl FaceMeshStiffness {
    /// The stiffness table (spec format) with `meta` completed by the method's fields (method,
    /// float when `meta` has none, slice width, contact ratio, mean, the columns' units) and the extra
    /// columns `approach_m`, `pairs_in_contact`, `load_centre_radius_m`, `loaded_width_m`,
    /// `max_contact_pressure_pa`, `face_top_edge_share` and `load_share_pinion_tooth_<k>` ("m"
    /// for minus) for every pair that bears somewhere in the cycle.
    ///
    /// # Errors
    /// [`FemError::Table`] if the table does not validate.
    pub fn to_table(&self, mut meta: table::TableMeta) -> Result<table::StiffnessTable, FemError> {
        use table::{columns, ColumnUnit};
        meta.method = table::TableMethod::Analytic;
        meta.method_detail = Some(
            "slices: pinion-rack pairs (potential energy, Yang & Lin Hertz, Sainsot pinion fillet) on the geometry's gap field".into(),
        );
        // The float of the model is the table's float (the caller's drive carries it).
        meta.float_offset_m = Some(self.float_offset_m);
        meta.slice_width_m = Some(self.slice_width_m);
        meta.contact_ratio = Some(self.contact_ratio);
        meta.mean_k_mesh_n_per_m = Some(self.mean_n_per_m);
        if meta.units.is_empty() {
            meta.units = vec![
                ColumnUnit::of(columns::MESH_PHASE),
                ColumnUnit::of(columns::K_MESH),
                ColumnUnit::of(columns::APPROACH),
                ColumnUnit::of(columns::PAIRS_IN_CONTACT),
                ColumnUnit::of(columns::LOAD_CENTRE_RADIUS),
                ColumnUnit::of(columns::LOADED_WIDTH),
                ColumnUnit::of(columns::MAX_CONTACT_PRESSURE),
                ColumnUnit::of(columns::FACE_TOP_EDGE_SHARE),
                ColumnUnit {
                    column: format!("{}_pinion_tooth_*", columns::LOAD_SHARE_PREFIX),
                    unit: "1".into(),
                    note: None,
                },
            ];
        }
        let mut extra = vec![
            ("approach_m".to_string(), self.approach_m.clone()),
            (
                "pairs_in_contact".to_string(),
                self.pairs_in_contact
                    .iter()
                    .map(|&n| f64::from(n))
                    .collect(),
            ),
            (
                "load_centre_radius_m".to_string(),
                self.load_centre_radius_m.clone(),
            ),
            ("loaded_width_m".to_string(), self.loaded_width_m.clone()),
            (
                "max_contact_pressure_pa".to_string(),
                self.max_contact_pressure_pa.clone(),
            ),
            (
                "face_top_edge_share".to_string(),
                self.face_top_edge_share.clone(),
            ),
        ];
        // One column per pair that bears anywhere in the cycle, named as the FE tables name them.
        let mut pairs: Vec<i32> = self.load_share.iter().flatten().map(|p| p.0).collect();
        pairs.sort_unstable();
        pairs.dedup();
        for k in pairs {
            let name = if k < 0 {
                format!("load_share_pinion_tooth_m{}", -k)
            } else {
                format!("load_share_pinion_tooth_{k}")
            };
            let column = self
                .load_share
                .iter()
                .map(|shares| shares.iter().find(|p| p.0 == k).map_or(0.0, |p| p.1))
                .collect();
            extra.push((name, column));
        }
        Ok(table::StiffnessTable::new(
            meta,
            self.mesh_phase.clone(),
            self.k_mesh_n_per_m.clone(),
            None,
            extra,
        )?)
    }
}
