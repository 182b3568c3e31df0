//! An independent check of the analytic gaps of `tca.rs` with parry3d's closest-point query on
//! the triangulated flanks.
//!
//! `FaceGearDrive::gap_root` solves P₁ + g·n₁ = R_z(φ₂ + 2πk/N₂)·r₂(u_s, θ_s) by Newton's method
//! on the exact shaper-generated flank; `face_top_edge_gap` measures the face gear's top edge
//! along the pinion's involute normal in closed form. Here each flank is sampled on a
//! structured grid, triangulated, handed to parry3d as a `TriMesh`, placed at the mesh position,
//! and the distance from the query point to the mesh is compared with the analytic g.
//!
//! # The bound (face-gear flank S, pinion point P, foot F = P + g·n₁ on S)
//!
//! Let ν = n₂(F), cos β = |n₁·ν|, s = |g|·sin β (the offset of P's projection on the tangent
//! plane Π_F from F) and κ the largest principal curvature of S on the patch (taken at the
//! grid's vertices; measured, it changes by < 0.6 % from a vertex to the next). Within a distance
//! ρ of F the flank deviates from Π_F by at most κρ²/2, so
//!
//! ```text
//! d_S ≤ min(|g|, |g|·cos β + κ·s²/2)        (F itself, and the flank point over P's projection)
//! d_S ≥ |g|·cos β − 2κ·s²                   (points within 2s of F; farther ones are farther
//!                                            from P as long as κ·|g| ≤ 1/4)
//! ```
//!
//! so the closest distance d_S and the normal gap |g| differ by |g|(1 − cos β) + O(κ g² β²):
//! second order in the angle β between the normals, which vanishes at the contact. The
//! triangulation T interpolates S at its vertices; linear interpolation on a triangle deviates
//! from a surface of normal curvature ≤ κ by at most κ·R²/2, R the radius of the smallest disc
//! containing the triangle (Waldron, SIAM J. Numer. Anal. 35 (1998) 1191; κh²/8 for a chord of
//! length h, R = h/2), so |d_T − d_S| ≤ e_c = κ·R_max²/2. The test asserts
//!
//! ```text
//! |g|·cos β − 2κ·s² − e_c − ε  ≤  d_T  ≤  min(|g|, |g|·cos β + κ·s²/2) + e_c + ε
//! ```
//!
//! with ε = 1e-12 m for rounding (Newton stops at 1e-15 m; parry's projection of a point 0.2 m
//! from the origin loses a few ulps, ~1e-16 m). Neglected: terms of relative size (κR)² ≈ 1e-6.
//!
//! For the pinion the flank is an involute cylinder: its closest point to any point outside the
//! base cylinder lies on the involute's normal through it (the only normal of that involute
//! branch through the point), so d_S = |g| exactly and only the chord error remains: the
//! triangles of one roll interval [t_j, t_j+1] project onto the transverse chord, whose distance
//! from the arc is at most the sagitta of a circle of the arc's largest curvature 1/(r_b·t_j).
//!
//! # Existence and sign
//!
//! Where `gap_root` finds no gap (the normal line leaves the flank above the top land or past
//! the fillet junction θ_s = θ_as), parry's closest point must lie on that edge of the mesh; where
//! it finds one well inside, on no edge. With `TriMeshFlags::ORIENTED` parry reports whether the
//! point lies behind the outward pseudo-normal, which must agree with the sign of g.
//!
//! parry3d-f64 0.31 does its math in glam 0.33 (`DVec3`, `DQuat`), not nalgebra; points and
//! poses cross with nalgebra's `convert-glam033` conversions (the same glam parry uses).

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::f64::consts::PI;

use geometry::{Design, FaceGearDrive, ToothSide};
use nalgebra::{Isometry3, Rotation3, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::PointQueryWithLocation;
use parry3d_f64::shape::{TriMesh, TriMeshFlags, TrianglePointLocation};

/// Rounding floor of the comparisons, metres (see the module doc).
const ROUNDING_M: f64 = 1e-12;

fn drive() -> FaceGearDrive {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/seed-helicopter.toml"
    ))
    .unwrap();
    match Design::from_toml_str(&text, "seed.toml").unwrap() {
        Design::FaceGear(d) => d,
        Design::Spur(_) => panic!("a face-gear file"),
    }
}

