//! Hexahedral meshes of spur gear bodies that follow the rack-generated tooth profile of
//! `geometry` (involute, trochoidal fillet, root land), extruded along the face width.
//!
//! # Topology (one tooth pitch, right half; the left half is its mirror)
//!
//! ```text
//!            tip land (r_a)
//!        ┌───────────────┐ T        tooth block: rows j = flank points P_j from F (fillet,
//!        │  tooth block  │ ╲           γ = γ_F) up the fillet and the involute to the tip T;
//!        │  nw × nh      │  ╲ flank    row j is the arc r = |P_j| from the centre line to P_j,
//!        │               │   ╲         nodes graded toward the flank (geometric)
//!  r_c ──┼───────────────┼ F  ╲___ lower fillet, root land (r_f) to the space middle θ = π/N
//!        │   rim block: radial lines from the bore to the top boundary (arc r_c under the
//!        │   tooth, the lower fillet, the root land), layers graded toward the root
//!  r_i ──┴──────────────────────── bore (tied to the rigid hub)
//! ```
//! γ is the fillet's normal angle from the radial direction (0 at the root, π/2 − α at the
//! form point); the tooth and rim blocks meet at F, γ_F = 45°, where the corner angles of the
//! three elements are 45°, 90°, 45°. The mid-space lines carry the same nodes for fine and
//! coarse teeth (same rim layers), so fine and coarse teeth join conformingly.
//!
//! # Frame
//! The gear's own frame of `geometry::spur`: z the axis (z ∈ [−b/2, b/2]), tooth 0 centred on
//! +y, tooth k that tooth turned by +2πk/N about +z (counter-clockwise seen from +z).
//!
//! # Sets
//! Node set `hub` (the bore). Facet sets, for each meshed tooth k: `tooth{k}_left_flank`,
//! `tooth{k}_right_flank` (the involute, form point to tip), `tooth{k}_left_fillet`,
//! `tooth{k}_right_fillet`, `tooth{k}_top_land`; `bore`; `cut` (the free cut faces of a sector).
//! Left/right as `geometry::ToothSide` (left = x < 0 for tooth 0).

use super::builder::MeshBuilder;
use super::settings::{BodyModel, MeshSettings};
use super::{Facet, HexMesh};
use crate::element::FACES;
use crate::error::FemError;
use geometry::{SpurGearDesign, ToothSide};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::PI;

/// A meshed spur body and what it contains.
#[derive(Debug, Clone)]
pub struct SpurBodyMesh {
    /// the mesh, in the gear's own frame (m)
    pub mesh: HexMesh,
    /// indices of the meshed teeth (all N for a whole body)
    pub teeth: Vec<usize>,
    /// which of `teeth` are meshed fine
    pub fine: Vec<bool>,
    /// bore radius (m)
    pub bore_radius_m: f64,
    /// whole or sector
    pub model: BodyModel,
    /// the tooth (index into the gear's teeth) each element belongs to
    pub element_tooth: Vec<usize>,
    /// axial positions of the node layers (m), ascending (−b/2 … b/2)
    pub z_nodes_m: Vec<f64>,
    /// involute roll angles of the flank node rows of a fine tooth (rad), form point to tip
    pub fine_flank_roll_rad: Vec<f64>,
    /// the same for a coarse tooth (rad)
    pub coarse_flank_roll_rad: Vec<f64>,
}

/// Element counts of one tooth pitch.
#[derive(Debug, Clone, Copy)]
struct Density {
    half_width: usize,
    flank: usize,
    fillet: usize,
    lower_fillet: usize,
    root_land: usize,
}

impl Density {
    fn fine(s: &MeshSettings) -> Self {
        Self {
            half_width: s.tooth_half_width_elements,
            flank: s.flank_elements,
            fillet: s.fillet_elements,
            lower_fillet: s.lower_fillet_elements,
            root_land: s.root_land_elements,
        }
    }

    fn scaled(&self, ratio: f64) -> Self {
        let f = |n: usize| ((n as f64 * ratio).round() as usize).max(1);
        Self {
            half_width: f(self.half_width),
            flank: f(self.flank),
            fillet: f(self.fillet),
            lower_fillet: f(self.lower_fillet),
            root_land: f(self.root_land),
        }
    }
}

