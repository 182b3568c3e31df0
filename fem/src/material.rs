//! Isotropic linear elasticity.

use crate::error::FemError;
use nalgebra::SMatrix;

/// The 6×6 elasticity matrix in Voigt order (xx, yy, zz, xy, yz, zx) with engineering shear
/// strains γ = 2ε.
pub type Elasticity = SMatrix<f64, 6, 6>;

/// An isotropic linear-elastic material.
///
/// ```text
/// λ = E ν / ((1 + ν)(1 − 2ν)),   μ = G = E / (2(1 + ν))
/// σ = λ tr(ε) I + 2 μ ε
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Young's modulus E (Pa), > 0.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν (dimensionless), in (−1, 0.5).
    pub poisson_ratio: f64,
}

impl Material {
    /// A validated material.
    ///
    /// # Errors
    /// [`FemError::InvalidMaterial`] if E ≤ 0 or not finite, or ν ∉ (−1, 0.5).
    pub fn new(youngs_modulus_pa: f64, poisson_ratio: f64) -> Result<Self, FemError> {
        if !(youngs_modulus_pa.is_finite() && youngs_modulus_pa > 0.0) {
            return Err(FemError::InvalidMaterial {
                key: "youngs_modulus_pa",
                value: youngs_modulus_pa,
                valid: "(0, inf)",
            });
        }
        if !(poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return Err(FemError::InvalidMaterial {
                key: "poisson_ratio",
                value: poisson_ratio,
                valid: "(-1, 0.5)",
            });
        }
        Ok(Self {
            youngs_modulus_pa,
            poisson_ratio,
        })
    }

    /// Steel as in the spur validation case: E = 206 GPa, ν = 0.3.
    pub fn steel() -> Self {
        Self {
            youngs_modulus_pa: 206.0e9,
            poisson_ratio: 0.3,
        }
    }

    /// Shear modulus G = E / (2(1 + ν)) (Pa).
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Lamé's first parameter λ = E ν / ((1 + ν)(1 − 2ν)) (Pa).
    pub fn lame_lambda_pa(&self) -> f64 {
        let nu = self.poisson_ratio;
        self.youngs_modulus_pa * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// The elasticity matrix D (σ = D ε, Voigt order xx, yy, zz, xy, yz, zx, engineering shear).
    pub fn elasticity(&self) -> Elasticity {
        let lambda = self.lame_lambda_pa();
        let mu = self.shear_modulus_pa();
        let mut d = Elasticity::zeros();
        for i in 0..3 {
            for j in 0..3 {
                d[(i, j)] = lambda;
            }
            d[(i, i)] = lambda + 2.0 * mu;
            d[(i + 3, i + 3)] = mu;
        }
        d
    }
}