/// A rows × cols grid of surface points (row-major) triangulated two triangles per cell, wound
/// so that every triangle's normal points out of the material.
struct GridMesh {
    mesh: TriMesh,
    rows: usize,
    cols: usize,
    /// Largest radius of the smallest disc containing a triangle, metres.
    enclosing_radius_m: f64,
}

/// Which grid line a projection landed on, if it landed on the boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Boundary {
    FirstRow,
    LastRow,
    FirstCol,
    LastCol,
}

fn to_parry(v: Vector3<f64>) -> Vector {
    v.into()
}

fn from_parry(v: Vector) -> Vector3<f64> {
    v.into()
}

/// Radius of the smallest disc containing the triangle (a, b, c): half the longest edge for a
/// right or obtuse triangle, the circumradius for an acute one.
fn enclosing_radius(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> f64 {
    let mut e = [(b - c).norm(), (c - a).norm(), (a - b).norm()];
    e.sort_by(f64::total_cmp);
    if e[2] * e[2] >= e[0] * e[0] + e[1] * e[1] {
        0.5 * e[2]
    } else {
        let area2 = (b - a).cross(&(c - a)).norm();
        e[0] * e[1] * e[2] / (2.0 * area2)
    }
}

impl GridMesh {
    fn new(points: &[Vector3<f64>], outward: &[Vector3<f64>], rows: usize, cols: usize) -> Self {
        assert_eq!(points.len(), rows * cols);
        let id = |i: usize, j: usize| (i * cols + j) as u32;
        let a0 = points[0];
        let flip = (points[cols] - a0)
            .cross(&(points[cols + 1] - a0))
            .dot(&outward[0])
            < 0.0;
        let mut indices = Vec::with_capacity(2 * (rows - 1) * (cols - 1));
        let mut enclosing_radius_m: f64 = 0.0;
        for i in 0..rows - 1 {
            for j in 0..cols - 1 {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                let tris = if flip {
                    [[a, c, b], [a, d, c]]
                } else {
                    [[a, b, c], [a, c, d]]
                };
                for t in tris {
                    let [p, q, r] = t.map(|k| points[k as usize]);
                    // One winding for the whole grid: every triangle faces out of the material.
                    assert!(
                        (q - p).cross(&(r - p)).dot(&outward[t[0] as usize]) > 0.0,
                        "triangle {t:?} faces into the material"
                    );
                    enclosing_radius_m = enclosing_radius_m.max(enclosing_radius(p, q, r));
                    indices.push(t);
                }
            }
        }
        let vertices = points.iter().map(|p| to_parry(*p)).collect();
        // ORIENTED: pseudo-normals, so that the projection says on which side the point lies.
        let mesh = TriMesh::with_flags(vertices, indices, TriMeshFlags::ORIENTED).unwrap();
        Self {
            mesh,
            rows,
            cols,
            enclosing_radius_m,
        }
    }

    /// The grid line the projection's feature lies on, `None` for an interior feature.
    fn boundary(&self, triangle: u32, location: TrianglePointLocation) -> Option<Boundary> {
        let bary = location.barycentric_coordinates()?;
        let tri = self.mesh.indices()[triangle as usize];
        let on: Vec<(usize, usize)> = (0..3)
            .filter(|&k| bary[k] > 0.0)
            .map(|k| {
                let v = tri[k] as usize;
                (v / self.cols, v % self.cols)
            })
            .collect();
        if on.len() > 2 {
            return None; // inside a triangle
        }
        let all = |f: &dyn Fn(&(usize, usize)) -> bool| on.iter().all(f);
        if all(&|&(i, _)| i == 0) {
            Some(Boundary::FirstRow)
        } else if all(&|&(i, _)| i == self.rows - 1) {
            Some(Boundary::LastRow)
        } else if all(&|&(_, j)| j == 0) {
            Some(Boundary::FirstCol)
        } else if all(&|&(_, j)| j == self.cols - 1) {
            Some(Boundary::LastCol)
        } else {
            None
        }
    }

    /// Projects `p` (S_f) on the mesh placed at `pose`: (distance, whether p is behind the
    /// outward pseudo-normal, the boundary line the projection lies on).
    fn project(&self, pose: &Pose, p: Vector3<f64>) -> (f64, bool, Option<Boundary>) {
        let (proj, (tri, loc)) = self
            .mesh
            .project_point_and_get_location(pose, to_parry(p), false);
        let dist = (from_parry(proj.point) - p).norm();
        (dist, proj.is_inside, self.boundary(tri, loc))
    }
}

/// Largest principal curvature |κ| of the face-gear flank at (u_s, θ_s), 1/m: the shape operator
/// from the first and second fundamental forms, with positions and normals differenced
/// centrally (steps 1e-6 m and 1e-6 rad: truncation ≈ (1e-6 m / 1 cm)² = 1e-8 relative,
/// rounding ≈ 1e-10).
fn face_flank_curvature(d: &FaceGearDrive, side: ToothSide, u: f64, theta: f64) -> f64 {
    let (hu, ht) = (1e-6, 1e-6);
    let at = |u: f64, t: f64| d.flank_point(side, u, t).unwrap();
    let (up, um, tp, tm) = (
        at(u + hu, theta),
        at(u - hu, theta),
        at(u, theta + ht),
        at(u, theta - ht),
    );
    let ru = (up.point_m - um.point_m) / (2.0 * hu);
    let rt = (tp.point_m - tm.point_m) / (2.0 * ht);
    let nu = (up.normal - um.normal) / (2.0 * hu);
    let nt = (tp.normal - tm.normal) / (2.0 * ht);
    let (e, f, g) = (ru.dot(&ru), ru.dot(&rt), rt.dot(&rt));
    let (l, m, n) = (
        -nu.dot(&ru),
        -0.5 * (nu.dot(&rt) + nt.dot(&ru)),
        -nt.dot(&rt),
    );
    let det = e * g - f * f;
    let k_gauss = (l * n - m * m) / det;
    let h_mean = (e * n - 2.0 * f * m + g * l) / (2.0 * det);
    h_mean.abs() + (h_mean * h_mean - k_gauss).max(0.0).sqrt()
}

/// The face-gear tooth's flank of `side` in S_2 (tooth 0): `rows` radii from the inner to the
/// outer radius, `cols` rolls from the top edge θ_top(R) (column 0) to the shaper's tip roll
/// θ_as (the fillet junction, last column). This is the footprint of `gap_root`: the flank
/// between its top edge and θ_s = θ_as. Returns the mesh and the largest curvature κ.
fn face_flank_mesh(
    d: &FaceGearDrive,
    side: ToothSide,
    rows: usize,
    cols: usize,
) -> (GridMesh, f64) {
    let (r_in, r_out) = (d.face_gear.inner_radius_m, d.face_gear.outer_radius_m);
    let tas = d.shaper.tip_roll_rad();
    let mut points = Vec::with_capacity(rows * cols);
    let mut normals = Vec::with_capacity(rows * cols);
    let mut kappa: f64 = 0.0;
    for i in 0..rows {
        let r = r_in + (r_out - r_in) * i as f64 / (rows - 1) as f64;
        let t_top = d.top_roll_at_radius(r).unwrap();
        for j in 0..cols {
            let t = t_top + (tas - t_top) * j as f64 / (cols - 1) as f64;
            let p = d.flank_point_at_radius(side, r, t).unwrap();
            kappa = kappa.max(face_flank_curvature(d, side, p.u_s_m, t));
            points.push(p.point_m);
            normals.push(p.normal);
        }
    }
    (GridMesh::new(&points, &normals, rows, cols), kappa)
}

/// The pinion's involute flank of `side` in S_1: `rows` axial sections across the face width,
/// `cols` rolls from the form roll (column 0) to the tip roll. Returns the mesh and its chord
/// error: the largest sagitta of a roll interval's chord on a circle of the interval's largest
/// curvature 1/(r_b·t_j).
fn pinion_flank_mesh(
    d: &FaceGearDrive,
    side: ToothSide,
    rows: usize,
    cols: usize,
) -> (GridMesh, f64) {
    let b = d.pinion.face_width_m;
    let (t0, t1) = (d.pinion.form_roll_rad(), d.pinion.tip_roll_rad());
    let rb = d.pinion.base_radius_m();
    let roll = |j: usize| t0 + (t1 - t0) * j as f64 / (cols - 1) as f64;
    let mut points = Vec::with_capacity(rows * cols);
    let mut normals = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        let z = -0.5 * b + b * i as f64 / (rows - 1) as f64;
        for j in 0..cols {
            let (q, n) = d.pinion.involute_point(side, roll(j));
            points.push(Vector3::new(q.x, q.y, z));
            normals.push(Vector3::new(n.x, n.y, 0.0));
        }
    }
    let mut sagitta: f64 = 0.0;
    for j in 0..cols - 1 {
        let chord = (d.pinion.involute_point(side, roll(j + 1)).0
            - d.pinion.involute_point(side, roll(j)).0)
            .norm();
        let radius = rb * roll(j);
        sagitta = sagitta.max(radius - (radius * radius - 0.25 * chord * chord).sqrt());
    }
    (GridMesh::new(&points, &normals, rows, cols), sagitta)
}

