//! Stress recovery: element stresses at the 2×2×2 Gauss points from the nodal displacements,
//! extrapolated to the element's nodes and averaged over the elements that share a node.
//!
//! ```text
//! σ_g   = S_g u_e                                  (Hex8::stress_operators, Gauss point g)
//! σ_a^e = Σ_g N_g(√3 ξ_a) σ_g                      (extrapolation to node a of element e)
//! σ_n   = (1 / |E_n|) Σ_{e ∈ E_n} σ_{a(e,n)}^e     (unweighted mean over the elements E_n at n)
//! ```
//!
//! The extrapolation treats the eight Gauss points as the corners of a trilinear "Gauss
//! element" of natural coordinates ±1/√3, so node a (at ±1) sits at ±√3 in its coordinates;
//! N_g is the trilinear shape function of Gauss point g. It is exact for a stress field that is
//! trilinear in ξ (the C3D8I element's bending stress is linear), and a constant stress is
//! reproduced at every node to round-off (Σ_g N_g = 1): the patch test of this module's tests.
//! Averaging at nodes is the usual smoothing of a C⁰-discontinuous stress (Zienkiewicz & Zhu's
//! superconvergent recovery would be more accurate at the same cost on these meshes' regular
//! patches; the nodal mean is what the convergence checks of [`crate::stress`] are made with).
//!
//! Source: O. C. Zienkiewicz, R. L. Taylor, J. Z. Zhu, The Finite Element Method: Its Basis and
//! Fundamentals, 7th ed., Butterworth-Heinemann 2013, §6.2 (stress extrapolation and nodal
//! averaging); E. Hinton, J. S. Campbell, Int. J. Numer. Methods Eng. 8 (1974) 461–480 (local
//! smoothing from Gauss points).

use crate::element::hex8::{StressOperator, CORNERS};
use crate::element::Formulation;
use crate::error::FemError;
use crate::material::Material;
use crate::mesh::HexMesh;
use crate::quadrature::gauss_cube;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// A stress in Voigt order (xx, yy, zz, xy, yz, zx), Pa.
pub type Voigt = SVector<f64, 6>;

/// The 8×8 extrapolation matrix E_ag = N_g(√3 ξ_a): node a's stress from the Gauss points'.
pub fn extrapolation_matrix() -> SMatrix<f64, 8, 8> {
    let gp = gauss_cube(2);
    let s3 = 3.0_f64.sqrt();
    let mut e = SMatrix::<f64, 8, 8>::zeros();
    for (a, c) in CORNERS.iter().enumerate() {
        for (g, (xi, _)) in gp.iter().enumerate() {
            // Gauss point g is the corner (sign ξ_g) of the Gauss element.
            let mut n = 0.125;
            for k in 0..3 {
                n *= 1.0 + s3 * c[k] * xi[k].signum();
            }
            e[(a, g)] = n;
        }
    }
    e
}

/// The nodal stress operators of one element: σ_a = R_a u_e for its eight nodes a
/// (R_a = Σ_g E_ag S_g).
///
/// # Errors
/// [`FemError::NonPositiveJacobian`] for a broken element.
pub fn nodal_operators(
    mesh: &HexMesh,
    element: usize,
    material: &Material,
    formulation: Formulation,
) -> Result<[StressOperator; 8], FemError> {
    let s = mesh
        .element(element)
        .stress_operators(&material.elasticity(), formulation)
        .map_err(|(gauss_point, det_j)| FemError::NonPositiveJacobian {
            element,
            gauss_point,
            det_j,
        })?;
    let e = extrapolation_matrix();
    let mut r = [StressOperator::zeros(); 8];
    for (a, ra) in r.iter_mut().enumerate() {
        for (g, sg) in s.iter().enumerate() {
            *ra += sg * e[(a, g)];
        }
    }
    Ok(r)
}

/// The element's nodal displacement vector u_e (24, node by node) from the global field.
pub fn element_displacement(
    mesh: &HexMesh,
    element: usize,
    displacement_m: &[Vector3<f64>],
) -> SVector<f64, 24> {
    let mut u = SVector::<f64, 24>::zeros();
    for (a, &n) in mesh.elements[element].iter().enumerate() {
        for c in 0..3 {
            u[3 * a + c] = displacement_m[n][c];
        }
    }
    u
}

/// The Gauss-point stresses σ_g of one element under a displacement field (Pa).
///
/// # Errors
/// [`FemError::NonPositiveJacobian`] for a broken element.
pub fn gauss_stresses(
    mesh: &HexMesh,
    element: usize,
    material: &Material,
    formulation: Formulation,
    displacement_m: &[Vector3<f64>],
) -> Result<[Voigt; 8], FemError> {
    let s = mesh
        .element(element)
        .stress_operators(&material.elasticity(), formulation)
        .map_err(|(gauss_point, det_j)| FemError::NonPositiveJacobian {
            element,
            gauss_point,
            det_j,
        })?;
    let u = element_displacement(mesh, element, displacement_m);
    Ok(s.map(|sg| sg * u))
}

