//! The factorized body: K_ff of one gear body factorized once by faer's sparse Cholesky, and the
//! solves the contact analysis needs from it (compliance matrices at surface points, displacement
//! fields under a load set).
//!
//! ```text
//! K_ff = Pᵀ L Lᵀ P          (AMD ordering P, supernodal or simplicial L; faer)
//! u_f  = K_ff⁻¹ f_f         (forward and back substitution, many right-hand sides at once)
//! C_ji = Σ_b w_jb d_jᵀ u_b(i),   u(i) = K⁻¹ (Σ_a w_ia d_i ⊗ e_a)
//! ```
//! A load point i is a unit force along d_i spread over nodes a with weights w_ia (Σ w = 1): the
//! consistent load of a point force on a facet (bilinear shape functions at the point), or of a
//! uniform traction over a facet (∫N_a dA / A). Its displacement is the same weighted mean, so C
//! is symmetric (Maxwell–Betti) and positive definite when the points are independent.

use crate::assembly::assemble_upper;
use crate::boundary::{Constraints, DofMap};
use crate::element::hex8::{face_area_vector, face_shape};
use crate::element::Formulation;
use crate::error::FemError;
use crate::material::Material;
use crate::mesh::{Facet, HexMesh};
use crate::quadrature::gauss_square;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
};
/// faer's parallelism switch, re-exported for callers (`Par::Seq`, `Par::rayon(n)`).
pub use faer::Par;
use faer::{Conj, Mat, MatMut, Side};
use nalgebra::{DMatrix, Vector3};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

/// Right-hand sides per block in [`FactorizedBody::compliance`]: wide enough for dense-kernel
/// efficiency in the supernodal solve, narrow enough to keep n_free × 64 doubles per thread.
const RHS_BLOCK: usize = 64;

/// A unit force along `direction` spread over nodes with weights (the load's node weights sum to
/// 1); the same weights read the displacement at the point.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadPoint {
    /// (node, weight) pairs, Σ weight = 1
    pub weights: Vec<(usize, f64)>,
    /// unit direction of the force and of the displacement read
    pub direction: Vector3<f64>,
}

impl LoadPoint {
    /// A force at a node.
    pub fn at_node(node: usize, direction: Vector3<f64>) -> Self {
        Self {
            weights: vec![(node, 1.0)],
            direction: direction.normalize(),
        }
    }

    /// A point force at (s, t) ∈ [−1, 1]² of a facet (bilinear weights N_k(s, t) of its four
    /// corners in [`crate::element::FACES`] order).
    pub fn on_facet(mesh: &HexMesh, facet: Facet, st: [f64; 2], direction: Vector3<f64>) -> Self {
        let nodes = mesh.facet_nodes(facet);
        let w = face_shape(st);
        Self {
            weights: nodes.iter().copied().zip(w).collect(),
            direction: direction.normalize(),
        }
    }

    /// A unit force spread uniformly over a facet (consistent nodal loads of a uniform traction:
    /// w_k = ∫ N_k dA / A, 2×2 Gauss, exact for the bilinear face).
    pub fn facet_uniform(mesh: &HexMesh, facet: Facet, direction: Vector3<f64>) -> Self {
        let nodes = mesh.facet_nodes(facet);
        let x = mesh.facet_coords(facet);
        let mut w = [0.0; 4];
        let mut area = 0.0;
        for (st, wg) in gauss_square(2) {
            let da = face_area_vector(&x, st).norm() * wg;
            let n = face_shape(st);
            for k in 0..4 {
                w[k] += n[k] * da;
            }
            area += da;
        }
        Self {
            weights: nodes.iter().copied().zip(w.map(|v| v / area)).collect(),
            direction: direction.normalize(),
        }
    }
}

impl LoadPoint {
    /// A unit force spread uniformly over several facets (area-weighted consistent nodal loads
    /// of a uniform traction on their union): a load patch larger than one facet.
    pub fn facets_uniform(mesh: &HexMesh, facets: &[Facet], direction: Vector3<f64>) -> Self {
        let mut acc: std::collections::BTreeMap<usize, f64> = std::collections::BTreeMap::new();
        let mut total = 0.0;
        for &f in facets {
            let (_, area) = mesh.facet_normal_area(f);
            for (n, w) in Self::facet_uniform(mesh, f, direction).weights {
                *acc.entry(n).or_insert(0.0) += w * area;
            }
            total += area;
        }
        Self {
            weights: acc.into_iter().map(|(n, w)| (n, w / total)).collect(),
            direction: direction.normalize(),
        }
    }
}

