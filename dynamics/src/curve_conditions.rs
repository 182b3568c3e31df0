//! The defining conditions of the codimension-1 curves that [`crate::curve_continuation`]
//! continues in two parameters: one scalar ψ that vanishes on the curve, beside the orbit's
//! equations Pⁿ(u; x, y) − u = 0.
//!
//! ```text
//! fold             ψ = g(A₊),  A₊ = D(Φ − I)D⁻¹   (a multiplier at +1)
//! period doubling  ψ = g(A₋),  A₋ = D(Φ + I)D⁻¹   (a multiplier at −1)
//! Neimark–Sacker   ψ = |μ_c|² − 1,  μ_c the complex multiplier nearest the unit circle
//! grazing          ψ = (λ_ext − s·b) / b,   λ_ext = λ_min or λ_max of the orbit, s = ±1
//!
//! g(A): the minimally augmented test function,  ⎡ A   β ⎤ ⎡ v ⎤   ⎡ 0 ⎤
//!                                               ⎣ γᵀ  0 ⎦ ⎣ g ⎦ = ⎣ 1 ⎦
//! ```
//!
//! β and γ are the left and right singular vectors of A's smallest singular value at the
//! last accepted point of the curve (renewed at every point, fixed within one corrector).
//! The bordered matrix is nonsingular when A has a simple zero singular value and β, γ are
//! not orthogonal to its null vectors, and then g = 0 exactly where A is singular: unlike
//! det(Φ ± I) = ∏(μᵢ ± 1), g is O(1)-scaled whatever the other nine multipliers are, and its
//! gradient does not vanish at a simple fold or period doubling. D is the weighting of
//! [`RelativeCoordinates::weight`](crate::RelativeCoordinates::weight) (velocities / ω_m),
//! which makes A's entries comparable. λ_min and λ_max are parabola-refined extremes of a
//! uniform sampling of the orbit ([`crate::continuation::refined_extrema`]).
//!
//! Reference: W. Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*,
//! SIAM 2000, §3.4 (minimally augmented systems); Yu. A. Kuznetsov, *Elements of Applied
//! Bifurcation Theory*, 3rd ed., Springer 2004, §10.2.

use nalgebra::{SMatrix, SVector};
use serde::Serialize;

use crate::continuation_events::BifurcationKind;
use crate::relative_coordinates::{RelMatrix, NREL};

/// Which extreme of λ touches the backlash surface at a grazing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GrazingExtreme {
    /// λ_min = +b: the onset of contact loss.
    MinAtPlusB,
    /// λ_max = +b: the orbit leaves the drive-side contact entirely.
    MaxAtPlusB,
    /// λ_min = −b: the onset of back-side impact.
    MinAtMinusB,
    /// λ_max = −b.
    MaxAtMinusB,
}

/// The Neimark–Sacker ψ of the module doc from the multipliers; `None` without a complex pair
/// (|Im μ| > 10⁻⁶|μ|).
pub(crate) fn neimark_sacker_psi(mu: &[crate::floquet::Multiplier]) -> Option<f64> {
    mu.iter()
        .filter(|m| m.im.abs() > 1e-6 * m.abs())
        .map(|m| m.abs())
        .min_by(|a, b| (a - 1.0).abs().total_cmp(&(b - 1.0).abs()))
        .map(|r| r * r - 1.0)
}

/// The defining condition of a codimension-1 curve (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CurveCondition {
    /// A multiplier at +1: ψ = g(D(Φ − I)D⁻¹).
    Fold,
    /// A multiplier at −1: ψ = g(D(Φ + I)D⁻¹).
    PeriodDoubling,
    /// A complex pair on the unit circle: ψ = |μ_c|² − 1.
    NeimarkSacker,
    /// An extreme of λ at ±b: ψ = (λ_ext ∓ b)/b.
    Grazing(GrazingExtreme),
}

impl CurveCondition {
    /// The condition of a point located by a one-parameter continuation, from its type and
    /// the test that vanished ([`crate::BifurcationPoint::detail`]); `None` for a detail
    /// this module does not know.
    pub fn of_located(kind: BifurcationKind, detail: &str) -> Option<Self> {
        match (kind, detail) {
            (BifurcationKind::NeimarkSacker, _) => Some(CurveCondition::NeimarkSacker),
            (BifurcationKind::Fold, _) => Some(CurveCondition::Fold),
            (BifurcationKind::PeriodDoubling, _) => Some(CurveCondition::PeriodDoubling),
            (BifurcationKind::Grazing, "lambda_min = +b") => {
                Some(CurveCondition::Grazing(GrazingExtreme::MinAtPlusB))
            }
            (BifurcationKind::Grazing, "lambda_max = +b") => {
                Some(CurveCondition::Grazing(GrazingExtreme::MaxAtPlusB))
            }
            (BifurcationKind::Grazing, "lambda_min = -b") => {
                Some(CurveCondition::Grazing(GrazingExtreme::MinAtMinusB))
            }
            (BifurcationKind::Grazing, "lambda_max = -b") => {
                Some(CurveCondition::Grazing(GrazingExtreme::MaxAtMinusB))
            }
            _ => None,
        }
    }

