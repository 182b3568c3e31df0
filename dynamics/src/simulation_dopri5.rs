//! The dopri5 path of [`crate::simulate`]: the gear model as a switched system (the contact
//! mode changes where |λ| crosses the backlash, located as events) with and without its tangent,
//! integrated period by period with stops at the table's kinks and, at low speeds, at the
//! tangent's renormalisations; the period ends are [`crate::simulation`]'s, shared with RK4.

use crate::error::Result;
use crate::integrate::dopri5::{Dopri5, Dopri5Settings, SwitchedSystem};
use crate::model::{ContactMode, Model, State, NDOF, NSTATE};
use crate::simulation::{
    initial_tangent, push_sample, Accumulator, IntegratorSettings, PeriodEnd, RunLabel, RunOutput,
    TimeSeries,
};
use crate::tangent_renormalization::renormalizations_per_period;

/// The gear model as a switched system for dopri5 (state only).
pub struct GearSwitched<'a>(pub &'a Model);

fn guard_of(model: &Model, lam: f64, mode: ContactMode) -> f64 {
    let b = model.half_backlash_m;
    if b == 0.0 {
        // No backlash: both contact branches give F = k_m λ + c_m λ'; nothing switches.
        return 1.0;
    }
    match mode {
        ContactMode::Drive => lam - b,
        ContactMode::Back => -b - lam,
        ContactMode::Free => b - lam.abs(),
    }
}

fn mode_after(lam: f64, old: ContactMode) -> ContactMode {
    match old {
        ContactMode::Drive | ContactMode::Back => ContactMode::Free,
        ContactMode::Free if lam > 0.0 => ContactMode::Drive,
        ContactMode::Free => ContactMode::Back,
    }
}

impl SwitchedSystem<NSTATE> for GearSwitched<'_> {
    type Mode = ContactMode;
    fn mode_at(&self, t: f64, x: &State) -> ContactMode {
        if self.0.half_backlash_m == 0.0 {
            return ContactMode::Drive;
        }
        let ex = self.0.excitation_at(t);
        self.0.mode_of(self.0.mesh_deflection(x, &ex).0)
    }
    #[inline]
    fn rhs(&self, t: f64, x: &State, mode: ContactMode, dx: &mut State) {
        let ex = self.0.excitation_at(t);
        self.0.rhs_in_mode(x, &ex, mode, dx);
    }
    fn guard(&self, t: f64, x: &State, mode: ContactMode) -> f64 {
        let ex = self.0.excitation_at(t);
        guard_of(self.0, self.0.mesh_deflection(x, &ex).0, mode)
    }
    fn switch(&self, t: f64, x: &mut State, old: ContactMode) -> ContactMode {
        let ex = self.0.excitation_at(t);
        mode_after(self.0.mesh_deflection(x, &ex).0, old)
    }
}

/// The gear model with its tangent vector (24 states) for dopri5; the saltation is applied
/// at every located switch.
pub struct GearSwitchedTangent<'a>(pub &'a Model);

fn split(x: &[f64; 2 * NSTATE]) -> (State, State) {
    let mut a = [0.0; NSTATE];
    let mut b = [0.0; NSTATE];
    a.copy_from_slice(&x[..NSTATE]);
    b.copy_from_slice(&x[NSTATE..]);
    (a, b)
}

