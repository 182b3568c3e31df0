//! The schema (config::schema): the field names probed from the owners' serde structs, the design
//! sections those geometry reads, and the nearest valid name suggested for a misspelling.

use config::schema::{field_names, nearest, sections};

#[test]
fn the_probe_reads_the_fields_of_a_serde_struct() {
    let f = field_names::<geometry::Misalignment>();
    assert_eq!(
        f,
        [
            "float_offset_m",
            "offset_error_m",
            "shaft_angle_error_rad",
            "pinion_axial_shift_m"
        ]
    );
    assert!(field_names::<f64>().is_empty());
}

#[test]
fn the_design_sections_are_those_geometry_reads() {
    // geometry's DesignFile names every design section: a section it adds is either in the
    // schema or this fails.
    let design = field_names::<geometry::DesignFile>();
    let schema: Vec<&str> = sections().iter().map(|s| s.name).collect();
    for name in design {
        assert!(schema.contains(name), "[{name}] missing from the schema");
    }
    let m = sections()
        .into_iter()
        .find(|s| s.name == "modification")
        .expect("modification");
    let subs: Vec<&str> = m.subsections.iter().map(|s| s.name).collect();
    assert_eq!(
        m.keys, subs,
        "every member of [modification] is a subsection"
    );
}

#[test]
fn near_names_are_suggested_and_far_ones_not() {
    let keys = ["positions", "bore_radius_ratio", "face_width_elements"];
    assert_eq!(nearest("position", keys), Some("positions"));
    assert_eq!(
        nearest("face_width_element", keys),
        Some("face_width_elements")
    );
    assert_eq!(
        nearest("max_float", ["max_float_m", "lower"]),
        Some("max_float_m")
    );
    assert_eq!(
        nearest("misalignement", ["misalignment", "material"]),
        Some("misalignment")
    );
    assert_eq!(nearest("zzz", keys), None);
}
