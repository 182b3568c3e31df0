//! Tests of `cli::commands::relief_map`.

use cli::commands::relief_map::*;

#[test]
fn axes_parse_and_bad_ones_are_refused() {
    assert_eq!(
        parse_axis("--amount-m", "0:2e-6:3", false).ok(),
        Some(vec![0.0, 1e-6, 2e-6])
    );
    assert_eq!(
        parse_axis("--crowning-m", "5e-6", true).ok(),
        Some(vec![5e-6])
    );
    for bad in [
        "5e-6",
        "0:1e-6:1",
        "1e-6:0:4",
        "0:x:3",
        "0:1e-6:2.5",
        "0:1:2:3",
    ] {
        let e = parse_axis("--amount-m", bad, false)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.starts_with(&format!("--amount-m {bad}:")), "{bad}: {e}");
    }
}
