//! Writing meshes and results for other programs: legacy VTK unstructured grids for ParaView,
//! and Abaqus/CalculiX input decks (`.inp`) so any result can be cross-checked in an independent
//! solver. Files are written atomically (a temporary file in the same folder, then renamed).
//!
//! The `.inp` uses C3D8I (CalculiX and Abaqus both implement the Wilson–Taylor incompatible
//! brick) with the node order of [`crate::element::hex8`] (the same as Abaqus), element faces
//! S1..S6 as [`crate::element::FACES`], SI units (m, N, Pa).

use crate::element::Formulation;
use crate::error::FemError;
use crate::material::Material;
use crate::mesh::HexMesh;
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::Path;

/// Fields to attach to a VTK file. Names must not contain spaces (VTK's rule).
#[derive(Debug, Clone, Default)]
pub struct VtkFields<'a> {
    /// per-node vectors, e.g. ("displacement_m", u)
    pub point_vectors: Vec<(&'a str, &'a [Vector3<f64>])>,
    /// per-node scalars, e.g. ("contact_pressure_pa", p)
    pub point_scalars: Vec<(&'a str, &'a [f64])>,
    /// per-element scalars
    pub cell_scalars: Vec<(&'a str, &'a [f64])>,
}

fn check_len(what: &'static str, got: usize, want: usize) -> Result<(), FemError> {
    if got == want {
        Ok(())
    } else {
        Err(FemError::InvalidSetting {
            key: what,
            value: got as f64,
            valid: "one value per node (point data) or per element (cell data)",
        })
    }
}

fn finite(what: &'static str, v: f64) -> Result<f64, FemError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(FemError::NonFinite { what, value: v })
    }
}

/// The mesh and fields as a legacy ASCII VTK unstructured grid (VTK_HEXAHEDRON = 12).
///
/// # Errors
/// [`FemError::InvalidSetting`] if a field's length does not match; [`FemError::NonFinite`] for
/// a NaN or infinite value (ParaView would silently show garbage).
pub fn vtk_string(mesh: &HexMesh, title: &str, fields: &VtkFields<'_>) -> Result<String, FemError> {
    let nn = mesh.n_nodes();
    let ne = mesh.n_elements();
    let mut s = String::with_capacity(64 * nn + 64 * ne);
    let title: String = title.chars().filter(|c| *c != '\n').take(250).collect();
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET UNSTRUCTURED_GRID"
    );
    let _ = writeln!(s, "POINTS {nn} double");
    for x in &mesh.nodes_m {
        let _ = writeln!(s, "{:.12e} {:.12e} {:.12e}", x[0], x[1], x[2]);
    }
    let _ = writeln!(s, "CELLS {ne} {}", 9 * ne);
    for e in &mesh.elements {
        let _ = writeln!(
            s,
            "8 {} {} {} {} {} {} {} {}",
            e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]
        );
    }
    let _ = writeln!(s, "CELL_TYPES {ne}");
    for _ in 0..ne {
        s.push_str("12\n");
    }
    if !fields.point_vectors.is_empty() || !fields.point_scalars.is_empty() {
        let _ = writeln!(s, "POINT_DATA {nn}");
        for (name, v) in &fields.point_vectors {
            check_len("vtk point vector length", v.len(), nn)?;
            let _ = writeln!(s, "VECTORS {name} double");
            for u in v.iter() {
                let _ = writeln!(
                    s,
                    "{:.9e} {:.9e} {:.9e}",
                    finite("vtk point vector", u[0])?,
                    finite("vtk point vector", u[1])?,
                    finite("vtk point vector", u[2])?
                );
            }
        }
        for (name, v) in &fields.point_scalars {
            check_len("vtk point scalar length", v.len(), nn)?;
            let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
            for x in v.iter() {
                let _ = writeln!(s, "{:.9e}", finite("vtk point scalar", *x)?);
            }
        }
    }
    if !fields.cell_scalars.is_empty() {
        let _ = writeln!(s, "CELL_DATA {ne}");
        for (name, v) in &fields.cell_scalars {
            check_len("vtk cell scalar length", v.len(), ne)?;
            let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
            for x in v.iter() {
                let _ = writeln!(s, "{:.9e}", finite("vtk cell scalar", *x)?);
            }
        }
    }
    Ok(s)
}

/// Writes a VTK file (see [`vtk_string`]) atomically.
///
/// # Errors
/// As [`vtk_string`] and [`geometry::write_atomic`].
pub fn write_vtk(
    path: &Path,
    mesh: &HexMesh,
    title: &str,
    fields: &VtkFields<'_>,
) -> Result<(), FemError> {
    Ok(geometry::write_atomic(
        path,
        vtk_string(mesh, title, fields)?.as_bytes(),
    )?)
}

