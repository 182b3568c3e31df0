//! The FE fields of a solved mesh position: each body's displacement under its contact forces
//! and a nodal contact pressure on its loaded flank, written as VTK files (one per body per
//! position, nodes placed in the assembled frame) with ParaView `.vtk.series` files that animate
//! the mesh cycle.
//!
//! # From the contact solution to the body loads
//!
//! A loaded contact point i with force f_i (N) sits on a body's coarse flank grid with weights
//! w_ia ([`crate::contact::CandidateOnGrids`]); grid point a's load is the unit normal traction
//! on its patch pressing into the body ([`crate::fe_bodies::FeBody::grid_loads`]: node weights
//! v_an, Σ_n v_an = 1, direction d_a = −n_a). The body load and its displacement are
//!
//! ```text
//! g_a = Σ_i f_i · w_ia                         (grid force, N)
//! F_n = Σ_a g_a · v_an · d_a                   (nodal force vector, N)
//! u   = K_ff⁻¹ F                               (FactorizedBody::displacement, held dofs 0)
//! ```
//!
//! so the normal displacements read at the grid loads, Σ_n v_an d_a·u_n, are C·g with C the
//! flank compliance the contact was solved with (its coarse FE part: the analytic near-field
//! correction of [`crate::contact::candidate_compliance`] is a local half-space term that has no
//! FE field, so the displacement field shows the bodies' bending, shear and base rotation and
//! the patch-scale flattening, not the Hertzian indentation below the patch scale).
//!
//! # Nodal contact pressure
//!
//! The normal contact force of node n is f_n = Σ_a g_a·v_an (Σ_n f_n = Σ_a g_a = Σ_i f_i, the
//! position's total normal force, because Σ_a w_ia = 1 and Σ_n v_an = 1). Its tributary flank
//! area is the consistent area of the loaded flank facets F (the flank sets of the grid's
//! teeth), and the nodal pressure is their ratio:
//!
//! ```text
//! A_n = Σ_{facets e ∈ F ∋ n} ∫_e N_n dA        (2×2 Gauss, exact on the bilinear facet)
//! p_n = f_n / A_n   (A_n > 0),   p_n = 0 off the loaded flanks
//! ```
//!
//! A uniform pressure p over the flank gives p_n = p exactly (its consistent nodal forces are
//! p·A_n). The nodal pressure is the patch-averaged one of the coarse grid, so it is lower than
//! the peak Hertz pressure `max_contact_pressure_pa` of the table, which the contact solution
//! resolves on its fine candidate patches.
//!
//! # Frames of the written files
//!
//! Spur pair: the pair frame of `geometry::spur` (pinion centre at the origin, gear centre at
//! (0, a, 0)), pinion nodes by `pinion_pose(φ₁)`, gear nodes by `gear_pose(φ₂)`, φ₂ = φ₁·N₁/N₂.
//! Face-gear drive: S_f of `geometry`, pinion nodes by `FaceGearDrive::pinion_pose(φ₁)` (the
//! float and every misalignment of the drive included), face-gear nodes (S_2) turned by φ₂
//! about z (the face gear held where the position loop holds it,
//! [`FacePositionResult::face_gear_angle_rad`]).
//! Displacements are written in the same assembled frame (rotated with the body); they are
//! relative to the held hub (pinion, spur gear) or base (face gear): the pinion's rigid loaded
//! rotation θ − θ₀ is the contact problem's unknown, not an FE displacement.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::cycle::face_gear::FacePositionResult;
use crate::cycle::grid_forces::{grid_forces, Member};
use crate::cycle::PositionResult;
use crate::error::FemError;
use crate::export::{write_vtk, VtkFields};
use crate::fe_bodies::{FaceGearFeBodies, FeBody, SpurFeBodies};
use crate::mesh::HexMesh;
use crate::solve::LoadPoint;
use geometry::{FaceGearDrive, SpurPair};

