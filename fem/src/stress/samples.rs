//! Reference problems for the root stress: a tooth-like cantilever (a tooth on a base block,
//! its flanks straight lines at the flank angle α to the centre line, joined to the base by
//! circular fillets of radius ρ) under a tip load, against beam theory with ISO 6336-3's stress
//! correction factor Y_S.
//!
//! ```text
//! (x across the tooth, y up it, z along the width b; fillet centres (±c_x, 0), c_x = s/2 + ρ/cos α)
//! flanks:  x = ±(s/2 − y tan α), from the fillet's tangent point (y = −ρ sin α) to the tip y = h_t
//! fillets: arcs from the tangent angle α (at the flank) to 90° (at the root line y = −ρ)
//! base:    |x| ≤ c_x + land, −ρ − depth ≤ y ≤ −ρ, its bottom face clamped
//! load:    F along (cos β, −sin β), a uniform traction on the tip face y = h_t
//! ```
//!
//! ISO 6336-3's critical section is where the fillet's tangent makes 30° with the tooth's centre
//! line (the fillet point at the tangent angle 30°), and its nominal stress is the bending of the
//! load's tangential component F cos β about that section, with the arm h_F from the section to
//! where the line of action crosses the centre line (here the tip face's centre):
//!
//! ```text
//! s_F = 2 (c_x − ρ cos 30°),   y_F = −ρ sin 30°,   h_F = h_t − y_F,   ρ_F = ρ
//! σ = 6 F cos β h_F / (b s_F²) · Y_S,   Y_S = (1.2 + 0.13 L) q_s^(1/(1.21 + 2.3/L)),  L = s_F/h_F, q_s = s_F/(2ρ)
//! ```
//!
//! (Y_S: [`crate::reference::iso6336_strength::stress_correction_factor`]). For a basic-rack tooth
//! ([`FilletedCantilever::rack_tooth`]: α = β = α_n, the fillet radius of the tool's tip, the load
//! normal to the flank at the tip) this is exactly ISO's σ_F0 = F_t/(b m) Y_F Y_S of a gear of
//! infinite tooth count: with α_Fen = α_n, Y_F = 6 (h_Fe/m) cos α_Fen / ((s_Fn/m)² cos α_n) and
//! F_t = F cos α_n the product is the σ above. The tension is on the fillet at x < 0 (the side
//! the load's lateral part pulls away from), the compression on the other.
//!
//! The straight tooth ([`FilletedCantilever::tooth_like`], α = β = 0) is a cantilever of three
//! tooth thicknesses' height under a purely lateral load: beyond the proportions (L = 0.66
//! against 1.1–2.2 on gear teeth) and the load (no radial part) of the gear-tooth fillets Y_S is
//! fitted to, and its FE factor on the nominal stress is not Y_S (the README's stress section
//! gives both, and how each difference adds up).

use crate::boundary::Constraints;
use crate::element::Formulation;
use crate::error::FemError;
use crate::material::Material;
use crate::mesh::builder::MeshBuilder;
use crate::mesh::HexMesh;
use crate::reference::iso6336_strength::stress_correction_factor;
use crate::solve::{FactorizedBody, LoadPoint};
use crate::stress::recovery::{nodal_stress, principal};
use faer::Par;
use nalgebra::{Vector2, Vector3};
use std::f64::consts::PI;

/// The filleted cantilever (lengths in m, angles in rad, force in N) and its element counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilletedCantilever {
    /// s: tooth thickness where the flank lines cross the fillet centres' height y = 0.
    pub thickness_m: f64,
    /// α: the angle of each flank to the centre line (0: a straight tooth), in [0, 40°].
    pub flank_angle_rad: f64,
    /// β: the load's angle below the lateral direction (0: lateral; α: normal to the flank).
    pub load_angle_rad: f64,
    /// Length of the base's top land beyond the fillet, on either side.
    pub land_m: f64,
    /// Depth of the base block below the root line.
    pub base_depth_m: f64,
    /// h_t: tooth height above the fillets' top (y = 0) to the loaded tip face.
    pub height_m: f64,
    /// ρ: fillet radius.
    pub fillet_radius_m: f64,
    /// b: width along z.
    pub width_m: f64,
    /// F: the tip force, along (cos β, −sin β).
    pub force_n: f64,
    /// Elements along each fillet's quarter circle (half of them in the tooth block).
    pub fillet_elements: usize,
    /// Mesh refinement multiplier of every other count (1 = the base mesh).
    pub refine: usize,
}

