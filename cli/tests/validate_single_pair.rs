//! Tests of `cli::commands::validate`.

use cli::commands::validate::*;
use config::ConfigFile;
use std::path::Path;
use table::{StiffnessTable, TableMeta};

/// The definition is `fem::single_pair` (tested there); here: a table without a
/// single-pair position is an error that says what to do, not a silent number.
#[test]
fn single_pair_stiffness_from_a_table() {
    let t = StiffnessTable::new(
        TableMeta::default(),
        vec![0.0, 0.5],
        vec![4e8, 4.2e8],
        None,
        vec![("pairs_in_contact".into(), vec![2.0, 2.0])],
    )
    .expect("table");
    let e = single_pair_from_table(&t)
        .expect_err("no single pair")
        .to_string();
    assert!(e.contains("--positions"), "{e}");
    let t = StiffnessTable::new(
        TableMeta::default(),
        vec![0.0, 0.5],
        vec![4e8, 2.5e8],
        None,
        vec![],
    )
    .expect("table");
    assert_eq!(single_pair_from_table(&t).expect("single").0, 2.5e8);
}

#[test]
fn bad_config_extras_name_the_file_and_key() {
    let dir = std::env::temp_dir().join(format!("facegear-validate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("bad.toml");
    let spur = include_str!("../../examples/spur-validation.toml");
    let read = |path: &Path| -> anyhow::Result<ConfigExtras> { extras(&ConfigFile::read(path)?) };
    std::fs::write(
        &path,
        spur.replace("bore_radius_ratio = 0.5", "bore_radius_ratio = 1.5"),
    )
    .expect("write");
    let err = read(&path).expect_err("out of range");
    let msg = format!("{err:#}");
    assert!(
        msg.contains("bad.toml") && msg.contains("bore_radius_ratio"),
        "{msg}"
    );
    std::fs::write(
        &path,
        spur.replace("pinion_torque_n_m = 500.0", "pinion_torque_n_m = \"a lot\""),
    )
    .expect("write");
    let msg = format!("{:#}", read(&path).expect_err("not a number"));
    assert!(msg.contains("pinion_torque_n_m"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}
