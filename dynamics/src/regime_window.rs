//! The record windows of [`crate::regime`]'s labelled run: one window integrated and classified
//! with its evidence (amplitude A, accuracy floor ε, λ₁ and the 0–1 value K), the refined re-run
//! of the accuracy check, and the comparisons that decide a label (two windows agree; the
//! refined window's points within max(tolerance · A, ε)). The module doc of [`crate::regime`]
//! states the procedure.

use crate::classify::{classify, cycle_distance, Classification, Evidence, Motion};
use crate::error::Result;
use crate::integrate::Integrator;
use crate::model::{Model, State};
use crate::regime::RegimeSettings;
use crate::simulation::{simulate, IntegratorSettings, RunLabel, RunOutput};
use crate::zero_one_test::{zero_one_test, MIN_SAMPLES};

/// Smallest dopri5 rtol of the refined check (rounding sets in below).
const DOPRI5_MIN_RTOL: f64 = 1e-13;

/// One classified record window.
pub(crate) struct Window {
    pub(crate) out: RunOutput,
    pub(crate) class: Classification,
    pub(crate) floor: f64,
    pub(crate) one_period_error: f64,
    pub(crate) amplitude: f64,
    pub(crate) k: Option<f64>,
    /// Whether λ₁ and K were computed (see [`window`]).
    pub(crate) evidence: bool,
}

/// ε, the recurrence floor, m. dopri5's steps are placed anew every period, so its period map
/// varies by its one-period error ε₁: ε = ε₁. RK4's fixed steps make its period map the same
/// function every period, so its periodic orbits repeat to rounding: ε = 100 · S · u ·
/// (max|λ| + max|λ'|/ω_m), the accumulated rounding of S steps with a factor 100 of margin
/// (u = 2.2e-16; converged P1 orbits measured repeat to 2e-19 to 3e-18 m at S = 128 against
/// ε ≈ 6e-16 m). RK4's one-period truncation error ε₁ is a bias of that map, common to
/// every period: it is not a floor of the recurrence but what the accuracy check tests.
fn recurrence_floor(model: &Model, s: &IntegratorSettings, out: &RunOutput, error: f64) -> f64 {
    match s.integrator {
        Integrator::Dopri5 => error,
        Integrator::Rk4 => {
            let w = std::f64::consts::TAU * model.mesh_frequency_hz;
            let st = &out.statistics;
            let scale = st.lambda_range_m[0].abs().max(st.lambda_range_m[1].abs())
                + st.lambda_rate_range_m_per_s[0]
                    .abs()
                    .max(st.lambda_rate_range_m_per_s[1].abs())
                    / w;
            100.0 * s.steps_per_period as f64 * f64::EPSILON * scale
        }
    }
}

/// The refined settings of the accuracy floor and check, and their name.
pub(crate) fn refined(s: &IntegratorSettings) -> (IntegratorSettings, String) {
    let mut r = s.clone();
    let name = match s.integrator {
        Integrator::Rk4 => {
            r.steps_per_period = 2 * s.steps_per_period;
            format!("rk4 {} steps/period", r.steps_per_period)
        }
        Integrator::Dopri5 => {
            r.rtol = (s.rtol / 100.0).max(DOPRI5_MIN_RTOL);
            r.atol_m = s.atol_m / 100.0;
            format!("dopri5 rtol {:e}", r.rtol)
        }
    };
    (r, name)
}

fn plane_point(model: &Model, out: &RunOutput) -> Option<[f64; 2]> {
    out.poincare
        .plane_points(model.mesh_frequency_hz)
        .last()
        .copied()
}

/// ε₁: one period from `start` with the run's and the refined integrator, the distance of the
/// end points in the (λ, λ'/ω_m) plane, m.
fn one_period_error(
    model: &Model,
    s: &IntegratorSettings,
    fine: &IntegratorSettings,
    start: &State,
    label: &RunLabel,
) -> Result<f64> {
    let one = |st: &IntegratorSettings| {
        let st = IntegratorSettings {
            transient_periods: 0,
            record_periods: 1,
            lyapunov: false,
            record_timeseries: false,
            ..st.clone()
        };
        simulate(model, &st, start, label)
    };
    let a = plane_point(model, &one(s)?);
    let b = plane_point(model, &one(fine)?);
    Ok(match (a, b) {
        (Some(a), Some(b)) => ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt(),
        _ => 0.0,
    })
}

/// Classifies one finished window with its floor; K is computed on `earlier` (the λ series of
/// the previous window, if any) followed by this window's Poincaré λ.
fn classify_window(
    model: &Model,
    rs: &RegimeSettings,
    out: RunOutput,
    floor: f64,
    earlier: &[f64],
) -> Window {
    let amplitude = out.statistics.orbit_amplitude_m(model.mesh_frequency_hz);
    let series: Vec<f64> = earlier
        .iter()
        .chain(&out.poincare.lambda_m)
        .copied()
        .collect();
    let k = if series.len() >= MIN_SAMPLES {
        zero_one_test(&series).ok().flatten()
    } else {
        None
    };
    classify_points(model, rs, out, floor, amplitude, k)
}