/// One body's fields at one position (in the body's own frame).
#[derive(Debug, Clone)]
pub struct BodyField {
    /// g_a: the contact force on each grid point (N).
    pub grid_force_n: Vec<f64>,
    /// u_n: nodal displacement (m).
    pub displacement_m: Vec<Vector3<f64>>,
    /// f_n: nodal normal contact force (N).
    pub nodal_force_n: Vec<f64>,
    /// F_n: nodal contact force vector (N).
    pub nodal_force_vector_n: Vec<Vector3<f64>>,
    /// p_n = f_n / A_n: nodal contact pressure (Pa).
    pub contact_pressure_pa: Vec<f64>,
    /// σ₁ of the nodal-averaged stress (Pa, tension positive; [`crate::stress::recovery`]);
    /// empty until [`add_stress_fields`] fills the stress fields.
    pub stress_max_principal_pa: Vec<f64>,
    /// σ₃ of the nodal-averaged stress (Pa).
    pub stress_min_principal_pa: Vec<f64>,
    /// The von Mises stress of the nodal-averaged stress (Pa).
    pub stress_von_mises_pa: Vec<f64>,
}

/// A_n: each node's consistent area on the body's loaded flank facets (m²) (0 off them).
pub fn tributary_area_m2(body: &FeBody) -> Vec<f64> {
    let mesh = &body.body.mesh;
    let mut a = vec![0.0; mesh.n_nodes()];
    for &f in &body.flank_facets {
        let (nrm, area) = mesh.facet_normal_area(f);
        for (n, w) in LoadPoint::facet_uniform(mesh, f, nrm).weights {
            a[n] += w * area;
        }
    }
    a
}

/// The normal displacement read at each grid load, Σ_n v_an·d_a·u_n (m) (as
/// [`crate::solve::FactorizedBody::compliance`] reads it).
pub fn grid_normal_displacement_m(body: &FeBody, displacement_m: &[Vector3<f64>]) -> Vec<f64> {
    body.grid_loads
        .iter()
        .map(|p| {
            p.weights
                .iter()
                .map(|&(n, w)| w * p.direction.dot(&displacement_m[n]))
                .sum()
        })
        .collect()
}

/// The body's fields under grid forces `grid_force_n` (the module's equations), with the
/// tributary areas of [`tributary_area_m2`].
///
/// # Errors
/// [`FemError::InvalidContactProblem`] if the length of `grid_force_n` is not the body's grid
/// size or a node carries force with no flank area (a broken grid); the displacement solve's
/// errors.
pub fn body_field(
    body: &FeBody,
    grid_force_n: &[f64],
    tributary_m2: &[f64],
    position: usize,
) -> Result<BodyField, FemError> {
    let bad = |reason: String| FemError::InvalidContactProblem { position, reason };
    if grid_force_n.len() != body.grid_loads.len() {
        return Err(bad(format!(
            "{} grid forces for {} grid loads",
            grid_force_n.len(),
            body.grid_loads.len()
        )));
    }
    let nn = body.body.mesh.n_nodes();
    let mut f = vec![0.0; nn];
    let mut fv = vec![Vector3::zeros(); nn];
    let mut loads: Vec<(LoadPoint, f64)> = Vec::new();
    for (p, &g) in body.grid_loads.iter().zip(grid_force_n) {
        if g == 0.0 {
            continue;
        }
        for &(n, w) in &p.weights {
            f[n] += g * w;
            fv[n] += p.direction * (g * w);
        }
        loads.push((p.clone(), g));
    }
    let displacement_m = if loads.is_empty() {
        vec![Vector3::zeros(); nn]
    } else {
        body.body.displacement(&loads)?
    };
    let mut pressure = vec![0.0; nn];
    for n in 0..nn {
        if f[n] != 0.0 {
            if tributary_m2[n] <= 0.0 {
                return Err(bad(format!(
                    "node {n} carries {} N of contact force but has no loaded-flank area",
                    f[n]
                )));
            }
            pressure[n] = f[n] / tributary_m2[n];
        }
    }
    Ok(BodyField {
        stress_max_principal_pa: Vec::new(),
        stress_min_principal_pa: Vec::new(),
        stress_von_mises_pa: Vec::new(),
        grid_force_n: grid_force_n.to_vec(),
        displacement_m,
        nodal_force_n: f,
        nodal_force_vector_n: fv,
        contact_pressure_pa: pressure,
    })
}

