//! The labelled run integrates the tangent (λ₁) and takes the 0–1 value K only where a label can
//! rest on them (`dynamics::regime`, `run_regime_with`): these tests check that this changes no
//! label and no number it is given with.
//!
//! Cells of the bundled synthetic table's regime map over speed 1000–12000 rpm (24 values) ×
//! pinion support stiffness 5e8–2e9 N/m (8 values), from rest, the default settings (128
//! steps per period, 300 + 100 periods, windows extended up to 10 000 periods): a P3, a P-n
//! found only after the transient was extended and then refused by the accuracy check, and a
//! chaotic cell (the last two windows at the limit carry its λ₁ and K).

use crate::common;

use dynamics::{
    run_regime, run_regime_with, simulate, IntegratorSettings, LabelEvidence, MapAxis, Model,
    ModelParam, Motion, RegimeSettings, RunLabel, NSTATE,
};

fn cell(ix: usize, iy: usize) -> (Model, RunLabel) {
    let xs = MapAxis {
        from: 1000.0,
        to: 12000.0,
        steps: 24,
    }
    .values("x")
    .expect("axis");
    let ys = MapAxis {
        from: 5e8,
        to: 2e9,
        steps: 8,
    }
    .values("y")
    .expect("axis");
    let p = ModelParam::SpeedRpm
        .apply(&common::seed_params(), xs[ix], "x")
        .expect("speed");
    let p = ModelParam::PinionSupportStiffness
        .apply(&p, ys[iy], "y")
        .expect("stiffness");
    let label = RunLabel {
        name: "speed-rpm".into(),
        value: xs[ix],
    };
    (common::model(&p, &common::synthetic_table()), label)
}

/// The tangent does not feed back into the state: with and without it the RK4 run is the same
/// bit for bit (on a chaotic cell with contact loss, so that every branch of the backlash and
/// the saltation at its crossings are met).
#[test]
fn the_tangent_leaves_the_state_trajectory_unchanged_to_the_bit() {
    let (m, label) = cell(13, 3);
    let run = |lyapunov| {
        let s = IntegratorSettings {
            transient_periods: 30,
            record_periods: 50,
            lyapunov,
            ..IntegratorSettings::default()
        };
        simulate(&m, &s, &[0.0; NSTATE], &label).expect("run")
    };
    let (a, b) = (run(true), run(false));
    assert!(a.lyapunov.is_some() && b.lyapunov.is_none());
    assert!(
        a.statistics.contact_loss_fraction > 0.0,
        "the cell must lose contact: {}",
        a.statistics.contact_loss_fraction
    );
    assert_eq!(a.poincare, b.poincare);
    assert_eq!(a.statistics, b.statistics);
    assert_eq!(a.final_state, b.final_state);
}

/// The label, its numbers and the accuracy check are the same with λ₁ and K for every label
/// and with them only where the class needs them; a P-n then has no λ₁, a chaotic label the
/// same λ₁ and K to the bit.
#[test]
fn labels_and_their_numbers_do_not_depend_on_where_the_evidence_is_taken() {
    let rs = RegimeSettings::default();
    let settings = IntegratorSettings::default();
    // (ix, iy, expected label, expected periods before the final record)
    for (ix, iy, motion, used) in [
        (22, 0, Motion::Periodic(3), 420),
        (7, 7, Motion::Unconverged, 780),
        (13, 3, Motion::Chaotic, 9900),
    ] {
        let (m, label) = cell(ix, iy);
        let every = run_regime(&m, &settings, &rs, &[0.0; NSTATE], &label).expect("run");
        let needed = run_regime_with(
            &m,
            &settings,
            &rs,
            &[0.0; NSTATE],
            &label,
            LabelEvidence::NonPeriodic,
        )
        .expect("run");
        let (e, n) = (&every.regime, &needed.regime);
        assert_eq!(e.motion, motion, "cell ({ix}, {iy})");
        assert_eq!(e.transient_periods_used, used, "cell ({ix}, {iy})");
        assert_eq!(n.motion, e.motion);
        assert_eq!(n.window_motion, e.window_motion);
        assert_eq!(n.accuracy, e.accuracy);
        assert_eq!(n.transient_periods_used, e.transient_periods_used);
        assert_eq!(
            n.recurrence_distance_m.to_bits(),
            e.recurrence_distance_m.to_bits()
        );
        assert_eq!(n.accuracy_floor_m, e.accuracy_floor_m);
        assert_eq!(needed.output.poincare, every.output.poincare);
        assert_eq!(needed.output.statistics, every.output.statistics);
        // Every label carries λ₁ under `Every`.
        assert!(e.lyapunov.is_some());
        if matches!(e.window_motion, Motion::Periodic(_)) {
            assert!(n.lyapunov.is_none() && n.zero_one_k.is_none());
        } else {
            assert_eq!(n.lyapunov, e.lyapunov);
            assert_eq!(n.zero_one_k, e.zero_one_k);
        }
        if motion == Motion::Chaotic {
            let l = e.lyapunov.expect("exponent").per_s;
            let k = e.zero_one_k.expect("K");
            // Measured 1168 1/s and K = 0.996 on this cell.
            assert!(l > 100.0 && k > 0.9, "λ₁ = {l} 1/s, K = {k}");
        }
    }
}
