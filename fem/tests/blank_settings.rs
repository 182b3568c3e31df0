//! The gear blanks' settings ([`fem::mesh::blank`]): the default is valid, each key is checked
//! by name, and the keys are those of a serialized default.

use fem::mesh::blank::*;

use crate::example_designs::seed_drive as drive;

#[test]
fn the_default_blank_is_valid_and_each_key_is_checked_by_name() {
    let d = drive();
    assert!(FaceGearBlank::default().validate(&d).is_ok());
    let bad = [
        (
            FaceGearBlank {
                rim_thickness_m: 0.001,
                ..FaceGearBlank::default()
            },
            "rim_thickness_m",
        ),
        (
            FaceGearBlank {
                web_thickness_m: 0.013,
                ..FaceGearBlank::default()
            },
            "web_thickness_m",
        ),
        (
            FaceGearBlank {
                web_offset_m: 0.007,
                ..FaceGearBlank::default()
            },
            "web_offset_m",
        ),
        (
            FaceGearBlank {
                web_hub_radius_m: 0.195,
                ..FaceGearBlank::default()
            },
            "web_hub_radius_m",
        ),
        (
            FaceGearBlank {
                held_radius_m: 0.18,
                ..FaceGearBlank::default()
            },
            "held_radius_m",
        ),
        (
            FaceGearBlank {
                held_radius_m: f64::NAN,
                ..FaceGearBlank::default()
            },
            "held_radius_m",
        ),
    ];
    for (b, key) in bad {
        let e = b.validate(&d).expect_err(key).to_string();
        assert!(e.contains(&format!("face_gear_blank.{key}")), "{e}");
    }
    // Unknown keys are refused by serde.
    let e = toml::from_str::<FaceGearBlank>("rim_thicknes_m = 0.01\n")
        .expect_err("typo")
        .to_string();
    assert!(e.contains("rim_thicknes_m"), "{e}");
}

#[test]
fn the_keys_are_those_of_a_serialized_default() {
    let v = toml::Value::try_from(FaceGearBlank::default()).expect("serializes");
    let written: Vec<&str> = v
        .as_table()
        .expect("table")
        .keys()
        .map(String::as_str)
        .collect();
    let mut keys = FaceGearBlank::KEYS.to_vec();
    keys.sort_unstable();
    let mut written = written;
    written.sort_unstable();
    assert_eq!(written, keys);
}
