//! Two-parameter continuation of codimension-1 points (`dynamics::continue_curve`) on the seed
//! config and synthetic table, against the points that one-parameter continuations locate
//! independently on rows of the plane (a different extended system: the branch's own
//! arclength and the Illinois iteration on a test-function sign change).
//!
//! Cost: the four tests take 38 s at a load average of 8–10 on 2 cores (96 s at 16–18) with
//! the default map settings (dopri5, rtol 1e-11); no reduced accuracy was needed, the boxes
//! are kept small instead (a few per cent of a parameter, ≤ 25 points per curve).

use std::path::Path;
use std::time::Instant;

use dynamics::{
    continue_branches, continue_curve, curve_points_at_y, shoot, BifurcationKind, BifurcationPoint,
    ContinuationSettings, ContinuationSpec, ContinuedCurve, CurveCondition, CurvePlane, CurveSeed,
    CurveSettings, DynamicsParams, MapSettings, Model, ModelParam, PoincareMap,
    RelativeCoordinates, ShootingSettings, StiffnessTable,
};

const TABLE: &str = "../examples/seed-helicopter-stiffness-synthetic.csv";

fn table() -> StiffnessTable {
    StiffnessTable::from_csv_path(Path::new(env!("CARGO_MANIFEST_DIR")).join(TABLE))
        .expect("the bundled synthetic table is valid")
}

fn seed() -> DynamicsParams {
    dynamics::samples::seed_params().expect("the bundled config is valid")
}

/// The located points of `kind` of the period-1 branch continued in `param` over [from, to].
fn located(
    params: &DynamicsParams,
    table: &StiffnessTable,
    param: ModelParam,
    (from, to): (f64, f64),
    kind: BifurcationKind,
) -> Vec<BifurcationPoint> {
    let branches = continue_branches(
        params,
        table,
        TABLE,
        &ContinuationSpec {
            param,
            from,
            to,
            period: Some(1),
        },
        &ContinuationSettings::default(),
    )
    .expect("the branch continues");
    branches[0]
        .bifurcations
        .iter()
        .filter(|e| e.kind == kind)
        .cloned()
        .collect()
}

fn print_curve(curve: &ContinuedCurve) {
    for p in &curve.points {
        eprintln!(
            "  {:.4}, {:.6e}  ψ = {:.1e}  residual {:.1e}  max|μ| = {:.6}",
            p.x, p.y, p.test_residual, p.newton_residual, p.max_abs_multiplier
        );
    }
    eprintln!(
        "  {} points, ends {:?} / {:?}",
        curve.points.len(),
        curve.start,
        curve.finish
    );
}

/// The distance of the multiplier nearest `target` (±1) from it.
fn nearest(p: &dynamics::ContinuedPoint, target: f64) -> f64 {
    p.multipliers
        .iter()
        .map(|m| (m.re - target).hypot(m.im))
        .fold(f64::INFINITY, f64::min)
}