impl SwitchedSystem<{ 2 * NSTATE }> for GearSwitchedTangent<'_> {
    type Mode = ContactMode;
    fn mode_at(&self, t: f64, x: &[f64; 2 * NSTATE]) -> ContactMode {
        GearSwitched(self.0).mode_at(t, &split(x).0)
    }
    fn rhs(&self, t: f64, x: &[f64; 2 * NSTATE], mode: ContactMode, dx: &mut [f64; 2 * NSTATE]) {
        let (a, b) = split(x);
        let ex = self.0.excitation_at(t);
        let mut da = [0.0; NSTATE];
        let mut db = [0.0; NSTATE];
        self.0.rhs_in_mode(&a, &ex, mode, &mut da);
        self.0.tangent_rhs(&b, ex.k_mesh_n_per_m, mode, &mut db);
        dx[..NSTATE].copy_from_slice(&da);
        dx[NSTATE..].copy_from_slice(&db);
    }
    fn guard(&self, t: f64, x: &[f64; 2 * NSTATE], mode: ContactMode) -> f64 {
        GearSwitched(self.0).guard(t, &split(x).0, mode)
    }
    fn switch(&self, t: f64, x: &mut [f64; 2 * NSTATE], old: ContactMode) -> ContactMode {
        let (a, mut b) = split(x);
        let new = GearSwitched(self.0).switch(t, &mut a.clone(), old);
        if new != old {
            self.0.apply_saltation(new != ContactMode::Free, &mut b);
        }
        x[NSTATE..].copy_from_slice(&b);
        new
    }
}

/// The table's kink phases (where k_m or e' change slope), as dopri5 stop points.
fn breakpoints_in_period(model: &Model) -> Vec<f64> {
    model.kink_phases()
}

/// dopri5's absolute tolerance of the unit tangent vector's components (velocities: times ω_m).
const TANGENT_ATOL: f64 = 1e-6;

