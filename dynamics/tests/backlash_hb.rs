//! The one-harmonic harmonic balance of the single-DOF backlash oscillator of
//! [`crate::backlash_oscillator`] (its module doc derives the reduction and the describing
//! functions used here): the reduced equation's parameters from a model, the frequency-response
//! curve ω(A) and its folds, and the higher-harmonic content that sets the test's tolerance.

use std::f64::consts::{PI, TAU};

use dynamics::Model;
use geometry::minimum::{brent_minimum, MinimumError};

/// The reduced oscillator m u'' + c H(|u| > b) u' + k f(u) = F₀ + m e_a ω² sin ωt (module doc).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Oscillator {
    /// m = m_e/cos²γ, kg.
    pub(crate) mass_kg: f64,
    /// c = c_m/(1 + k_m c_s)², N·s/m (in contact only).
    pub(crate) damping_n_s_per_m: f64,
    /// k = k_m/(1 + k_m c_s), N/m.
    pub(crate) stiffness_n_per_m: f64,
    /// b, m.
    pub(crate) half_backlash_m: f64,
    /// F₀ = T_p/(R_p cos γ), N.
    pub(crate) static_force_n: f64,
    /// e_a, m.
    pub(crate) te_amplitude_m: f64,
    /// N_p.
    pub(crate) teeth: f64,
}

/// One point of the HB frequency-response curve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HbFold {
    /// Pinion speed, rpm.
    pub(crate) rpm: f64,
    /// A, m.
    pub(crate) amplitude_m: f64,
    /// u₀, m.
    pub(crate) offset_m: f64,
}

impl Oscillator {
    pub(crate) fn of_model(model: &Model) -> Self {
        let g = &model.mesh_direction;
        let c_s: f64 = [0, 1, 3, 4]
            .iter()
            .map(|&j| g[j] * g[j] / model.support_stiffness_n_per_m[j])
            .sum();
        let s = 1.0 / (1.0 + model.k_mean_n_per_m * c_s);
        Self {
            mass_kg: model.equivalent_mass_kg / model.params.mesh_angle_rad.cos().powi(2),
            damping_n_s_per_m: model.mesh_damping_n_s_per_m * s * s,
            stiffness_n_per_m: model.k_mean_n_per_m * s,
            half_backlash_m: model.half_backlash_m,
            static_force_n: model.static_mesh_force_n(),
            te_amplitude_m: model.static_te_amplitude_m,
            teeth: model.params.pinion_teeth as f64,
        }
    }

    pub(crate) fn omega_of_rpm(&self, rpm: f64) -> f64 {
        TAU * self.teeth * rpm / 60.0
    }

    pub(crate) fn rpm_of_omega(&self, w: f64) -> f64 {
        60.0 * w / (TAU * self.teeth)
    }

    /// λ_s = F₀/k, m.
    pub(crate) fn static_deflection_m(&self) -> f64 {
        self.static_force_n / self.stiffness_n_per_m
    }

    /// F₁/|k − mω² + iωc|: the amplitude without contact loss, m.
    pub(crate) fn linear_amplitude_m(&self, w: f64) -> f64 {
        let f1 = self.mass_kg * self.te_amplitude_m * w * w;
        f1 / (self.stiffness_n_per_m - self.mass_kg * w * w).hypot(self.damping_n_s_per_m * w)
    }

    /// (N₀, N₁, D) of the module doc at offset u₀ and amplitude A.
    pub(crate) fn describing(&self, u0: f64, a: f64) -> (f64, f64, f64) {
        let b = self.half_backlash_m;
        let al = ((b - u0) / a).clamp(-1.0, 1.0).acos();
        let be = ((-b - u0) / a).clamp(-1.0, 1.0).acos();
        let (sa, ca) = al.sin_cos();
        let (sb, cb) = be.sin_cos();
        let n0 = ((u0 - b) * al + a * sa + (u0 + b) * (PI - be) - a * sb) / PI;
        let n1 = (2.0 * (u0 - b) * sa + a * (al + sa * ca) - 2.0 * (u0 + b) * sb
            + a * (PI - be - sb * cb))
            / PI;
        let d = (al - sa * ca + PI - be + sb * cb) / PI;
        (n0, n1, d)
    }

