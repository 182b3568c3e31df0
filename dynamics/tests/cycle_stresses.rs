//! The contact pressure over the mesh cycle (dynamics::cycle_stresses): it scales with the root
//! of the force, and needs the force column and valid values.

use dynamics::cycle_stresses::{
    PressurePerRootForce, CONTACT_PRESSURE_COLUMN, NORMAL_FORCE_COLUMN,
};
use dynamics::{CycleStresses, DynamicsError, StiffnessTable};

fn table(columns: Vec<(String, Vec<f64>)>) -> StiffnessTable {
    let n = columns[0].1.len();
    StiffnessTable::new(
        table::TableMeta::default(),
        (0..n).map(|i| i as f64 / n as f64).collect(),
        vec![5e8; n],
        None,
        columns,
    )
    .expect("table")
}

/// At a table row's phase the pressure is the row's at the row's force and scales as √F:
/// four times the force, twice the pressure (exact up to rounding).
#[test]
fn pressure_scales_with_the_root_of_the_force() {
    let t = table(vec![
        (
            CONTACT_PRESSURE_COLUMN.into(),
            vec![1.0e9, 1.2e9, 0.8e9, 1.0e9],
        ),
        (NORMAL_FORCE_COLUMN.into(), vec![1e4, 2e4, 1e4, 1e4]),
    ]);
    let q = PressurePerRootForce::from_table(&t, "t")
        .expect("ok")
        .expect("pressure");
    assert!((q.pressure_pa(0.25, 2e4) / 1.2e9 - 1.0).abs() < 1e-14);
    assert!((q.pressure_pa(0.25, 8e4) / 2.4e9 - 1.0).abs() < 1e-14);
    assert_eq!(q.pressure_pa(0.25, 0.0), 0.0);
    assert_eq!(q.pressure_pa(0.25, -5e3), 0.0);
    // The dynamic maximum over a record: the largest of q(φ)·√F.
    let s = CycleStresses::from_table(&t, "t")
        .expect("ok")
        .expect("columns");
    assert!(!s.has_root_stress() && s.has_contact_pressure());
    let d = s.dynamic_max(&[0.0, 0.25e-3, 0.5e-3], &[1e4, 4.5e4, 1e4], 1000.0);
    assert_eq!(d.root_stress_pinion_pa, None);
    let expected = 1.2e9 * (4.5e4f64 / 2e4).sqrt();
    let got = d.contact_pressure_pa.expect("pressure");
    assert!((got / expected - 1.0).abs() < 1e-14, "{got} {expected}");
}

#[test]
fn a_pressure_column_needs_the_force_and_valid_values() {
    // An analytic table: the pressure without the force cannot be scaled.
    let t = table(vec![(CONTACT_PRESSURE_COLUMN.into(), vec![1e9; 3])]);
    assert!(PressurePerRootForce::from_table(&t, "t")
        .expect("ok")
        .is_none());
    let t = table(vec![
        (CONTACT_PRESSURE_COLUMN.into(), vec![1e9, -1.0, 1e9]),
        (NORMAL_FORCE_COLUMN.into(), vec![1e4; 3]),
    ]);
    assert!(matches!(
        PressurePerRootForce::from_table(&t, "t"),
        Err(DynamicsError::ConfigOutOfRange { .. })
    ));
    let t = table(vec![("something_else".into(), vec![1.0; 3])]);
    assert!(CycleStresses::from_table(&t, "t").expect("ok").is_none());
}
