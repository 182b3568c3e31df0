//! The involute function and its inverse.
//!
//! ```text
//! inv α = tan α − α                         (Litvin & Fuentes 2004, ch. 10)
//! ```

use crate::error::{GeometryError, Result};

/// The involute function inv α = tan α − α (α in radians, 0 ≤ α < π/2).
pub fn inv(alpha_rad: f64) -> f64 {
    alpha_rad.tan() - alpha_rad
}

/// The inverse of [`inv`]: the α in [0, π/2) with tan α − α = `value` (value ≥ 0).
///
/// Newton's method on f(α) = tan α − α − v, f′ = tan² α, from the start α₀ = (3v)^(1/3) (the
/// series inv α ≈ α³/3), bracketed to stay in (0, π/2).
///
/// # Errors
/// [`GeometryError::OutOfRange`] for a negative or non-finite value;
/// [`GeometryError::NotConverged`] if Newton fails (it does not, for finite inputs).
pub fn inv_inverse(value: f64) -> Result<f64> {
    if !value.is_finite() || value < 0.0 {
        return Err(GeometryError::OutOfRange {
            key: "involute function value".to_string(),
            value,
            valid: ">= 0".to_string(),
        });
    }
    if value == 0.0 {
        return Ok(0.0);
    }
    let half_pi = std::f64::consts::FRAC_PI_2;
    let mut a = (3.0 * value).cbrt().min(half_pi - 1e-3);
    let mut residual = f64::INFINITY;
    for _ in 0..100 {
        residual = inv(a) - value;
        let t = a.tan();
        let step = residual / (t * t);
        if step.abs() <= 1e-15 * a {
            return Ok(a - step);
        }
        let mut next = a - step;
        if next <= 0.0 {
            next = 0.5 * a;
        }
        if next >= half_pi {
            next = 0.5 * (a + half_pi);
        }
        a = next;
    }
    Err(GeometryError::NotConverged {
        what: "inverse involute function".to_string(),
        iterations: 100,
        residual,
    })
}
