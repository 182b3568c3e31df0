//! The gear's mean contact radius R_g (dynamics::gear_radius): the table's load centre first,
//! the config's value only without one, and an error naming the table and key with neither.

use approx::assert_relative_eq;
use dynamics::{gear_radius, DynamicsSection, GearRadiusSource, StiffnessTable};

const SEED: &str = include_str!("../../examples/seed-helicopter.toml");

fn sections() -> DynamicsSection {
    dynamics::DynamicsSections::from_toml_str(SEED, "cfg.toml")
        .expect("valid")
        .dynamics
}

fn table_with(load_centre_m: Option<f64>, load_centre: Option<Vec<f64>>) -> StiffnessTable {
    let meta = table::TableMeta {
        load_centre_radius_m: load_centre_m,
        ..Default::default()
    };
    let extra = load_centre
        .map(|c| vec![("load_centre_radius_m".to_string(), c)])
        .unwrap_or_default();
    StiffnessTable::new(meta, vec![0.0, 0.25, 0.5, 0.75], vec![1e8; 4], None, extra).expect("table")
}

#[test]
fn r_g_is_the_tables_load_centre_and_the_config_only_without_one() {
    let s = sections();
    // The column's mean over the cycle: (0.20 + 0.21 + 0.22 + 0.21)/4 = 0.21 exactly.
    let t = table_with(None, Some(vec![0.20, 0.21, 0.22, 0.21]));
    let (r, src) = gear_radius(&t, "t.csv", &s, "cfg.toml").expect("from the column");
    assert_relative_eq!(r, 0.21, max_relative = 1e-15);
    assert_eq!(src, GearRadiusSource::TableLoadCentre);
    // Metadata wins over the column.
    let t = table_with(Some(0.2103), Some(vec![0.20; 4]));
    assert_eq!(gear_radius(&t, "t", &s, "c").expect("meta").0, 0.2103);
    // No load centre: the config's value, said so.
    let t = table_with(None, None);
    let (r, src) = gear_radius(&t, "t.csv", &s, "cfg.toml").expect("config");
    assert_eq!((r, src), (0.206, GearRadiusSource::Config));
    // Neither: an error naming the table and the key.
    let none = DynamicsSection {
        gear_mean_contact_radius_m: None,
        ..s
    };
    let e = gear_radius(&t, "t.csv", &none, "cfg.toml")
        .expect_err("no R_g")
        .to_string();
    assert!(
        e.contains("t.csv") && e.contains("gear_mean_contact_radius_m"),
        "{e}"
    );
    // A row without a load centre is refused, not averaged around.
    let t = table_with(None, Some(vec![0.2, 0.0, 0.2, 0.2]));
    assert!(gear_radius(&t, "t.csv", &s, "cfg.toml").is_err());
}