/// The PD that continuation in e_a locates at 7800 rpm (e_a* ≈ 24.38 µm), continued in (speed,
/// e_a) over e_a*·[0.97, 1.03] × [7650, 7950] rpm, passes through the PD points that
/// continuation in speed locates on the rows e_a*·0.985 and e_a*·1.015 (7744.8 and 7854.2 rpm).
///
/// Tolerance: a row point is located to its Illinois bracket (the `bracket` it reports, at most
/// 10⁻⁷ of the 7650 rpm start); the curve's points solve ψ = g(Φ + I) to 10⁻⁹ and the orbit to
/// 10⁻¹⁰, an x error of |ψ|/|∂ψ/∂x| ≲ 10⁻⁶ rpm here: asserted |Δx| ≤ bracket + 10⁻⁵ rpm
/// (measured: 8.4·10⁻⁶ rpm against a bracket of 1.8·10⁻⁴, and 4·10⁻¹¹ rpm against 1.8·10⁻⁹).
/// Every curve point also has a multiplier within 10⁻⁶ of −1 (from Φ alone, not from ψ).
#[test]
fn the_period_doubling_curve_passes_through_the_points_located_on_neighbouring_rows() {
    let started = Instant::now();
    let table = table();
    let at_7800 = seed().with_speed_rpm(7800.0, "test").expect("speed");
    let pd = located(
        &at_7800,
        &table,
        ModelParam::StaticTeAmplitudeM,
        (0.0, 3e-5),
        BifurcationKind::PeriodDoubling,
    );
    let pd = &pd[0];
    let ea = pd.param_value;
    assert!((ea - 24.3819e-6).abs() < 1e-9, "e_a* = {ea:e} m");
    let plane = CurvePlane {
        params: &at_7800,
        table: &table,
        source: TABLE,
        x_param: ModelParam::SpeedRpm,
        y_param: ModelParam::StaticTeAmplitudeM,
        x_range: (7650.0, 7950.0),
        y_range: (0.97 * ea, 1.03 * ea),
    };
    let settings = CurveSettings::default();
    let curve = continue_curve(
        &plane,
        &CurveSeed {
            condition: CurveCondition::PeriodDoubling,
            period_mesh_cycles: 1,
            state: pd.point.state,
            x: 7800.0,
            y: ea,
        },
        &settings,
    )
    .expect("the PD curve continues");
    eprintln!("PD curve ({:.1} s):", started.elapsed().as_secs_f64());
    print_curve(&curve);
    for p in &curve.points {
        assert!(p.test_residual.abs() <= settings.test_tolerance);
        assert!(
            nearest(p, -1.0) <= 1e-6,
            "at ({}, {:e}) min |μ + 1| = {:e}",
            p.x,
            p.y,
            nearest(p, -1.0)
        );
    }
    for f in [0.985, 1.015] {
        let params = ModelParam::StaticTeAmplitudeM
            .apply(&at_7800, f * ea, "test")
            .expect("in range");
        let row = located(
            &params,
            &table,
            ModelParam::SpeedRpm,
            (7650.0, 7950.0),
            BifurcationKind::PeriodDoubling,
        );
        assert_eq!(row.len(), 1, "{row:?}");
        let on_curve = curve_points_at_y(&plane, &curve, f * ea, &settings).expect("crossing");
        assert_eq!(on_curve.len(), 1);
        let dx = on_curve[0].x - row[0].param_value;
        eprintln!(
            "row e_a = {:e}: one-parameter PD {:.5} rpm (bracket {:.1e}), curve {:.5} rpm, Δ = {dx:.2e} rpm",
            f * ea,
            row[0].param_value,
            row[0].bracket,
            on_curve[0].x
        );
        assert!(dx.abs() <= row[0].bracket + 1e-5, "Δx = {dx} rpm");
    }
    eprintln!("total {:.1} s", started.elapsed().as_secs_f64());
}

/// The S of the P1 branch between 5050 and 5150 rpm (two folds near 5085 and 5095 rpm, the jump
/// and hysteresis of a backlash gear), each fold continued in (speed, mesh damping ratio ζ_m)
/// from the seed's ζ_m = 0.03: the two fold curves pass through the four folds that
/// continuation in speed locates at ζ_m = 0.025 and 0.035, one curve through each upper and
/// one through each lower fold. (Issue 9 asks for a single-DOF backlash oscillator here; the
/// crate has no such sample, so the seed model's own S-shaped branch is used.)
///
/// Tolerance as in the PD test: |Δx| ≤ the row fold's bracket + 10⁻⁵ rpm (measured: 6·10⁻⁹,
/// 8·10⁻⁸, 3·10⁻¹² and 9·10⁻¹¹ rpm); every curve point has a multiplier within 10⁻⁶ of +1
/// (from Φ alone).
#[test]
fn the_fold_curves_pass_through_the_folds_located_at_other_damping_ratios() {
    let started = Instant::now();
    let table = table();
    let params = seed();
    let folds = located(
        &params,
        &table,
        ModelParam::SpeedRpm,
        (5050.0, 5150.0),
        BifurcationKind::Fold,
    );
    assert_eq!(folds.len(), 2, "{folds:?}");
    let plane = CurvePlane {
        params: &params,
        table: &table,
        source: TABLE,
        x_param: ModelParam::SpeedRpm,
        y_param: ModelParam::MeshDampingRatio,
        x_range: (5000.0, 5200.0),
        y_range: (0.02, 0.04),
    };
    let settings = CurveSettings::default();
    let curves: Vec<ContinuedCurve> = folds
        .iter()
        .map(|f| {
            continue_curve(
                &plane,
                &CurveSeed {
                    condition: CurveCondition::Fold,
                    period_mesh_cycles: 1,
                    state: f.point.state,
                    x: f.param_value,
                    y: params.mesh_damping_ratio,
                },
                &settings,
            )
            .expect("the fold curve continues")
        })
        .collect();
    for (k, c) in curves.iter().enumerate() {
        eprintln!("fold curve {k} from {:.4} rpm:", folds[k].param_value);
        print_curve(c);
        for p in &c.points {
            assert!(p.test_residual.abs() <= settings.test_tolerance);
            assert!(
                nearest(p, 1.0) <= 1e-6,
                "at ({}, {}) min |μ − 1| = {:e}",
                p.x,
                p.y,
                nearest(p, 1.0)
            );
        }
    }
    for zeta in [0.025, 0.035] {
        let p = ModelParam::MeshDampingRatio
            .apply(&params, zeta, "test")
            .expect("in range");
        let mut row = located(
            &p,
            &table,
            ModelParam::SpeedRpm,
            (5000.0, 5200.0),
            BifurcationKind::Fold,
        );
        assert_eq!(row.len(), 2, "ζ_m = {zeta}: {row:?}");
        row.sort_by(|a, b| a.param_value.total_cmp(&b.param_value));
        // Curve k was seeded at fold k of ζ_m = 0.03 (folds[0] the upper, reached first going up).
        for (k, c) in curves.iter().enumerate() {
            let on_curve = curve_points_at_y(&plane, c, zeta, &settings).expect("crossing");
            assert_eq!(on_curve.len(), 1, "curve {k} at ζ_m = {zeta}");
            let upper = folds[k].param_value > folds[1 - k].param_value;
            let r = &row[usize::from(upper)];
            let dx = on_curve[0].x - r.param_value;
            eprintln!(
                "ζ_m = {zeta}: one-parameter fold {:.6} rpm (bracket {:.1e}), curve {k} {:.6} rpm, Δ = {dx:.1e} rpm",
                r.param_value, r.bracket, on_curve[0].x
            );
            assert!(dx.abs() <= r.bracket + 1e-5, "Δx = {dx} rpm");
        }
    }
    eprintln!("total {:.1} s", started.elapsed().as_secs_f64())
}