/// What the FE gives and what beam theory with Y_S predicts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilletedCantileverResult {
    /// Largest σ₁ on the tension fillet (Pa).
    pub fe_tension_pa: f64,
    /// Smallest σ₃ on the compression fillet (Pa).
    pub fe_compression_pa: f64,
    /// Largest σ₁ on the tension fillet in the mid-plane z = 0 (Pa).
    pub fe_tension_mid_plane_pa: f64,
    /// 6 F cos β h_F / (b s_F²) (Pa).
    pub nominal_pa: f64,
    /// Y_S of ISO 6336-3 at this section.
    pub stress_correction_factor: f64,
    /// Degrees of freedom of the model.
    pub dofs: usize,
}

impl FilletedCantilever {
    /// A tooth-like proportion: s = 4 mm, h_t = 6 mm, ρ = 1 mm, b = 8 mm, F = 1 kN
    /// (q_s = 2.13, L = 0.66: inside Y_S's fitted range, like a gear tooth of module ≈ 2 mm).
    pub fn tooth_like() -> Self {
        Self {
            thickness_m: 4e-3,
            flank_angle_rad: 0.0,
            load_angle_rad: 0.0,
            land_m: 4e-3,
            base_depth_m: 4e-3,
            height_m: 6e-3,
            fillet_radius_m: 1e-3,
            width_m: 8e-3,
            force_n: 1000.0,
            fillet_elements: 12,
            refine: 1,
        }
    }

    /// A tooth of the ISO 53 basic rack (profile A) of module `module_m`: α_n = 20°, tip
    /// (addendum) 1.0 m and root (dedendum) 1.25 m from the reference line, where the tooth is
    /// π m/2 thick, root fillet ρ = 0.38 m (the tool's tip radius); the load F normal to the
    /// flank at the tip (β = α_n), on a base of land π m/2 beyond each fillet and depth 3 m, face
    /// width 4 m. The gear of infinite tooth count, the limit ISO 6336-3's Y_F and Y_S cover.
    pub fn rack_tooth(module_m: f64) -> Self {
        let (m, a) = (module_m, 20f64.to_radians());
        let rho = 0.38 * m;
        let y_ref = -rho + 1.25 * m;
        Self {
            thickness_m: 2.0 * (0.25 * PI * m + y_ref * a.tan()),
            flank_angle_rad: a,
            load_angle_rad: a,
            land_m: 0.5 * PI * m,
            base_depth_m: 3.0 * m,
            height_m: y_ref + m,
            fillet_radius_m: rho,
            width_m: 4.0 * m,
            force_n: 1000.0,
            fillet_elements: 12,
            refine: 1,
        }
    }

    /// The fillet centres' distance from the centre line, c_x = s/2 + ρ/cos α.
    fn centre_x_m(&self) -> f64 {
        0.5 * self.thickness_m + self.fillet_radius_m / self.flank_angle_rad.cos()
    }

    /// Beam theory with ISO's Y_S: (nominal 6 F cos β h_F/(b s_F²), Y_S).
    ///
    /// # Errors
    /// As [`stress_correction_factor`].
    pub fn reference(&self) -> Result<(f64, f64), FemError> {
        let rho = self.fillet_radius_m;
        let a = PI / 6.0;
        let s_f = 2.0 * (self.centre_x_m() - rho * a.cos());
        let h_f = self.height_m + rho * a.sin();
        let nominal =
            6.0 * self.force_n * self.load_angle_rad.cos() * h_f / (self.width_m * s_f * s_f);
        let (y_s, _) = stress_correction_factor(s_f, h_f, rho)?;
        Ok((nominal, y_s))
    }

