//! Bifurcation curves in (speed, static-TE amplitude) on the seed config and synthetic table,
//! against the period doubling that a continuation in the *other* parameter locates: at
//! 7800 rpm the P1 orbit doubles at e_a* (continued in e_a from 0); the curve traced by
//! continuation in speed at the rows e_a*·(0.985, 1, 1.015) must cross the row y = e_a* at
//! 7800 rpm, and its three points must be linked into one curve.

use std::path::Path;

use dynamics::{
    bifurcation_curves, continue_branches, BifurcationKind, ContinuationSettings, ContinuationSpec,
    CurveRowInput, DynamicsParams, ModelParam, StiffnessTable,
};

const TABLE: &str = "../examples/seed-helicopter-stiffness-synthetic.csv";

fn table() -> StiffnessTable {
    StiffnessTable::from_csv_path(Path::new(env!("CARGO_MANIFEST_DIR")).join(TABLE))
        .expect("the bundled synthetic table is valid")
}

fn seed() -> DynamicsParams {
    dynamics::samples::seed_params().expect("the bundled config is valid")
}

/// The two continuations locate their points to |Δp|/p ≤ 1e-7 (the default location
/// tolerance); the speed of the curve at e_a* then matches 7800 rpm to the speed bracket plus
/// what the e_a bracket moves it, ∂n/∂e_a·δe_a, both below 1e-6 relative: asserted 0.01 rpm.
#[test]
fn the_period_doubling_curve_in_speed_passes_through_the_point_located_in_amplitude() {
    let table = table();
    let at_7800 = seed().with_speed_rpm(7800.0, "test").expect("speed");
    let settings = ContinuationSettings::default();
    let branches = continue_branches(
        &at_7800,
        &table,
        TABLE,
        &ContinuationSpec {
            param: ModelParam::StaticTeAmplitudeM,
            from: 0.0,
            to: 3e-5,
            period: Some(1),
        },
        &settings,
    )
    .expect("the amplitude branch continues");
    let pd = branches[0]
        .bifurcations
        .iter()
        .find(|e| e.kind == BifurcationKind::PeriodDoubling)
        .expect("a period doubling in e_a");
    let ea = pd.param_value;
    let params: Vec<DynamicsParams> = [0.985, 1.0, 1.015]
        .iter()
        .map(|f| {
            ModelParam::StaticTeAmplitudeM
                .apply(&at_7800, f * ea, "test")
                .expect("in range")
        })
        .collect();
    let rows: Vec<CurveRowInput<'_>> = params
        .iter()
        .map(|p| CurveRowInput {
            y: p.static_te_amplitude_m,
            params: p,
            table: &table,
            source: TABLE,
            start_x: None,
        })
        .collect();
    let curves = bifurcation_curves(
        ModelParam::SpeedRpm,
        7500.0,
        8100.0,
        Some(1),
        &rows,
        &settings,
    )
    .expect("curves");
    for p in &curves.points {
        eprintln!(
            "curve {} {} ({}) P{}: {:.4} rpm at e_a = {:e} m (bracket {:.1e} rpm)",
            p.curve,
            p.kind.name(),
            p.detail,
            p.period_mesh_cycles,
            p.x,
            p.y,
            p.bracket_x
        );
    }
    for r in &curves.rows {
        assert!(r.error.is_none(), "row {:e}: {:?}", r.y, r.error);
    }
    let pd_points: Vec<_> = curves
        .points
        .iter()
        .filter(|p| p.kind == BifurcationKind::PeriodDoubling && p.period_mesh_cycles == 1)
        .collect();
    let at_star: Vec<_> = pd_points.iter().filter(|p| p.y == ea).collect();
    assert_eq!(
        at_star.len(),
        1,
        "one P1 period doubling at e_a*: {at_star:?}"
    );
    let x = at_star[0].x;
    assert!((x - 7800.0).abs() <= 0.01, "PD at {x} rpm, e_a* = {ea:e} m");
    // The PD points of the three rows on one curve.
    let id = at_star[0].curve;
    let on_curve = pd_points.iter().filter(|p| p.curve == id).count();
    assert_eq!(on_curve, 3, "{pd_points:?}");
}
