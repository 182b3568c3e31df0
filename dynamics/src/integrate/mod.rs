//! Time integrators: classical RK4 with a fixed step ([`rk4`]) and the adaptive embedded
//! Runge–Kutta 5(4) of Dormand & Prince with dense output and switching-surface events
//! ([`dopri5`]).

pub mod dopri5;
pub mod rk4;
pub mod rk4_lanes;

use serde::{Deserialize, Serialize};

/// A smooth ODE system x' = f(t, x) of fixed dimension N.
pub trait OdeSystem<const N: usize> {
    /// Writes f(t, x) into `dx`.
    fn rhs(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]);
}

/// An ODE system that also provides its Jacobian–vector product J(t, x)·δ (for the
/// variational equation δ' = J δ).
pub trait TangentSystem<const N: usize>: OdeSystem<N> {
    /// Writes J(t, x)·d into `out`.
    fn jvp(&self, t: f64, x: &[f64; N], d: &[f64; N], out: &mut [f64; N]);
}

/// Which integrator a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// Classical 4th-order Runge–Kutta, fixed step h = T_m / steps_per_period (reproducible).
    Rk4,
    /// Dormand–Prince 5(4), adaptive, switching surfaces |λ| = b located as events (accurate).
    Dopri5,
}

impl Integrator {
    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::Dopri5 => "dopri5",
        }
    }
}

/// One classical RK4 step of size h from (t, x), in place (Hairer–Nørsett–Wanner I, II.1):
///
/// ```text
/// k1 = f(t, x), k2 = f(t + h/2, x + h/2 k1), k3 = f(t + h/2, x + h/2 k2), k4 = f(t + h, x + h k3)
/// x ← x + h/6 (k1 + 2 k2 + 2 k3 + k4)
/// ```
#[inline]
pub fn rk4_step<S: OdeSystem<N>, const N: usize>(sys: &S, t: f64, h: f64, x: &mut [f64; N]) {
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut y = [0.0; N];
    sys.rhs(t, x, &mut k1);
    for i in 0..N {
        y[i] = x[i] + 0.5 * h * k1[i];
    }
    sys.rhs(t + 0.5 * h, &y, &mut k2);
    for i in 0..N {
        y[i] = x[i] + 0.5 * h * k2[i];
    }
    sys.rhs(t + 0.5 * h, &y, &mut k3);
    for i in 0..N {
        y[i] = x[i] + h * k3[i];
    }
    sys.rhs(t + h, &y, &mut k4);
    for i in 0..N {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// One RK4 step of the system and its variational equation together: the tangent vector `d`
/// is advanced with J evaluated at the same stage states (the exact derivative of the RK4 map).
#[inline]
pub fn rk4_tangent_step<S: TangentSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    h: f64,
    x: &mut [f64; N],
    d: &mut [f64; N],
) {
    let mut k = [[0.0; N]; 4];
    let mut l = [[0.0; N]; 4];
    let mut y = *x;
    let mut e = *d;
    let cs = [0.0, 0.5, 0.5, 1.0];
    for s in 0..4 {
        if s > 0 {
            let a = if s == 3 { h } else { 0.5 * h };
            for i in 0..N {
                y[i] = x[i] + a * k[s - 1][i];
                e[i] = d[i] + a * l[s - 1][i];
            }
        }
        let ts = t + cs[s] * h;
        let (ks, ls) = (&mut k[s], &mut l[s]);
        sys.rhs(ts, &y, ks);
        sys.jvp(ts, &y, &e, ls);
    }
    for i in 0..N {
        x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        d[i] += h / 6.0 * (l[0][i] + 2.0 * l[1][i] + 2.0 * l[2][i] + l[3][i]);
    }
}
