//! Floquet multipliers: the eigenvalues of a periodic orbit's monodromy matrix Φ (the
//! Jacobian of the n-period stroboscopic map at the orbit's Poincaré point).
//!
//! ```text
//! μ_i = eig(Φ),   the orbit is asymptotically stable if max |μ_i| < 1
//! ```
//!
//! Φ here is the 10×10 matrix on the relative coordinates, so the two trivial multipliers
//! μ = 1 of the rigid rotation (a Jordan block) are not among them. Eigenvalues come from the
//! real Schur form (nalgebra's Francis QR). A multiplier through +1 marks a fold (or a
//! symmetry-breaking pitchfork), through −1 a period doubling, a complex pair through
//! |μ| = 1 a Neimark–Sacker bifurcation (Kuznetsov, *Elements of Applied Bifurcation Theory*,
//! 3rd ed., Springer 2004, §7.3; Leine & Nijmeijer 2004, §7 for non-smooth systems).

use nalgebra::Complex;
use serde::{Deserialize, Serialize};

use crate::relative_coordinates::RelMatrix;

/// One Floquet multiplier.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Multiplier {
    /// |μ|.
    pub fn abs(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// The multipliers of `monodromy`, largest modulus first. Pass a balanced matrix (the
/// weighted Φ of [`RelativeCoordinates::weighted`](crate::RelativeCoordinates::weighted)):
/// the backward-stable Schur form gives eigenvalues to ~ε‖Φ‖·condition, and the SI matrix's
/// norm is set by its velocity rows (×ω_m). (ties: larger real part, then larger
/// imaginary part, so the order is reproducible). `None` if the Schur iteration fails to
/// converge or the matrix holds a non-finite entry.
pub fn multipliers(monodromy: &RelMatrix) -> Option<Vec<Multiplier>> {
    if monodromy.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let schur = nalgebra::Schur::try_new(*monodromy, f64::EPSILON, 10_000)?;
    let ev = schur.complex_eigenvalues();
    let mut mu: Vec<Multiplier> = ev
        .iter()
        .map(|c: &Complex<f64>| Multiplier { re: c.re, im: c.im })
        .collect();
    mu.sort_by(|a, b| {
        b.abs()
            .total_cmp(&a.abs())
            .then(b.re.total_cmp(&a.re))
            .then(b.im.total_cmp(&a.im))
    });
    Some(mu)
}

/// The largest modulus of a set of multipliers (0 for none).
pub fn max_abs(mu: &[Multiplier]) -> f64 {
    mu.iter().map(Multiplier::abs).fold(0.0, f64::max)
}
