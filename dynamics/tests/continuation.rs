//! Pseudo-arclength continuation of the seed model's P1 orbit (bundled config and synthetic
//! table) and its located bifurcation points, checked against what does not share the
//! continuation's code: the Floquet multipliers at the located point, a fresh Newton shooting
//! there sampled finely, and a brute-force dopri5 sweep.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;

use dynamics::{
    continue_branches, run_sweep, shoot, BifurcationKind, Branch, ContinuationSettings,
    ContinuationSpec, Integrator, IntegratorSettings, MapSettings, Model, ModelParam, Motion,
    PoincareMap, RegimeSettings, RelativeCoordinates, ShootingSettings, StiffnessTable, SweepPoint,
    SweepSpec,
};

const TABLE: &str = "../examples/seed-helicopter-stiffness-synthetic.csv";

fn table() -> StiffnessTable {
    StiffnessTable::from_csv_path(Path::new(env!("CARGO_MANIFEST_DIR")).join(TABLE))
        .expect("the bundled synthetic table is valid")
}

fn seed_params() -> dynamics::DynamicsParams {
    dynamics::samples::seed_params().expect("the bundled config is valid")
}

fn continue_speed(from: f64, to: f64) -> Branch {
    continue_branches(
        &seed_params(),
        &table(),
        TABLE,
        &ContinuationSpec {
            param: ModelParam::SpeedRpm,
            from,
            to,
            period: Some(1),
        },
        &ContinuationSettings::default(),
    )
    .expect("the branch continues")
    .remove(0)
}

/// Going down from 3760 rpm (where the orbit shot after 300 periods from rest is the P1 that
/// the brute-force sweep follows) the P1 loses stability at a period doubling near 3681 rpm.
#[test]
fn period_doubling_has_a_multiplier_minus_one_and_the_sweep_doubles_within_one_step() {
    let branch = continue_speed(3760.0, 3660.0);
    assert!(branch.complete);
    let pd: Vec<_> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
        .collect();
    assert_eq!(pd.len(), 1, "{:?}", branch.bifurcations);
    let pd = pd[0];
    let p = pd.param_value;
    assert!(p > 3670.0 && p < 3690.0, "PD at {p} rpm");
    // Located to 1e-6 relative in the parameter (the Illinois bracket).
    assert!(pd.bracket <= 1e-6 * p, "bracket {} rpm", pd.bracket);
    // A real multiplier at −1: 1e-4 is what a 1e-7-wide bracket on a multiplier moving
    // O(1) per unit relative parameter leaves, with room for the map's 1e-11 tolerance.
    let nearest = pd
        .point
        .multipliers
        .iter()
        .map(|m| (m.re + 1.0).hypot(m.im))
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "PD at {p} rpm, bracket {:.2e} rpm, min |μ + 1| = {nearest:.2e}",
        pd.bracket
    );
    assert!(nearest <= 1e-4, "min |μ + 1| = {nearest}");
    // The branch is stable above the PD and unstable below.
    let above = branch.points.iter().filter(|q| q.param_value > p + 1.0);
    assert!(above.clone().count() > 3 && above.clone().all(|q| q.stable));
    assert!(branch
        .points
        .iter()
        .filter(|q| q.param_value < p - 1.0)
        .all(|q| !q.stable));

    // The brute-force sweep (existing `bifurcation`, dopri5, each value from the previous
    // final state) in 10 rpm steps from 3760 rpm down: P1 down to the last value above the
    // PD, a period-doubled motion (even period) at the first value below it. Reduced to 9
    // values and 1000 transient periods to keep the test fast; 1000 periods let the
    // slow decay near μ = −1 (|μ| ≈ 0.97 at 3690 rpm) settle.
    let spec = SweepSpec {
        param: ModelParam::SpeedRpm,
        from: 3760.0,
        to: 3680.0,
        steps: 9,
        continuation: true,
        shard: None,
        starts: 1,
    };
    let settings = IntegratorSettings {
        integrator: Integrator::Dopri5,
        transient_periods: 1000,
        lyapunov: false,
        ..IntegratorSettings::default()
    };
    let found = Mutex::new(Vec::new());
    run_sweep(
        &seed_params(),
        &table(),
        TABLE,
        &spec,
        &settings,
        // The labels need two record windows that agree (the transient is extended until
        // they do, up to 3000 periods here); the label is then the checked one.
        &RegimeSettings {
            max_transient_periods: 3000,
            ..RegimeSettings::default()
        },
        &BTreeMap::new(),
        |pt: SweepPoint| found.lock().expect("lock").push((pt.value, pt.motion)),
    )
    .expect("the sweep runs");
    let mut found = found.into_inner().expect("lock");
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    eprintln!("sweep: {found:?}");
    let step = 10.0;
    for (v, m) in &found {
        if *v > p {
            assert_eq!(*m, Motion::Periodic(1), "{v} rpm");
        } else {
            assert!(
                p - v < step,
                "{v} rpm is more than a step below the PD at {p}"
            );
            assert!(
                matches!(m, Motion::Periodic(n) if n % 2 == 0),
                "{v} rpm: {m:?}"
            );
        }
    }
}

