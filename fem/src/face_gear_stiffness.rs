//! The FE mesh stiffness k_m(t) of a face-gear drive (spur pinion on a shaper-generated face
//! gear) by contact analysis at N positions over one mesh cycle, for any float.
//!
//! The method of [`crate::stiffness_table`] (the spur pair), with the face gear's localized
//! contact:
//!
//! 1. positions φ₁ = a + (m/N)·2π/N₁ (a: the start of the geometry's engagement interval, so
//!    phase 0 is where a new pair enters); the face gear at the TCA's φ₂ of the first pair to
//!    touch (`geometry`'s rule, as in [`crate::analytic::face_gear`]), then held;
//! 2. pairs: pair k (pinion tooth k, face tooth k) is a candidate when its φ₁ + k·2π/N₁ lies
//!    within `engagement_margin` pitches of the engagement interval;
//! 3. candidate points on the pinion flank (roll t, axial z): axial strips at spacing
//!    Δz = b/`axial_points` through the TCA contact's z* (the grid follows the contact across
//!    the face width); in each strip the roll t_min(z) of the smallest gap (scan + Brent's
//!    method), and the strip is kept when that gap is below `gap_window_m`; in a kept strip
//!    `profile_points` points evenly in arc length s = r_b t²/2 over ± `window_half_widths`
//!    Hertz half-widths about t_min (clipped at the form point; the pinion's tip edge is a
//!    candidate when the window reaches it); a point whose foot lies on the face gear's top
//!    edge is left to the edge candidates of 4;
//! 4. the gap h_i = [`FaceGearDrive::gap_root`] (along the pinion normal; none above the top
//!    land) and the rigid approach a_i = −σ·∂h_i/∂φ₁ in closed form (face gear held), σ = ±1
//!    the sense of pinion rotation that closes the loaded flank (θ below is measured in that
//!    sense); and the face gear's top edge every ≈ Δz of radius against each pinion flank
//!    ([`FaceGearDrive::face_top_edge_gap_at`] from edge points found once per cycle, its a_i
//!    by central difference, ε = 1e-6 rad), a near-field group of its own;
//! 5. compliance: the pinion's coarse FE flank compliance ([`crate::contact::flank_fe`], the
//!    pinion is a spur gear) at (k, t, z); the face-gear sector's FE compliance at its flank
//!    facets ([`FaceFlankCompliance`]) at the mating point P₁ + h·n₁ taken into S₂ (radius and
//!    height, which do not depend on the tooth's turn); both computed once, reused for every
//!    position and every float, and interpolated with the half-space near field by
//!    [`crate::contact::candidate_compliance`];
//! 6. the exact contact solution ([`crate::contact::solve_contact`]) with Σ a_i p_i = T_p and
//!
//! ```text
//! k_m = T_p / (r_b1² · (θ − θ₀)),   θ₀ = min_i h_i / a_i      (dynamics.md; face gear held)
//! R_load = Σ p_i R_i / Σ p_i                                   (face-gear radius of the load centre)
//! ```
//!
//! Sources: Conry & Seireg (1971); Vijayakar (1991); Litvin & Fuentes (2004) ch. 18–19 (face
//! gears, TCA).

use nalgebra::{DMatrix, DVector, Point3, Vector3};
use rayon::prelude::*;
use std::f64::consts::PI;

use crate::contact::half_space::love_rectangle_displacement;
use crate::contact::{
    candidate_compliance, solve_contact, BodyGridCompliance, CandidateOnGrids, ContactProblem,
    ContactSettings, FlankCompliance,
};
use crate::error::FemError;
use crate::solve::{FactorizedBody, LoadPoint};
use crate::stiffness_table::{ContactPointResult, FeRunStats, PositionResult, StiffnessTable};
use geometry::{FaceGearDrive, GapRoot, ToothSide};

/// The compliance of the face-gear sector at its flank facets, computed once.
///
/// Patch = one flank facet of the sector mesh ([`crate::mesh::face_gear`]), loaded by a
/// uniform normal traction. Nodes: radial columns c (the mesh's radial cells, centre R_c) ×
/// profile rows r (the flank facet rows, centre height z_cr, ascending); index
/// (tooth·C + c)·Rw + r. A point (R, z) of S₂ is interpolated linearly in R between the two
/// nearest columns and in each of them linearly in z (clamped at the ends).
#[derive(Debug, Clone)]
pub struct FaceFlankCompliance {
    /// The face-gear teeth covered (S₂ indices, modulo `tooth_count`).
    pub teeth: Vec<i32>,
    /// N₂.
    pub tooth_count: u32,
    /// Column radii R_c \[m\], ascending.
    pub column_radius_m: Vec<f64>,
    /// Row heights z_cr \[m\] of each column, ascending.
    pub row_z_m: Vec<Vec<f64>>,
    /// Patch centre (s along the profile, R) \[m\] and size (Δs, ΔR) \[m\] of one tooth's nodes.
    pub patches: Vec<([f64; 2], [f64; 2])>,
    /// C [m/N], square of size teeth·C·Rw.
    pub compliance_m_per_n: DMatrix<f64>,
    /// (1−ν²)/E [1/Pa].
    pub half_space_factor_per_pa: f64,
}

impl FaceFlankCompliance {
    fn per_tooth(&self) -> usize {
        self.patches.len()
    }

    fn rows(&self) -> usize {
        self.row_z_m.first().map_or(0, Vec::len)
    }