    /// The half-profile quads of x ≥ 0 (2D nodes), and whether each node lies on the fillet.
    fn half_quads(&self) -> Vec<[(Vector2<f64>, bool); 4]> {
        let r = self.refine.max(1);
        let (s, h, rho) = (self.thickness_m, self.height_m, self.fillet_radius_m);
        let (alpha, tan_a) = (self.flank_angle_rad, self.flank_angle_rad.tan());
        let nf = self.fillet_elements.max(2) / 2 * r;
        let nw = 6 * r;
        let nside = 12 * r;
        let nland = 6 * r;
        let nr = 8 * r;
        let c = Vector2::new(self.centre_x_m(), 0.0);
        let fillet = |phi: f64| c + rho * Vector2::new(-phi.cos(), -phi.sin());
        // Geometric grading toward the surface: the first (surface) cell 1/4 of the last.
        let graded = |n: usize| -> Vec<f64> {
            let q = 4f64.powf(1.0 / (n as f64 - 1.0));
            let sizes: Vec<f64> = (0..n).map(|k| q.powi(k as i32)).collect();
            let tot: f64 = sizes.iter().sum();
            let mut acc = 0.0;
            let mut out = vec![0.0];
            for sz in sizes {
                acc += sz;
                out.push(acc / tot);
            }
            out
        };
        let mut quads = Vec::new();
        // Tooth block: rows from the 45° fillet point to the flank's tangent point (angle α),
        // up the flank to the tip; row j from x = 0 to P_j, nodes graded toward the flank
        // (t = 1 − graded).
        let mut rows: Vec<(Vector2<f64>, bool)> = Vec::new();
        for k in 0..=nf {
            let phi = PI / 4.0 + (alpha - PI / 4.0) * k as f64 / nf as f64;
            rows.push((fillet(phi), true));
        }
        let y_t = -rho * alpha.sin();
        for k in 1..=nside {
            let y = y_t + (h - y_t) * k as f64 / nside as f64;
            rows.push((Vector2::new(0.5 * s - y * tan_a, y), false));
        }
        let across: Vec<f64> = graded(nw).iter().rev().map(|g| 1.0 - g).collect();
        let node_t = |p: &(Vector2<f64>, bool), i: usize| -> (Vector2<f64>, bool) {
            let t = across[i];
            (Vector2::new(p.0.x * t, p.0.y), p.1 && i == nw)
        };
        for j in 0..rows.len() - 1 {
            for i in 0..nw {
                quads.push([
                    node_t(&rows[j], i),
                    node_t(&rows[j], i + 1),
                    node_t(&rows[j + 1], i + 1),
                    node_t(&rows[j + 1], i),
                ]);
            }
        }
        // Base block: its top from the centre line under the tooth to the 45° point, down the
        // lower fillet to (s/2 + ρ, −ρ), along the land to the base's end; vertical lines down to
        // the clamped bottom, layers graded toward the top.
        let mut top: Vec<(Vector2<f64>, bool)> = (0..=nw).map(|i| node_t(&rows[0], i)).collect();
        for k in 1..=nf {
            let phi = PI / 4.0 * (1.0 + k as f64 / nf as f64);
            top.push((fillet(phi), true));
        }
        let x0 = c.x;
        for k in 1..=nland {
            top.push((
                Vector2::new(x0 + self.land_m * k as f64 / nland as f64, -rho),
                false,
            ));
        }
        let y_bot = -rho - self.base_depth_m;
        let depth = graded(nr);
        let at = |p: &(Vector2<f64>, bool), k: usize| -> (Vector2<f64>, bool) {
            let t = depth[k];
            (
                Vector2::new(p.0.x, p.0.y + (y_bot - p.0.y) * t),
                p.1 && k == 0,
            )
        };
        for i in 0..top.len() - 1 {
            for k in 0..nr {
                quads.push([
                    at(&top[i], k),
                    at(&top[i], k + 1),
                    at(&top[i + 1], k + 1),
                    at(&top[i + 1], k),
                ]);
            }
        }
        quads
    }