/// Cumulative fractions 0 = c_0 < … < c_n = 1 of n intervals in geometric progression whose
/// first interval is `first_over_last` times the last.
fn geometric(n: usize, first_over_last: f64) -> Vec<f64> {
    if n == 1 {
        return vec![0.0, 1.0];
    }
    let q = first_over_last.powf(-1.0 / (n as f64 - 1.0));
    let sizes: Vec<f64> = (0..n).map(|m| q.powi(m as i32)).collect();
    let total: f64 = sizes.iter().sum();
    let mut c = vec![0.0];
    let mut acc = 0.0;
    for s in sizes {
        acc += s;
        c.push(acc / total);
    }
    c[n] = 1.0;
    c
}

/// (r, θ) of a point of the right half, θ the polar angle from +y toward +x.
fn polar(p: Vector2<f64>) -> (f64, f64) {
    (p.norm(), p.x.atan2(p.y))
}

/// Roll angles of the involute node rows: uniform in arc length s = r_b t²/2.
fn flank_rolls(gear: &SpurGearDesign, n: usize) -> Vec<f64> {
    let (t_form, t_tip) = (gear.form_roll_rad(), gear.tip_roll_rad());
    (0..=n)
        .map(|j| (t_form * t_form + (t_tip * t_tip - t_form * t_form) * j as f64 / n as f64).sqrt())
        .collect()
}

/// The 2D node grids of one half pitch (right half, tooth 0), as (r, θ).
struct HalfPitch {
    /// tooth block [j][i], j = 0..=nh (F to tip), i = 0..=nw (centre line to flank)
    tooth: Vec<Vec<(f64, f64)>>,
    /// rows of the tooth block that lie on the fillet (rows 0..n_fillet)
    n_fillet: usize,
    /// rim block [k][i], k = 0..=nr (bore to top), i = 0..=nc (centre line to space middle)
    rim: Vec<Vec<(f64, f64)>>,
    /// columns of the rim top under the tooth (0..nw), then lower fillet, then root land
    nw: usize,
    n_lower_fillet: usize,
}

fn half_pitch(
    gear: &SpurGearDesign,
    d: Density,
    settings: &MeshSettings,
    bore_radius_m: f64,
) -> HalfPitch {
    let alpha = gear.pressure_angle_rad;
    let gamma_form = PI / 2.0 - alpha;
    let gamma_f = (PI / 4.0).min(0.5 * gamma_form);
    let side = ToothSide::Right;
    // Flank rows: upper fillet (γ_F → γ_form), then the involute uniformly in arc length
    // (s ∝ t², t the roll angle) from the form point to the tip.
    let mut flank_pts: Vec<(f64, f64)> = Vec::new();
    for j in 0..d.fillet {
        let g = gamma_f + (gamma_form - gamma_f) * j as f64 / d.fillet as f64;
        flank_pts.push(polar(gear.fillet_point(side, g).0));
    }
    for t in flank_rolls(gear, d.flank) {
        flank_pts.push(polar(gear.involute_point(side, t).0));
    }
    let across = geometric(d.half_width, settings.flank_grading);
    let tooth: Vec<Vec<(f64, f64)>> = flank_pts
        .iter()
        .map(|&(r, th)| across.iter().map(|&c| (r, th * c)).collect())
        .collect();
    // Rim top boundary: under the tooth, lower fillet (γ_F → 0, F excluded), root land.
    let mut top: Vec<(f64, f64)> = tooth[0].clone();
    for m in 1..=d.lower_fillet {
        let g = gamma_f * (1.0 - m as f64 / d.lower_fillet as f64);
        top.push(polar(gear.fillet_point(side, g).0));
    }
    let (rf, th_r0) = *top.last().unwrap_or(&(gear.root_radius_m(), 0.0));
    let th_mid = PI / f64::from(gear.teeth);
    if th_mid - th_r0 > 1e-9 * th_mid {
        for m in 1..=d.root_land {
            top.push((rf, th_r0 + (th_mid - th_r0) * m as f64 / d.root_land as f64));
        }
    } else if let Some(last) = top.last_mut() {
        last.1 = th_mid;
    }
    // Rim layers from the bore: successive sizes shrink by rim_grading toward the root.
    let nr = settings.rim_elements;
    let layers = geometric(nr, settings.rim_grading.powi(nr as i32 - 1));
    let rim: Vec<Vec<(f64, f64)>> = layers
        .iter()
        .map(|&s| {
            top.iter()
                .map(|&(r, th)| (bore_radius_m + (r - bore_radius_m) * s, th))
                .collect()
        })
        .collect();
    HalfPitch {
        tooth,
        n_fillet: d.fillet,
        rim,
        nw: d.half_width,
        n_lower_fillet: d.lower_fillet,
    }
}