/// The grazing where the P1 orbit's λ_min rises through +b near 7615 rpm (contact loss ends),
/// continued in (speed, ζ_m) from the seed's ζ_m = 0.03: the curve passes through the grazings
/// that continuation in speed locates at ζ_m = 0.028 and 0.032, and on it λ_min = b.
///
/// Tolerance: |Δx| ≤ the row grazing's bracket + 10⁻⁴ rpm (ψ = (λ_min − b)/b is solved to
/// 10⁻⁹, and λ_min is the parabola-refined extreme of 1024 samples per period on both sides).
/// Measured: 5.7·10⁻⁷ rpm at ζ_m = 0.028; at 0.032 the row's own location stopped with a
/// bracket of 0.41 rpm (its corrector failed inside the bracket, which it reports) and the
/// curve's point lies 0.019 rpm from it; so each curve point at a row is also checked
/// independently: Newton shooting afresh at its (speed, ζ_m) from its state, then 8192 bare
/// samples of the orbit: |λ_min − b| ≤ 10⁻⁹ m, as the one-parameter grazing test asserts
/// (measured 2.8·10⁻¹² and 2.9·10⁻¹³ m).
#[test]
fn the_grazing_curve_passes_through_the_grazings_located_at_other_damping_ratios() {
    let started = Instant::now();
    let table = table();
    let params = seed();
    let range = (7590.0, 7650.0);
    let grazing = |p: &DynamicsParams| {
        let g = located(
            p,
            &table,
            ModelParam::SpeedRpm,
            range,
            BifurcationKind::Grazing,
        );
        assert_eq!(g.len(), 1, "{g:?}");
        assert_eq!(g[0].detail, "lambda_min = +b");
        g[0].clone()
    };
    let g0 = grazing(&params);
    let plane = CurvePlane {
        params: &params,
        table: &table,
        source: TABLE,
        x_param: ModelParam::SpeedRpm,
        y_param: ModelParam::MeshDampingRatio,
        x_range: (7550.0, 7700.0),
        y_range: (0.027, 0.033),
    };
    let settings = CurveSettings::default();
    let condition = CurveCondition::of_located(g0.kind, g0.detail).expect("a grazing");
    let curve = continue_curve(
        &plane,
        &CurveSeed {
            condition,
            period_mesh_cycles: 1,
            state: g0.point.state,
            x: g0.param_value,
            y: params.mesh_damping_ratio,
        },
        &settings,
    )
    .expect("the grazing curve continues");
    eprintln!("grazing curve ({:.1} s):", started.elapsed().as_secs_f64());
    print_curve(&curve);
    for zeta in [0.028, 0.032] {
        let p = ModelParam::MeshDampingRatio
            .apply(&params, zeta, "test")
            .expect("in range");
        let row = grazing(&p);
        let on_curve = curve_points_at_y(&plane, &curve, zeta, &settings).expect("crossing");
        assert_eq!(on_curve.len(), 1);
        let dx = on_curve[0].x - row.param_value;
        eprintln!(
            "ζ_m = {zeta}: one-parameter grazing {:.6} rpm (bracket {:.1e}), curve {:.6} rpm, Δ = {dx:.1e} rpm",
            row.param_value, row.bracket, on_curve[0].x
        );
        assert!(dx.abs() <= row.bracket + 1e-4, "Δx = {dx} rpm");
        let q = ModelParam::SpeedRpm
            .apply(&p, on_curve[0].x, "test")
            .expect("speed");
        let model = Model::new(&q, &table, TABLE).expect("model");
        let map = PoincareMap::new(&model, MapSettings::default());
        let rc = RelativeCoordinates::new(&model);
        let orbit = shoot(
            &map,
            &rc.reduce(&on_curve[0].state),
            1,
            &ShootingSettings::default(),
        )
        .expect("the orbit shoots");
        let lambda_min = map
            .sample(&orbit.state, 1, 8192)
            .expect("samples")
            .iter()
            .map(|s| s.lambda_m)
            .fold(f64::INFINITY, f64::min);
        let gap = lambda_min - model.half_backlash_m;
        eprintln!("  fresh shooting there: λ_min − b = {gap:.2e} m");
        assert!(gap.abs() <= 1e-9, "λ_min − b = {gap:e} m");
    }
    eprintln!("total {:.1} s", started.elapsed().as_secs_f64())
}