    /// Interpolation weights (flat index, weight) at the S₂ point of radius R and height z of
    /// `tooth`; `None` if the tooth is not covered.
    pub fn weights(&self, tooth: i32, radius_m: f64, z_m: f64) -> Option<Vec<(usize, f64)>> {
        let n = self.tooth_count as i32;
        let ti = self
            .teeth
            .iter()
            .position(|&t| t.rem_euclid(n) == tooth.rem_euclid(n))?;
        let nc = self.column_radius_m.len();
        let nr = self.rows();
        let mut out = Vec::with_capacity(4);
        for (c, a) in crate::contact::linear_weights(&self.column_radius_m, radius_m) {
            for (r, b) in crate::contact::linear_weights(&self.row_z_m[c], z_m) {
                if a * b != 0.0 {
                    out.push(((ti * nc + c) * nr + r, a * b));
                }
            }
        }
        Some(out)
    }

    /// This body's share of [`candidate_compliance`], with `coarse_half_space` from
    /// [`FaceFlankCompliance::coarse_half_space`].
    pub fn on_grid<'a>(&'a self, coarse_half_space: &'a DMatrix<f64>) -> BodyGridCompliance<'a> {
        BodyGridCompliance {
            compliance_m_per_n: &self.compliance_m_per_n,
            coarse_half_space_m_per_n: coarse_half_space,
            points_per_tooth: self.per_tooth(),
            half_space_factor_per_pa: self.half_space_factor_per_pa,
        }
    }

    /// The coarse half-space matrix of one tooth's patches, L(x_a − x_b; Δ_b)·f.
    pub fn coarse_half_space(&self) -> DMatrix<f64> {
        let m = self.per_tooth();
        DMatrix::from_fn(m, m, |a, b| {
            let (ca, _) = self.patches[a];
            let (cb, sb) = self.patches[b];
            love_rectangle_displacement(
                ca[0] - cb[0],
                ca[1] - cb[1],
                0.5 * sb[0],
                0.5 * sb[1],
                self.half_space_factor_per_pa,
            )
        })
    }
}

/// A flank facet with its centre's radius and height, its area and outward normal.
type FacetEntry = (crate::mesh::Facet, f64, f64, f64, Vector3<f64>);

/// The flank compliance of the `side` flanks of `teeth` of a factorized face-gear sector.
///
/// # Errors
/// [`FemError::MissingSet`] for a tooth not meshed, [`FemError::InvalidContactProblem`] if a
/// column's facet rows are not complete, and the compliance solve's errors.
pub fn face_flank_compliance(
    drive: &FaceGearDrive,
    body: &FactorizedBody,
    sector: &crate::mesh::face_gear::FaceGearSectorMesh,
    side: ToothSide,
    teeth: &[i32],
) -> Result<FaceFlankCompliance, FemError> {
    face_flank_compliance_with_loads(drive, body, sector, side, teeth).map(|(c, _)| c)
}

/// [`face_flank_compliance`] and its patch loads: entry a is the unit normal traction (pressing
/// into the body) on flank facet a, the load whose response C reads.
///
/// # Errors
/// As [`face_flank_compliance`].
pub fn face_flank_compliance_with_loads(
    drive: &FaceGearDrive,
    body: &FactorizedBody,
    sector: &crate::mesh::face_gear::FaceGearSectorMesh,
    side: ToothSide,
    teeth: &[i32],
) -> Result<(FaceFlankCompliance, Vec<LoadPoint>), FemError> {
    let n = drive.face_gear.teeth as i32;
    let sname = match side {
        ToothSide::Left => "left",
        ToothSide::Right => "right",
    };
    let radii = &sector.radii_m;
    let nc = radii.len() - 1;
    let mut points: Vec<LoadPoint> = Vec::new();
    let mut column_radius_m = Vec::new();
    let mut row_z_m: Vec<Vec<f64>> = Vec::new();
    let mut patches = Vec::new();
    let mut nrows = None;
    for (ti, &k) in teeth.iter().enumerate() {
        let km = k.rem_euclid(n);
        let facets = body.mesh.facet_set(&format!("tooth{km}_{sname}_flank"))?;
        // (facet, radius, z, area, normal) bucketed by radial cell.
        let mut cols: Vec<Vec<FacetEntry>> = vec![Vec::new(); nc];
        for &f in facets {
            let x = body.mesh.facet_coords(f);
            let c = (x[0] + x[1] + x[2] + x[3]) * 0.25;
            let r = c.xy().norm();
            let l = radii.partition_point(|&e| e <= r).clamp(1, nc) - 1;
            let (nrm, area) = body.mesh.facet_normal_area(f);
            cols[l].push((f, r, c.z, area, nrm));
        }
        for (l, col) in cols.iter_mut().enumerate() {
            col.sort_by(|a, b| a.2.total_cmp(&b.2));
            if *nrows.get_or_insert(col.len()) != col.len() || col.is_empty() {
                return Err(FemError::InvalidContactProblem {
                    position: 0,
                    reason: format!(
                        "face tooth {k}: radial column {l} has {} flank facets, expected {nrows:?}",
                        col.len()
                    ),
                });
            }
            let dr = radii[l + 1] - radii[l];
            if ti == 0 {
                column_radius_m.push(col.iter().map(|e| e.1).sum::<f64>() / col.len() as f64);
                row_z_m.push(col.iter().map(|e| e.2).collect());
            }
            // Profile arc coordinate: cumulative facet heights Δs = area/ΔR from the flank foot.
            let mut s = 0.0;
            for &(f, r, _, area, nrm) in col.iter() {
                let ds = area / dr;
                if ti == 0 {
                    patches.push(([s + 0.5 * ds, r], [ds, dr]));
                }
                s += ds;
                points.push(LoadPoint::facet_uniform(&body.mesh, f, -nrm));
            }
        }
    }
    // Rows must ascend in z within each column for the interpolation.
    for (c, z) in row_z_m.iter().enumerate() {
        if z.windows(2).any(|w| w[1] <= w[0]) {
            return Err(FemError::InvalidContactProblem {
                position: 0,
                reason: format!("face-gear flank column {c}: facet heights not distinct"),
            });
        }
    }
    let compliance = body.compliance(&points)?;
    let mat = body.material;
    let fc = FaceFlankCompliance {
        teeth: teeth.to_vec(),
        tooth_count: drive.face_gear.teeth,
        column_radius_m,
        row_z_m,
        patches,
        compliance_m_per_n: compliance,
        half_space_factor_per_pa: (1.0 - mat.poisson_ratio.powi(2)) / mat.youngs_modulus_pa,
    };
    Ok((fc, points))
}

