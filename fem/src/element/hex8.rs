//! The 8-node hexahedron, trilinear, with or without the Wilson–Taylor incompatible modes.
//!
//! Node order (VTK_HEXAHEDRON = Abaqus C3D8): nodes 0–3 on ζ = −1 counter-clockwise seen from
//! +ζ, nodes 4–7 above them on ζ = +1.
//!
//! ```text
//! N_a(ξ, η, ζ) = ⅛ (1 + ξ ξ_a)(1 + η η_a)(1 + ζ ζ_a)                      a = 0..7
//! u(ξ)         = Σ_a N_a u_a + Σ_k P_k(ξ) α_k,   P = (1 − ξ², 1 − η², 1 − ζ²)   (α_k ∈ ℝ³)
//! ∂P_k/∂x      = (det J₀ / det J(ξ)) · J₀⁻ᵀ ∂P_k/∂ξ                          (Taylor's correction)
//! K_e          = K_cc − K_ci K_ii⁻¹ K_ic                                   (static condensation)
//! ```
//!
//! The nine incompatible modes α (bubble displacements, element-internal) let the element bend
//! without the parasitic shear that locks the trilinear brick. Evaluating their gradients with
//! the Jacobian J₀ at the element centre, scaled by det J₀/det J, makes ∫ B_i dV = 0 on any
//! element shape, so a constant strain produces no incompatible-mode energy and the element
//! passes the patch test on distorted meshes (Taylor, Beresford & Wilson 1976). Integration:
//! 2×2×2 Gauss, full for the trilinear part.
//!
//! Sources: E. L. Wilson, R. L. Taylor, W. P. Doherty, J. Ghaboussi, "Incompatible displacement
//! models", in Numerical and Computer Methods in Structural Mechanics, Academic Press 1973,
//! 43–57; R. L. Taylor, P. J. Beresford, E. L. Wilson, "A non-conforming element for stress
//! analysis", Int. J. Numer. Methods Eng. 10 (1976) 1211–1219; J. C. Simo, M. S. Rifai, Int. J.
//! Numer. Methods Eng. 29 (1990) 1595–1638 (the same element as an enhanced-strain method).
//! Abaqus calls it C3D8I.

use crate::material::Elasticity;
use crate::quadrature::gauss_cube;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Natural coordinates of the 8 nodes.
pub const CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// The six faces as local node lists, ordered so that ∂x/∂s × ∂x/∂t points out of the element
/// for the bilinear face map x(s, t) = Σ_k ¼(1 ± s)(1 ± t) x_k (corners in the order
/// (−1,−1), (1,−1), (1,1), (−1,1)). Index f is Abaqus's face S(f+1):
/// S1 ζ = −1, S2 ζ = +1, S3 η = −1, S4 ξ = +1, S5 η = +1, S6 ξ = −1.
pub const FACES: [[usize; 4]; 6] = [
    [0, 3, 2, 1],
    [4, 5, 6, 7],
    [0, 1, 5, 4],
    [1, 2, 6, 5],
    [2, 3, 7, 6],
    [3, 0, 4, 7],
];

/// Element stiffness, 24×24, dofs ordered (u_x, u_y, u_z) node by node.
pub type Stiffness = SMatrix<f64, 24, 24>;

/// Which kinematics the brick uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Formulation {
    /// Trilinear plus the nine Wilson–Taylor incompatible modes (Abaqus C3D8I). The default.
    Incompatible,
    /// Plain trilinear (Abaqus C3D8): locks in bending; kept to show why it is not used.
    Standard,
}

/// An 8-node hexahedron given by its node coordinates (m).
#[derive(Debug, Clone, Copy)]
pub struct Hex8 {
    /// node coordinates (m), in the order of [`CORNERS`]
    pub coords: [Vector3<f64>; 8],
}

/// A Gauss point with a non-positive Jacobian: (Gauss point index, det J); index 8 is the centre.
pub type BadJacobian = (usize, f64);

/// Shape functions at ξ.
pub fn shape(xi: [f64; 3]) -> [f64; 8] {
    let mut n = [0.0; 8];
    for (a, c) in CORNERS.iter().enumerate() {
        n[a] = 0.125 * (1.0 + xi[0] * c[0]) * (1.0 + xi[1] * c[1]) * (1.0 + xi[2] * c[2]);
    }
    n
}

/// Shape-function derivatives ∂N_a/∂ξ_j at ξ.
pub fn shape_derivatives(xi: [f64; 3]) -> [[f64; 3]; 8] {
    let mut d = [[0.0; 3]; 8];
    for (a, c) in CORNERS.iter().enumerate() {
        let f = [1.0 + xi[0] * c[0], 1.0 + xi[1] * c[1], 1.0 + xi[2] * c[2]];
        d[a] = [
            0.125 * c[0] * f[1] * f[2],
            0.125 * f[0] * c[1] * f[2],
            0.125 * f[0] * f[1] * c[2],
        ];
    }
    d
}