/// The local face of element `e` holding global nodes `a` and `b` (a lateral face).
fn face_with(conn: &[usize; 8], a: usize, b: usize) -> usize {
    (2..6)
        .find(|&f| {
            let nodes = FACES[f].map(|k| conn[k]);
            nodes.contains(&a) && nodes.contains(&b)
        })
        .unwrap_or(2)
}

/// Meshes a spur gear body.
///
/// `centre_tooth` is the tooth at the centre of the contact zone: the `fine_teeth` teeth nearest
/// to it are meshed fine, the rest with `coarse_ratio` of the counts, and a sector model keeps
/// the `sector_teeth` teeth nearest to it. The bore (radius `bore_radius_ratio` · r_f) is the
/// node set `hub`.
///
/// # Errors
/// [`FemError::InvalidSetting`] for settings out of range or a sector larger than the gear;
/// [`FemError::NonPositiveJacobian`] if an element comes out inverted (a profile the topology
/// cannot follow).
pub fn spur_body(
    gear: &SpurGearDesign,
    settings: &MeshSettings,
    centre_tooth: usize,
) -> Result<SpurBodyMesh, FemError> {
    settings.validate()?;
    let n = gear.teeth as usize;
    if settings.model == BodyModel::Sector && settings.sector_teeth >= n {
        return Err(FemError::InvalidSetting {
            key: "fem.sector_teeth",
            value: settings.sector_teeth as f64,
            valid: "fewer than the gear's teeth (use model = \"whole\")",
        });
    }
    let bore_radius_m = settings.bore_radius_ratio * gear.root_radius_m();
    let cyc = |k: usize| {
        let d = (k + n - centre_tooth % n) % n;
        d.min(n - d)
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&k| (cyc(k), k));
    let teeth: Vec<usize> = match settings.model {
        BodyModel::Whole => (0..n).collect(),
        BodyModel::Sector => {
            let mut t = order[..settings.sector_teeth].to_vec();
            t.sort_unstable();
            t
        }
    };
    let fine_set: Vec<usize> = order[..settings.fine_teeth.min(n)].to_vec();
    let fine: Vec<bool> = teeth.iter().map(|k| fine_set.contains(k)).collect();
    let fine_d = Density::fine(settings);
    let coarse_d = fine_d.scaled(settings.coarse_ratio);
    let hp_fine = half_pitch(gear, fine_d, settings, bore_radius_m);
    let hp_coarse = half_pitch(gear, coarse_d, settings, bore_radius_m);
    let nz = settings.face_width_elements;
    let b = gear.face_width_m;
    let zs: Vec<f64> = (0..=nz)
        .map(|l| -0.5 * b + b * l as f64 / nz as f64)
        .collect();
    let tol = 1e-6 * gear.module_m;
    let mut mb = MeshBuilder::new(tol);
    let pitch = 2.0 * PI / n as f64;
    let mut element_tooth: Vec<usize> = Vec::new();
    for (ti, &k) in teeth.iter().enumerate() {
        let hp = if fine[ti] { &hp_fine } else { &hp_coarse };
        let phi = pitch * k as f64;
        let (c, s) = (phi.cos(), phi.sin());
        for side in [ToothSide::Left, ToothSide::Right] {
            let sign = if side == ToothSide::Right { 1.0 } else { -1.0 };
            let place = |(r, th): (f64, f64), z: f64| {
                let (x, y) = (sign * r * th.sin(), r * th.cos());
                Vector3::new(c * x - s * y, s * x + c * y, z)
            };
            // Node ids [layer][row][col] of both blocks.
            let ids = |grid: &Vec<Vec<(f64, f64)>>, mb: &mut MeshBuilder| -> Vec<Vec<Vec<usize>>> {
                zs.iter()
                    .map(|&z| {
                        grid.iter()
                            .map(|row| row.iter().map(|&p| mb.node(place(p, z))).collect())
                            .collect()
                    })
                    .collect()
            };
            let tid = ids(&hp.tooth, &mut mb);
            let rid = ids(&hp.rim, &mut mb);
            let sname = if side == ToothSide::Right {
                "right"
            } else {
                "left"
            };
            // Quads (i, j) → element nodes, counter-clockwise seen from +z.
            let quad = |g: &Vec<Vec<Vec<usize>>>, l: usize, j: usize, i: usize| -> [usize; 8] {
                let q = if side == ToothSide::Right {
                    [(j, i), (j, i + 1), (j + 1, i + 1), (j + 1, i)]
                } else {
                    [(j, i + 1), (j, i), (j + 1, i), (j + 1, i + 1)]
                };
                let lo = q.map(|(jj, ii)| g[l][jj][ii]);
                let hi = q.map(|(jj, ii)| g[l + 1][jj][ii]);
                [lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]]
            };
            let nh = hp.tooth.len() - 1;
            let nw = hp.nw;
            for l in 0..nz {
                for j in 0..nh {
                    for i in 0..nw {
                        let conn = quad(&tid, l, j, i);
                        let e = mb.element(conn);
                        if i + 1 == nw {
                            let (a, bb) = (tid[l][j][nw], tid[l][j + 1][nw]);
                            let f = Facet {
                                element: e,
                                face: face_with(&conn, a, bb),
                            };
                            let region = if j < hp.n_fillet { "fillet" } else { "flank" };
                            mb.add_facet_to_set(&format!("tooth{k}_{sname}_{region}"), f);
                        }
                        if j + 1 == nh {
                            let (a, bb) = (tid[l][nh][i], tid[l][nh][i + 1]);
                            let f = Facet {
                                element: e,
                                face: face_with(&conn, a, bb),
                            };
                            mb.add_facet_to_set(&format!("tooth{k}_top_land"), f);
                        }
                    }
                }
                let nr = hp.rim.len() - 1;
                let nc = hp.rim[0].len() - 1;
                for kk in 0..nr {
                    for i in 0..nc {
                        let conn = quad(&rid, l, kk, i);
                        let e = mb.element(conn);
                        if kk == 0 {
                            let f = Facet {
                                element: e,
                                face: face_with(&conn, rid[l][0][i], rid[l][0][i + 1]),
                            };
                            mb.add_facet_to_set("bore", f);
                        }
                        if kk + 1 == nr && i >= nw && i < nw + hp.n_lower_fillet {
                            let f = Facet {
                                element: e,
                                face: face_with(&conn, rid[l][nr][i], rid[l][nr][i + 1]),
                            };
                            mb.add_facet_to_set(&format!("tooth{k}_{sname}_fillet"), f);
                        }
                    }
                }
            }
            for layer in &rid {
                mb.add_nodes_to_set("hub", layer[0].iter().copied());
            }
            element_tooth.resize(mb.mesh().n_elements(), k);
        }
    }
    let mut mesh = mb.finish();
    if settings.model == BodyModel::Sector {
        // The cut faces: boundary facets on the two mid-space planes at the ends of the sector.
        let ends = sector_end_angles(&teeth, n);
        let mut cut = Vec::new();
        for f in mesh.boundary_facets() {
            let x = mesh.facet_coords(f);
            let on = |ang: f64| {
                let nrm = Vector2::new(ang.cos(), ang.sin());
                x.iter()
                    .all(|p| (p.x * nrm.x + p.y * nrm.y).abs() <= 1e3 * tol)
            };
            if ends.iter().any(|&a| on(a)) {
                cut.push(f);
            }
        }
        mesh.facet_sets.insert("cut".to_string(), cut);
    }
    mesh.check_jacobians()?;
    Ok(SpurBodyMesh {
        mesh,
        teeth,
        fine,
        bore_radius_m,
        model: settings.model,
        element_tooth,
        z_nodes_m: zs,
        fine_flank_roll_rad: flank_rolls(gear, fine_d.flank),
        coarse_flank_roll_rad: flank_rolls(gear, coarse_d.flank),
    })
}

/// Angles (from +x, counter-clockwise) of the normals of the two cut planes of a sector, each
/// plane through the axis and a mid-space line: tooth k is centred at polar angle π/2 + 2πk/N, its
/// spaces at ± π/N from there; the normal of the plane at angle ψ is at ψ + π/2.
fn sector_end_angles(teeth: &[usize], n: usize) -> Vec<f64> {
    let pitch = 2.0 * PI / n as f64;
    // The sector is contiguous (cyclically); find its two ends: a tooth whose neighbour is absent.
    let has = |k: usize| teeth.contains(&(k % n));
    let mut out = Vec::new();
    for &k in teeth {
        let centre = PI / 2.0 + pitch * k as f64;
        if !has(k + 1) {
            out.push(centre + 0.5 * pitch + PI / 2.0);
        }
        if !has(k + n - 1) {
            out.push(centre - 0.5 * pitch + PI / 2.0);
        }
    }
    out
}