/// A static linear-elastic analysis as an Abaqus/CalculiX model.
#[derive(Debug, Clone)]
pub struct InpModel<'a> {
    /// the mesh
    pub mesh: &'a HexMesh,
    /// the material
    pub material: Material,
    /// the element kinematics (C3D8I or C3D8)
    pub formulation: Formulation,
    /// node sets whose nodes are held in all three directions
    pub held_sets: Vec<String>,
    /// concentrated nodal forces (node, component 0..3, force (N))
    pub nodal_forces_n: Vec<(usize, usize, f64)>,
    /// facet sets written as element-face `*SURFACE`s (the contact surfaces)
    pub surfaces: Vec<String>,
    /// a line for `*HEADING`
    pub heading: String,
}

fn inp_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c.to_ascii_uppercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// 1-based ids, 16 per line (the `.inp` line limit).
pub(crate) fn write_id_list(s: &mut String, ids: impl IntoIterator<Item = usize>) {
    for (k, id) in ids.into_iter().enumerate() {
        if k > 0 {
            s.push_str(if k % 16 == 0 { "\n" } else { ", " });
        }
        let _ = write!(s, "{id}");
    }
    s.push('\n');
}

/// The model as an `.inp` deck (1-based node and element numbers): nodes, elements, node sets,
/// surfaces, material, section, one static step with the held sets, the nodal loads, and nodal
/// displacement output (`*NODE FILE` / `*NODE PRINT`).
///
/// # Errors
/// [`FemError::MissingSet`] for a named set the mesh lacks; [`FemError::NonFinite`] for a load.
pub fn inp_string(model: &InpModel<'_>) -> Result<String, FemError> {
    let m = model.mesh;
    let mut s = String::with_capacity(80 * (m.n_nodes() + m.n_elements()));
    let _ = writeln!(s, "*HEADING\n{}", model.heading.replace('\n', " "));
    s.push_str("** units: m, N, Pa. Written by facegear-fem.\n*NODE, NSET=NALL\n");
    for (i, x) in m.nodes_m.iter().enumerate() {
        let _ = writeln!(s, "{}, {:.12e}, {:.12e}, {:.12e}", i + 1, x[0], x[1], x[2]);
    }
    let etype = match model.formulation {
        Formulation::Incompatible => "C3D8I",
        Formulation::Standard => "C3D8",
    };
    let _ = writeln!(s, "*ELEMENT, TYPE={etype}, ELSET=EALL");
    for (i, e) in m.elements.iter().enumerate() {
        let _ = write!(s, "{}", i + 1);
        for n in e {
            let _ = write!(s, ", {}", n + 1);
        }
        s.push('\n');
    }
    for name in &model.held_sets {
        let nodes = m.node_set(name)?;
        let _ = writeln!(s, "*NSET, NSET={}", inp_name(name));
        write_id_list(&mut s, nodes.iter().map(|n| n + 1));
    }
    for name in &model.surfaces {
        let facets = m.facet_set(name)?;
        let _ = writeln!(s, "*SURFACE, NAME={}, TYPE=ELEMENT", inp_name(name));
        for f in facets {
            let _ = writeln!(s, "{}, S{}", f.element + 1, f.face + 1);
        }
    }
    let _ = writeln!(
        s,
        "*MATERIAL, NAME=STEEL\n*ELASTIC\n{:.6e}, {}\n*SOLID SECTION, ELSET=EALL, MATERIAL=STEEL",
        model.material.youngs_modulus_pa, model.material.poisson_ratio
    );
    s.push_str("*STEP\n*STATIC\n");
    if !model.held_sets.is_empty() {
        s.push_str("*BOUNDARY\n");
        for name in &model.held_sets {
            let _ = writeln!(s, "{}, 1, 3, 0.0", inp_name(name));
        }
    }
    if !model.nodal_forces_n.is_empty() {
        s.push_str("*CLOAD\n");
        for &(n, c, f) in &model.nodal_forces_n {
            let _ = writeln!(
                s,
                "{}, {}, {:.12e}",
                n + 1,
                c + 1,
                finite("inp nodal force", f)?
            );
        }
    }
    s.push_str("*NODE FILE\nU\n*NODE PRINT, NSET=NALL\nU\n*END STEP\n");
    Ok(s)
}

/// Writes an `.inp` deck (see [`inp_string`]) atomically.
///
/// # Errors
/// As [`inp_string`] and [`geometry::write_atomic`].
pub fn write_inp(path: &Path, model: &InpModel<'_>) -> Result<(), FemError> {
    Ok(geometry::write_atomic(path, inp_string(model)?.as_bytes())?)
}
