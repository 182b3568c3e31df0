//! The labelled run: a motion class that is backed by numbers and checked before it is given.
//!
//! 1. **Steps.** RK4 runs with at least S_min steps per period ([`crate::step_choice`]): raised
//!    automatically when `auto_steps` is set, refused with the number to pass otherwise.
//! 2. **Transient and windows.** After `transient_periods`, record windows of `record_periods`
//!    follow one another (each after `lyapunov_align_periods` unrecorded periods in which its
//!    tangent vector aligns). Each window is classified ([`crate::classify()`]) with its own
//!    evidence: the orbit's amplitude A, the accuracy floor ε, λ₁ and the 0–1 test value K of
//!    its Poincaré λ series. The label is given when two successive windows agree: the same
//!    class, and for P-n the same n points within τ (up to the cyclic shift,
//!    [`crate::classify::cycle_distance`]). Otherwise the transient is extended window by
//!    window up to `max_transient_periods`; if no two successive windows agreed by then, the
//!    label is `unconverged`. A periodic label is given as soon as two windows agree (a periodic
//!    attractor, once reached, is kept); a chaotic or quasi-periodic one only when the last two
//!    windows at the limit agree, since a chaotic transient looks like a chaotic attractor over
//!    any shorter time. Two `unresolved` windows do not agree (no attractor is identified).
//! 3. **Accuracy floor ε.** One period from the start state of the window, once with the run's
//!    integrator and once refined (RK4 at 2S steps, dopri5 at rtol/100): ε₁ is the distance of
//!    the two end points in the (λ, λ'/ω_m) plane. dopri5's floor is ε₁; RK4's is its rounding
//!    (see `regime_window::recurrence_floor`: its fixed-step map repeats exactly, its truncation error is a
//!    bias that the accuracy check tests).
//! 4. **Accuracy check.** The last two windows are integrated again from the start state of
//!    the first of them with the refined integrator (so the refined run has R + align periods
//!    to settle on its own orbit before the final window's times), and the final window's
//!    times are classified alike. The label stands if the class is the same and, for P-n, the
//!    n points agree within max(accuracy_relative_tolerance · A, ε); otherwise the label is
//!    `unconverged` and both classes are reported. (Re-running the final window alone, from
//!    its own start, is not enough: at 7217.4 rpm and k_p = 5e8 N/m on the bundled synthetic
//!    table RK4 at 128 steps gives a P2 whose split, 1.2 % of A, decays so slowly under 256
//!    steps that the final window alone still looks P2, while RK4 at 256 and 512 steps and
//!    dopri5 at rtol 1e-11 from rest all reach P1.)
//!
//! What is integrated with the tangent (λ₁) and tested for K: only what a label can rest on
//! ([`run_regime_with`]). A window's class is P-n by the recurrence of its points alone, so the
//! windows of the extension run for their state only, and only the last two windows before
//! the transient limit (which decide a chaotic, quasi-periodic or unresolved label) carry λ₁
//! and K; the final window of a P-n label is run again with them when every label reports
//! them ([`LabelEvidence::Every`]). The state trajectory is the same bit for bit with and
//! without the tangent, so the labels and their numbers do not depend on this.
//!
//! Floquet multipliers of a P-n label come from the periodic orbit found by shooting
//! ([`crate::floquet_check`], run by the sweeps on each P-n label); they are not part of this
//! record.

use serde::{Deserialize, Serialize};

use crate::classify::{set_radius, ClassifySettings, Motion};
use crate::error::{DynamicsError, Result};
use crate::integrate::Integrator;
use crate::model::{Model, State};
use crate::regime_window::{agree, refined, refined_window, verdict, window};
use crate::simulation::{simulate, IntegratorSettings, LyapunovEstimate, RunLabel, RunOutput};
use crate::step_choice::{
    highest_natural_frequency_rad_per_s, rk4_min_steps_per_period, rk4_step_limit_s,
};

/// How labels are checked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegimeSettings {
    /// The classification's tolerances.
    pub classify: ClassifySettings,
    /// The transient is extended, window by window, up to this many periods (at least two
    /// windows are always run).
    pub max_transient_periods: usize,
    /// The accuracy check passes a P-n when its points move by at most this share of the
    /// orbit's amplitude A under refinement.
    pub accuracy_relative_tolerance: f64,
}

impl Default for RegimeSettings {
    fn default() -> Self {
        Self {
            classify: ClassifySettings::default(),
            max_transient_periods: 10_000,
            accuracy_relative_tolerance: 1e-2,
        }
    }
}

/// The result of the refined re-run of the final window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AccuracyCheck {
    /// The refined integrator, e.g. `rk4 256 steps/period` or `dopri5 rtol 1e-11`.
    pub refined: String,
    /// The class the refined run gives.
    pub refined_motion: Motion,
    /// For P-n in both: the largest distance between the two runs' n points, m.
    pub point_shift_m: Option<f64>,
    /// The largest shift that passes: max(accuracy_relative_tolerance · A, ε), m.
    pub shift_tolerance_m: f64,
    /// Whether the class (and the points of a P-n) survived.
    pub passed: bool,
}