/// From 7200 to 7700 rpm the P1 loses stability at a Neimark–Sacker point near 7388 rpm,
/// regains it near 7576 rpm, and its λ_min rises through +b (contact loss ends) near 7615 rpm.
#[test]
fn grazing_touches_the_backlash_and_neimark_sacker_pairs_sit_on_the_unit_circle() {
    let branch = continue_speed(7200.0, 7700.0);
    assert!(branch.complete);
    let kinds: Vec<_> = branch.bifurcations.iter().map(|b| b.kind).collect();
    assert_eq!(
        kinds,
        [
            BifurcationKind::NeimarkSacker,
            BifurcationKind::NeimarkSacker,
            BifurcationKind::Grazing
        ]
    );
    for ns in &branch.bifurcations[..2] {
        let pair = ns
            .point
            .multipliers
            .iter()
            .filter(|m| m.im.abs() > 1e-6)
            .map(|m| (m.abs() - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        // A complex pair on the unit circle, to the same 1e-4 as the PD test.
        eprintln!(
            "NS at {} rpm, ||μ| − 1| = {pair:.2e}, bracket {:.2e}",
            ns.param_value, ns.bracket
        );
        assert!(pair <= 1e-4, "NS at {}: ||μ| − 1| = {pair}", ns.param_value);
        assert!(ns.bracket <= 1e-6 * ns.param_value);
    }
    let gr = &branch.bifurcations[2];
    assert!(
        gr.bracket <= 1e-6 * gr.param_value,
        "grazing at {} rpm: bracket {:.3e} rpm, ψ = {:.3e}",
        gr.param_value,
        gr.bracket,
        gr.test_value
    );
    // Independently: Newton shooting at the located speed from the located point, then
    // 8192 samples of the orbit (the bare minimum sample is within ~1e-12 m of the true one).
    let params = seed_params()
        .with_speed_rpm(gr.param_value, "test")
        .expect("speed");
    let model = Model::new(&params, &table(), TABLE).expect("model");
    let map = PoincareMap::new(&model, MapSettings::default());
    let rc = RelativeCoordinates::new(&model);
    let orbit = shoot(
        &map,
        &rc.reduce(&gr.point.state),
        1,
        &ShootingSettings::default(),
    )
    .expect("the orbit shoots");
    let samples = map.sample(&orbit.state, 1, 8192).expect("samples");
    let lambda_min = samples
        .iter()
        .map(|s| s.lambda_m)
        .fold(f64::INFINITY, f64::min);
    let b = model.half_backlash_m;
    eprintln!(
        "grazing at {} rpm, λ_min − b = {:.2e} m (refined on the branch: {:.2e} m)",
        gr.param_value,
        lambda_min - b,
        gr.point.statistics.lambda_min_m - b
    );
    assert!(
        (lambda_min - b).abs() <= 1e-9,
        "λ_min − b = {:.3e} m",
        lambda_min - b
    );
}

/// Between 5050 and 5150 rpm the P1 branch folds twice (an S: the jump and hysteresis of a
/// backlash gear) near 5085 and 5095 rpm.
#[test]
fn folds_have_a_vertical_tangent_and_a_multiplier_plus_one() {
    let branch = continue_speed(5050.0, 5150.0);
    assert!(branch.complete);
    let folds: Vec<_> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", branch.bifurcations);
    for f in &folds {
        let plus_one = f
            .point
            .multipliers
            .iter()
            .map(|m| (m.re - 1.0).hypot(m.im))
            .fold(f64::INFINITY, f64::min);
        eprintln!(
            "fold at {} rpm: t_s = {:.2e}, min |μ − 1| = {plus_one:.2e}, bracket {:.2e} rpm",
            f.param_value, f.point.tangent_param, f.bracket
        );
        // The tangent's parameter component is the located zero (the σ-bracket of 1e-7 on a
        // component that turns O(1) per unit arclength); the multiplier +1 comes from Φ alone,
        // an independent witness of the same fold, to the 1e-4 of the other tests.
        assert!(
            f.point.tangent_param.abs() <= 1e-5,
            "t_s = {}",
            f.point.tangent_param
        );
        assert!(plus_one <= 1e-4, "min |μ − 1| = {plus_one}");
        assert!(f.bracket <= 1e-6 * f.param_value);
    }
    // The branch passes the upper fold going up, comes back below the lower one and goes on:
    // the speeds between the folds are covered three times.
    let (lo, hi) = (
        folds[0].param_value.min(folds[1].param_value),
        folds[0].param_value.max(folds[1].param_value),
    );
    let mid = 0.5 * (lo + hi);
    let crossings = branch
        .points
        .windows(2)
        .filter(|w| (w[0].param_value - mid) * (w[1].param_value - mid) < 0.0)
        .count();
    assert_eq!(crossings, 3);
}
