//! Tests of `cli::list_flag`.

use cli::list_flag::*;

#[test]
fn pieces_with_spaces_parse_and_bad_pieces_are_quoted() {
    assert_eq!(number(" 0.1"), Ok(0.1));
    assert_eq!(number("-0.05 "), Ok(-0.05));
    assert_eq!(index(" 6 "), Ok(6));
    let e = number("0.1mm").expect_err("not a number");
    assert!(e.contains("`0.1mm`"), "{e}");
    assert!(index("-1").is_err());
    assert!(number("").is_err());
}