fn isometry_to_pose(iso: &Isometry3<f64>) -> Pose {
    Pose::from_parts(iso.translation.vector.into(), iso.rotation.into())
}

/// The face-gear flank grid: 641 radii (0.05 mm apart) × 161 rolls (≈ 0.04 mm apart on the
/// profile), so that e_c = κ·R²/2 ≈ 13 nm for the flank's κ ≈ 24 /m.
const FACE_ROWS: usize = 641;
const FACE_COLS: usize = 161;
/// The pinion flank grid: 37 sections 1 mm apart (the involute cylinder is straight along its
/// axis, so the axial spacing adds no error) × 401 rolls (sagitta ≈ 2.4 nm).
const PINION_ROWS: usize = 37;
const PINION_COLS: usize = 401;

/// The mesh positions the checks run at: the TCA's contacts over one mesh cycle.
fn contacts(d: &FaceGearDrive, side: ToothSide) -> Vec<geometry::ContactPoint> {
    d.tca(side, 8, 1, 3).unwrap().points
}

/// The face gear's placement at φ₂ for face tooth k, as `gap_root` places it: R_z(φ₂ + 2πk/N₂).
fn face_pose(d: &FaceGearDrive, phi2_rad: f64, face_tooth: i32) -> (Pose, Rotation3<f64>) {
    let a = phi2_rad + 2.0 * PI * f64::from(face_tooth) / f64::from(d.face_gear.teeth);
    (
        Pose::from_rotation(Rotation::from_rotation_z(a)),
        Rotation3::from_axis_angle(&Vector3::z_axis(), a),
    )
}