    /// u₀ solving k N₀(u₀, A) = F₀ (N₀ rises from −A, all back contact, to A + λ_s, all drive).
    pub(crate) fn offset_m(&self, a: f64) -> f64 {
        let target = self.static_deflection_m();
        let (mut lo, mut hi) = (-self.half_backlash_m - a, self.half_backlash_m + a + target);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.describing(mid, a).0 < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// ω₋(A) ≤ ω₊(A), rad/s: the roots of (k N₁ − mω²A)² + (cωDA)² = (m e_a ω²)², a quadratic
    /// in ω²; `None` above the peak amplitude.
    pub(crate) fn frequencies(&self, a: f64) -> Option<(f64, f64)> {
        let (m, c, k) = (self.mass_kg, self.damping_n_s_per_m, self.stiffness_n_per_m);
        let (_, n1, d) = self.describing(self.offset_m(a), a);
        let qa = m * m * (a * a - self.te_amplitude_m.powi(2));
        let qb = (c * a * d).powi(2) - 2.0 * k * n1 * m * a;
        let qc = (k * n1).powi(2);
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 || qa <= 0.0 {
            return None;
        }
        let (r1, r2) = (
            (-qb - disc.sqrt()) / (2.0 * qa),
            (-qb + disc.sqrt()) / (2.0 * qa),
        );
        (r1 > 0.0).then(|| (r1.sqrt(), r2.sqrt()))
    }

    /// The smallest frequency of the curve at A.
    pub(crate) fn lowest(&self, a: f64) -> f64 {
        self.frequencies(a)
            .map_or(f64::INFINITY, |(w1, w2)| w1.min(w2))
    }

    /// The HB folds (lower, upper) in speed.
    pub(crate) fn folds(&self) -> (HbFold, HbFold) {
        let a_min = 0.5 * self.static_deflection_m();
        assert!(self.frequencies(a_min).is_some());
        // The peak amplitude: the largest A with real roots.
        let (mut lo, mut hi) = (a_min, 20.0 * self.static_deflection_m());
        assert!(self.frequencies(hi).is_none());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.frequencies(mid).is_some() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let a_max = lo;
        let n = 4000;
        let grid: Vec<f64> = (0..=n)
            .map(|i| a_min + (a_max - a_min) * i as f64 / n as f64)
            .collect();
        let lower_root = |a: f64| self.frequencies(a).map_or(f64::NEG_INFINITY, |w| w.0);
        // Upper fold: the maximum of ω₋ on the grid, refined by Brent's method.
        let i = (1..n)
            .max_by(|&i, &j| lower_root(grid[i]).total_cmp(&lower_root(grid[j])))
            .expect("grid");
        let a_up = minimize(|a| -lower_root(a), grid[i - 1], grid[i + 1], grid[i]);
        // Lower fold: the minimum of ω over both roots beyond the upper fold (it sits at the
        // peak, whose last grid cell reaches a_max).
        let j = (i..=n)
            .min_by(|&i, &j| self.lowest(grid[i]).total_cmp(&self.lowest(grid[j])))
            .expect("grid");
        let a_lo = minimize(
            |a| self.lowest(a),
            grid[j - 1],
            grid[(j + 1).min(n)],
            grid[j],
        );
        let fold = |a: f64, w: f64| HbFold {
            rpm: self.rpm_of_omega(w),
            amplitude_m: a,
            offset_m: self.offset_m(a),
        };
        (fold(a_lo, self.lowest(a_lo)), fold(a_up, lower_root(a_up)))
    }

    /// ε: the rms of the harmonics n ≥ 2 of f(u₀ + A cos θ) over its first harmonic (4096-point
    /// quadrature, harmonics up to 32).
    pub(crate) fn harmonic_content(&self, u0: f64, a: f64) -> f64 {
        let b = self.half_backlash_m;
        let m = 4096;
        let f: Vec<(f64, f64)> = (0..m)
            .map(|q| {
                let th = TAU * q as f64 / m as f64;
                let u = u0 + a * th.cos();
                let f = if u > b {
                    u - b
                } else if u < -b {
                    u + b
                } else {
                    0.0
                };
                (th, f)
            })
            .collect();
        let coef = |n: f64| {
            let (c, s) = f.iter().fold((0.0, 0.0), |(c, s), (th, v)| {
                (c + v * (n * th).cos(), s + v * (n * th).sin())
            });
            2.0 / m as f64 * c.hypot(s)
        };
        let higher: f64 = (2..=32).map(|n| coef(n as f64).powi(2)).sum();
        higher.sqrt() / coef(1.0)
    }
}

/// The minimizer of `f` on [a, b] (f unimodal there) by Brent's method (`geometry::minimum`,
/// the workspace's one 1-D minimiser), from the grid point `start`, to 1e-12 of the width.
fn minimize(f: impl Fn(f64) -> f64, a: f64, b: f64, start: f64) -> f64 {
    let mut g = |x: f64| Ok::<f64, MinimumError>(f(x));
    brent_minimum(&mut g, a, b, (start, f(start)), 1e-12 * (b - a))
        .expect("a finite bracket holding its start")
        .x
}