/// Fills the stress fields (σ₁, σ₃, von Mises of the nodal-averaged stress) of several of a
/// body's fields at once ([`crate::stress::recovery::nodal_stress_many`]).
///
/// # Errors
/// As [`crate::stress::recovery::nodal_stress_many`].
pub fn add_stress_fields(body: &FeBody, fields: &mut [&mut BodyField]) -> Result<(), FemError> {
    use crate::stress::recovery::{nodal_stress_many, principal, von_mises};
    let us: Vec<&[Vector3<f64>]> = fields.iter().map(|f| f.displacement_m.as_slice()).collect();
    let sigma = nodal_stress_many(
        &body.body.mesh,
        &body.body.material,
        body.body.formulation,
        &us,
    )?;
    for (f, s) in fields.iter_mut().zip(sigma) {
        let p: Vec<[f64; 3]> = s.iter().map(principal).collect();
        f.stress_max_principal_pa = p.iter().map(|v| v[0]).collect();
        f.stress_min_principal_pa = p.iter().map(|v| v[2]).collect();
        f.stress_von_mises_pa = s.iter().map(von_mises).collect();
    }
    Ok(())
}

/// The moment of the nodal contact forces about the body's own z axis, Σ_n (x_n × F_n)·ẑ (N·m).
pub fn axial_moment_n_m(body: &FeBody, field: &BodyField) -> f64 {
    body.body
        .mesh
        .nodes_m
        .iter()
        .zip(&field.nodal_force_vector_n)
        .map(|(x, f)| x.x * f.y - x.y * f.x)
        .sum()
}

/// Writes one body's fields as a VTK unstructured grid with its nodes (and displacements) moved
/// by `pose` into the assembled frame: point data `displacement_m`, `contact_pressure_pa`,
/// `contact_force_n` (f_n), and when [`add_stress_fields`] has filled them
/// `stress_max_principal_pa`, `stress_min_principal_pa`, `stress_von_mises_pa` (nodal-averaged
/// stress, tension positive), cell data `tooth` (the body's tooth index of each element).
///
/// # Errors
/// As [`crate::export::write_vtk`].
pub fn write_body_vtk(
    path: &Path,
    body: &FeBody,
    field: &BodyField,
    pose: &Isometry3<f64>,
    title: &str,
) -> Result<(), FemError> {
    let mesh = &body.body.mesh;
    let placed = HexMesh {
        nodes_m: mesh
            .nodes_m
            .iter()
            .map(|x| (pose * Point3::from(*x)).coords)
            .collect(),
        elements: mesh.elements.clone(),
        node_sets: Default::default(),
        facet_sets: Default::default(),
    };
    let u: Vec<Vector3<f64>> = field
        .displacement_m
        .iter()
        .map(|u| pose.rotation * u)
        .collect();
    let tooth: Vec<f64> = body.element_tooth.iter().map(|&t| t as f64).collect();
    let mut point_scalars: Vec<(&str, &[f64])> = vec![
        ("contact_pressure_pa", &field.contact_pressure_pa),
        ("contact_force_n", &field.nodal_force_n),
    ];
    if !field.stress_max_principal_pa.is_empty() {
        point_scalars.extend([
            (
                "stress_max_principal_pa",
                field.stress_max_principal_pa.as_slice(),
            ),
            ("stress_min_principal_pa", &field.stress_min_principal_pa),
            ("stress_von_mises_pa", &field.stress_von_mises_pa),
        ]);
    }
    let fields = VtkFields {
        point_vectors: vec![("displacement_m", &u)],
        point_scalars,
        cell_scalars: vec![("tooth", &tooth)],
    };
    write_vtk(path, &placed, title, &fields)
}