#[test]
fn face_flank_distance_agrees_with_the_normal_gap_to_second_order() {
    let d = drive();
    let n1 = f64::from(d.pinion.teeth);
    let tas = d.shaper.tip_roll_rad();
    let (r_in, r_out) = (d.face_gear.inner_radius_m, d.face_gear.outer_radius_m);
    let (mut checked, mut near_edge, mut negative) = (0, 0, 0);
    let (mut max_small, mut max_all, mut max_cos): (f64, f64, f64) = (0.0, 0.0, 0.0);
    // The largest share of its allowance any point used (deviation from |g|·cos β over the
    // bound's room on that side).
    let mut max_share: f64 = 0.0;
    for side in [ToothSide::Left, ToothSide::Right] {
        let (face, kappa) = face_flank_mesh(&d, side, FACE_ROWS, FACE_COLS);
        let e_c = 0.5 * kappa * face.enclosing_radius_m.powi(2);
        // No triangle is wider than the diameter of its enclosing disc.
        let cell = 2.0 * face.enclosing_radius_m;
        eprintln!(
            "{side:?} face flank: κ = {kappa:.3} 1/m, R = {:.3e} m, e_c = {e_c:.3e} m",
            face.enclosing_radius_m
        );
        for c in contacts(&d, side) {
            let k = c.pair;
            let phi1 = c.phi1_rad + 2.0 * PI * f64::from(k) / n1; // pinion tooth −k
                                                                  // The face gear at the TCA's φ₂ and turned ±1e-5 rad, which moves its flank ≈ 1.8 µm
                                                                  // along the normal (r_bs/m_s2 = 0.18 m times the turn): gaps of both signs.
            for dphi2 in [-1e-5, 0.0, 1e-5] {
                let phi2 = c.phi2_rad + dphi2;
                let (pose, rot) = face_pose(&d, phi2, k);
                for dz in [-3e-3, -1e-3, 0.0, 1e-3, 3e-3] {
                    for dt in [-0.3, -0.2, -0.1, -0.04, 0.0, 0.04, 0.1, 0.2, 0.3] {
                        let (z, t) = (c.pinion_axial_m + dz, c.pinion_roll_rad + dt);
                        let Some(root) = d
                            .gap_root(side, -k, k, c.phi1_rad, phi2, z, t, None)
                            .unwrap()
                        else {
                            continue; // the existence test below takes these
                        };
                        let (p1, nrm1) = d.pinion_point_f(side, phi1, z, t);
                        let fp = d.flank_point(side, root.u_s_m, root.theta_s_rad).unwrap();
                        let foot = rot * fp.point_m;
                        // The root is what it claims to be: P₁ + g·n₁ on the placed flank.
                        assert!((p1 + root.gap_m * nrm1 - foot).norm() < 1e-12);
                        let g = root.gap_m.abs();
                        let cos_b = nrm1.dot(&(rot * fp.normal)).abs().min(1.0);
                        let s = g * (1.0 - cos_b * cos_b).sqrt();
                        // The lower bound's condition (module doc).
                        assert!(kappa * g <= 0.25, "κ·|g| = {}", kappa * g);
                        let (dist, inside, boundary) = face.project(&pose, p1);
                        assert!(dist.is_finite());
                        let lower = g * cos_b - 2.0 * kappa * s * s - e_c - ROUNDING_M;
                        assert!(
                            dist >= lower,
                            "{side:?} pair {k} φ₁ {} z {z} t {t}: parry {dist:e} below {lower:e} (g {:e})",
                            c.phi1_rad,
                            root.gap_m
                        );
                        // The upper bound needs the flank around F (out to s from it) inside the
                        // mesh: the foot's clearance to its section's ends and to the end radii.
                        let r = fp.point_m.xy().norm();
                        let top = d
                            .flank_point_at_radius(side, r, d.top_roll_at_radius(r).unwrap())
                            .unwrap()
                            .point_m;
                        let bottom = d.flank_point_at_radius(side, r, tas).unwrap().point_m;
                        let clearance = (r - r_in)
                            .min(r_out - r)
                            .min((fp.point_m - top).norm())
                            .min((fp.point_m - bottom).norm());
                        if clearance < s + 2.0 * cell {
                            near_edge += 1;
                            continue;
                        }
                        let upper = g.min(g * cos_b + 0.5 * kappa * s * s) + e_c + ROUNDING_M;
                        assert!(
                            dist <= upper,
                            "{side:?} pair {k} φ₁ {} z {z} t {t}: parry {dist:e} above {upper:e} (g {:e})",
                            c.phi1_rad,
                            root.gap_m
                        );
                        // Inside the footprint, parry's closest point is inside the mesh too.
                        assert_eq!(boundary, None, "z {z} t {t}: g {:e}", root.gap_m);
                        // The sign: behind the flank's outward pseudo-normal iff g < 0 (where the
                        // gap exceeds what the chords can move).
                        if g > e_c + ROUNDING_M {
                            assert_eq!(inside, root.gap_m < 0.0, "z {z} t {t}: g {:e}", root.gap_m);
                        }
                        if root.gap_m < 0.0 {
                            negative += 1;
                        }
                        checked += 1;
                        let dev = dist - g * cos_b;
                        max_share = max_share.max(if dev > 0.0 {
                            dev / (upper - g * cos_b)
                        } else {
                            -dev / (g * cos_b - lower)
                        });
                        max_all = max_all.max((dist - g).abs());
                        max_cos = max_cos.max((dist - g * cos_b).abs());
                        if g <= 5e-5 {
                            max_small = max_small.max((dist - g).abs());
                        }
                    }
                }
            }
        }
    }
    eprintln!(
        "{checked} gaps checked ({negative} negative, {near_edge} near the flank's edge: lower \
         bound only): max |d − |g|| = {max_small:.3e} m for |g| ≤ 50 µm, {max_all:.3e} m overall; \
         max |d − |g|·cos β| = {max_cos:.3e} m; largest share of the bound used {max_share:.3}"
    );
    assert!(checked > 1000, "only {checked} gaps checked");
    assert!(negative > 20, "only {negative} negative gaps");
}

