//! Global stiffness assembly: element matrices by Gauss quadrature (in parallel), scattered as
//! the upper triangle of the free dofs into a faer compressed-sparse-column matrix.
//!
//! ```text
//! K_ff = Σ_e  Aᵉᵀ K_e Aᵉ   restricted to free dofs, upper triangle (row ≤ col) only
//! ```
//! The upper triangle is all the sparse Cholesky of [`crate::solve`] reads.

use crate::boundary::DofMap;
use crate::element::Formulation;
use crate::error::FemError;
use crate::material::Material;
use crate::mesh::HexMesh;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use rayon::prelude::*;

/// Element stiffness matrices of the whole mesh, computed in parallel.
///
/// # Errors
/// [`FemError::NonPositiveJacobian`] for the first element with det J ≤ 0 at a Gauss point.
pub fn element_stiffnesses(
    mesh: &HexMesh,
    material: &Material,
    formulation: Formulation,
) -> Result<Vec<crate::element::hex8::Stiffness>, FemError> {
    let d = material.elasticity();
    (0..mesh.n_elements())
        .into_par_iter()
        .map(|e| {
            mesh.element(e)
                .stiffness(&d, formulation)
                .map_err(|(gauss_point, det_j)| FemError::NonPositiveJacobian {
                    element: e,
                    gauss_point,
                    det_j,
                })
        })
        .collect()
}

/// The upper triangle of K_ff as a faer CSC matrix (n_free × n_free).
///
/// The sparsity pattern comes from the node adjacency (two nodes couple when they share an
/// element), rows sorted in each column; element matrices (computed in parallel) are then added
/// in place, each entry found by binary search in its column. No triplet list is formed.
///
/// # Errors
/// [`FemError::NonPositiveJacobian`] for a broken element.
pub fn assemble_upper(
    mesh: &HexMesh,
    material: &Material,
    formulation: Formulation,
    dofs: &DofMap,
) -> Result<SparseColMat<usize, f64>, FemError> {
    let ke = element_stiffnesses(mesh, material, formulation)?;
    let nn = mesh.n_nodes();
    // Node adjacency (including the node itself), sorted and unique.
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); nn];
    for conn in &mesh.elements {
        for &a in conn {
            adj[a].extend_from_slice(conn);
        }
    }
    adj.par_iter_mut().for_each(|v| {
        v.sort_unstable();
        v.dedup();
    });
    // Column pointers and row indices: column j (free dof of node a, component c) holds the free
    // dofs r ≤ j of the neighbours of a. The free numbering is increasing in the global dof, so
    // walking neighbours and components in order yields sorted rows.
    let n = dofs.n_free;
    let mut col_ptr = Vec::with_capacity(n + 1);
    col_ptr.push(0usize);
    let mut row_idx: Vec<usize> = Vec::new();
    for (a, neighbours) in adj.iter().enumerate() {
        for c in 0..3 {
            let Some(j) = dofs.free[3 * a + c] else {
                continue;
            };
            for &b in neighbours {
                for cb in 0..3 {
                    if let Some(r) = dofs.free[3 * b + cb] {
                        if r <= j {
                            row_idx.push(r);
                        }
                    }
                }
            }
            col_ptr.push(row_idx.len());
        }
    }
    drop(adj);
    let mut values = vec![0.0; row_idx.len()];
    for (e, k) in ke.iter().enumerate() {
        let conn = mesh.elements[e];
        for b in 0..24 {
            let Some(gb) = dofs.free[3 * conn[b / 3] + b % 3] else {
                continue;
            };
            let (lo, hi) = (col_ptr[gb], col_ptr[gb + 1]);
            let rows = &row_idx[lo..hi];
            for a in 0..24 {
                let Some(ga) = dofs.free[3 * conn[a / 3] + a % 3] else {
                    continue;
                };
                if ga <= gb {
                    // Invariant: (ga, gb) is in the pattern (the two nodes share element e).
                    if let Ok(p) = rows.binary_search(&ga) {
                        values[lo + p] += k[(a, b)];
                    }
                }
            }
        }
    }
    let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
    Ok(SparseColMat::new(symbolic, values))
}
