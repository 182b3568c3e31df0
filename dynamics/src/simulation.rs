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
use crate::integrate::rk4::GearRk4;
use crate::integrate::rk4_lanes::LaneStatistics;
use crate::integrate::Integrator;
use crate::model::{Model, State, NDOF, NSTATE};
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

pub(crate) struct Accumulator {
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
    pub(crate) fn new(b: f64) -> Self {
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
    pub(crate) fn add(&mut self, lam: f64, dlam: f64, f: f64) {
        self.n += 1;
        // Selects rather than f64::min/max, as the lanes (`integrate::rk4_lanes`) compute them:
        // the same ranges to the bit (a NaN λ ends the run before it is summed).
        let [lo, hi] = self.lam_range;
        self.lam_range = [
            if lam < lo { lam } else { lo },
            if lam > hi { lam } else { hi },
        ];
        let [lo, hi] = self.rate_range;
        self.rate_range = [
            if dlam < lo { dlam } else { lo },
            if dlam > hi { dlam } else { hi },
        ];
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

    /// The sums of lane `l` (`integrate::rk4_lanes`) over `n` recorded steps.
    pub(crate) fn from_lane(s: &LaneStatistics, l: usize, n: u64, b: f64) -> Self {
        Self {
            n,
            sum: s.sum[l],
            sum2: s.sum2[l],
            loss: s.loss[l] as u64,
            back: s.back[l] as u64,
            max_f: s.max_f[l],
            lam_range: [s.lam_min[l], s.lam_max[l]],
            rate_range: [s.rate_min[l], s.rate_max[l]],
            b,
        }
    }

    pub(crate) fn finish(&self, model: &Model) -> RunStatistics {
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

pub(crate) fn tangent_norm(d: &State, inv_omega: f64) -> f64 {
    let mut s = 0.0;
    for j in 0..NDOF {
        s += d[j] * d[j] + (d[NDOF + j] * inv_omega).powi(2);
    }
    s.sqrt()
}

pub(crate) fn initial_tangent(model: &Model, omega: f64) -> State {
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
    // On an item thread of `lane_pool::for_each`, a state-only RK4 run goes to the SIMD lanes
    // (the same output to the bit).
    if let Some(out) = crate::lane_pool::simulate_in_lanes(model, settings, initial, label) {
        return out;
    }
    match settings.integrator {
        Integrator::Rk4 => simulate_rk4(model, settings, initial, label),
        Integrator::Dopri5 => {
            crate::simulation_dopri5::simulate_dopri5(model, settings, initial, label)
        }
    }
}

/// What both integrators do at the end of every mesh period: check the state, renormalize the
/// tangent vector (Benettin: its log growth summed while recording) and sample the Poincaré
/// section at t = k·T_m.
pub(crate) struct PeriodEnd<'a> {
    model: &'a Model,
    label: &'a RunLabel,
    tm: f64,
    inv_omega: f64,
    n_rec: usize,
    log_sum: f64,
    section: PoincareSection,
}

impl<'a> PeriodEnd<'a> {
    pub(crate) fn new(
        model: &'a Model,
        label: &'a RunLabel,
        tm: f64,
        inv_omega: f64,
        n_rec: usize,
    ) -> Self {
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
    pub(crate) fn renormalize(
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
    pub(crate) fn close(
        &mut self,
        period: usize,
        x: &State,
        d: &mut State,
        tangent: bool,
        recording: bool,
    ) -> Result<()> {
        close_state(
            self.model,
            self.label,
            &mut self.section,
            period,
            x,
            recording,
        )?;
        if tangent {
            let t_end = (period + 1) as f64 * self.tm;
            self.renormalize(t_end, period, d, recording)?;
        }
        Ok(())
    }

    /// The run's output once every period is closed.
    pub(crate) fn finish(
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

/// The end of period `period` (0-based) for the state of any run (the scalar ones'
/// [`PeriodEnd::close`], the lanes' `lane_pool`): the state checked, and its Poincaré point at
/// t = (period + 1)·T recorded when `recording`.
pub(crate) fn close_state(
    model: &Model,
    label: &RunLabel,
    section: &mut PoincareSection,
    period: usize,
    x: &State,
    recording: bool,
) -> Result<()> {
    if x.iter().any(|v| !v.is_finite()) {
        let t_end = (period + 1) as f64 * model.period_s();
        return Err(non_finite(t_end, period + 1, label));
    }
    if recording {
        let ex = model.excitation_at_phase(0.0);
        let (lam, dlam) = model.mesh_deflection(x, &ex);
        section.push(period + 1, *x, lam, dlam);
    }
    Ok(())
}

pub(crate) fn non_finite(t: f64, period: usize, label: &RunLabel) -> DynamicsError {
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

pub(crate) fn push_sample(ts: &mut TimeSeries, t: f64, x: &State, lam: f64, dlam: f64, f: f64) {
    ts.t_s.push(t);
    ts.states.push(*x);
    ts.lambda_m.push(lam);
    ts.lambda_rate_m_per_s.push(dlam);
    ts.mesh_force_n.push(f);
}
