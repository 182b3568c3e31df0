//! The `[fem]` section's parameters ([`fem::params`]): its keys, their defaults and the
//! refusal of unknown ones.

use fem::mesh::settings::MeshSettings;
use serde::Deserialize;

use fem::params::*;

fn fem(text: &str) -> Result<FemSection, String> {
    #[derive(Deserialize)]
    struct F {
        fem: FemSection,
    }
    toml::from_str::<F>(text)
        .map(|f| f.fem)
        .map_err(|e| e.to_string())
}

#[test]
fn the_fem_section_takes_the_positions_and_the_mesh_and_nothing_else() {
    let s = fem("[fem]\npositions = 8\nflank_elements = 12\n").expect("valid");
    assert_eq!((s.positions, s.mesh.flank_elements), (8, 12));
    assert_eq!(s.mesh.rim_elements, MeshSettings::default().rim_elements);
    let e = fem("[fem]\nposition = 8\n").expect_err("typo");
    assert!(e.contains("position"), "{e}");
    let e = fem("[fem]\nface_width_element = 3\n").expect_err("typo");
    assert!(e.contains("face_width_element"), "{e}");
    let e = fem("[fem]\npositions = 2.5\n").expect_err("not whole");
    assert!(e.contains("positions"), "{e}");
    let low = fem("[fem]\npositions = 1\n").expect("parses");
    assert!(low.validate().is_err());
}

#[test]
fn the_keys_are_those_of_a_serialized_default() {
    // Every field of the two structs is a plain value (no Option), so the serialized
    // default has every key: KEYS cannot drift from the struct.
    let v = toml::Value::try_from(FemSection::default()).expect("serializes");
    let mut written: Vec<String> = v.as_table().expect("table").keys().cloned().collect();
    let mut keys: Vec<String> = FemSection::keys().iter().map(|s| s.to_string()).collect();
    written.sort();
    keys.sort();
    assert_eq!(written, keys);
}

#[test]
fn the_torque_split_defaults_its_bound_and_refuses_a_misspelled_one() {
    #[derive(Deserialize)]
    struct F {
        torque_split: TorqueSplitSection,
    }
    let base = "[torque_split]\nupper_path_torsional_stiffness_n_m_per_rad = 4e6\nlower_path_torsional_stiffness_n_m_per_rad = 2.5e6\n";
    let s = toml::from_str::<F>(base).expect("valid").torque_split;
    assert_eq!(s.max_float_m, DEFAULT_MAX_FLOAT_M);
    let e = toml::from_str::<F>(&format!("{base}max_float = 1e-4\n"))
        .err()
        .expect("typo")
        .to_string();
    assert!(e.contains("max_float"), "{e}");
    let bad = TorqueSplitSection {
        max_float_m: -1e-4,
        ..s
    };
    let e = bad.validate().expect_err("negative").to_string();
    assert!(e.contains("torque_split.max_float_m"), "{e}");
}