    /// The bifurcation type of the curve.
    pub fn kind(self) -> BifurcationKind {
        match self {
            CurveCondition::Fold => BifurcationKind::Fold,
            CurveCondition::PeriodDoubling => BifurcationKind::PeriodDoubling,
            CurveCondition::NeimarkSacker => BifurcationKind::NeimarkSacker,
            CurveCondition::Grazing(_) => BifurcationKind::Grazing,
        }
    }

    /// The defining condition as written to files.
    pub fn detail(self) -> &'static str {
        match self {
            CurveCondition::Fold => "mu = +1 (bordered g)",
            CurveCondition::PeriodDoubling => "mu = -1 (bordered g)",
            CurveCondition::NeimarkSacker => "|mu|^2 = 1 (complex pair)",
            CurveCondition::Grazing(GrazingExtreme::MinAtPlusB) => "lambda_min = +b",
            CurveCondition::Grazing(GrazingExtreme::MaxAtPlusB) => "lambda_max = +b",
            CurveCondition::Grazing(GrazingExtreme::MinAtMinusB) => "lambda_min = -b",
            CurveCondition::Grazing(GrazingExtreme::MaxAtMinusB) => "lambda_max = -b",
        }
    }

    /// Whether ψ needs the monodromy matrix (fold, period doubling, Neimark–Sacker) rather
    /// than the sampled orbit (grazing).
    pub(crate) fn needs_monodromy(self) -> bool {
        !matches!(self, CurveCondition::Grazing(_))
    }

    /// Whether ψ is the bordered g (fold, period doubling).
    pub(crate) fn is_bordered(self) -> bool {
        matches!(self, CurveCondition::Fold | CurveCondition::PeriodDoubling)
    }

    /// The shift σ of A = D(Φ − σI)D⁻¹: +1 for a fold, −1 for a period doubling.
    fn shift(self) -> f64 {
        match self {
            CurveCondition::Fold => 1.0,
            _ => -1.0,
        }
    }

    /// A = D(Φ − σI)D⁻¹ from the weighted Φ (D Φ D⁻¹).
    pub(crate) fn shifted(self, phi_weighted: &RelMatrix) -> RelMatrix {
        phi_weighted - RelMatrix::identity() * self.shift()
    }

    /// ψ of a grazing from the orbit's refined λ extremes and the half backlash, m.
    pub(crate) fn grazing_test(self, lambda_min_m: f64, lambda_max_m: f64, b_m: f64) -> f64 {
        let scale = if b_m > 0.0 { b_m } else { 1e-6 };
        let v = match self {
            CurveCondition::Grazing(GrazingExtreme::MinAtPlusB) => lambda_min_m - b_m,
            CurveCondition::Grazing(GrazingExtreme::MaxAtPlusB) => lambda_max_m - b_m,
            CurveCondition::Grazing(GrazingExtreme::MinAtMinusB) => lambda_min_m + b_m,
            CurveCondition::Grazing(GrazingExtreme::MaxAtMinusB) => lambda_max_m + b_m,
            _ => f64::NAN,
        };
        v / scale
    }
}

/// The bordering of the minimally augmented test function g(A) of the module doc (Govaerts
/// §3.4): β (left) and γ (right) are the singular vectors of the smallest singular value of a
/// reference matrix A₀ ([`Border::of`]), and for any A near A₀ [`Border::g`] solves
///
/// ```text
/// ⎡ A   β ⎤ ⎡ v ⎤   ⎡ 0 ⎤
/// ⎣ γᵀ  0 ⎦ ⎣ g ⎦ = ⎣ 1 ⎦
/// ```
///
/// for g, which vanishes exactly where A is singular and changes sign through a simple zero
/// singular value. A is the weighted Φ ± I (dimensionless), so g is dimensionless too.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Border {
    beta: SVector<f64, NREL>,
    gamma: SVector<f64, NREL>,
}

impl Border {
    /// β, γ: the left and right singular vectors of A's smallest singular value (A = U Σ Vᵀ,
    /// β = U's and γ = V's column of the least σ); `None` if the SVD fails.
    pub fn of(a: &RelMatrix) -> Option<Self> {
        let svd = nalgebra::SVD::try_new(*a, true, true, f64::EPSILON, 10_000)?;
        let k = svd.singular_values.imin();
        let beta = svd.u?.column(k).into_owned();
        let gamma = svd.v_t?.row(k).transpose();
        Some(Self { beta, gamma })
    }

    /// g(A) of the module doc, the last unknown of the bordered system above (solved by LU);
    /// `None` if the bordered matrix is singular.
    pub fn g(&self, a: &RelMatrix) -> Option<f64> {
        let mut m = SMatrix::<f64, { NREL + 1 }, { NREL + 1 }>::zeros();
        m.fixed_view_mut::<NREL, NREL>(0, 0).copy_from(a);
        m.fixed_view_mut::<NREL, 1>(0, NREL).copy_from(&self.beta);
        m.fixed_view_mut::<1, NREL>(NREL, 0)
            .copy_from(&self.gamma.transpose());
        let mut rhs = SVector::<f64, { NREL + 1 }>::zeros();
        rhs[NREL] = 1.0;
        m.lu().solve(&rhs).map(|s| s[NREL])
    }
}