/// The nodal forces (node, component 0..3, force (N)) of forces on load points: what an `.inp`
/// `*CLOAD` writes. Zero components are left out.
pub fn nodal_forces(loads: &[(LoadPoint, f64)]) -> Vec<(usize, usize, f64)> {
    let mut out = Vec::new();
    for (p, f) in loads {
        for &(node, w) in &p.weights {
            for c in 0..3 {
                let v = f * w * p.direction[c];
                if v != 0.0 {
                    out.push((node, c, v));
                }
            }
        }
    }
    out
}

/// Sizes and timings of one factorization.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FactorStats {
    /// nodes in the mesh
    pub n_nodes: usize,
    /// elements in the mesh
    pub n_elements: usize,
    /// free dofs (order of K_ff)
    pub n_free_dofs: usize,
    /// stored entries of the upper triangle of K_ff
    pub nnz_k_upper: usize,
    /// stored entries of the Cholesky factor L (faer's value count)
    pub nnz_l: usize,
    /// element matrices and sparse assembly wall time (s)
    pub assembly_s: f64,
    /// symbolic analysis (AMD ordering, elimination tree) wall time (s)
    pub symbolic_s: f64,
    /// numeric factorization wall time (s)
    pub numeric_s: f64,
}

/// One elastic body, its constraints and the Cholesky factor of its free-dof stiffness.
#[derive(Debug, Clone)]
pub struct FactorizedBody {
    /// the mesh
    pub mesh: HexMesh,
    /// the material
    pub material: Material,
    /// the element kinematics used
    pub formulation: Formulation,
    /// the free-dof numbering
    pub dofs: DofMap,
    /// sizes and timings
    pub stats: FactorStats,
    symbolic: Arc<SymbolicCholesky<usize>>,
    l_values: Arc<Vec<f64>>,
}

