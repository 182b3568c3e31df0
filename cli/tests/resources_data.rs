//! Tests of `cli::resources`.

use cli::resources::*;

#[test]
fn the_issue_s_48_gb_run_is_refused_and_the_default_passes() {
    let gib24 = Some(24 * 1024 * 1024 * 1024);
    let e = check_timeseries(1_000_000_000, 1, gib24).expect_err("refused");
    let msg = e.to_string();
    // 1e9 samples × 600 B = 600 GB against half of 25.8 GB.
    assert!(
        msg.contains("600.0 GB") && msg.contains("25.8 GB") && msg.contains("--record-periods"),
        "{msg}"
    );
    // The default 128 × 100 needs 7.7 MB.
    check_timeseries(128, 100, gib24).expect("the default run fits");
    check_timeseries(usize::MAX, usize::MAX, gib24).expect_err("no overflow");
}
