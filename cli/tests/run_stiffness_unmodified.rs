//! Tests of `cli::run_stiffness`.

use cli::commands::stiffness::StiffnessMethod;
use cli::run_stiffness::*;
use config::ConfigFile;
use std::path::Path;

/// The unmodified copy of the relieved example is the nominal design, every other key kept.
#[test]
fn the_unmodified_copy_drops_the_modification_only() {
    let text = include_str!("../../examples/seed-helicopter-relieved.toml");
    let copy = without_modification(text, "relieved.toml").expect("TOML");
    assert!(!copy.contains("[modification") && !copy.contains("tip_relief_m"));
    let back = ConfigFile::from_text(&copy, Path::new("copy.toml")).expect("valid");
    assert!(!back.has_modification());
    let relieved = ConfigFile::from_text(text, Path::new("relieved.toml")).expect("valid");
    let (geometry::Design::FaceGear(a), geometry::Design::FaceGear(b)) =
        (back.design(), relieved.design())
    else {
        panic!("face-gear designs")
    };
    assert!(a.pinion_modification.is_none() && !b.pinion_modification.is_none());
    assert_eq!(a.misalignment, b.misalignment);
    assert_eq!(a.face_gear.inner_radius_m, b.face_gear.inner_radius_m);
}

/// A float below 5 µm was once named `float0.00mm` like the standard mesh and overwrote
/// its table. Now the stage hands over the tables it wrote with their paths: 3 µm and 0 are
/// two files, each holding its own float; an unfloated design is one table used as both.
/// The table handed over in memory is the file's table exactly (round-trip decimals), so
/// the later stages see what a reader of the folder sees. (Analytic method, 8 positions:
/// milliseconds; the naming does not depend on the method.)
#[test]
fn a_float_of_3_um_and_the_standard_mesh_are_two_tables() {
    let config = ConfigFile::read(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/seed-helicopter.toml"
    )))
    .expect("the example");
    let dir = tempfile::tempdir().expect("temp dir");
    let (standard, floated) = stiffness_stage(
        &config,
        0.003,
        Some(8),
        StiffnessMethod::Analytic,
        &dir.path().join("stiffness"),
    )
    .expect("stage");
    assert_ne!(standard.path, floated.path);
    let s = table::StiffnessTable::from_csv_path(&standard.path).expect("standard table");
    let f = table::StiffnessTable::from_csv_path(&floated.path).expect("floated table");
    assert_eq!(
        s, standard.table,
        "the standard table in memory is its file's"
    );
    assert_eq!(
        f, floated.table,
        "the floated table in memory is its file's"
    );
    assert_eq!(s.meta.float_offset_m, Some(0.0));
    assert_eq!(f.meta.float_offset_m, Some(0.003 * 1e-3));
    assert_ne!(
        s.k_mesh_n_per_m, f.k_mesh_n_per_m,
        "two computations, not one copied"
    );
    let (a, b) = stiffness_stage(
        &config,
        0.0,
        Some(8),
        StiffnessMethod::Analytic,
        &dir.path().join("unfloated"),
    )
    .expect("stage");
    assert_eq!(a, b);
    assert_eq!(
        table::StiffnessTable::from_csv_path(&a.path)
            .expect("table")
            .meta
            .float_offset_m,
        Some(0.0)
    );
}