#[test]
fn points_without_a_gap_project_onto_the_edge_of_the_flank() {
    // gap_root answers None where the pinion's normal line leaves the flank: above the top land
    // or past the fillet junction θ_s = θ_as. parry's closest point on the bounded flank must then
    // lie on that edge of the mesh. Near the transition the two footprints differ by the closest
    // point's offset from the normal's foot, ≈ |g|·sin β, so a point counts only if it lies more
    // than twice that (plus two cells) past the transition on its roll line.
    let d = drive();
    let n1 = f64::from(d.pinion.teeth);
    let tas = d.shaper.tip_roll_rad();
    let (mut top_edge, mut fillet_edge, mut skipped) = (0, 0, 0);
    for side in [ToothSide::Left, ToothSide::Right] {
        let (face, _) = face_flank_mesh(&d, side, FACE_ROWS, FACE_COLS);
        let cell = 2.0 * face.enclosing_radius_m;
        for c in contacts(&d, side) {
            let k = c.pair;
            let phi1 = c.phi1_rad + 2.0 * PI * f64::from(k) / n1;
            let (pose, rot) = face_pose(&d, c.phi2_rad, k);
            for dz in [-3e-3, 0.0, 3e-3] {
                let z = c.pinion_axial_m + dz;
                let gap_at = |dt: f64| {
                    d.gap_root(
                        side,
                        -k,
                        k,
                        c.phi1_rad,
                        c.phi2_rad,
                        z,
                        c.pinion_roll_rad + dt,
                        None,
                    )
                    .unwrap()
                };
                if gap_at(0.0).is_none() {
                    continue;
                }
                for i in -8..=8 {
                    let dt = 0.05 * f64::from(i);
                    if gap_at(dt).is_some() {
                        continue;
                    }
                    // The transition between this point and the contact's roll, by bisection.
                    let (mut out, mut inn) = (dt, 0.0);
                    for _ in 0..40 {
                        let mid = 0.5 * (out + inn);
                        if gap_at(mid).is_some() {
                            inn = mid;
                        } else {
                            out = mid;
                        }
                    }
                    let root = gap_at(inn).unwrap();
                    let fp = d.flank_point(side, root.u_s_m, root.theta_s_rad).unwrap();
                    let (p_star, n_star) = d.pinion_point_f(side, phi1, z, c.pinion_roll_rad + inn);
                    let (p, _) = d.pinion_point_f(side, phi1, z, c.pinion_roll_rad + dt);
                    let cos_b = n_star.dot(&(rot * fp.normal)).abs().min(1.0);
                    let shift = root.gap_m.abs() * (1.0 - cos_b * cos_b).sqrt();
                    if (p - p_star).norm() < 2.0 * shift + 2.0 * cell {
                        skipped += 1;
                        continue;
                    }
                    // Which edge the normal line left by: the top land or the fillet junction.
                    let expect = if fp.point_m.z > d.top_land_z_m() - 1e-9 {
                        top_edge += 1;
                        Boundary::FirstCol
                    } else {
                        assert!(root.theta_s_rad > tas - 1e-9, "transition inside the flank");
                        fillet_edge += 1;
                        Boundary::LastCol
                    };
                    let (dist, _, boundary) = face.project(&pose, p);
                    assert_eq!(
                        boundary,
                        Some(expect),
                        "{side:?} pair {k} φ₁ {} z {z} dt {dt}: no gap, parry {dist:e} m away \
                         inside the flank",
                        c.phi1_rad
                    );
                }
            }
        }
    }
    eprintln!("no gap: {top_edge} past the top edge, {fillet_edge} past the fillet junction, {skipped} too near to call");
    assert!(
        top_edge > 20 && fillet_edge > 20,
        "{top_edge} / {fillet_edge}"
    );
}

