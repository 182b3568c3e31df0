//! Tests of `cli::progress`.

use cli::progress::{rate_text, rate_text_in};

#[test]
fn rates_print_in_plain_units() {
    // The case: 115.0694/s.
    assert_eq!(rate_text(115.0694), "115/s");
    assert_eq!(rate_text(9.96), "10/s");
    assert_eq!(rate_text(2.54), "2.5/s");
    assert_eq!(rate_text(0.25), "4.0 s each");
    assert_eq!(rate_text(0.0), "");
    assert_eq!(rate_text(f64::NAN), "");
    assert_eq!(rate_text_in(12.3, "positions"), "12 positions/s");
    assert_eq!(rate_text_in(2.54, "load points"), "2.5 load points/s");
    assert_eq!(rate_text_in(0.25, "positions"), "4.0 s per position");
    assert_eq!(rate_text_in(0.0, "positions"), "");
}