/// A ParaView file series (`.vtk.series`, JSON): `files` = (file name relative to the series
/// file, time); ParaView reads it as one time-dependent data set.
///
/// # Errors
/// [`FemError::NonFinite`] for a non-finite time, [`FemError::Io`].
pub fn write_vtk_series(path: &Path, files: &[(String, f64)]) -> Result<(), FemError> {
    let mut s = String::from("{\n  \"file-series-version\" : \"1.0\",\n  \"files\" : [\n");
    for (i, (name, t)) in files.iter().enumerate() {
        if !t.is_finite() {
            return Err(FemError::NonFinite {
                what: "vtk series time",
                value: *t,
            });
        }
        let name: String = name.chars().filter(|c| *c != '"' && *c != '\\').collect();
        let _ = write!(s, "    {{ \"name\" : \"{name}\", \"time\" : {t:.9} }}");
        s.push_str(if i + 1 < files.len() { ",\n" } else { "\n" });
    }
    s.push_str("  ]\n}\n");
    Ok(geometry::write_atomic(path, s.as_bytes())?)
}

/// The loaded contact points of one position as VTK polydata (legacy ASCII): one vertex per
/// point in the pair's frame (m), with its mean patch pressure `contact_pressure_pa` and its
/// normal force `contact_force_n` as point data.
pub fn contact_points_vtk(points: &[crate::cycle::ContactPointResult]) -> String {
    let n = points.len();
    let mut s = String::from(
        "# vtk DataFile Version 3.0\nfacegear contact points\nASCII\nDATASET POLYDATA\n",
    );
    let _ = writeln!(s, "POINTS {n} double");
    for p in points {
        let _ = writeln!(
            s,
            "{:.9e} {:.9e} {:.9e}",
            p.point_m.x, p.point_m.y, p.point_m.z
        );
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(
        s,
        "POINT_DATA {n}\nSCALARS contact_pressure_pa double 1\nLOOKUP_TABLE default"
    );
    for p in points {
        let _ = writeln!(s, "{:.6e}", p.pressure_pa);
    }
    s.push_str("SCALARS contact_force_n double 1\nLOOKUP_TABLE default\n");
    for p in points {
        let _ = writeln!(s, "{:.6e}", p.force_n);
    }
    s
}

/// Writes the loaded contact points of every position into `dir` (`contact_MMM.vtk`,
/// [`contact_points_vtk`]) and their ParaView series over the mesh phase
/// (`contact.vtk.series`).
///
/// # Errors
/// [`FemError::Io`] for a folder or file that cannot be written, [`FemError::NonFinite`] for a
/// non-finite mesh phase.
pub fn write_contact_points_vtk(dir: &Path, results: &[PositionResult]) -> Result<(), FemError> {
    std::fs::create_dir_all(dir).map_err(|e| FemError::Io {
        path: dir.display().to_string(),
        source: e,
    })?;
    let mut series = Vec::with_capacity(results.len());
    for r in results {
        let name = format!("contact_{:03}.vtk", r.position);
        geometry::write_atomic(&dir.join(&name), contact_points_vtk(&r.points).as_bytes())?;
        series.push((name, r.mesh_phase));
    }
    write_vtk_series(&dir.join("contact.vtk.series"), &series)
}

/// What one position's fields carry, for checks and the summary line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionFieldSummary {
    /// Position index m.
    pub position: usize,
    /// Σ_i f_i of the contact solution (N).
    pub total_normal_force_n: f64,
    /// Σ_n f_n on the pinion and on the gear / face gear (N).
    pub nodal_force_n: [f64; 2],
    /// Moment of the pinion's nodal contact forces about its own axis (N·m).
    pub pinion_moment_n_m: f64,
    /// Largest nodal pressure on the pinion and on the gear / face gear (Pa).
    pub max_nodal_pressure_pa: [f64; 2],
    /// Largest displacement magnitude on the pinion and on the gear / face gear (m).
    pub max_displacement_m: [f64; 2],
}