fn classify_points(
    model: &Model,
    rs: &RegimeSettings,
    out: RunOutput,
    floor: f64,
    amplitude: f64,
    k: Option<f64>,
) -> Window {
    let pts = out.poincare.plane_points(model.mesh_frequency_hz);
    let evidence = Evidence {
        attractor_size: amplitude,
        // Rounding of λ (a difference of coordinates of the size of the static deflection).
        accuracy_floor: floor,
        lyapunov_per_period: out.lyapunov.map(|l| l.per_period),
        zero_one_k: k,
    };
    let class = classify(&pts, &evidence, &rs.classify);
    Window {
        out,
        class,
        floor: evidence.accuracy_floor,
        one_period_error: 0.0,
        amplitude,
        k,
        evidence: true,
    }
}

/// Integrates and classifies one window (align + record periods) from `start`.
///
/// With `evidence` the window carries its λ₁ (the tangent integrated alongside, if the
/// settings ask for it) and its 0–1 value K, and a non-periodic window gets its full class
/// (chaotic, quasi-periodic or unresolved). Without, the state alone is integrated and the
/// class is decided by the recurrence only: a P-n is the same P-n (the class of a periodic
/// window does not look at λ₁ or K, [`classify()`]), anything else is `unresolved`. The state
/// trajectory is the same bit for bit either way (the tangent does not feed back into the
/// state, [`crate::integrate::rk4::GearRk4::step_with_tangent`]), so a window run without
/// evidence and again with it gives the same points, statistics and floor.
#[allow(clippy::too_many_arguments)]
pub(crate) fn window(
    model: &Model,
    s: &IntegratorSettings,
    fine: &IntegratorSettings,
    rs: &RegimeSettings,
    start: &State,
    label: &RunLabel,
    earlier: &[f64],
    evidence: bool,
    timeseries: bool,
) -> Result<Window> {
    let w = IntegratorSettings {
        transient_periods: s.lyapunov_align_periods,
        lyapunov: s.lyapunov && evidence,
        record_timeseries: timeseries,
        ..s.clone()
    };
    let out = simulate(model, &w, start, label)?;
    let error = one_period_error(model, s, fine, start, label)?;
    let floor = recurrence_floor(model, s, &out, error);
    let mut w = if evidence {
        classify_window(model, rs, out, floor, earlier)
    } else {
        let amplitude = out.statistics.orbit_amplitude_m(model.mesh_frequency_hz);
        classify_points(model, rs, out, floor, amplitude, None)
    };
    w.one_period_error = error;
    w.evidence = evidence;
    Ok(w)
}

/// The refined re-run of the last two windows from the start of the first of them, without
/// the gap between them: align, then 2R + align recorded periods. Its last R Poincaré points
/// fall at the same times as the final window's; K is computed on all of them. `evidence` as
/// in [`window`]: without it the state alone is integrated and only a periodic class is told.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refined_window(
    model: &Model,
    s: &IntegratorSettings,
    fine: &IntegratorSettings,
    rs: &RegimeSettings,
    start: &State,
    label: &RunLabel,
    floor: f64,
    evidence: bool,
) -> Result<Window> {
    let r = s.record_periods;
    let w = IntegratorSettings {
        transient_periods: s.lyapunov_align_periods,
        record_periods: 2 * r + s.lyapunov_align_periods,
        record_timeseries: false,
        lyapunov: fine.lyapunov && evidence,
        ..fine.clone()
    };
    let mut out = simulate(model, &w, start, label)?;
    let amplitude = out.statistics.orbit_amplitude_m(model.mesh_frequency_hz);
    let k = if evidence {
        zero_one_test(&out.poincare.lambda_m).ok().flatten()
    } else {
        None
    };
    let p = &mut out.poincare;
    let cut = p.len() - r;
    p.period_index.drain(..cut);
    p.states.drain(..cut);
    p.lambda_m.drain(..cut);
    p.lambda_rate_m_per_s.drain(..cut);
    let mut w = classify_points(model, rs, out, floor, amplitude, k);
    w.evidence = evidence;
    Ok(w)
}

/// The accuracy check's verdict on a refined window: the point shift of a P-n in both, and
/// whether the class (and the points within `tolerance`) survived.
pub(crate) fn verdict(
    model: &Model,
    last: &Window,
    fine: &Window,
    tolerance: f64,
) -> (Option<f64>, bool) {
    let point_shift_m = match (last.class.motion, fine.class.motion) {
        (Motion::Periodic(n), Motion::Periodic(m)) if n == m => Some(cycle_distance(
            &last.out.poincare.plane_points(model.mesh_frequency_hz),
            &fine.out.poincare.plane_points(model.mesh_frequency_hz),
            n as usize,
        )),
        _ => None,
    };
    let passed =
        fine.class.motion == last.class.motion && point_shift_m.is_none_or(|d| d <= tolerance);
    (point_shift_m, passed)
}

/// Whether two classified windows show the same attractor.
pub(crate) fn agree(model: &Model, a: &Window, b: &Window) -> bool {
    match (a.class.motion, b.class.motion) {
        (Motion::Periodic(n), Motion::Periodic(m)) if n == m => {
            let pa = a.out.poincare.plane_points(model.mesh_frequency_hz);
            let pb = b.out.poincare.plane_points(model.mesh_frequency_hz);
            cycle_distance(&pa, &pb, n as usize) <= a.class.tolerance.max(b.class.tolerance)
        }
        // Neither class identifies an attractor: two such windows do not agree.
        (Motion::Unresolved, _) | (_, Motion::Unresolved) => false,
        (Motion::Periodic(_), _) | (_, Motion::Periodic(_)) => false,
        (x, y) => x == y,
    }
}
