//! One run of the model: `transient_periods` mesh periods, then `record_periods` more, with the
//! Poincaré section at t = k·T_m, the statistics of λ and F sampled uniformly in time (S samples
//! per period), optionally the time series, and the largest Lyapunov exponent from the
//! variational equation integrated alongside (Benettin et al. 1980).
//!
//! Lyapunov: the tangent vector starts `lyapunov_align_periods` periods before recording (so it
//! has turned into the most expanding direction), is renormalised at every period end (and, at
//! low speeds, within the period: [`crate::tangent_renormalization`]), and the logarithms of
//! its growth are summed over the recorded periods only:
//!
//! ```text
//! λ₁ ≈ (1 / (N_rec T_m)) Σ_k ln(‖δ_k‖ / ‖δ_{k−1}‖),   ‖δ‖² = |δq|² + |δv/ω_m|²,  ω_m = 2π f_m
//! ```
//!
//! The rigid rotation of both gears together is neutral and is projected out of δ (see
//! [`Model::remove_rigid_rotation`]).

use serde::{Deserialize, Serialize};

use crate::error::{DynamicsError, Result};
use crate::integrate::dopri5::{Dopri5, Dopri5Settings, SwitchedSystem};
use crate::integrate::rk4::GearRk4;
use crate::integrate::Integrator;
use crate::model::{ContactMode, Model, State, NDOF, NSTATE};
use crate::poincare::PoincareSection;
use crate::tangent_renormalization::renormalizations_per_period;

/// How a run is integrated and sampled (kept apart from the model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntegratorSettings {
    /// Which integrator.
    pub integrator: Integrator,
    /// S: RK4 steps per mesh period; for dopri5 the number of uniform output samples per period.
    pub steps_per_period: usize,
    /// Periods integrated before recording: mesh periods, or pinion revolutions for a table over
    /// a revolution ([`Model::period_s`], the table's `cycles`).
    pub transient_periods: usize,
    /// Periods recorded (one Poincaré point each, as above).
    pub record_periods: usize,
    /// Whether to estimate the largest Lyapunov exponent.
    pub lyapunov: bool,
    /// Periods before recording during which the tangent vector aligns (not counted).
    pub lyapunov_align_periods: usize,
    /// Whether to keep the recorded time series (S samples per period).
    pub record_timeseries: bool,
    /// dopri5 relative tolerance.
    pub rtol: f64,
    /// dopri5 absolute tolerance of the positions, m (velocities: this times ω_m).
    pub atol_m: f64,
    /// Whether a labelled run ([`crate::regime::run_regime`]) may raise RK4's steps per period
    /// to its stability need; if not, too few steps are refused with the number needed.
    #[serde(default)]
    pub auto_steps: bool,
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        Self {
            integrator: Integrator::Rk4,
            steps_per_period: 128,
            transient_periods: 300,
            record_periods: 100,
            lyapunov: true,
            lyapunov_align_periods: 20,
            record_timeseries: false,
            rtol: 1e-9,
            atol_m: 1e-15,
            auto_steps: true,
        }
    }
}

impl IntegratorSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`DynamicsError::Setting`] for S < 4, no recorded period, or dopri5 tolerances ≤ 0.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, value: String, valid: &str| {
            Err(DynamicsError::Setting {
                name,
                value,
                valid: valid.into(),
            })
        };
        if self.steps_per_period < 4 {
            return bad(
                "steps_per_period",
                self.steps_per_period.to_string(),
                "an integer ≥ 4",
            );
        }
        if self.record_periods < 1 {
            return bad(
                "record_periods",
                self.record_periods.to_string(),
                "an integer ≥ 1",
            );
        }
        if !(self.rtol > 0.0 && self.rtol.is_finite()) {
            return bad("rtol", format!("{:?}", self.rtol), "a finite number > 0");
        }
        if !(self.atol_m > 0.0 && self.atol_m.is_finite()) {
            return bad(
                "atol_m",
                format!("{:?}", self.atol_m),
                "a finite number > 0",
            );
        }
        Ok(())
    }
}