impl FactorizedBody {
    /// Assembles K_ff of `mesh` with the held dofs of `constraints` removed and factorizes it.
    /// `par` is faer's parallelism for the numeric factorization (use `Par::Seq` inside a rayon
    /// loop over bodies, `Par::rayon(0)` alone).
    ///
    /// # Errors
    /// [`FemError::NonPositiveJacobian`] for a broken element; [`FemError::NotPositiveDefinite`]
    /// if the body is not held against rigid motion; [`FemError::Sparse`] on allocation failure.
    pub fn new(
        mesh: HexMesh,
        material: Material,
        formulation: Formulation,
        constraints: &Constraints,
        par: Par,
    ) -> Result<Self, FemError> {
        let t0 = Instant::now();
        let dofs = constraints.dof_map();
        let k = assemble_upper(&mesh, &material, formulation, &dofs)?;
        let nnz_k_upper = k.compute_nnz();
        let t1 = Instant::now();
        let symbolic = factorize_symbolic_cholesky(
            k.symbolic(),
            Side::Upper,
            Default::default(),
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| FemError::Sparse(format!("{e:?}")))?;
        let t2 = Instant::now();
        let mut l_values = vec![0.0; symbolic.len_val()];
        let scratch = symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default());
        let mut mem =
            MemBuffer::try_new(scratch).map_err(|e| FemError::Sparse(format!("{e:?}")))?;
        symbolic
            .factorize_numeric_llt::<f64>(
                &mut l_values,
                k.as_ref(),
                Side::Upper,
                Default::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|_| FemError::NotPositiveDefinite {
                free_dofs: dofs.n_free,
            })?;
        let t3 = Instant::now();
        let stats = FactorStats {
            n_nodes: mesh.n_nodes(),
            n_elements: mesh.n_elements(),
            n_free_dofs: dofs.n_free,
            nnz_k_upper,
            nnz_l: l_values.len(),
            assembly_s: (t1 - t0).as_secs_f64(),
            symbolic_s: (t2 - t1).as_secs_f64(),
            numeric_s: (t3 - t2).as_secs_f64(),
        };
        Ok(Self {
            mesh,
            material,
            formulation,
            dofs,
            stats,
            symbolic: Arc::new(symbolic),
            l_values: Arc::new(l_values),
        })
    }

    /// Solves K_ff X = B in place for the columns of `rhs` (n_free rows).
    ///
    /// # Panics
    /// If `rhs.nrows() != n_free` (a programming error).
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>, par: Par) {
        let llt = LltRef::new(&self.symbolic, &self.l_values);
        let mut mem = MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), par),
        );
        llt.solve_in_place_with_conj(Conj::No, rhs, par, MemStack::new(&mut mem));
    }

    fn scatter(&self, p: &LoadPoint, scale: f64, mut col: faer::ColMut<'_, f64>) -> bool {
        let mut any = false;
        for &(node, w) in &p.weights {
            for c in 0..3 {
                if let Some(Some(r)) = self.dofs.free.get(3 * node + c) {
                    col[*r] += scale * w * p.direction[c];
                    any = true;
                }
            }
        }
        any
    }

    fn gather(&self, p: &LoadPoint, col: faer::ColRef<'_, f64>) -> f64 {
        let mut s = 0.0;
        for &(node, w) in &p.weights {
            for c in 0..3 {
                if let Some(Some(r)) = self.dofs.free.get(3 * node + c) {
                    s += w * p.direction[c] * col[*r];
                }
            }
        }
        s
    }

    fn check_points(&self, points: &[LoadPoint]) -> Result<(), FemError> {
        let n = self.mesh.n_nodes();
        for (i, p) in points.iter().enumerate() {
            for &(node, w) in &p.weights {
                if node >= n {
                    return Err(FemError::NodeOutOfRange { node, nodes: n });
                }
                if !w.is_finite() {
                    return Err(FemError::NonFinite {
                        what: "load-point weight",
                        value: w,
                    });
                }
            }
            let d = p.direction.norm();
            if !(d.is_finite() && d > 0.0) {
                return Err(FemError::NonFinite {
                    what: "load-point direction norm",
                    value: d,
                });
            }
            let any_free = p.weights.iter().any(|&(node, w)| {
                w != 0.0 && (0..3).any(|c| self.dofs.free[3 * node + c].is_some())
            });
            if !any_free {
                return Err(FemError::LoadOnHeldNodes { point: i });
            }
        }
        Ok(())
    }

    /// The compliance (influence-coefficient) matrix at the load points (m/N):
    /// C[(j, i)] = displacement along d_j at point j under a unit force along d_i at point i.
    /// Solved in blocks of 64 right-hand sides, the blocks in parallel on rayon's pool (faer
    /// sequential inside each); symmetrized, C ← (C + Cᵀ)/2, which removes round-off only.
    ///
    /// # Errors
    /// [`FemError::NodeOutOfRange`], [`FemError::LoadOnHeldNodes`] (a point with no free dof has
    /// no compliance), [`FemError::NonFinite`].
    pub fn compliance(&self, points: &[LoadPoint]) -> Result<DMatrix<f64>, FemError> {
        self.compliance_with_progress(points, &|_, _| {})
    }

    /// [`FactorizedBody::compliance`] calling `solved(w, m)` after each block of w of the m load
    /// points (from rayon's threads).
    ///
    /// # Errors
    /// As [`FactorizedBody::compliance`].
    pub fn compliance_with_progress(
        &self,
        points: &[LoadPoint],
        solved: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<DMatrix<f64>, FemError> {
        self.check_points(points)?;
        let m = points.len();
        let n = self.dofs.n_free;
        let starts: Vec<usize> = (0..m).step_by(RHS_BLOCK).collect();
        let blocks: Vec<(usize, Mat<f64>)> = starts
            .par_iter()
            .map(|&s| {
                let w = RHS_BLOCK.min(m - s);
                let mut rhs = Mat::<f64>::zeros(n, w);
                for k in 0..w {
                    self.scatter(&points[s + k], 1.0, rhs.col_mut(k));
                }
                self.solve_in_place(rhs.as_mut(), Par::Seq);
                let mut out = Mat::<f64>::zeros(m, w);
                for k in 0..w {
                    for (j, p) in points.iter().enumerate() {
                        out[(j, k)] = self.gather(p, rhs.col(k));
                    }
                }
                solved(w, m);
                (s, out)
            })
            .collect();
        let mut c = DMatrix::<f64>::zeros(m, m);
        for (s, out) in blocks {
            for k in 0..out.ncols() {
                for j in 0..m {
                    c[(j, s + k)] = out[(j, k)];
                }
            }
        }
        let c = (&c + c.transpose()) * 0.5;
        if let Some(bad) = c.iter().find(|v| !v.is_finite()) {
            return Err(FemError::NonFinite {
                what: "compliance",
                value: *bad,
            });
        }
        Ok(c)
    }

    /// The nodal displacement field (m) under forces `force_n` (N) at the load points (held
    /// nodes read zero).
    ///
    /// # Errors
    /// As [`FactorizedBody::compliance`].
    pub fn displacement(&self, loads: &[(LoadPoint, f64)]) -> Result<Vec<Vector3<f64>>, FemError> {
        let points: Vec<LoadPoint> = loads.iter().map(|(p, _)| p.clone()).collect();
        self.check_points(&points)?;
        let mut rhs = Mat::<f64>::zeros(self.dofs.n_free, 1);
        for (p, f) in loads {
            if !f.is_finite() {
                return Err(FemError::NonFinite {
                    what: "load force",
                    value: *f,
                });
            }
            self.scatter(p, *f, rhs.col_mut(0));
        }
        self.solve_in_place(rhs.as_mut(), Par::Seq);
        Ok(self.expand(rhs.col(0)))
    }

    /// The nodal displacement fields (m) of several load sets at once: one multi-right-hand-side
    /// solve (columns = load sets), much cheaper per field than [`FactorizedBody::displacement`]
    /// called once per set.
    ///
    /// # Errors
    /// As [`FactorizedBody::displacement`].
    pub fn displacements(
        &self,
        load_sets: &[Vec<(LoadPoint, f64)>],
        par: Par,
    ) -> Result<Vec<Vec<Vector3<f64>>>, FemError> {
        let mut rhs = Mat::<f64>::zeros(self.dofs.n_free, load_sets.len());
        for (k, loads) in load_sets.iter().enumerate() {
            let points: Vec<LoadPoint> = loads.iter().map(|(p, _)| p.clone()).collect();
            self.check_points(&points)?;
            for (p, f) in loads {
                if !f.is_finite() {
                    return Err(FemError::NonFinite {
                        what: "load force",
                        value: *f,
                    });
                }
                self.scatter(p, *f, rhs.col_mut(k));
            }
        }
        self.solve_in_place(rhs.as_mut(), par);
        Ok((0..load_sets.len())
            .map(|k| self.expand(rhs.col(k)))
            .collect())
    }

    /// Nodal displacements (m) from a free-dof vector (held dofs zero).
    pub fn expand(&self, u_free: faer::ColRef<'_, f64>) -> Vec<Vector3<f64>> {
        (0..self.mesh.n_nodes())
            .map(|node| {
                let mut u = Vector3::zeros();
                for c in 0..3 {
                    if let Some(r) = self.dofs.free[3 * node + c] {
                        u[c] = u_free[r];
                    }
                }
                u
            })
            .collect()
    }
}