/// A label with the numbers behind it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Regime {
    /// The label.
    pub motion: Motion,
    /// The class of the final window before the accuracy check.
    pub window_motion: Motion,
    /// max_k ‖x_{k+n} − x_k‖ of the final window (n = 1 if not periodic), m.
    pub recurrence_distance_m: f64,
    /// τ = max(ρ·A, ε), m.
    pub tolerance_m: f64,
    /// A, the orbit's amplitude in the (λ, λ'/ω_m) plane, m.
    pub orbit_amplitude_m: f64,
    /// ε, the recurrence floor of the integrator, m.
    pub accuracy_floor_m: f64,
    /// ε₁, the one-period error of the run's integrator against the refined one, m.
    pub one_period_error_m: f64,
    /// The spread of the Poincaré set (largest distance from its centroid), m.
    pub poincare_radius_m: f64,
    /// λ₁ of the final window.
    pub lyapunov: Option<LyapunovEstimate>,
    /// The 0–1 test value K of the final window's Poincaré λ series.
    pub zero_one_k: Option<f64>,
    /// Mesh periods integrated before the final window's record.
    pub transient_periods_used: usize,
    /// Whether two successive windows agreed before the transient limit.
    pub windows_agree: bool,
    /// RK4 steps per period used (dopri5: output samples per period).
    pub steps_per_period: usize,
    /// The refined re-run of the final window.
    pub accuracy: AccuracyCheck,
}

/// The final window's output and its label.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeRun {
    /// The final window (its time series, if asked for, has t shifted to the true time).
    pub output: RunOutput,
    /// The label.
    pub regime: Regime,
}

/// The settings with S raised to RK4's stability need (or the refusal).
pub(crate) fn with_enough_steps(
    model: &Model,
    settings: &IntegratorSettings,
    label: &RunLabel,
) -> Result<IntegratorSettings> {
    let mut s = settings.clone();
    if s.integrator == Integrator::Rk4 {
        let needed = rk4_min_steps_per_period(model);
        if s.steps_per_period < needed {
            if !s.auto_steps {
                return Err(DynamicsError::StepsTooFew {
                    steps: s.steps_per_period,
                    needed,
                    omega_max_rad_per_s: highest_natural_frequency_rad_per_s(model),
                    step_limit_s: rk4_step_limit_s(model),
                    param: label.name.clone(),
                    param_value: label.value,
                });
            }
            s.steps_per_period = needed;
        }
    }
    Ok(s)
}

/// Which labels carry the λ₁ and the 0–1 value K of their final window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LabelEvidence {
    /// Every label, whatever its class (the sweeps and `dynamics` report λ₁ for every value).
    Every,
    /// Only the labels whose class rests on them: chaotic, quasi-periodic, unresolved (and
    /// `unconverged` at the transient limit). A P-n label is told by the recurrence of its
    /// points alone and is backed by its Floquet multipliers
    /// ([`crate::floquet_check::checked_regime`]), so its final window is not integrated
    /// with the tangent (regime maps: their cells report max |μ| for P-n, λ₁ otherwise).
    NonPeriodic,
}

/// Runs the model from `initial` and labels its motion (see the module doc), every label with
/// its λ₁ and K ([`LabelEvidence::Every`]).
///
/// # Errors
/// [`DynamicsError::StepsTooFew`] for too few RK4 steps without `auto_steps`; those of
/// [`simulate`].
pub fn run_regime(
    model: &Model,
    settings: &IntegratorSettings,
    rs: &RegimeSettings,
    initial: &State,
    label: &RunLabel,
) -> Result<RegimeRun> {
    run_regime_with(model, settings, rs, initial, label, LabelEvidence::Every)
}