/// The file names written for a series of positions.
#[derive(Debug, Clone, PartialEq)]
pub struct WrittenFields {
    /// The per-position summaries, in position order.
    pub positions: Vec<PositionFieldSummary>,
    /// Every file written (VTK files and series), in no particular order.
    pub files: Vec<PathBuf>,
}

/// The two bodies' poses (own frame → assembled frame) at a solved position.
type PosesAt<'a> = dyn Fn(&PositionResult) -> Result<[Isometry3<f64>; 2], FemError> + Sync + 'a;

struct Member2<'a> {
    name: &'static str,
    body: &'a FeBody,
    member: Member,
    tributary_m2: Vec<f64>,
}

fn write_cycle(
    dir: &Path,
    members: [Member2<'_>; 2],
    frame: &str,
    results: &[PositionResult],
    poses: &PosesAt<'_>,
    progress: &(dyn Fn() + Sync),
) -> Result<WrittenFields, FemError> {
    std::fs::create_dir_all(dir).map_err(|source| FemError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let n_pos = results.len();
    // Pass 1: each position's fields (one displacement solve per body), in parallel.
    let mut fields: Vec<(PositionFieldSummary, Vec<BodyField>)> = results
        .par_iter()
        .map(|r| {
            let total: f64 = r.points.iter().map(|p| p.force_n).sum();
            let mut s = PositionFieldSummary {
                position: r.position,
                total_normal_force_n: total,
                nodal_force_n: [0.0; 2],
                pinion_moment_n_m: 0.0,
                max_nodal_pressure_pa: [0.0; 2],
                max_displacement_m: [0.0; 2],
            };
            let mut out = Vec::with_capacity(2);
            for (k, m) in members.iter().enumerate() {
                let g = grid_forces(&r.points, m.member, m.body.grid_loads.len(), r.position)?;
                let field = body_field(m.body, &g, &m.tributary_m2, r.position)?;
                s.nodal_force_n[k] = field.nodal_force_n.iter().sum();
                s.max_nodal_pressure_pa[k] = field
                    .contact_pressure_pa
                    .iter()
                    .fold(0.0, |a: f64, &p| a.max(p));
                s.max_displacement_m[k] = field
                    .displacement_m
                    .iter()
                    .fold(0.0, |a: f64, u| a.max(u.norm()));
                if m.member == Member::Pinion {
                    s.pinion_moment_n_m = axial_moment_n_m(m.body, &field);
                }
                out.push(field);
            }
            Ok((s, out))
        })
        .collect::<Result<_, FemError>>()?;
    // Pass 2: the stress fields of every position at once per body (each element's stress
    // operators computed once).
    for (k, m) in members.iter().enumerate() {
        let mut refs: Vec<&mut BodyField> = fields.iter_mut().map(|f| &mut f.1[k]).collect();
        add_stress_fields(m.body, &mut refs)?;
    }
    // Pass 3: the files.
    let per: Vec<(PositionFieldSummary, Vec<PathBuf>)> = results
        .par_iter()
        .zip(fields.par_iter())
        .map(|(r, (s, body_fields))| {
            let pose = poses(r)?;
            let mut files = Vec::new();
            for (k, m) in members.iter().enumerate() {
                let title = format!(
                    "facegear {} at position {} of {n_pos}, mesh phase {:.6}, pinion angle {:.9} rad; frame: {frame}; units: points and displacement_m in m, contact_pressure_pa in Pa, contact_force_n in N (nodal normal contact force), stress_*_pa in Pa (nodal-averaged, tension positive), cell tooth = tooth index",
                    m.name, r.position, r.mesh_phase, r.pinion_angle_rad
                );
                let path = dir.join(format!("{}_{:03}.vtk", m.name, r.position));
                write_body_vtk(&path, m.body, &body_fields[k], &pose[k], &title)?;
                files.push(path);
            }
            progress();
            Ok((*s, files))
        })
        .collect::<Result<_, FemError>>()?;
    let mut out = WrittenFields {
        positions: Vec::with_capacity(n_pos),
        files: Vec::new(),
    };
    for (s, f) in per {
        out.positions.push(s);
        out.files.extend(f);
    }
    for m in &members {
        let list: Vec<(String, f64)> = results
            .iter()
            .map(|r| (format!("{}_{:03}.vtk", m.name, r.position), r.mesh_phase))
            .collect();
        let path = dir.join(format!("{}.vtk.series", m.name));
        write_vtk_series(&path, &list)?;
        out.files.push(path);
    }
    Ok(out)
}

/// Writes `pinion_NNN.vtk` and `gear_NNN.vtk` for every solved spur position into `dir` (in
/// parallel over the positions, `progress` called after each) and `pinion.vtk.series`,
/// `gear.vtk.series`; nodes in the pair frame (module doc).
///
/// # Errors
/// [`FemError::Geometry`] for the gear's pose, the field and writing errors.
pub fn write_spur_fields(
    dir: &Path,
    bodies: &SpurFeBodies,
    pair: &SpurPair,
    results: &[PositionResult],
    progress: &(dyn Fn() + Sync),
) -> Result<WrittenFields, FemError> {
    let poses = |r: &PositionResult| -> Result<[Isometry3<f64>; 2], FemError> {
        let phi1 = r.pinion_angle_rad;
        let gear = pair
            .gear_pose(phi1 / pair.ratio())
            .map_err(|e| FemError::Geometry(e.to_string()))?;
        Ok([pair.pinion_pose(phi1), gear])
    };
    write_cycle(
        dir,
        [
            Member2 {
                name: "pinion",
                body: &bodies.pinion,
                member: Member::Pinion,
                tributary_m2: tributary_area_m2(&bodies.pinion),
            },
            Member2 {
                name: "gear",
                body: &bodies.gear,
                member: Member::Gear,
                tributary_m2: tributary_area_m2(&bodies.gear),
            },
        ],
        "spur pair frame (pinion centre at the origin, gear centre at (0, a, 0), z the axes)",
        results,
        &poses,
        progress,
    )
}

/// Writes `pinion_NNN.vtk` and `face_gear_NNN.vtk` for every solved face-gear position of
/// `drive` (its float included) into `dir`, and their `.vtk.series`; nodes in S_f (module doc).
///
/// The face gear is placed at each position's own held angle
/// ([`FacePositionResult::face_gear_angle_rad`]).
///
/// # Errors
/// [`FemError::InvalidContactProblem`] for a position without its face-gear result, the field
/// and writing errors.
pub fn write_face_gear_fields(
    dir: &Path,
    bodies: &FaceGearFeBodies,
    drive: &FaceGearDrive,
    results: &[FacePositionResult],
    progress: &(dyn Fn() + Sync),
) -> Result<WrittenFields, FemError> {
    let base: Vec<PositionResult> = results.iter().map(|r| r.base.clone()).collect();
    let poses = |r: &PositionResult| -> Result<[Isometry3<f64>; 2], FemError> {
        let phi2 = results
            .iter()
            .find(|f| f.base.position == r.position)
            .map(|f| f.face_gear_angle_rad)
            .ok_or_else(|| FemError::InvalidContactProblem {
                position: r.position,
                reason: "no face-gear result for this position".into(),
            })?;
        let face = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), phi2),
        );
        Ok([drive.pinion_pose(r.pinion_angle_rad), face])
    };
    write_cycle(
        dir,
        [
            Member2 {
                name: "pinion",
                body: &bodies.pinion,
                member: Member::Pinion,
                tributary_m2: tributary_area_m2(&bodies.pinion),
            },
            Member2 {
                name: "face_gear",
                body: &bodies.face_gear,
                member: Member::Gear,
                tributary_m2: tributary_area_m2(&bodies.face_gear),
            },
        ],
        "S_f of geometry (face gear turned by phi2 about z_f, pinion by pinion_pose with the float)",
        &base,
        &poses,
        progress,
    )
}
