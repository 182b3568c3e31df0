//! Tests of `cli::commands::stiffness`.

use cli::commands::stiffness::*;
use std::path::{Path, PathBuf};

#[test]
fn float_tags_are_the_float_exactly_and_never_collide() {
    assert_eq!(float_tag(0.0), "0");
    assert_eq!(float_tag(-0.0), "0");
    assert_eq!(float_tag(0.1), "0.1");
    assert_eq!(float_tag(-0.05), "m0.05");
    assert_eq!(float_tag(0.0042), "0.0042");
    assert_eq!(float_tag(1e-4 * 1e3), "0.1");
    // A float below 5 µm was once named float0.00mm and overwrote the standard table.
    assert_eq!(float_tag(0.003), "0.003");
    assert_ne!(float_tag(0.003), float_tag(0.0));
    assert_ne!(float_tag(0.0421), float_tag(0.04));
    // Floats 1e-12 mm apart still get two names, and each name reads back to its float.
    for f in [0.1, 0.1 + 1e-12, 1e-10, 0.123456789012345] {
        assert_eq!(float_tag(f).parse::<f64>().expect("a number"), f);
    }
    assert_ne!(float_tag(0.1), float_tag(0.1 + 1e-12));
    assert_eq!(
        float_path(Path::new("out/k.csv"), 0.003),
        PathBuf::from("out/k_float0.003mm.csv")
    );
}