/// [`run_regime`] with the choice of which labels carry λ₁ and K.
///
/// The label is the same either way. Only the windows whose class can decide a non-periodic
/// label (the last two before the transient limit) are integrated with the tangent and get K;
/// every other window is integrated for its state alone, which tells a P-n (the recurrence)
/// from anything else, and that is all the extension loop asks of it: a non-periodic window
/// before the limit only continues the loop. The final window of a P-n label is integrated
/// again from its start with the tangent when `evidence` is [`LabelEvidence::Every`] (the
/// same state trajectory bit for bit, the private `window`). The refined re-run of a P-n label is
/// integrated for its state first, and again with the tangent only if it is not periodic
/// (its class is then reported).
///
/// # Errors
/// As [`run_regime`].
pub fn run_regime_with(
    model: &Model,
    settings: &IntegratorSettings,
    rs: &RegimeSettings,
    initial: &State,
    label: &RunLabel,
    evidence: LabelEvidence,
) -> Result<RegimeRun> {
    settings.validate()?;
    let s = with_enough_steps(model, settings, label)?;
    let (fine, fine_name) = refined(&s);
    let window_len = s.lyapunov_align_periods + s.record_periods;
    // The transient before the first window (its last align periods are the window's own).
    let mut start = *initial;
    let mut used = s.transient_periods.saturating_sub(s.lyapunov_align_periods);
    if used > 0 {
        let tr = IntegratorSettings {
            transient_periods: used - 1,
            record_periods: 1,
            lyapunov: false,
            record_timeseries: false,
            ..s.clone()
        };
        start = simulate(model, &tr, &start, label)?.final_state;
    }
    // At least two windows, however small the limit.
    let limit = rs
        .max_transient_periods
        .max(s.transient_periods + window_len);
    // The loop below ends at the limit after the window that leaves no room for another
    // (used + L + align > limit after it). A window started at `used` = u is that last one
    // if u + 2L + align > limit, the one before it if u + 3L + align > limit: those two
    // decide a label at the limit and carry the evidence.
    let at_limit = |u: usize| u + 3 * window_len + s.lyapunov_align_periods > limit;
    let first_at_limit = used + 2 * window_len + s.lyapunov_align_periods > limit;
    let mut prev = window(
        model,
        &s,
        &fine,
        rs,
        &start,
        label,
        &[],
        first_at_limit,
        s.record_timeseries && first_at_limit,
    )?;
    let mut prev_start = start;
    let mut agreed;
    let (mut last, last_start, earlier, before_last_start) = loop {
        let next_start = prev.out.final_state;
        let full = at_limit(used);
        let w = window(
            model,
            &s,
            &fine,
            rs,
            &next_start,
            label,
            &prev.out.poincare.lambda_m,
            full,
            s.record_timeseries && full,
        )?;
        used += window_len;
        agreed = agree(model, &prev, &w);
        // A periodic attractor, once reached, is kept: two agreeing windows label it. A
        // non-periodic one is only labelled at the limit: a chaotic transient looks like a
        // chaotic attractor over any shorter time (7078.5 rpm on the bundled synthetic table:
        // chaotic for 6000 periods, then P1).
        let periodic = matches!(w.class.motion, Motion::Periodic(_));
        let room = used + window_len + s.lyapunov_align_periods <= limit;
        if (agreed && periodic) || !room {
            debug_assert!(w.evidence || periodic);
            break (w, next_start, prev.out.poincare.lambda_m, prev_start);
        }
        prev = w;
        prev_start = next_start;
    };
    // A P-n's final window run for its state alone: again with the tangent and K if every
    // label reports them, and with the time series if asked for.
    let want_evidence = evidence == LabelEvidence::Every && !last.evidence;
    let want_series = s.record_timeseries && last.out.timeseries.is_none();
    if want_evidence || want_series {
        let again = window(
            model,
            &s,
            &fine,
            rs,
            &last_start,
            label,
            &earlier,
            last.evidence || want_evidence,
            s.record_timeseries,
        )?;
        debug_assert_eq!(again.class.motion, last.class.motion);
        last = again;
    }
    let transient_periods_used = used + s.lyapunov_align_periods;

    // The accuracy check: the last two windows again, refined, from the same state (the
    // refined run has R + align periods to settle on its own orbit before the final window's
    // times). A P-n asks only whether the refined run is the same P-n at the same points: its
    // state first, its λ₁ and K (its class) only if it is not periodic. Any other class: with
    // λ₁ and K.
    let shift_tolerance_m = rs.accuracy_relative_tolerance * last.amplitude;
    let tolerance = shift_tolerance_m.max(last.floor);
    let refine = |evidence: bool| {
        refined_window(
            model,
            &s,
            &fine,
            rs,
            &before_last_start,
            label,
            last.floor,
            evidence,
        )
    };
    let periodic = matches!(last.class.motion, Motion::Periodic(_));
    let mut fine_w = refine(!periodic)?;
    if !matches!(fine_w.class.motion, Motion::Periodic(_)) && !fine_w.evidence {
        fine_w = refine(true)?;
    }
    let (point_shift_m, passed) = verdict(model, &last, &fine_w, tolerance);
    let motion = if agreed && passed {
        last.class.motion
    } else {
        Motion::Unconverged
    };
    let mut output = last.out;
    if let Some(ts) = output.timeseries.as_mut() {
        let shift = (transient_periods_used - s.lyapunov_align_periods) as f64 * model.period_s();
        ts.t_s.iter_mut().for_each(|t| *t += shift);
    }
    let regime = Regime {
        motion,
        window_motion: last.class.motion,
        recurrence_distance_m: last.class.recurrence_distance,
        tolerance_m: last.class.tolerance,
        orbit_amplitude_m: last.amplitude,
        accuracy_floor_m: last.floor,
        one_period_error_m: last.one_period_error,
        poincare_radius_m: set_radius(&output.poincare.plane_points(model.mesh_frequency_hz)),
        lyapunov: output.lyapunov,
        zero_one_k: last.k,
        transient_periods_used,
        windows_agree: agreed,
        steps_per_period: s.steps_per_period,
        accuracy: AccuracyCheck {
            refined: fine_name,
            refined_motion: fine_w.class.motion,
            point_shift_m,
            shift_tolerance_m: shift_tolerance_m.max(last.floor),
            passed,
        },
    };
    Ok(RegimeRun { output, regime })
}