pub(crate) fn simulate_dopri5(
    model: &Model,
    settings: &IntegratorSettings,
    initial: &State,
    label: &RunLabel,
) -> Result<RunOutput> {
    // Samples per period T = C·T_m (crate::model: the excitation's period); the step bounds
    // stay fractions of the mesh period, which the step must resolve.
    let s = settings.steps_per_period * model.cycles;
    let tm = model.period_s();
    let t_mesh = model.mesh_period_s();
    let omega = std::f64::consts::TAU * model.mesh_frequency_hz;
    let n_tr = settings.transient_periods;
    let n_rec = settings.record_periods;
    let align = settings.lyapunov_align_periods.min(n_tr);
    let tangent_from = n_tr - align;
    let lab = (label.name.as_str(), label.value);
    let kinks = breakpoints_in_period(model);
    // Within a long period (low speed) the integration also stops n_sub − 1 times at equal
    // intervals, where the tangent is renormalised (crate::tangent_renormalization); the
    // 12-state run stops there too, so that with and without a tangent a run meets the same
    // stop times.
    let n_sub = renormalizations_per_period(model);
    let renorm_phases: Vec<f64> = (1..n_sub).map(|j| j as f64 / n_sub as f64).collect();
    let mut stop_phases: Vec<(f64, bool)> = kinks
        .iter()
        .map(|&p| (p, false))
        .chain(renorm_phases.iter().map(|&p| (p, true)))
        .collect();
    stop_phases.sort_by(|a, b| a.0.total_cmp(&b.0));
    stop_phases.dedup_by(|b, a| {
        let same = a.0 == b.0;
        if same {
            a.1 |= b.1;
        }
        same
    });

    let mut atol12 = [0.0; NSTATE];
    for j in 0..NDOF {
        atol12[j] = settings.atol_m;
        atol12[NDOF + j] = settings.atol_m * omega;
    }
    let set12 = Dopri5Settings {
        rtol: settings.rtol,
        atol: atol12,
        h_max: t_mesh / 4.0,
        h_min: t_mesh * 1e-14,
        guard_samples: 3,
    };
    // The tangent's error is controlled too, to TANGENT_ATOL of its unit norm: where the steps
    // are bounded by stability rather than accuracy (low speeds: the motion is quasi-static),
    // an uncontrolled tangent keeps the stiffest mode at |R(hλ)| ≈ 1 on the stability boundary
    // and λ₁ comes out as that numerical decay (−65 1/s at 1 rpm on the bundled model, RK4 and
    // a controlled tangent: −238 to −240 1/s).
    let mut atol24 = [0.0; 2 * NSTATE];
    atol24[..NSTATE].copy_from_slice(&atol12);
    for j in 0..NDOF {
        atol24[NSTATE + j] = TANGENT_ATOL;
        atol24[NSTATE + NDOF + j] = TANGENT_ATOL * omega;
    }
    let set24 = Dopri5Settings {
        rtol: settings.rtol,
        atol: atol24,
        h_max: set12.h_max,
        h_min: set12.h_min,
        guard_samples: 3,
    };
    let sys12 = GearSwitched(model);
    let sys24 = GearSwitchedTangent(model);
    let h0 = tm / s as f64;
    let mut acc = Accumulator::new(model.half_backlash_m);
    let mut ts = settings.record_timeseries.then(TimeSeries::default);
    let mut period_end = PeriodEnd::new(model, label, tm, 1.0 / omega, n_rec);
    let mut x = *initial;
    let mut d = initial_tangent(model, omega);
    let mut steps = 0u64;
    let mut h_prop = h0;
    let mut stop_times = Vec::with_capacity(kinks.len() + 1);
    let mut samples = Vec::with_capacity(s);
    for period in 0..n_tr + n_rec {
        let recording = period >= n_tr;
        let tangent = settings.lyapunov && period >= tangent_from;
        let t0 = period as f64 * tm;
        stop_times.clear();
        stop_times.extend(stop_phases.iter().map(|&(p, r)| (t0 + p * tm, r)));
        stop_times.push(((period + 1) as f64 * tm, false));
        samples.clear();
        if recording {
            // Samples at t0 + i h, i = 0..S−1; t0 itself is the previous period's end state.
            samples.extend((1..s).map(|i| t0 + i as f64 * tm / s as f64));
            let ex = model.excitation_at(t0);
            let (lam, dlam) = model.mesh_deflection(&x, &ex);
            let f = model.mesh_force_in_mode(model.mode_of(lam), lam, dlam, ex.k_mesh_n_per_m);
            acc.add(lam, dlam, f);
            if let Some(ts) = ts.as_mut() {
                push_sample(ts, t0, &x, lam, dlam, f);
            }
        }
        let mut on_sample = |t: f64, y: &State, mode: ContactMode| {
            let ex = model.excitation_at(t);
            let (lam, dlam) = model.mesh_deflection(y, &ex);
            let f = model.mesh_force_in_mode(mode, lam, dlam, ex.k_mesh_n_per_m);
            acc.add(lam, dlam, f);
            if let Some(ts) = ts.as_mut() {
                push_sample(ts, t, y, lam, dlam, f);
            }
        };
        let mut t_start = t0;
        if tangent {
            let mut z = [0.0; 2 * NSTATE];
            z[..NSTATE].copy_from_slice(&x);
            z[NSTATE..].copy_from_slice(&d);
            let mut used = 0;
            for &(te, renorm) in &stop_times {
                let mut integ = Dopri5::new(&sys24, t_start, z, h_prop);
                used +=
                    integ.integrate_to(&sys24, &set24, te, &samples[used..], lab, |t, y, m| {
                        on_sample(t, &split(y).0, m)
                    })?;
                steps += integ.stats.accepted as u64;
                z = integ.x;
                h_prop = integ.h;
                t_start = te;
                if renorm {
                    let mut dz = split(&z).1;
                    period_end.renormalize(te, period, &mut dz, recording)?;
                    z[NSTATE..].copy_from_slice(&dz);
                }
            }
            let (a, b) = split(&z);
            x = a;
            d = b;
        } else {
            let mut used = 0;
            for &(te, _) in &stop_times {
                let mut integ = Dopri5::new(&sys12, t_start, x, h_prop);
                used += integ.integrate_to(
                    &sys12,
                    &set12,
                    te,
                    &samples[used..],
                    lab,
                    &mut on_sample,
                )?;
                steps += integ.stats.accepted as u64;
                x = integ.x;
                h_prop = integ.h;
                t_start = te;
            }
        }
        period_end.close(period, &x, &mut d, tangent, recording)?;
    }
    Ok(period_end.finish(settings.lyapunov, ts, acc, x, steps))
}