/// Solves a static problem with prescribed (possibly non-zero) displacements: the patch test's
/// solver. Dofs in `prescribed` (dof = 3·node + component, value (m)) are eliminated and moved to
/// the right-hand side, f_f ← f_f − K_fp u_p; `loads` are nodal forces (dof, N).
///
/// # Errors
/// As [`FactorizedBody::new`].
pub fn solve_prescribed(
    mesh: &HexMesh,
    material: &Material,
    formulation: Formulation,
    prescribed: &[(usize, f64)],
    loads: &[(usize, f64)],
) -> Result<Vec<Vector3<f64>>, FemError> {
    let mut cons = Constraints::free(mesh.n_nodes());
    let mut up = vec![0.0; 3 * mesh.n_nodes()];
    for &(dof, v) in prescribed {
        cons.hold_dof(dof / 3, dof % 3)?;
        up[dof] = v;
    }
    let body = FactorizedBody::new(mesh.clone(), *material, formulation, &cons, Par::Seq)?;
    let ke = crate::assembly::element_stiffnesses(mesh, material, formulation)?;
    let mut rhs = Mat::<f64>::zeros(body.dofs.n_free, 1);
    for (e, k) in ke.iter().enumerate() {
        let conn = mesh.elements[e];
        for a in 0..24 {
            let Some(ra) = body.dofs.free[3 * conn[a / 3] + a % 3] else {
                continue;
            };
            for b in 0..24 {
                let gb = 3 * conn[b / 3] + b % 3;
                if body.dofs.free[gb].is_none() {
                    rhs[(ra, 0)] -= k[(a, b)] * up[gb];
                }
            }
        }
    }
    for &(dof, f) in loads {
        if let Some(Some(r)) = body.dofs.free.get(dof) {
            rhs[(*r, 0)] += f;
        }
    }
    body.solve_in_place(rhs.as_mut(), Par::Seq);
    let mut u = body.expand(rhs.col(0));
    for &(dof, v) in prescribed {
        u[dof / 3][dof % 3] = v;
    }
    Ok(u)
}