/// The recorded time series: S uniform samples per recorded period.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// The 12 states at each time.
    pub states: Vec<State>,
    /// λ, m.
    pub lambda_m: Vec<f64>,
    /// λ', m/s.
    pub lambda_rate_m_per_s: Vec<f64>,
    /// Mesh force F, N.
    pub mesh_force_n: Vec<f64>,
}

/// Statistics of the recorded part of a run (uniform samples in time).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunStatistics {
    /// Mean of λ, m.
    pub lambda_mean_m: f64,
    /// Root mean square of λ, m.
    pub lambda_rms_m: f64,
    /// Share of time with |λ| ≤ b (teeth apart).
    pub contact_loss_fraction: f64,
    /// Share of time with λ < −b (back-side contact).
    pub back_contact_fraction: f64,
    /// Largest mesh force, N.
    pub max_mesh_force_n: f64,
    /// Largest mesh force over the static mesh force T_p/(R_p cos γ); `None` if T_p = 0.
    pub dynamic_factor: Option<f64>,
    /// Smallest and largest λ, m.
    pub lambda_range_m: [f64; 2],
    /// Smallest and largest λ', m/s.
    pub lambda_rate_range_m_per_s: [f64; 2],
}

impl RunStatistics {
    /// The orbit's size A in the (λ, λ'/ω_m) plane of the Poincaré section: half the larger
    /// peak-to-peak extent of λ and λ'/ω_m, m (a harmonic λ = a sin ω_m t gives A = a).
    pub fn orbit_amplitude_m(&self, mesh_frequency_hz: f64) -> f64 {
        let w = std::f64::consts::TAU * mesh_frequency_hz;
        let dl = self.lambda_range_m[1] - self.lambda_range_m[0];
        let dv = (self.lambda_rate_range_m_per_s[1] - self.lambda_rate_range_m_per_s[0]) / w;
        0.5 * dl.max(dv)
    }
}

/// The largest Lyapunov exponent of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LyapunovEstimate {
    /// λ₁, 1/s.
    pub per_s: f64,
    /// λ₁·T_m, per mesh period.
    pub per_period: f64,
}

/// Everything one run produces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunOutput {
    /// The Poincaré section (one point per recorded period).
    pub poincare: PoincareSection,
    /// The time series, if requested.
    pub timeseries: Option<TimeSeries>,
    /// Statistics of the recorded periods.
    pub statistics: RunStatistics,
    /// The largest Lyapunov exponent, if requested.
    pub lyapunov: Option<LyapunovEstimate>,
    /// The state at the end.
    pub final_state: State,
    /// RK4 steps or dopri5 accepted steps taken.
    pub steps: u64,
}

/// Names the run in errors (the swept parameter and its value).
#[derive(Debug, Clone, PartialEq)]
pub struct RunLabel {
    /// Parameter name, e.g. `speed-rpm`.
    pub name: String,
    /// Its value.
    pub value: f64,
}

struct Accumulator {
    n: u64,
    sum: f64,
    sum2: f64,
    loss: u64,
    back: u64,
    max_f: f64,
    lam_range: [f64; 2],
    rate_range: [f64; 2],
    b: f64,
}

impl Accumulator {
    fn new(b: f64) -> Self {
        Self {
            n: 0,
            sum: 0.0,
            sum2: 0.0,
            loss: 0,
            back: 0,
            max_f: f64::NEG_INFINITY,
            lam_range: [f64::INFINITY, f64::NEG_INFINITY],
            rate_range: [f64::INFINITY, f64::NEG_INFINITY],
            b,
        }
    }
    #[inline(always)]
    fn add(&mut self, lam: f64, dlam: f64, f: f64) {
        self.n += 1;
        self.lam_range = [self.lam_range[0].min(lam), self.lam_range[1].max(lam)];
        self.rate_range = [self.rate_range[0].min(dlam), self.rate_range[1].max(dlam)];
        self.sum += lam;
        self.sum2 += lam * lam;
        if lam.abs() <= self.b {
            self.loss += 1;
        }
        if lam < -self.b {
            self.back += 1;
        }
        if f > self.max_f {
            self.max_f = f;
        }
    }
    fn finish(&self, model: &Model) -> RunStatistics {
        let n = self.n.max(1) as f64;
        let fs = model.static_mesh_force_n();
        RunStatistics {
            lambda_mean_m: self.sum / n,
            lambda_rms_m: (self.sum2 / n).sqrt(),
            contact_loss_fraction: self.loss as f64 / n,
            back_contact_fraction: self.back as f64 / n,
            max_mesh_force_n: self.max_f,
            dynamic_factor: if fs != 0.0 {
                Some(self.max_f / fs)
            } else {
                None
            },
            lambda_range_m: self.lam_range,
            lambda_rate_range_m_per_s: self.rate_range,
        }
    }
}