/// The loaded flank (the analytic method's default: the pinion drives with its right flank).
pub const LOADED_SIDE: ToothSide = ToothSide::Right;

/// The FE compliance of both bodies of a face-gear drive, computed once: the pinion as a spur
/// body ([`crate::mesh::spur::spur_body`], centred on tooth `centre`, hub held) and the face-gear
/// sector ([`crate::mesh::face_gear::face_gear_sector`], centred on tooth `centre`, base held),
/// their flank compliances on the [`LOADED_SIDE`] flanks of the fine teeth. The pairs k of the
/// cycle are pinion tooth k with face tooth k, k ≥ 0, so `centre` = 1 covers k = 0..=2 with 5
/// teeth (the seed's pairs).
///
/// # Errors
/// Meshing, factorization and solve errors.
pub fn face_gear_fe_compliance(
    drive: &FaceGearDrive,
    mesh: &crate::mesh::settings::MeshSettings,
    centre: i32,
) -> Result<(FlankCompliance, FaceFlankCompliance, FeRunStats), FemError> {
    crate::fe_bodies::face_gear_fe_bodies(drive, mesh, centre)
        .map(|b| (b.pinion_flank, b.face_flank, b.stats))
}

/// A flank candidate's foot within this height of the top land is on the top edge \[m\]:
/// far above Newton's 1e-12 m, far below a profile patch (≈ 0.1 mm).
const EDGE_TOLERANCE_M: f64 = 1e-9;

/// The face gear's top edge of tooth 0 in S_2 at the sampled radii (radius, point), and their
/// spacing, the same at every position.
struct TopEdge<'a> {
    points: &'a [(f64, Vector3<f64>)],
    spacing_m: f64,
}

/// Settings of the face-gear position loop.
#[derive(Debug, Clone, Copy)]
pub struct FaceCycleSettings {
    /// Positions N over one mesh cycle (≥ 2).
    pub positions: usize,
    /// Pinion torque T_p [N·m], > 0.
    pub pinion_torque_n_m: f64,
    /// Candidate points across the contact in each strip (profile direction, ≥ 3).
    pub profile_points: usize,
    /// Axial strip spacing Δz = b / `axial_points` (b the pinion face width).
    pub axial_points: usize,
    /// Half-width of the profile window in Hertz half-widths.
    pub window_half_widths: f64,
    /// A strip is kept when its smallest unloaded gap is below this \[m\].
    pub gap_window_m: f64,
    /// Pairs within this many pinion pitches outside the engagement interval are candidates
    /// (loaded teeth enter early and leave late).
    pub engagement_margin: f64,
    /// Contact-solver settings.
    pub contact: ContactSettings,
}

impl Default for FaceCycleSettings {
    fn default() -> Self {
        Self {
            positions: 32,
            pinion_torque_n_m: 400.0,
            profile_points: 11,
            axial_points: 36,
            window_half_widths: 3.0,
            gap_window_m: 60e-6,
            engagement_margin: 0.15,
            contact: ContactSettings {
                max_additions_per_step: 64,
                ..ContactSettings::default()
            },
        }
    }
}

/// One solved face-gear position.
#[derive(Debug, Clone)]
pub struct FacePositionResult {
    /// The position as the spur table has it (pinion teeth = pair indices k).
    pub base: PositionResult,
    /// Face-gear radius of the load centre, Σ p_i R_i / Σ p_i \[m\].
    pub load_centre_radius_m: f64,
    /// Face-gear radius of the TCA contact of the loaded pairs, weighted by their loads \[m\].
    pub tca_radius_m: f64,
    /// Axial strip spacing Δz \[m\].
    pub strip_spacing_m: f64,
    /// The face-gear angle φ₂ at which the position holds the face gear \[rad\]: the TCA angle of
    /// the first pair to touch (what places the face gear in S_f, e.g. for the VTK fields).
    pub face_gear_angle_rad: f64,
}

struct Cand {
    gap_m: f64,
    approach: f64,
    grid: CandidateOnGrids,
    point_m: Point3<f64>,
    face_radius_m: f64,
    pair: i32,
}

