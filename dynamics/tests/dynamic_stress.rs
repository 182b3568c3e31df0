//! The dynamic root stress (dynamics::dynamic_stress): the stress per force read at the mesh
//! phase over the table's cycles and scaled by the dynamic force; tables without stress columns
//! have none, partial ones are refused.

use dynamics::dynamic_stress::StressPerForce;
use dynamics::{DynamicsError, StiffnessTable};

fn table(stress: [Vec<f64>; 2], w: Vec<f64>) -> StiffnessTable {
    let n = w.len();
    StiffnessTable::new(
        table::TableMeta::default(),
        (0..n).map(|i| i as f64 / n as f64).collect(),
        vec![5e8; n],
        None,
        vec![
            ("root_stress_pinion_pa".into(), stress[0].clone()),
            ("root_stress_gear_pa".into(), stress[1].clone()),
            ("normal_force_n".into(), w),
        ],
    )
    .expect("table")
}

/// A constant stress per force: σ_dyn,max = s·max F exactly, and at the static force the
/// dynamic factor is 1.
#[test]
fn constant_stress_per_force_scales_the_largest_force() {
    let t = table([vec![300e6; 4], vec![200e6; 4]], vec![1e4; 4]);
    let s = StressPerForce::from_table(&t, "t")
        .expect("ok")
        .expect("columns");
    let ts: Vec<f64> = (0..100).map(|i| i as f64 * 1e-4).collect();
    let f: Vec<f64> = ts
        .iter()
        .map(|t| 1e4 * (1.0 + 0.5 * (900.0 * t).sin()))
        .collect();
    let fmax = f.iter().copied().fold(0.0, f64::max);
    let d = s.dynamic_max(&ts, &f, 1000.0);
    // s = 3e4 and 2e4 Pa/N exactly; the products are round-off only.
    assert!((d.max_pa[0] / (3e4 * fmax) - 1.0).abs() < 1e-14);
    assert!((d.max_pa[1] / (2e4 * fmax) - 1.0).abs() < 1e-14);
    assert!((d.dynamic_factor[0] - fmax / 1e4).abs() < 1e-12);
    let st = s.dynamic_max(&ts, &vec![1e4; ts.len()], 1000.0);
    assert!((st.dynamic_factor[0] - 1.0).abs() < 1e-14);
}

/// The phase is f_m t modulo the table's cycles: a force pulse at t = 0.25/f_m meets s at phase 0.25.
#[test]
fn the_stress_per_force_is_read_at_the_mesh_phase() {
    let t = table(
        [vec![100e6, 400e6, 100e6, 100e6], vec![1e6; 4]],
        vec![1e4, 2e4, 1e4, 1e4],
    );
    let s = StressPerForce::from_table(&t, "t")
        .expect("ok")
        .expect("columns");
    // Phase 0.25: 400e6 / 2e4 = 2e4 Pa/N; a force of 3e4 N there gives 6e8 Pa, one period on.
    let d = s.dynamic_max(&[1.25e-3], &[3e4], 1000.0);
    assert!((d.max_pa[0] - 6e8).abs() < 1e-3);
    assert!((s.at_phase(0.125)[0] - 0.5 * (1e4 + 2e4)).abs() < 1e-9);
}

/// A table over 2 cycles (`cycles: 2`, phases in [0, 2)): read periodically over 2, so the
/// second cycle's stress is seen in the second mesh period, not the first one's again.
#[test]
fn a_multi_cycle_table_is_read_over_its_cycles() {
    let phases = vec![0.0, 0.5, 1.0, 1.5];
    let t = StiffnessTable::new(
        table::TableMeta {
            cycles: 2,
            ..Default::default()
        },
        phases,
        vec![5e8; 4],
        None,
        vec![
            ("root_stress_pinion_pa".into(), vec![1e8, 1e8, 5e8, 1e8]),
            ("root_stress_gear_pa".into(), vec![1e8; 4]),
            ("normal_force_n".into(), vec![1e4; 4]),
        ],
    )
    .expect("a two-cycle table");
    let s = StressPerForce::from_table(&t, "t")
        .expect("ok")
        .expect("columns");
    // f_m = 1000 Hz: t = 1.0e-3 s is phase 1.0 (the second cycle's peak), 3.0e-3 s phase 3
    // ≡ 1 again, 2.0e-3 s phase 2 ≡ 0.
    assert!((s.at_phase(1.0)[0] - 5e4).abs() < 1e-9);
    let d = s.dynamic_max(&[1.0e-3], &[1e4], 1000.0);
    assert!((d.max_pa[0] - 5e8).abs() < 1e-3, "{}", d.max_pa[0]);
    let d = s.dynamic_max(&[3.0e-3], &[1e4], 1000.0);
    assert!((d.max_pa[0] - 5e8).abs() < 1e-3, "{}", d.max_pa[0]);
    let d = s.dynamic_max(&[2.0e-3], &[1e4], 1000.0);
    assert!((d.max_pa[0] - 1e8).abs() < 1e-3, "{}", d.max_pa[0]);
}

#[test]
fn tables_without_stress_have_none_and_partial_ones_are_refused() {
    let t = StiffnessTable::new(
        table::TableMeta::default(),
        vec![0.0, 0.5],
        vec![1e8, 2e8],
        None,
        vec![],
    )
    .expect("table");
    assert!(StressPerForce::from_table(&t, "t").expect("ok").is_none());
    let mut t2 = table([vec![1.0; 2], vec![1.0; 2]], vec![1.0; 2]);
    t2.extra_columns.pop();
    assert!(matches!(
        StressPerForce::from_table(&t2, "t"),
        Err(DynamicsError::TableMissingColumn { .. })
    ));
    let t3 = table([vec![1.0; 2], vec![1.0; 2]], vec![1.0, 0.0]);
    assert!(StressPerForce::from_table(&t3, "t").is_err());
}
