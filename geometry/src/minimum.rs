//! The minimum of a function of one variable on an interval: Brent's method (golden section
//! with parabolic interpolation; R. P. Brent, *Algorithms for Minimization without
//! Derivatives*, Prentice-Hall 1973, ch. 5), alone on a bracket ([`brent_minimum`]) or after a
//! scan that brackets the smallest sample ([`scan_minimum`]). The one 1-D minimiser of the
//! workspace: the unloaded contact of modified flanks (here, [`crate::modified_contact`]), and in
//! `fem` the spur cycle's closest point of a flank, the face-gear cycle's smallest gap of a strip,
//! the analytic face gear's smallest gap of a slice and `validate`'s phase alignment. The
//! functions take the caller's error type, which must hold a [`MinimumError`].
//!
//! ```text
//! stop when |x − m| ≤ 2·tol − (b − a)/2,   m = (a + b)/2     (the minimum within ±2·tol)
//! ```
//!
//! A smooth minimum is not located more finely than about √ε·|x| from its values, so callers ask
//! for tol ≈ 1e-8 of their interval. An infinite value (the function undefined there) is a
//! valid sample that never wins; a parabola through one fails its tests and falls back to a
//! golden step.

/// A minimisation asked on a bracket or with settings that cannot be honoured.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MinimumError {
    /// The interval brackets nothing: lo ≥ hi, a bound that is not finite, or a start outside.
    #[error("minimum: the bracket [{lo}, {hi}] with start {start} is not an interval lo < hi of finite numbers holding the start")]
    InvalidBracket {
        /// The lower bound.
        lo: f64,
        /// The upper bound.
        hi: f64,
        /// The starting point.
        start: f64,
    },
    /// A setting out of range (the tolerance, the scan's sample count).
    #[error("minimum: {key} = {value:?} is not valid ({valid})")]
    InvalidSetting {
        /// The setting.
        key: &'static str,
        /// Its value.
        value: f64,
        /// What is valid.
        valid: &'static str,
    },
}

/// A minimum found: where, the value there, and how many evaluations it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Minimum {
    /// The abscissa x of the minimum.
    pub x: f64,
    /// f(x).
    pub value: f64,
    /// Evaluations of f, the scan's included.
    pub evaluations: usize,
}

/// Brent's iterations stop after this many steps whatever the tolerance (a golden step alone
/// shrinks the bracket by 0.618, so 100 steps reach 1e-21 of it).
const MAX_ITERATIONS: usize = 100;

/// The minimum of f on the bracket [lo, hi] by Brent's method, starting from `start` = (x₀,
/// f(x₀)) inside it, to the absolute tolerance `tol`. Returns a point with f(x) ≤ f(x₀).
///
/// # Errors
/// [`MinimumError::InvalidBracket`] when lo < hi are not finite numbers holding x₀,
/// [`MinimumError::InvalidSetting`] for a tolerance that is not finite and > 0, and f's errors.
pub fn brent_minimum<E: From<MinimumError>>(
    f: &mut dyn FnMut(f64) -> Result<f64, E>,
    lo: f64,
    hi: f64,
    start: (f64, f64),
    tol: f64,
) -> Result<Minimum, E> {
    let (x0, f0) = start;
    if !(lo.is_finite() && hi.is_finite() && lo < hi && (lo..=hi).contains(&x0)) {
        return Err(MinimumError::InvalidBracket { lo, hi, start: x0 }.into());
    }
    if !(tol.is_finite() && tol > 0.0) {
        return Err(MinimumError::InvalidSetting {
            key: "minimum tolerance",
            value: tol,
            valid: "finite and > 0",
        }
        .into());
    }
    let (mut a, mut b) = (lo, hi);
    let c_gold = 0.5 * (3.0 - 5f64.sqrt());
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let (mut fx, mut fw, mut fv) = (f0, f0, f0);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    let mut evaluations = 0;
    for _ in 0..MAX_ITERATIONS {
        let xm = 0.5 * (a + b);
        if (x - xm).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            // The parabola through (x, fx), (w, fw), (v, fv); NaN from an infinite sample
            // fails the tests below and falls back to a golden step.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_prev = e;
            e = d;
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < 2.0 * tol || b - u < 2.0 * tol {
                    d = tol.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = c_gold * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = f(u)?;
        evaluations += 1;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    Ok(Minimum {
        x,
        value: fx,
        evaluations,
    })
}

/// The minimum of f on [lo, hi]: `samples` + 1 evenly spaced samples bracket the smallest one
/// (the first of equal ones), then [`brent_minimum`] refines it on the two intervals about it
/// to `relative_tol`·(hi − lo). `Ok(None)` when every sample is infinite (f defined nowhere
/// it was sampled).
///
/// # Errors
/// [`MinimumError::InvalidBracket`] when lo < hi are not finite, [`MinimumError::InvalidSetting`]
/// for fewer than 2 samples or a tolerance that is not finite and > 0, and f's errors.
pub fn scan_minimum<E: From<MinimumError>>(
    f: &mut dyn FnMut(f64) -> Result<f64, E>,
    lo: f64,
    hi: f64,
    samples: usize,
    relative_tol: f64,
) -> Result<Option<Minimum>, E> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(MinimumError::InvalidBracket { lo, hi, start: lo }.into());
    }
    if samples < 2 {
        return Err(MinimumError::InvalidSetting {
            key: "minimum scan samples",
            value: samples as f64,
            valid: ">= 2",
        }
        .into());
    }
    let n = samples;
    let step = (hi - lo) / n as f64;
    let (mut ib, mut fb) = (0usize, f64::INFINITY);
    for i in 0..=n {
        let v = f(lo + step * i as f64)?;
        if v < fb {
            (ib, fb) = (i, v);
        }
    }
    if !fb.is_finite() {
        return Ok(None);
    }
    let x0 = lo + step * ib as f64;
    let (a, b) = (
        lo + step * (ib as f64 - 1.0).max(0.0),
        lo + step * (ib as f64 + 1.0).min(n as f64),
    );
    let m = brent_minimum(f, a, b, (x0, fb), relative_tol * (hi - lo))?;
    Ok(Some(Minimum {
        evaluations: m.evaluations + n + 1,
        ..m
    }))
}