fn tangent_norm(d: &State, inv_omega: f64) -> f64 {
    let mut s = 0.0;
    for j in 0..NDOF {
        s += d[j] * d[j] + (d[NDOF + j] * inv_omega).powi(2);
    }
    s.sqrt()
}

fn initial_tangent(model: &Model, omega: f64) -> State {
    // A fixed, generic direction (deterministic runs), rigid rotation removed, unit norm.
    let mut d = [0.0; NSTATE];
    for (j, v) in d.iter_mut().enumerate() {
        let w = 1.0 + 0.37 * j as f64;
        *v = if j < NDOF { w } else { w * omega };
    }
    model.remove_rigid_rotation(&mut d);
    let n = tangent_norm(&d, 1.0 / omega);
    d.map(|v| v / n)
}

/// Integrates one run from `initial` at t = 0.
///
/// # Errors
/// [`DynamicsError::Setting`] for invalid settings; [`DynamicsError::NonFiniteState`] (naming
/// the time and `label`) if the state becomes non-finite; dopri5's step-size failure.
pub fn simulate(
    model: &Model,
    settings: &IntegratorSettings,
    initial: &State,
    label: &RunLabel,
) -> Result<RunOutput> {
    settings.validate()?;
    match settings.integrator {
        Integrator::Rk4 => simulate_rk4(model, settings, initial, label),
        Integrator::Dopri5 => simulate_dopri5(model, settings, initial, label),
    }
}

/// What both integrators do at the end of every mesh period: check the state, renormalize the
/// tangent vector (Benettin: its log growth summed while recording) and sample the Poincaré
/// section at t = k·T_m.
struct PeriodEnd<'a> {
    model: &'a Model,
    label: &'a RunLabel,
    tm: f64,
    inv_omega: f64,
    n_rec: usize,
    log_sum: f64,
    section: PoincareSection,
}

impl<'a> PeriodEnd<'a> {
    fn new(model: &'a Model, label: &'a RunLabel, tm: f64, inv_omega: f64, n_rec: usize) -> Self {
        Self {
            model,
            label,
            tm,
            inv_omega,
            n_rec,
            log_sum: 0.0,
            section: PoincareSection::with_capacity(n_rec),
        }
    }

    /// Projects the rigid rotation out of the tangent `d` at time `t_s` (in period `period`,
    /// 0-based), adds ln ‖d‖ to the sum when recording and scales `d` to unit norm.
    fn renormalize(
        &mut self,
        t_s: f64,
        period: usize,
        d: &mut State,
        recording: bool,
    ) -> Result<()> {
        self.model.remove_rigid_rotation(d);
        let n = tangent_norm(d, self.inv_omega);
        if !(n.is_finite() && n > 0.0) {
            return Err(non_finite(t_s, period + 1, self.label));
        }
        if recording {
            self.log_sum += n.ln();
        }
        d.iter_mut().for_each(|v| *v /= n);
        Ok(())
    }