#[test]
fn face_top_edge_distance_to_the_pinion_flank_matches_the_closed_form() {
    let d = drive();
    let n1 = f64::from(d.pinion.teeth);
    let (t0, t1) = (d.pinion.form_roll_rad(), d.pinion.tip_roll_rad());
    let roll_cell = (t1 - t0) / (PINION_COLS - 1) as f64;
    let half_width = 0.5 * d.pinion.face_width_m;
    let (r_in, r_out) = (d.face_gear.inner_radius_m, d.face_gear.outer_radius_m);
    let (mut on_flank, mut below_form, mut max_diff) = (0, 0, 0.0_f64);
    for side in [ToothSide::Left, ToothSide::Right] {
        let (pinion, sagitta) = pinion_flank_mesh(&d, side, PINION_ROWS, PINION_COLS);
        eprintln!("{side:?} pinion flank: sagitta {sagitta:.3e} m");
        // pinion_point_f puts the left flank's mate one tooth on (tooth 1 beside face tooth 0's
        // space); the mesh in S_1 goes where pinion_point_f puts that tooth.
        let mate = match side {
            ToothSide::Right => 0.0,
            ToothSide::Left => 1.0,
        };
        for c in contacts(&d, side) {
            for k in -2..=2 {
                let phi1 = c.phi1_rad + 2.0 * PI * f64::from(k) / n1;
                let iso = d.pinion_pose(phi1 - 2.0 * PI * mate / n1);
                let (q, _) = d.pinion.involute_point(side, 0.3);
                let (p, _) = d.pinion_point_f(side, phi1, 3e-3, 0.3);
                assert!(
                    (iso * nalgebra::Point3::new(q.x, q.y, 3e-3))
                        .coords
                        .metric_distance(&p)
                        < 1e-15
                );
                let pose = isometry_to_pose(&iso);
                for i in 0..=20 {
                    let radius = r_in + (r_out - r_in) * f64::from(i) / 20.0;
                    let Some(e) = d
                        .face_top_edge_gap(side, -k, k, c.phi1_rad, c.phi2_rad, radius)
                        .unwrap()
                    else {
                        continue;
                    };
                    let (t, z) = (e.pinion_roll_rad, e.pinion_axial_m);
                    // Every edge point faces the pinion's width (its axis runs radially).
                    assert!(z.abs() < half_width, "z {z}");
                    let (dist, inside, boundary) = pinion.project(&pose, e.edge_point_m);
                    let g = e.gap_m.abs();
                    if t > t0 + roll_cell && t < t1 - roll_cell {
                        // The involute's normal distance is the closest distance: only the
                        // chords' sagitta separates the mesh from the flank.
                        assert!(
                            (dist - g).abs() <= sagitta + ROUNDING_M,
                            "{side:?} pair {k} R {radius}: parry {dist:e}, closed form {:e}",
                            e.gap_m
                        );
                        assert_eq!(boundary, None);
                        if g > sagitta + ROUNDING_M {
                            assert_eq!(inside, e.gap_m < 0.0, "g {:e}", e.gap_m);
                        }
                        max_diff = max_diff.max((dist - g).abs());
                        on_flank += 1;
                    } else if t < t0 - roll_cell {
                        // The foot lies below the form circle: on the bounded flank the closest
                        // point is on its form edge (the distance along the involute cylinder has
                        // one minimum, at the foot).
                        assert_eq!(
                            boundary,
                            Some(Boundary::FirstCol),
                            "t {t} below t_form {t0}"
                        );
                        assert!(dist >= g - sagitta - ROUNDING_M);
                        below_form += 1;
                    } else if t > t1 + roll_cell {
                        assert_eq!(boundary, Some(Boundary::LastCol), "t {t} above t_tip {t1}");
                    }
                }
            }
        }
    }
    eprintln!("top edge: {on_flank} feet on the pinion flank, max |d − |g|| = {max_diff:.3e} m; {below_form} below its form circle");
    assert!(
        on_flank > 200 && below_form > 50,
        "{on_flank} / {below_form}"
    );
}