/// The nodal-averaged stress of every node of the mesh under a displacement field (Pa); the
/// formula of the module doc over all elements (every node belongs to one at least).
///
/// # Errors
/// [`FemError::NonPositiveJacobian`] for a broken element; [`FemError::InvalidSetting`] for a
/// field whose length is not the mesh's node count.
pub fn nodal_stress(
    mesh: &HexMesh,
    material: &Material,
    formulation: Formulation,
    displacement_m: &[Vector3<f64>],
) -> Result<Vec<Voigt>, FemError> {
    if displacement_m.len() != mesh.n_nodes() {
        return Err(FemError::InvalidSetting {
            key: "displacement field length",
            value: displacement_m.len() as f64,
            valid: "the mesh's node count",
        });
    }
    let mut sum = vec![Voigt::zeros(); mesh.n_nodes()];
    let mut count = vec![0u32; mesh.n_nodes()];
    for e in 0..mesh.n_elements() {
        let r = nodal_operators(mesh, e, material, formulation)?;
        let u = element_displacement(mesh, e, displacement_m);
        for (a, &n) in mesh.elements[e].iter().enumerate() {
            sum[n] += r[a] * u;
            count[n] += 1;
        }
    }
    Ok(sum
        .into_iter()
        .zip(count)
        .map(|(s, c)| if c > 0 { s / f64::from(c) } else { s })
        .collect())
}

/// The nodal-averaged stress of every node under several displacement fields of the same mesh
/// (Pa), `[field][node]`: each element's operators computed once for all fields (in parallel over
/// blocks of elements), which is what makes a stress field per mesh position affordable.
///
/// # Errors
/// As [`nodal_stress`].
pub fn nodal_stress_many(
    mesh: &HexMesh,
    material: &Material,
    formulation: Formulation,
    fields: &[&[Vector3<f64>]],
) -> Result<Vec<Vec<Voigt>>, FemError> {
    use rayon::prelude::*;
    if let Some(bad) = fields.iter().find(|u| u.len() != mesh.n_nodes()) {
        return Err(FemError::InvalidSetting {
            key: "displacement field length",
            value: bad.len() as f64,
            valid: "the mesh's node count",
        });
    }
    let nf = fields.len();
    let mut sum = vec![vec![Voigt::zeros(); mesh.n_nodes()]; nf];
    let mut count = vec![0u32; mesh.n_nodes()];
    const BLOCK: usize = 2048;
    for start in (0..mesh.n_elements()).step_by(BLOCK) {
        let end = (start + BLOCK).min(mesh.n_elements());
        // Per element: its 8 nodes' stresses under every field.
        let part: Vec<Vec<[Voigt; 8]>> = (start..end)
            .into_par_iter()
            .map(|e| {
                let r = nodal_operators(mesh, e, material, formulation)?;
                Ok(fields
                    .iter()
                    .map(|u| {
                        let ue = element_displacement(mesh, e, u);
                        let mut out = [Voigt::zeros(); 8];
                        for (a, o) in out.iter_mut().enumerate() {
                            *o = r[a] * ue;
                        }
                        out
                    })
                    .collect())
            })
            .collect::<Result<_, FemError>>()?;
        for (e, per_field) in (start..end).zip(part) {
            for (a, &n) in mesh.elements[e].iter().enumerate() {
                count[n] += 1;
                for (k, s) in per_field.iter().enumerate() {
                    sum[k][n] += s[a];
                }
            }
        }
    }
    for field in &mut sum {
        for (s, &c) in field.iter_mut().zip(&count) {
            if c > 0 {
                *s /= f64::from(c);
            }
        }
    }
    Ok(sum)
}

/// The symmetric stress tensor of a Voigt vector.
pub fn tensor(s: &Voigt) -> Matrix3<f64> {
    Matrix3::new(s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2])
}

/// Principal stresses σ₁ ≥ σ₂ ≥ σ₃ (Pa) (eigenvalues of the symmetric tensor).
pub fn principal(s: &Voigt) -> [f64; 3] {
    let ev = tensor(s).symmetric_eigenvalues();
    let mut v = [ev[0], ev[1], ev[2]];
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

/// The von Mises equivalent stress (Pa):
/// √(½[(σxx−σyy)² + (σyy−σzz)² + (σzz−σxx)²] + 3(τxy² + τyz² + τzx²)).
pub fn von_mises(s: &Voigt) -> f64 {
    let d = (s[0] - s[1]).powi(2) + (s[1] - s[2]).powi(2) + (s[2] - s[0]).powi(2);
    (0.5 * d + 3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])).sqrt()
}