impl Hex8 {
    /// The Jacobian J_ij = ∂x_i/∂ξ_j at ξ.
    pub fn jacobian(&self, xi: [f64; 3]) -> Matrix3<f64> {
        let d = shape_derivatives(xi);
        let mut j = Matrix3::zeros();
        for (a, da) in d.iter().enumerate() {
            for i in 0..3 {
                for k in 0..3 {
                    j[(i, k)] += self.coords[a][i] * da[k];
                }
            }
        }
        j
    }

    /// Position x(ξ) = Σ N_a x_a.
    pub fn position(&self, xi: [f64; 3]) -> Vector3<f64> {
        let n = shape(xi);
        let mut x = Vector3::zeros();
        for (a, na) in n.iter().enumerate() {
            x += self.coords[a] * *na;
        }
        x
    }

    /// Volume ∫ dV by 2×2×2 Gauss (exact for the trilinear map) (m³).
    pub fn volume(&self) -> f64 {
        gauss_cube(2)
            .iter()
            .map(|&(xi, w)| self.jacobian(xi).determinant() * w)
            .sum()
    }

    /// The smallest det J over the 8 Gauss points and the centre, with where it occurs.
    pub fn min_jacobian(&self) -> (usize, f64) {
        let mut worst = (8, self.jacobian([0.0; 3]).determinant());
        for (g, &(xi, _)) in gauss_cube(2).iter().enumerate() {
            let dj = self.jacobian(xi).determinant();
            if dj < worst.1 {
                worst = (g, dj);
            }
        }
        worst
    }

    /// The element stiffness K_e (24×24, symmetric) for the elasticity matrix `d`.
    ///
    /// # Errors
    /// The first Gauss point (or the centre, index 8) where det J ≤ 0 or is not finite.
    pub fn stiffness(
        &self,
        d: &Elasticity,
        formulation: Formulation,
    ) -> Result<Stiffness, BadJacobian> {
        let j0 = self.jacobian([0.0; 3]);
        let det0 = j0.determinant();
        if !(det0.is_finite() && det0 > 0.0) {
            return Err((8, det0));
        }
        let j0_inv_t = j0.try_inverse().ok_or((8, det0))?.transpose();
        let mut kcc = Stiffness::zeros();
        let mut kci = SMatrix::<f64, 24, 9>::zeros();
        let mut kii = SMatrix::<f64, 9, 9>::zeros();
        for (g, &(xi, w)) in gauss_cube(2).iter().enumerate() {
            let j = self.jacobian(xi);
            let det = j.determinant();
            if !(det.is_finite() && det > 0.0) {
                return Err((g, det));
            }
            let j_inv_t = j.try_inverse().ok_or((g, det))?.transpose();
            let dn = shape_derivatives(xi);
            let mut b = SMatrix::<f64, 6, 24>::zeros();
            for (a, dna) in dn.iter().enumerate() {
                let gx = j_inv_t * Vector3::new(dna[0], dna[1], dna[2]);
                fill_b_block(&mut b, 3 * a, &gx);
            }
            let db = d * b;
            let dv = det * w;
            kcc += b.transpose() * db * dv;
            if formulation == Formulation::Incompatible {
                let scale = det0 / det;
                let mut bi = SMatrix::<f64, 6, 9>::zeros();
                for k in 0..3 {
                    let mut dp = Vector3::zeros();
                    dp[k] = -2.0 * xi[k];
                    let gx = j0_inv_t * dp * scale;
                    fill_b_block(&mut bi, 3 * k, &gx);
                }
                kci += db.transpose() * bi * dv;
                kii += bi.transpose() * d * bi * dv;
            }
        }
        if formulation == Formulation::Incompatible {
            let chol = kii.cholesky().ok_or((8, det0))?;
            let x = chol.solve(&kci.transpose());
            kcc -= kci * x;
            // Symmetrize away the round-off of the condensation.
            kcc = (kcc + kcc.transpose()) * 0.5;
        }
        Ok(kcc)
    }
}

/// Stress at one Gauss point per unit element displacement: σ_g = S_g u_e (Pa per m), Voigt
/// order (xx, yy, zz, xy, yz, zx), the 24 element dofs ordered as in [`Stiffness`].
pub type StressOperator = SMatrix<f64, 6, 24>;

