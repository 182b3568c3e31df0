//! Editing a config file's text (config::edit): a number set in place keeps the file's comments
//! and order, and a missing key or section is added at the end.

use config::edit::set_number;
use config::ConfigFile;

fn seed() -> ConfigFile {
    ConfigFile::from_text(
        include_str!("../../examples/seed-helicopter.toml"),
        std::path::Path::new("seed.toml"),
    )
    .expect("the bundled example")
}

#[test]
fn a_copy_keeps_the_comments_and_the_order_of_the_file() {
    let c = seed();
    let copy = c
        .with_number("misalignment", "float_offset_m", 4.21e-5)
        .expect("copy");
    assert_eq!(
        copy,
        c.text()
            .replace("float_offset_m = 1.0e-4\n", "float_offset_m = 4.21e-5\n")
    );
    // The copy is itself a valid config with the new value.
    let back = ConfigFile::from_text(&copy, std::path::Path::new("copy.toml")).expect("valid");
    let geometry::Design::FaceGear(d) = back.design() else {
        panic!("a face-gear design")
    };
    assert_eq!(d.misalignment.float_offset_m, 4.21e-5);
}

#[test]
fn a_missing_key_and_section_are_added_at_the_end() {
    let text = "# the design\n[misalignment]\n# the float\nfloat_offset_m = 1e-4 # toward the lower face gear\n";
    let copy = set_number(text, "c.toml", "misalignment", "float_offset_m", 2.5e-5).expect("copy");
    assert_eq!(copy, text.replace("1e-4 ", "2.5e-5 "));
    let added = set_number(text, "c.toml", "torque_split", "max_float_m", 3e-4).expect("copy");
    assert!(added.starts_with(text) && added.contains("[torque_split]\nmax_float_m = 3e-4"));
}
