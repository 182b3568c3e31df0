//! Tests of `cli::commands::stiffness_torques`.

use cli::commands::stiffness_torques::*;
use std::path::{Path, PathBuf};

#[test]
fn torque_tables_are_named_by_their_torque() {
    assert_eq!(torque_tag(50.0), "50Nm");
    assert_eq!(torque_tag(12.5), "12.5Nm");
    assert_eq!(
        case_path(Path::new("out/k.csv"), 1, 0.0, 3, 100.0),
        PathBuf::from("out/k_torque100Nm.csv")
    );
    assert_eq!(
        case_path(Path::new("out/k.csv"), 1, 0.0, 1, 100.0),
        PathBuf::from("out/k.csv")
    );
}