    /// The mesh (both halves, extruded over the width) with node sets `clamp` (bottom),
    /// `fillet_tension` (x < 0), `fillet_compression` (x > 0) and facet set `tip`.
    pub fn mesh(&self) -> HexMesh {
        let nz = 4 * self.refine.max(1);
        let tol = 1e-6 * self.fillet_radius_m / self.fillet_elements as f64;
        let mut mb = MeshBuilder::new(tol);
        let y_bot = -self.fillet_radius_m - self.base_depth_m;
        let half = self.half_quads();
        let mut sets: Vec<(usize, &'static str)> = Vec::new();
        let mut tip = Vec::new();
        for mirror in [1.0, -1.0] {
            for q in &half {
                let mut q2 = q.map(|(p, f)| (Vector2::new(mirror * p.x, p.y), f));
                let area2: f64 = (0..4)
                    .map(|k| {
                        let (a, b) = (q2[k].0, q2[(k + 1) % 4].0);
                        a.x * b.y - b.x * a.y
                    })
                    .sum();
                if area2 < 0.0 {
                    q2.reverse();
                }
                for l in 0..nz {
                    let z0 = self.width_m * (l as f64 / nz as f64 - 0.5);
                    let z1 = self.width_m * ((l + 1) as f64 / nz as f64 - 0.5);
                    let mut conn = [0usize; 8];
                    for k in 0..4 {
                        let (p, on_fillet) = q2[k];
                        for (off, z) in [(0, z0), (4, z1)] {
                            let n = mb.node(Vector3::new(p.x, p.y, z));
                            conn[k + off] = n;
                            if on_fillet {
                                let name = if p.x < 0.0 {
                                    "fillet_tension"
                                } else {
                                    "fillet_compression"
                                };
                                sets.push((n, name));
                            }
                            if (p.y - y_bot).abs() < tol {
                                sets.push((n, "clamp"));
                            }
                        }
                    }
                    let e = mb.element(conn);
                    for face in 0..6 {
                        let f = crate::mesh::Facet { element: e, face };
                        let on_tip = crate::element::FACES[face]
                            .iter()
                            .all(|&a| (mb.mesh().nodes_m[conn[a]].y - self.height_m).abs() < tol);
                        if on_tip {
                            tip.push(f);
                        }
                    }
                }
            }
        }
        for (n, name) in sets {
            mb.add_nodes_to_set(name, [n]);
        }
        for f in tip {
            mb.add_facet_to_set("tip", f);
        }
        mb.finish()
    }

    /// Solves the cantilever (C3D8I) and reads the fillets.
    ///
    /// # Errors
    /// [`FemError::InvalidInput`] for a flank angle outside [0, 40°] or flanks that meet below
    /// the tip; meshing, factorization and stress-recovery errors; as [`Self::reference`].
    pub fn solve(&self) -> Result<FilletedCantileverResult, FemError> {
        let a = self.flank_angle_rad;
        if !(0.0..=40f64.to_radians()).contains(&a) {
            return Err(FemError::InvalidInput {
                key: "FilletedCantilever::flank_angle_rad",
                value: a,
                valid: "[0, 40°] in rad (the tooth block meets the fillet at its 45° point)",
            });
        }
        let tip_half_m = 0.5 * self.thickness_m - self.height_m * a.tan();
        if tip_half_m.is_nan() || tip_half_m <= 0.0 {
            return Err(FemError::InvalidInput {
                key: "FilletedCantilever::height_m",
                value: self.height_m,
                valid: "below the height where the flanks meet, s/(2 tan α)",
            });
        }
        let mesh = self.mesh();
        let mat = Material::steel();
        let mut cons = Constraints::free(mesh.n_nodes());
        cons.hold_set(&mesh, "clamp")?;
        let tip: Vec<_> = mesh.facet_set("tip")?.to_vec();
        let (sb, cb) = self.load_angle_rad.sin_cos();
        let load = LoadPoint::facets_uniform(&mesh, &tip, Vector3::new(cb, -sb, 0.0));
        let body = FactorizedBody::new(
            mesh.clone(),
            mat,
            Formulation::Incompatible,
            &cons,
            Par::Seq,
        )?;
        let u = body.displacement(&[(load, self.force_n)])?;
        let sigma = nodal_stress(&mesh, &mat, Formulation::Incompatible, &u)?;
        let tension = mesh
            .node_set("fillet_tension")?
            .iter()
            .map(|&n| principal(&sigma[n])[0])
            .fold(f64::NEG_INFINITY, f64::max);
        let compression = mesh
            .node_set("fillet_compression")?
            .iter()
            .map(|&n| principal(&sigma[n])[2])
            .fold(f64::INFINITY, f64::min);
        let mid = mesh
            .node_set("fillet_tension")?
            .iter()
            .filter(|&&n| mesh.nodes_m[n].z.abs() < 1e-9)
            .map(|&n| principal(&sigma[n])[0])
            .fold(f64::NEG_INFINITY, f64::max);
        let (nominal, y_s) = self.reference()?;
        Ok(FilletedCantileverResult {
            fe_tension_mid_plane_pa: mid,
            fe_tension_pa: tension,
            fe_compression_pa: compression,
            nominal_pa: nominal,
            stress_correction_factor: y_s,
            dofs: body.dofs.n_free,
        })
    }
}
