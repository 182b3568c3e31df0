//! The single-body load cases of `facegear mesh` and of the CalculiX cross-checks of one body: a
//! normal force on one tooth's flank line, spread over the line's nodes, as solver load points.
//! Apart from the meshes (which know nothing of loads or solvers) so that `mesh` depends on
//! neither `solve` nor `boundary`.

use crate::error::FemError;
use crate::mesh::face_gear::FaceGearSectorMesh;
use crate::mesh::spur::SpurBodyMesh;
use crate::solve::LoadPoint;
use geometry::{FaceGearDrive, SpurGearDesign, ToothSide};
use nalgebra::Vector3;
use std::f64::consts::PI;

fn geo(e: geometry::GeometryError) -> FemError {
    FemError::Geometry(e.to_string())
}

/// A normal force `force_n` (N) on the line of a tooth's flank nearest the pitch circle, spread
/// over the face width (trapezoidal weights of the node row), pushing into the material along
/// the involute's normal there: the load of a single tooth pair at the pitch point, F_n = T/r_b
/// for a torque T. Returns the load points with their forces (sum = `force_n`).
///
/// # Errors
/// [`FemError::MissingSet`] if the tooth or side is not meshed.
pub fn pitch_line_load(
    body: &SpurBodyMesh,
    gear: &SpurGearDesign,
    tooth: usize,
    side: ToothSide,
    force_n: f64,
) -> Result<Vec<(LoadPoint, f64)>, FemError> {
    let sname = if side == ToothSide::Right {
        "right"
    } else {
        "left"
    };
    let nodes = body
        .mesh
        .facet_set_nodes(&format!("tooth{tooth}_{sname}_flank"))?;
    let fine = body
        .teeth
        .iter()
        .position(|&k| k == tooth)
        .map(|i| body.fine[i])
        .unwrap_or(true);
    let rolls = if fine {
        &body.fine_flank_roll_rad
    } else {
        &body.coarse_flank_roll_rad
    };
    let t_pitch = gear.pressure_angle_rad.tan();
    let t_row = rolls
        .iter()
        .copied()
        .min_by(|a, b| (a - t_pitch).abs().total_cmp(&(b - t_pitch).abs()))
        .unwrap_or(t_pitch);
    let r_row = gear.base_radius_m() * (1.0 + t_row * t_row).sqrt();
    let (_, n2) = gear.involute_point(side, t_row);
    let phi = 2.0 * PI * tooth as f64 / f64::from(gear.teeth);
    let (c, s) = (phi.cos(), phi.sin());
    let inward = -Vector3::new(c * n2.x - s * n2.y, s * n2.x + c * n2.y, 0.0);
    let mut row: Vec<(f64, usize)> = nodes
        .iter()
        .map(|&nd| (body.mesh.nodes_m[nd], nd))
        .filter(|(p, _)| ((p.x * p.x + p.y * p.y).sqrt() - r_row).abs() < 1e-6 * gear.module_m)
        .map(|(p, nd)| (p.z, nd))
        .collect();
    row.sort_by(|a, b| a.0.total_cmp(&b.0));
    let b = gear.face_width_m;
    let mut out = Vec::with_capacity(row.len());
    for (i, &(z, nd)) in row.iter().enumerate() {
        let lo = if i == 0 { z } else { 0.5 * (z + row[i - 1].0) };
        let hi = if i + 1 == row.len() {
            z
        } else {
            0.5 * (z + row[i + 1].0)
        };
        out.push((LoadPoint::at_node(nd, inward), force_n * (hi - lo) / b));
    }
    Ok(out)
}

/// A normal force `force_n` (N) on the middle node row of a tooth's flank (the flank row at
/// mid-height), spread along the radius (trapezoidal weights over the sections), pushing into
/// the material along the generated surface's normal there. Returns the load points with their
/// forces (sum = `force_n`).
///
/// # Errors
/// [`FemError::MissingSet`] if the tooth or side is not meshed; [`FemError::Geometry`] if the
/// flank point cannot be recomputed.
pub fn mid_flank_load(
    sector: &FaceGearSectorMesh,
    drive: &FaceGearDrive,
    tooth: usize,
    side: ToothSide,
    force_n: f64,
) -> Result<Vec<(LoadPoint, f64)>, FemError> {
    let sname = if side == ToothSide::Right {
        "right"
    } else {
        "left"
    };
    let nodes = sector
        .mesh
        .facet_set_nodes(&format!("tooth{tooth}_{sname}_flank"))?;
    let n = drive.face_gear.teeth as usize;
    let rot = 2.0 * PI * tooth as f64 / n as f64;
    let (c, s) = (rot.cos(), rot.sin());
    let turn = |v: Vector3<f64>| Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z);
    let radii = &sector.radii_m;
    let (r1, r2) = (radii[0], radii[radii.len() - 1]);
    let mut out = Vec::with_capacity(radii.len());
    for (l, &r) in radii.iter().enumerate() {
        let rolls = &sector.flank_roll_rad[l];
        let t = rolls[rolls.len() / 2];
        let p = drive.flank_point_at_radius(side, r, t).map_err(geo)?;
        let (x, nrm) = (turn(p.point_m), turn(p.normal));
        let node = nodes
            .iter()
            .copied()
            .min_by(|&a, &b| {
                (sector.mesh.nodes_m[a] - x)
                    .norm()
                    .total_cmp(&(sector.mesh.nodes_m[b] - x).norm())
            })
            .ok_or_else(|| FemError::MissingSet {
                name: format!("tooth{tooth}_{sname}_flank"),
            })?;
        let lo = if l == 0 { r } else { 0.5 * (r + radii[l - 1]) };
        let hi = if l + 1 == radii.len() {
            r
        } else {
            0.5 * (r + radii[l + 1])
        };
        out.push((
            LoadPoint::at_node(node, -nrm),
            force_n * (hi - lo) / (r2 - r1),
        ));
    }
    Ok(out)
}
