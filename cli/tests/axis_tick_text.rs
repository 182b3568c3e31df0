//! Tests of `cli::axis_ticks`.

use cli::axis_ticks::*;

#[test]
fn title_numbers_have_six_significant_digits_at_most() {
    assert_eq!(title_number(6996.655518394649), "6996.66");
    assert_eq!(title_number(7000.0), "7000");
    assert_eq!(title_number(1.5e9), "1.5e9");
    assert_eq!(title_number(0.1), "0.1");
    assert_eq!(title_number(-2.5e-5), "-2.5e-5");
    assert_eq!(title_number(0.0), "0");
}

#[test]
fn steps_are_one_two_or_five_times_a_power_of_ten_as_plotters_draws_them() {
    for (lo, hi) in [
        (0.0, 12000.0),
        (5e8, 2e9),
        (0.0, 1.0),
        (73.6, 79.4),
        (-3e-5, 0.0),
    ] {
        let step = nice_step(lo, hi);
        let m = step / 10f64.powf(step.log10().floor());
        let nice = [1.0, 2.0, 5.0, 10.0].iter().any(|n| (m - n).abs() < 1e-9);
        assert!(nice && (hi - lo) / step <= 20.0, "{lo}..{hi}: step {step}");
    }
    assert_eq!(nice_step(3.0, 3.0), 1.0);
}

#[test]
fn large_and_small_magnitudes_use_powers_of_ten() {
    assert_eq!(tick_label(6e8, 5e8, 2e9), "6e8");
    assert_eq!(tick_label(1.4e9, 5e8, 2e9), "1.4e9");
    assert_eq!(tick_label(-2e-5, -5e-5, 5e-5), "-2e-5");
    assert_eq!(tick_label(-2.5e-5, -3e-5, 0.0), "-2.5e-5");
    assert_eq!(tick_label(0.0, -5e-5, 5e-5), "0");
    assert_eq!(tick_label(9.999_999e8, 5e8, 2e9), "1e9");
}

#[test]
fn ordinary_magnitudes_are_plain_with_the_step_s_decimals() {
    assert_eq!(tick_label(12000.0, 1000.0, 12000.0), "12000");
    assert_eq!(tick_label(0.3, 0.0, 1.0), "0.3");
    assert_eq!(tick_label(-0.0, 0.0, 1.0), "0");
    assert_eq!(tick_label(205.0, 190.0, 222.0), "205");
    // The ticks plotters draws on 74..78.5 are half-units apart: each keeps its decimal.
    assert_eq!(tick_label(74.5, 74.0, 78.5), "74.5");
    assert_eq!(tick_label(75.0, 74.0, 78.5), "75.0");
    assert_eq!(tick_label(2.5, 0.0, 4.0), "2.5");
}