impl Hex8 {
    /// The Gauss-point stress operators S_g of the element (g in the order of
    /// [`gauss_cube`]`(2)`), with the incompatible modes recovered from the element's nodal
    /// displacements as in the static condensation of [`Hex8::stiffness`]:
    ///
    /// ```text
    /// α   = −K_ii⁻¹ K_ic u_e                       (the condensed bubble amplitudes)
    /// σ_g = D (B_g u_e + B_i,g α) = D (B_g − B_i,g K_ii⁻¹ K_ic) u_e
    /// ```
    ///
    /// Because Taylor's correction makes ∫ B_i dV = 0, a linear displacement field gives α = 0
    /// and σ_g = D ε exactly on any element shape (the stress patch test).
    ///
    /// # Errors
    /// As [`Hex8::stiffness`]: the first Gauss point (or the centre, index 8) with det J ≤ 0.
    pub fn stress_operators(
        &self,
        d: &Elasticity,
        formulation: Formulation,
    ) -> Result<[StressOperator; 8], BadJacobian> {
        let j0 = self.jacobian([0.0; 3]);
        let det0 = j0.determinant();
        if !(det0.is_finite() && det0 > 0.0) {
            return Err((8, det0));
        }
        let j0_inv_t = j0.try_inverse().ok_or((8, det0))?.transpose();
        let mut bs = [SMatrix::<f64, 6, 24>::zeros(); 8];
        let mut bis = [SMatrix::<f64, 6, 9>::zeros(); 8];
        let mut kci = SMatrix::<f64, 24, 9>::zeros();
        let mut kii = SMatrix::<f64, 9, 9>::zeros();
        for (g, &(xi, w)) in gauss_cube(2).iter().enumerate() {
            let j = self.jacobian(xi);
            let det = j.determinant();
            if !(det.is_finite() && det > 0.0) {
                return Err((g, det));
            }
            let j_inv_t = j.try_inverse().ok_or((g, det))?.transpose();
            for (a, dna) in shape_derivatives(xi).iter().enumerate() {
                let gx = j_inv_t * Vector3::new(dna[0], dna[1], dna[2]);
                fill_b_block(&mut bs[g], 3 * a, &gx);
            }
            if formulation == Formulation::Incompatible {
                let scale = det0 / det;
                for k in 0..3 {
                    let mut dp = Vector3::zeros();
                    dp[k] = -2.0 * xi[k];
                    let gx = j0_inv_t * dp * scale;
                    fill_b_block(&mut bis[g], 3 * k, &gx);
                }
                let dv = det * w;
                kci += (d * bs[g]).transpose() * bis[g] * dv;
                kii += bis[g].transpose() * d * bis[g] * dv;
            }
        }
        let mut out = [StressOperator::zeros(); 8];
        if formulation == Formulation::Incompatible {
            let chol = kii.cholesky().ok_or((8, det0))?;
            // α = −K_ii⁻¹ K_ic u_e, K_ic = K_ciᵀ.
            let alpha = -chol.solve(&kci.transpose());
            for g in 0..8 {
                out[g] = d * (bs[g] + bis[g] * alpha);
            }
        } else {
            for g in 0..8 {
                out[g] = d * bs[g];
            }
        }
        Ok(out)
    }
}

/// Writes the strain–displacement block of one vector unknown with gradient g into columns
/// c..c+3 of B (Voigt xx, yy, zz, xy, yz, zx; engineering shear).
fn fill_b_block<const C: usize>(b: &mut SMatrix<f64, 6, C>, c: usize, g: &Vector3<f64>) {
    b[(0, c)] = g[0];
    b[(1, c + 1)] = g[1];
    b[(2, c + 2)] = g[2];
    b[(3, c)] = g[1];
    b[(3, c + 1)] = g[0];
    b[(4, c + 1)] = g[2];
    b[(4, c + 2)] = g[1];
    b[(5, c)] = g[2];
    b[(5, c + 2)] = g[0];
}

/// Bilinear shape functions of a face at (s, t) ∈ [−1, 1]², corner order of [`FACES`].
pub fn face_shape(st: [f64; 2]) -> [f64; 4] {
    let (s, t) = (st[0], st[1]);
    [
        0.25 * (1.0 - s) * (1.0 - t),
        0.25 * (1.0 + s) * (1.0 - t),
        0.25 * (1.0 + s) * (1.0 + t),
        0.25 * (1.0 - s) * (1.0 + t),
    ]
}

/// The area vector ∂x/∂s × ∂x/∂t of a bilinear face at (s, t) (outward for [`FACES`] order);
/// its norm is the area per unit (s, t) area (m²).
pub fn face_area_vector(x: &[Vector3<f64>; 4], st: [f64; 2]) -> Vector3<f64> {
    let (s, t) = (st[0], st[1]);
    let ds = (x[1] - x[0]) * (0.25 * (1.0 - t)) + (x[2] - x[3]) * (0.25 * (1.0 + t));
    let dt = (x[3] - x[0]) * (0.25 * (1.0 - s)) + (x[2] - x[1]) * (0.25 * (1.0 + s));
    ds.cross(&dt)
}