/// Solves the contact at every position (in parallel) of a face-gear drive with the FE
/// compliances of [`face_gear_fe_compliance`] (any float: the bodies do not depend on it).
///
/// # Errors
/// [`FemError::InvalidSetting`] for settings out of range, [`FemError::Geometry`] when the
/// geometry finds no engagement, [`FemError::InvalidContactProblem`] for a pair outside the
/// compliance grids or a position without candidates, and the contact solver's errors.
pub fn face_gear_mesh_cycle(
    drive: &FaceGearDrive,
    pinion: &FlankCompliance,
    face: &FaceFlankCompliance,
    settings: &FaceCycleSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<FacePositionResult>, FemError> {
    crate::stiffness_table::check_cycle_settings(
        settings.positions,
        settings.pinion_torque_n_m,
        settings.profile_points,
        settings.axial_points,
        2,
    )?;
    let geo = |e: geometry::GeometryError| FemError::Geometry(e.to_string());
    let (a, b) = drive.engagement_interval(LOADED_SIDE).map_err(geo)?;
    let lc_p = pinion.coarse_half_space();
    let lc_g = face.coarse_half_space();
    // The face gear's top edge at radii every ≈ Δz across the annulus (the pinion axis runs
    // along the face-gear radius), in S_2: the same at every position, so found once.
    let (r_in, r_out) = (
        drive.face_gear.inner_radius_m,
        drive.face_gear.outer_radius_m,
    );
    let dz = drive.pinion.face_width_m / settings.axial_points as f64;
    let n_r = ((r_out - r_in) / dz).ceil().max(1.0) as usize;
    let dr = (r_out - r_in) / n_r as f64;
    let edge_points: Vec<(f64, Vector3<f64>)> = (0..=n_r)
        .map(|ir| r_in + dr * ir as f64)
        .filter_map(|r| Some((r, drive.face_top_edge_point_m(LOADED_SIDE, r).ok()?)))
        .collect();
    let edges = TopEdge {
        points: &edge_points,
        spacing_m: dr,
    };
    (0..settings.positions)
        .into_par_iter()
        .map(|m| {
            let r = solve_position(
                drive,
                pinion,
                face,
                &lc_p,
                &lc_g,
                (a, b),
                &edges,
                settings,
                m,
            );
            progress();
            r
        })
        .collect()
}

/// Minimum of f on [lo₀, hi₀]: a 16-point scan brackets the smallest sample, then Brent's
/// method (golden section with parabolic interpolation; R. P. Brent, *Algorithms for
/// Minimization without Derivatives*, 1973, ch. 5) refines it to 1e-8·(hi₀ − lo₀), about √ε:
/// a smooth minimum is not located more finely from its values. That takes 5 evaluations inside
/// the range and 16 at an end (measured in the test), where golden section alone took 40.
/// Returns (x, f(x)); when every sample is infinite (no gap anywhere) it returns the scan's
/// first point.
fn minimise(f: &dyn Fn(f64) -> f64, lo0: f64, hi0: f64) -> (f64, f64) {
    let n = 16;
    let step = (hi0 - lo0) / n as f64;
    let (mut ib, mut fb) = (0usize, f64::INFINITY);
    for i in 0..=n {
        let v = f(lo0 + step * i as f64);
        if v < fb {
            (ib, fb) = (i, v);
        }
    }
    let x0 = lo0 + step * ib as f64;
    if !fb.is_finite() {
        return (x0, fb);
    }
    let (mut a, mut b) = (
        lo0 + step * (ib as f64 - 1.0).max(0.0),
        lo0 + step * (ib as f64 + 1.0).min(n as f64),
    );
    let c_gold = 0.5 * (3.0 - 5f64.sqrt());
    let tol = 1e-8 * (hi0 - lo0);
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let (mut fx, mut fw, mut fv) = (fb, fb, fb);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    for _ in 0..100 {
        let xm = 0.5 * (a + b);
        if (x - xm).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            // The parabola through (x, fx), (w, fw), (v, fv); NaN from an infinite sample
            // fails the tests below and falls back to a golden step.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_prev = e;
            e = d;
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < 2.0 * tol || b - u < 2.0 * tol {
                    d = tol.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = c_gold * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

#[allow(clippy::too_many_arguments)]
fn solve_position(
    drive: &FaceGearDrive,
    pinion: &FlankCompliance,
    face: &FaceFlankCompliance,
    lc_p: &DMatrix<f64>,
    lc_g: &DMatrix<f64>,
    (ea, eb): (f64, f64),
    edges: &TopEdge<'_>,
    settings: &FaceCycleSettings,
    m: usize,
) -> Result<FacePositionResult, FemError> {
    let side = LOADED_SIDE;
    let p1 = &drive.pinion;
    let n1 = f64::from(p1.teeth);
    let n2 = f64::from(drive.face_gear.teeth);
    let pitch1 = 2.0 * PI / n1;
    let rb1 = p1.base_radius_m();
    let (tf, ta) = (p1.form_roll_rad(), p1.tip_roll_rad());
    let (s_form, s_tip) = (0.5 * rb1 * tf * tf, 0.5 * rb1 * ta * ta);
    let face_b = p1.face_width_m;
    let dz = face_b / settings.axial_points as f64;
    let (r_in, r_out) = (
        drive.face_gear.inner_radius_m,
        drive.face_gear.outer_radius_m,
    );
    let z_top = drive.top_land_z_m();
    let bad = |reason: String| FemError::InvalidContactProblem {
        position: m,
        reason,
    };
    let phase = m as f64 / settings.positions as f64;
    let phi1 = ea + phase * pitch1;
    let contact_ratio = (eb - ea) / pitch1;
    let kmax = contact_ratio.ceil() as i32 + 1;
    // Pairs near the engagement and their TCA contacts.
    let mut pairs = Vec::new();
    for k in 0..=kmax {
        let phi1k = phi1 + pitch1 * f64::from(k);
        let margin = settings.engagement_margin * pitch1;
        if phi1k < ea - margin || phi1k > eb + margin {
            continue;
        }
        let Ok(c) = drive.solve_contact(side, phi1k, None, None) else {
            continue;
        };
        let inside = phi1k >= ea - 1e-12 && phi1k <= eb + 1e-12;
        pairs.push((k, c, inside && c.active));
    }
    let phi2 = pairs
        .iter()
        .filter(|p| p.2)
        .map(|p| p.1.phi2_rad - 2.0 * PI * f64::from(p.0) / n2)
        .fold(
            match side {
                ToothSide::Right => f64::INFINITY,
                ToothSide::Left => f64::NEG_INFINITY,
            },
            |acc, v| match side {
                ToothSide::Right => acc.min(v),
                ToothSide::Left => acc.max(v),
            },
        );
    if !phi2.is_finite() {
        return Err(bad(format!(
            "no tooth pair in active contact at φ₁ = {phi1} rad"
        )));
    }
    // Hertz half-width estimate: the pinion (ρ = r_p sin α) on a flat flank, the whole normal
    // load on a quarter of the face width (the profile window only needs its order).
    let e = drive.material.youngs_modulus_pa;
    let nu = drive.material.poisson_ratio;
    let e_star = e / (2.0 * (1.0 - nu * nu));
    let force = settings.pinion_torque_n_m / rb1;
    let rho = p1.pitch_radius_m() * p1.pressure_angle_rad.sin();
    let hertz_b = (4.0 * force / (0.25 * face_b) * rho / (PI * e_star)).sqrt();
    let w = settings.window_half_widths * hertz_b;
    let du = 2.0 * w / (settings.profile_points - 1) as f64;
    // φ₁ step of the top-edge candidates' central difference (the flank candidates take the
    // geometry's closed-form rate dg/dφ₁).
    let eps = 1e-6;
    // Each query starts Newton from the root of the one before (the previous scan point or
    // candidate), which skips the search for a start; the root does not depend on it.
    let last = std::cell::Cell::new(None::<GapRoot>);
    let root_at = |k: i32, ph1: f64, z: f64, t: f64| -> Option<GapRoot> {
        let root = drive
            .gap_root(side, -k, k, ph1, phi2, z, t, last.get())
            .ok()
            .flatten()
            .filter(|r| r.gap_m.is_finite() && r.gap_rate_m_per_rad.is_finite());
        if root.is_some() {
            last.set(root);
        }
        root
    };
    let gap = |k: i32, ph1: f64, z: f64, t: f64| root_at(k, ph1, z, t).map(|r| r.gap_m);
    // Face-gear point (R, z₂) mating with pinion point (z, t) of pair k, gap g.
    let face_point = |k: i32, z: f64, t: f64, g: f64| -> (Point3<f64>, f64, f64) {
        let (p, nrm) = drive.pinion_point_f(side, phi1 + pitch1 * f64::from(k), z, t);
        let q = p + nrm * g;
        (Point3::from(p), q.xy().norm(), q.z)
    };
    // Pair k's weights on both bodies' grids: pinion point (roll t, axial z), face point (R, z₂).
    type Weights = Vec<(usize, f64)>;
    let grid_weights =
        |k: i32, t: f64, z: f64, r2: f64, z2: f64| -> Result<(Weights, Weights), FemError> {
            let missing = |body: &str, teeth: &[i32]| {
                bad(format!(
                    "{body} tooth {k} is not in the compliance grid {teeth:?}"
                ))
            };
            let pin_w = pinion
                .weights(k, t, z)
                .ok_or_else(|| missing("pinion", &pinion.teeth))?;
            let face_w = face
                .weights(k, r2, z2)
                .ok_or_else(|| missing("face", &face.teeth))?;
            Ok((pin_w, face_w))
        };
    let mut cands: Vec<Cand> = Vec::new();
    let mut group = 0usize;
    let mut row = 0usize;
    let mut pair_tca: Vec<(i32, f64)> = Vec::new();
    for &(k, c, _) in &pairs {
        pair_tca.push((k, c.face_radius_m));
        let z_star = c.pinion_axial_m.clamp(-0.5 * face_b, 0.5 * face_b);
        let j_lo = ((-0.5 * face_b - z_star) / dz).ceil() as i64;
        let j_hi = ((0.5 * face_b - z_star) / dz).floor() as i64;
        for jz in j_lo..=j_hi {
            let z = z_star + jz as f64 * dz;
            let f = |t: f64| gap(k, phi1, z, t).unwrap_or(f64::INFINITY);
            let (t_min, g_min) = minimise(&f, tf, ta);
            if g_min.is_infinite() || g_min >= settings.gap_window_m {
                continue;
            }
            let s_min = 0.5 * rb1 * t_min * t_min;
            // The strip's profile points s = s₀ + i·Δu (a row of the lattice the near field
            // exploits) and, when the window reaches it, the pinion tip s_tip (off the lattice).
            let s0 = s_min - w;
            let mut svals: Vec<(f64, Option<i64>)> = (0..settings.profile_points)
                .map(|i| (s0 + i as f64 * du, Some(i as i64)))
                .filter(|&(s, _)| s >= s_form && s < s_tip - 0.25 * du)
                .collect();
            if s_min + w >= s_tip - 0.25 * du {
                svals.push((s_tip, None));
            }
            row += 1;
            for &(s, lattice_index) in &svals {
                let t = (2.0 * s / rb1).sqrt();
                let Some(root) = root_at(k, phi1, z, t) else {
                    continue;
                };
                let h = root.gap_m;
                let (point, r2, z2) = face_point(k, z, t, h);
                // A foot on the top edge itself (the strip's minimum often lies there: the gap
                // ends at the edge) is the edge contact, which the top-edge candidates below
                // carry; a flank candidate there would count that contact twice.
                if r2 < r_in || r2 > r_out || z2 > z_top - EDGE_TOLERANCE_M {
                    continue;
                }
                let (pin_w, face_w) = grid_weights(k, t, z, r2, z2)?;
                cands.push(Cand {
                    gap_m: h,
                    // a = −∂h/∂φ₁ (the closed-form rate of the geometry).
                    approach: -root.gap_rate_m_per_rad,
                    grid: CandidateOnGrids {
                        pinion_weights: pin_w,
                        gear_weights: face_w,
                        group,
                        local_m: [s, z],
                        patch_m: [du, dz],
                        profile_row: lattice_index.map(|i| (row, i)),
                    },
                    point_m: point,
                    face_radius_m: r2,
                    pair: k,
                });
            }
        }
        group += 1;
        // The face gear's top edge against this pinion tooth (loaded teeth touch outside the
        // theoretical path: the face gear's tip on the pinion's lower flank), kept within the
        // gap window and on the pinion's active flank; its own near-field group.
        let dr = edges.spacing_m;
        let mut edge_points = 0;
        for &(radius, edge_s2) in edges.points {
            let edge = |ph1: f64| {
                drive
                    .face_top_edge_gap_at(side, -k, k, ph1, phi2, edge_s2)
                    .filter(|e| e.gap_m.is_finite())
            };
            let Some(e) = edge(phi1) else {
                continue;
            };
            let (t1, z1) = (e.pinion_roll_rad, e.pinion_axial_m);
            if e.gap_m >= settings.gap_window_m || t1 < tf || t1 > ta || z1.abs() > 0.5 * face_b {
                continue;
            }
            let (Some(hp), Some(hm)) = (edge(phi1 + eps), edge(phi1 - eps)) else {
                continue;
            };
            let (pin_w, face_w) = grid_weights(k, t1, z1, radius, e.edge_point_m.z)?;
            cands.push(Cand {
                gap_m: e.gap_m,
                approach: (hm.gap_m - hp.gap_m) / (2.0 * eps),
                grid: CandidateOnGrids {
                    pinion_weights: pin_w,
                    gear_weights: face_w,
                    group,
                    local_m: [0.5 * rb1 * t1 * t1, z1],
                    patch_m: [du, dr],
                    profile_row: None,
                },
                point_m: Point3::from(e.edge_point_m),
                face_radius_m: radius,
                pair: k,
            });
            edge_points += 1;
        }
        if edge_points > 0 {
            group += 1;
        }
    }
    if cands.is_empty() {
        return Err(bad(format!(
            "no candidate point within the gap window of {} m at φ₁ = {phi1} rad",
            settings.gap_window_m
        )));
    }
    // The loaded rotation turns the pinion the way that closes the loaded flank: σ = −1 when
    // +φ₁ closes it, +1 when +φ₁ opens it (the right flank of the seed), taken at the candidate
    // of smallest gap, so that a_i = −σ·∂h_i/∂φ₁ > 0 there.
    let closest = cands
        .iter()
        .min_by(|x, y| x.gap_m.total_cmp(&y.gap_m))
        .map_or(1.0, |c| c.approach);
    if closest < 0.0 {
        for c in &mut cands {
            c.approach = -c.approach;
        }
    }
    let problem = assemble(&cands, pinion, face, lc_p, lc_g, settings.pinion_torque_n_m);
    let n = cands.len();
    let sol = solve_contact(&problem, &settings.contact, m)?;
    let theta0 = (0..n)
        .filter(|&i| problem.approach_per_unit[i] > 0.0)
        .map(|i| problem.initial_gap_m[i] / problem.approach_per_unit[i])
        .fold(f64::INFINITY, f64::min);
    let dtheta = sol.approach - theta0;
    if dtheta.is_nan() || dtheta <= 0.0 {
        return Err(bad(format!(
            "loaded rotation {dtheta} rad beyond first contact is not positive"
        )));
    }
    let mut tooth_force: Vec<(i32, f64)> = pairs.iter().map(|p| (p.0, 0.0)).collect();
    let mut points = Vec::new();
    let (mut max_p, mut fsum, mut frad): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut loaded = std::collections::BTreeSet::new();
    for (i, c) in cands.iter().enumerate() {
        let f = sol.force_n[i];
        if let Some(e) = tooth_force.iter_mut().find(|t| t.0 == c.pair) {
            e.1 += f;
        }
        if f > 0.0 {
            let p = f / (c.grid.patch_m[0] * c.grid.patch_m[1]);
            max_p = max_p.max(p);
            loaded.insert(c.pair);
            fsum += f;
            frad += f * c.face_radius_m;
            points.push(ContactPointResult {
                point_m: c.point_m,
                force_n: f,
                pressure_pa: p,
                pinion_tooth: c.pair,
                grid: c.grid.clone(),
            });
        }
    }
    let tca_radius_m = tooth_force
        .iter()
        .filter_map(|&(k, f)| pair_tca.iter().find(|p| p.0 == k).map(|p| (f, p.1)))
        .fold((0.0, 0.0), |acc, (f, r)| (acc.0 + f, acc.1 + f * r));
    Ok(FacePositionResult {
        base: PositionResult {
            position: m,
            mesh_phase: phase,
            pinion_angle_rad: phi1,
            k_mesh_n_per_m: settings.pinion_torque_n_m / (rb1 * rb1 * dtheta),
            unloaded_te_m: rb1 * theta0,
            loaded_te_m: rb1 * sol.approach,
            tooth_force_n: tooth_force,
            pairs_in_contact: loaded.len(),
            max_pressure_pa: max_p,
            candidates: n,
            iterations: sol.iterations,
            residuals: sol.residuals,
            points,
        },
        load_centre_radius_m: frad / fsum,
        tca_radius_m: tca_radius_m.1 / tca_radius_m.0,
        strip_spacing_m: dz,
        face_gear_angle_rad: phi2,
    })
}

/// The contact problem of the candidates: [`candidate_compliance`] on both bodies' grids.
fn assemble(
    cands: &[Cand],
    pinion: &FlankCompliance,
    face: &FaceFlankCompliance,
    lc_p: &DMatrix<f64>,
    lc_g: &DMatrix<f64>,
    torque_n_m: f64,
) -> ContactProblem {
    let n = cands.len();
    let grids: Vec<CandidateOnGrids> = cands.iter().map(|c| c.grid.clone()).collect();
    let c = candidate_compliance(&grids, pinion.on_grid(lc_p), face.on_grid(lc_g), true);
    ContactProblem {
        compliance_m_per_n: c,
        initial_gap_m: DVector::from_iterator(n, cands.iter().map(|c| c.gap_m)),
        approach_per_unit: DVector::from_iterator(n, cands.iter().map(|c| c.approach)),
        load: torque_n_m,
    }
}

/// The stiffness table of a solved face-gear cycle: the columns of
/// [`crate::stiffness_table::cycle_table`] (load shares per pair k) plus
/// `load_centre_radius_m` and `tca_contact_radius_m`.
///
/// # Errors
/// As [`crate::stiffness_table::cycle_table`].
pub fn face_cycle_table(
    results: &[FacePositionResult],
    metadata: Vec<(String, String)>,
) -> Result<StiffnessTable, FemError> {
    let base: Vec<PositionResult> = results.iter().map(|r| r.base.clone()).collect();
    let mut t = crate::stiffness_table::cycle_table(&base, metadata)?;
    t.extra_columns.push((
        "load_centre_radius_m".into(),
        results.iter().map(|r| r.load_centre_radius_m).collect(),
    ));
    t.extra_columns.push((
        "tca_contact_radius_m".into(),
        results.iter().map(|r| r.tca_radius_m).collect(),
    ));
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::Design;

    fn drive(float_m: f64) -> FaceGearDrive {
        let text = include_str!("../../examples/seed-helicopter.toml");
        match Design::from_toml_str(text, "seed-helicopter.toml") {
            Ok(Design::FaceGear(mut d)) => {
                d.misalignment.float_offset_m = float_m;
                d
            }
            other => panic!("seed-helicopter.toml is not a face-gear drive: {other:?}"),
        }
    }

    #[test]
    fn brent_finds_smooth_minima_in_few_evaluations() {
        // Smooth functions on [0, 1] with the minimum between scan points, at a scan point and
        // at an end, and one that is infinite (no gap) over part of the range: Brent must
        // reach the minimum to its 1e-8 tolerance (so 1e-6 here) in at most 17 + 20 calls.
        let cases: [(&dyn Fn(f64) -> f64, f64); 4] = [
            (&|x: f64| (x - 0.3141).powi(2) + 2.0, 0.3141),
            (&|x: f64| (x - 0.5).powi(4) + 0.1 * (x - 0.5).powi(2), 0.5),
            (&|x: f64| (1.5 - x).powi(2), 1.0),
            (
                &|x: f64| {
                    if x < 0.6 {
                        f64::INFINITY
                    } else {
                        (x - 0.7234).powi(2)
                    }
                },
                0.7234,
            ),
        ];
        for (f, x_min) in cases {
            let calls = std::cell::Cell::new(0);
            let counted = |x: f64| {
                calls.set(calls.get() + 1);
                f(x)
            };
            let (x, v) = minimise(&counted, 0.0, 1.0);
            assert!((x - x_min).abs() < 1e-6, "minimum at {x}, expected {x_min}");
            assert!(
                v <= f(x_min) + 1e-12,
                "f(x) = {v} above the minimum {}",
                f(x_min)
            );
            assert!(calls.get() <= 17 + 20, "{} evaluations", calls.get());
        }
        // All infinite: the scan's first point, infinite (the caller then drops the strip).
        let (_, v) = minimise(&|_| f64::INFINITY, 0.0, 1.0);
        assert!(v.is_infinite());
    }

    /// The seed drive with the FE compliance of both bodies (computed once, reused for both
    /// floats and both torques): every position in equilibrium and complementary to 1e-8; at
    /// zero float no unloaded TE. Near zero load (10 N·m) the load centre sits at the TCA
    /// contact radius within one axial strip, at zero float and at 0.1 mm (the contact moves the
    /// way the TCA says). At 400 N·m the loaded band is wider than the TCA point (the gap opens
    /// more slowly outward than inward: measured g_min = 3.9 µm at 6 mm inward, 2.9 µm at 6 mm
    /// outward, and the annulus ends 10 mm inward of L), so the load centre sits outward of the
    /// TCA point; the 0.1 mm float still moves it outward by most of the TCA's shift.
    #[test]
    fn fe_face_gear_cycle_standard_and_floated() {
        let mesh = crate::mesh::settings::MeshSettings::default();
        let t0 = std::time::Instant::now();
        let (pc, fc, stats) = match face_gear_fe_compliance(&drive(0.0), &mesh, 1) {
            Ok(v) => v,
            Err(e) => panic!("{e}"),
        };
        eprintln!(
            "compliance in {:.1} s: patches {:?}, pinion {} dofs, face {} dofs",
            t0.elapsed().as_secs_f64(),
            stats.patches,
            stats.pinion.n_free_dofs,
            stats.gear.n_free_dofs
        );
        let mut centres = Vec::new();
        for torque in [400.0, 10.0] {
            let settings = FaceCycleSettings {
                positions: 4,
                pinion_torque_n_m: torque,
                ..FaceCycleSettings::default()
            };
            for float in [0.0, 1e-4] {
                let d = drive(float);
                let res = match face_gear_mesh_cycle(&d, &pc, &fc, &settings, &|| {}) {
                    Ok(r) => r,
                    Err(e) => panic!("{e}"),
                };
                let mut lc = 0.0;
                let mut tca = 0.0;
                for r in &res {
                    let b = &r.base;
                    eprintln!(
                        "T {torque} float {float:e}: phase {:.3} k {:.4e} TE0 {:.2e} pairs {} n {} pmax {:.0} MPa R_load {:.5} R_tca {:.5} forces {:?} res {:.1e}",
                        b.mesh_phase, b.k_mesh_n_per_m, b.unloaded_te_m, b.pairs_in_contact,
                        b.candidates, b.max_pressure_pa * 1e-6, r.load_centre_radius_m,
                        r.tca_radius_m, b.tooth_force_n, b.residuals.max()
                    );
                    // The issue's 1e-8 on equilibrium and complementarity.
                    assert!(b.residuals.max() < 1e-8, "{:?}", b.residuals);
                    lc += r.load_centre_radius_m / res.len() as f64;
                    tca += r.tca_radius_m / res.len() as f64;
                    if float == 0.0 {
                        // The aligned drive is conjugate at the TCA point: the first contact
                        // is at θ₀ = 0 up to Newton's tolerance of gap_m (1e-12 m).
                        assert!(b.unloaded_te_m.abs() < 1e-9, "TE0 {}", b.unloaded_te_m);
                    }
                    if torque < 100.0 {
                        // Near zero load the band shrinks onto the unloaded contact: the load
                        // centre within one axial strip (the grid spacing along the face).
                        assert!(
                            (r.load_centre_radius_m - r.tca_radius_m).abs() < r.strip_spacing_m,
                            "load centre {} vs TCA {}",
                            r.load_centre_radius_m,
                            r.tca_radius_m
                        );
                    }
                }
                centres.push((lc, tca));
            }
        }
        let ((lc0, tca0), (lc1, tca1)) = (centres[0], centres[1]);
        eprintln!("400 N·m: load centre {lc0:.5} -> {lc1:.5} m, TCA {tca0:.5} -> {tca1:.5} m");
        eprintln!(
            "10 N·m: load centre {:.5} -> {:.5} m",
            centres[2].0, centres[3].0
        );
        // The seed's TCA: L = 0.200 m aligned, 0.2053 m at 0.1 mm float (the example's comment,
        // L·(1 + float/(r_ps − r_p1))); 0.2 % = 0.4 mm, the TCA's variation over the cycle.
        approx::assert_relative_eq!(tca0, 0.200, max_relative = 2e-3);
        approx::assert_relative_eq!(tca1, 0.2053, max_relative = 2e-3);
        // The float moves the loaded centre outward by at least half the TCA's shift.
        assert!(lc1 - lc0 > 0.5 * (tca1 - tca0), "{lc0} -> {lc1}");
        // Edge contact (issue item 7): over the 32 positions at 400 N·m the leaving pair ends
        // on the face gear's top edge, so some loaded points are edge points (at the top-land
        // height, 1e-9 m), all of them at two-pair positions (the single pair runs on the
        // flanks), and they carry a few per cent of the load there, not all of it.
        let settings = FaceCycleSettings {
            pinion_torque_n_m: 400.0,
            ..FaceCycleSettings::default()
        };
        let d = drive(0.0);
        let res = match face_gear_mesh_cycle(&d, &pc, &fc, &settings, &|| {}) {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        };
        let z_top = d.top_land_z_m();
        let mut edge_positions = 0;
        for r in &res {
            let b = &r.base;
            let total: f64 = b.points.iter().map(|p| p.force_n).sum();
            let on_edge: f64 = b
                .points
                .iter()
                .filter(|p| (p.point_m.z - z_top).abs() < 1e-9)
                .map(|p| p.force_n)
                .sum();
            if on_edge > 0.0 {
                edge_positions += 1;
                assert_eq!(b.pairs_in_contact, 2, "edge load at phase {}", b.mesh_phase);
                assert!(on_edge < 0.5 * total, "edge {on_edge} N of {total} N");
            }
        }
        eprintln!("edge contact at {edge_positions} of 32 positions");
        assert!(
            edge_positions >= 2,
            "edge contact at {edge_positions} positions"
        );
    }
}
