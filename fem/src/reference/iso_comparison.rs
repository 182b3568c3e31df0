//! A spur pair's computed mesh stiffness against ISO 6336-1:2019 Method B
//! ([`crate::reference::iso6336`]): the computed mean k_m against c_γα·b and the computed
//! single-pair stiffness against c′·b, each a relative error (computed − ISO)/ISO checked
//! against one tolerance.

use serde::{Deserialize, Serialize};

use crate::error::FemError;
use crate::reference::iso6336::{Iso6336Pair, Iso6336Stiffness};
use crate::reference::validate::MetricComparison;

/// A spur pair's computed stiffness against ISO 6336-1 Method B.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IsoComparison {
    /// The ISO values.
    pub iso: Iso6336Stiffness,
    /// Computed mean k_m vs c_γα·b, and computed single-pair stiffness vs c′·b.
    pub metrics: Vec<MetricComparison>,
    /// Tolerance, %.
    pub tolerance_pct: f64,
    /// Both within the tolerance.
    pub pass: bool,
}

/// Compares a computed mean mesh stiffness with c_γα·b and a computed single-pair stiffness
/// with c′·b (ISO 6336-1:2019 Method B, [`crate::reference::iso6336`]).
///
/// # Errors
/// [`FemError::InvalidInput`] or [`FemError::Degenerate`] if ISO cannot be evaluated, and
/// [`FemError::InvalidInput`] for a negative tolerance or non-positive computed values.
pub fn compare_with_iso(
    pair: &Iso6336Pair,
    computed_mean_n_per_m: f64,
    computed_single_pair_n_per_m: f64,
    tolerance_pct: f64,
) -> Result<IsoComparison, FemError> {
    if !(tolerance_pct.is_finite() && tolerance_pct >= 0.0) {
        return Err(FemError::InvalidInput {
            key: "tolerance_pct",
            value: tolerance_pct,
            valid: ">= 0",
        });
    }
    for v in [computed_mean_n_per_m, computed_single_pair_n_per_m] {
        if !(v.is_finite() && v > 0.0) {
            return Err(FemError::InvalidInput {
                key: "computed stiffness",
                value: v,
                valid: "finite, > 0",
            });
        }
    }
    let iso = pair.stiffness()?;
    let tol = tolerance_pct / 100.0;
    let item = |name: &str, computed: f64, reference: f64| {
        MetricComparison::of(name, computed, reference, tol)
    };
    let metrics = vec![
        item(
            "mean_vs_c_gamma_alpha_b_n_per_m",
            computed_mean_n_per_m,
            iso.mesh_stiffness_n_per_m,
        ),
        item(
            "single_pair_vs_c_prime_b_n_per_m",
            computed_single_pair_n_per_m,
            iso.single_stiffness_n_per_m,
        ),
    ];
    let pass = metrics.iter().all(|m| m.pass);
    Ok(IsoComparison {
        iso,
        metrics,
        tolerance_pct,
        pass,
    })
}