/// The Neimark–Sacker point where the P1 orbit loses stability near 7388 rpm (a complex pair
/// through the unit circle), continued in (speed, ζ_m) from the seed's ζ_m = 0.03: the curve
/// passes through the Neimark–Sacker points that continuation in speed locates at ζ_m = 0.028
/// and 0.032 (ψ = |μ_c|² − 1 here, the one-parameter test the bialternate product
/// Re ∏_{i<j}(μᵢμⱼ − 1)). Tolerance: |Δx| ≤ the row point's bracket + 10⁻⁵ rpm (measured
/// 1.1·10⁻⁷ and 1.6·10⁻⁷ rpm).
#[test]
fn the_neimark_sacker_curve_passes_through_the_points_located_at_other_damping_ratios() {
    let started = Instant::now();
    let table = table();
    let params = seed();
    let range = (7300.0, 7450.0);
    let first_ns = |p: &DynamicsParams| {
        let ns = located(
            p,
            &table,
            ModelParam::SpeedRpm,
            range,
            BifurcationKind::NeimarkSacker,
        );
        assert_eq!(ns.len(), 1, "{ns:?}");
        ns[0].clone()
    };
    let ns0 = first_ns(&params);
    let plane = CurvePlane {
        params: &params,
        table: &table,
        source: TABLE,
        x_param: ModelParam::SpeedRpm,
        y_param: ModelParam::MeshDampingRatio,
        x_range: range,
        y_range: (0.027, 0.033),
    };
    let settings = CurveSettings::default();
    let curve = continue_curve(
        &plane,
        &CurveSeed {
            condition: CurveCondition::NeimarkSacker,
            period_mesh_cycles: 1,
            state: ns0.point.state,
            x: ns0.param_value,
            y: params.mesh_damping_ratio,
        },
        &settings,
    )
    .expect("the Neimark–Sacker curve continues");
    eprintln!("NS curve ({:.1} s):", started.elapsed().as_secs_f64());
    print_curve(&curve);
    for zeta in [0.028, 0.032] {
        let p = ModelParam::MeshDampingRatio
            .apply(&params, zeta, "test")
            .expect("in range");
        let row = first_ns(&p);
        let on_curve = curve_points_at_y(&plane, &curve, zeta, &settings).expect("crossing");
        assert_eq!(on_curve.len(), 1);
        let dx = on_curve[0].x - row.param_value;
        eprintln!(
            "ζ_m = {zeta}: one-parameter NS {:.6} rpm (bracket {:.1e}), curve {:.6} rpm, Δ = {dx:.1e} rpm",
            row.param_value, row.bracket, on_curve[0].x
        );
        assert!(dx.abs() <= row.bracket + 1e-5, "Δx = {dx} rpm");
    }
    eprintln!("total {:.1} s", started.elapsed().as_secs_f64())
}