    /// Closes period `period` (0-based) with the state `x` and the tangent `d`.
    fn close(
        &mut self,
        period: usize,
        x: &State,
        d: &mut State,
        tangent: bool,
        recording: bool,
    ) -> Result<()> {
        let t_end = (period + 1) as f64 * self.tm;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(non_finite(t_end, period + 1, self.label));
        }
        if tangent {
            self.renormalize(t_end, period, d, recording)?;
        }
        if recording {
            let ex = self.model.excitation_at_phase(0.0);
            let (lam, dlam) = self.model.mesh_deflection(x, &ex);
            self.section.push(period + 1, *x, lam, dlam);
        }
        Ok(())
    }

    /// The run's output once every period is closed.
    fn finish(
        self,
        lyapunov: bool,
        timeseries: Option<TimeSeries>,
        acc: Accumulator,
        final_state: State,
        steps: u64,
    ) -> RunOutput {
        let lyapunov = lyapunov.then(|| {
            let per_period = self.log_sum / self.n_rec as f64;
            LyapunovEstimate {
                per_s: per_period / self.tm,
                per_period,
            }
        });
        RunOutput {
            poincare: self.section,
            timeseries,
            statistics: acc.finish(self.model),
            lyapunov,
            final_state,
            steps,
        }
    }
}

fn non_finite(t: f64, period: usize, label: &RunLabel) -> DynamicsError {
    DynamicsError::NonFiniteState {
        time_s: t,
        period,
        param: label.name.clone(),
        param_value: label.value,
    }
}

fn simulate_rk4(
    model: &Model,
    settings: &IntegratorSettings,
    initial: &State,
    label: &RunLabel,
) -> Result<RunOutput> {
    let rk = GearRk4::new(model, settings.steps_per_period);
    // Steps per period T = C·T_m (crate::model: the excitation's period).
    let s = rk.steps_per_period();
    let tm = model.period_s();
    let h = rk.step_s();
    let omega = std::f64::consts::TAU * model.mesh_frequency_hz;
    let inv_omega = 1.0 / omega;
    let n_tr = settings.transient_periods;
    let n_rec = settings.record_periods;
    let align = settings.lyapunov_align_periods.min(n_tr);
    let tangent_from = n_tr - align;
    let mut x = *initial;
    let mut d = initial_tangent(model, omega);
    let mut period_end = PeriodEnd::new(model, label, tm, inv_omega, n_rec);
    // Within a long period (low speed) the tangent is renormalised every `renorm_every` steps
    // too (crate::tangent_renormalization); s itself at ordinary speeds.
    let renorm_every = s.div_ceil(renormalizations_per_period(model));
    let mut acc = Accumulator::new(model.half_backlash_m);
    let mut ts = settings.record_timeseries.then(|| TimeSeries {
        t_s: Vec::with_capacity(n_rec * s),
        states: Vec::with_capacity(n_rec * s),
        lambda_m: Vec::with_capacity(n_rec * s),
        lambda_rate_m_per_s: Vec::with_capacity(n_rec * s),
        mesh_force_n: Vec::with_capacity(n_rec * s),
    });
    for period in 0..n_tr + n_rec {
        let recording = period >= n_tr;
        let tangent = settings.lyapunov && period >= tangent_from;
        let t0 = period as f64 * tm;
        for i in 0..s {
            let x_before = x;
            let st = if tangent {
                rk.step_with_tangent(&mut x, &mut d, i)
            } else {
                rk.step(&mut x, i)
            };
            if tangent && (i + 1) % renorm_every == 0 && i + 1 < s {
                period_end.renormalize(t0 + (i + 1) as f64 * h, period, &mut d, recording)?;
            }
            if recording {
                acc.add(st.lambda_m, st.lambda_rate_m_per_s, st.mesh_force_n);
                if let Some(ts) = ts.as_mut() {
                    ts.t_s.push(t0 + i as f64 * h);
                    ts.states.push(x_before);
                    ts.lambda_m.push(st.lambda_m);
                    ts.lambda_rate_m_per_s.push(st.lambda_rate_m_per_s);
                    ts.mesh_force_n.push(st.mesh_force_n);
                }
            }
        }
        period_end.close(period, &x, &mut d, tangent, recording)?;
    }
    Ok(period_end.finish(settings.lyapunov, ts, acc, x, ((n_tr + n_rec) * s) as u64))
}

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

fn simulate_dopri5(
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

fn push_sample(ts: &mut TimeSeries, t: f64, x: &State, lam: f64, dlam: f64, f: f64) {
    ts.t_s.push(t);
    ts.states.push(*x);
    ts.lambda_m.push(lam);
    ts.lambda_rate_m_per_s.push(dlam);
    ts.mesh_force_n.push(f);
}
