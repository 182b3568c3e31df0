//! The bracketed scan and Brent minimiser (geometry::minimum) against smooth minima and a
//! closed-form minimum, with its evaluation counts, and its typed errors for bad brackets and
//! settings and the function's own.

use geometry::minimum::{brent_minimum, scan_minimum, MinimumError};

/// A caller's error type: the minimiser's errors, or the function's own.
#[derive(Debug)]
enum TestError {
    Minimum(MinimumError),
    Function,
}

impl From<MinimumError> for TestError {
    fn from(e: MinimumError) -> Self {
        TestError::Minimum(e)
    }
}

type Case = (&'static dyn Fn(f64) -> f64, f64);

#[test]
fn brent_finds_smooth_minima_in_few_evaluations() {
    // Smooth functions on [0, 1] with the minimum between scan points, at a scan point and
    // at an end, and one that is infinite (no gap) over part of the range: the scan and
    // Brent must reach the minimum to its 1e-8 tolerance (so 1e-6 here, the location of a
    // smooth minimum from its values being √ε-limited) in at most 17 + 20 calls.
    let cases: [Case; 4] = [
        (&|x: f64| (x - 0.3141).powi(2) + 2.0, 0.3141),
        (&|x: f64| (x - 0.5).powi(4) + 0.1 * (x - 0.5).powi(2), 0.5),
        (&|x: f64| (1.5 - x).powi(2), 1.0),
        (
            &|x: f64| {
                if x < 0.6 {
                    f64::INFINITY
                } else {
                    (x - 0.7234).powi(2)
                }
            },
            0.7234,
        ),
    ];
    for (f, x_min) in cases {
        let mut calls = 0;
        let mut counted = |x: f64| {
            calls += 1;
            Ok::<f64, TestError>(f(x))
        };
        let m = scan_minimum(&mut counted, 0.0, 1.0, 16, 1e-8)
            .expect("valid bracket")
            .expect("defined somewhere");
        assert!(
            (m.x - x_min).abs() < 1e-6,
            "minimum at {}, expected {x_min}",
            m.x
        );
        assert!(
            m.value <= f(x_min) + 1e-12,
            "f(x) = {} above the minimum {}",
            m.value,
            f(x_min)
        );
        assert_eq!(m.evaluations, calls, "evaluations counted");
        assert!(calls <= 17 + 20, "{calls} evaluations");
    }
    // All infinite: nothing found.
    let none = scan_minimum(
        &mut |_| Ok::<f64, TestError>(f64::INFINITY),
        0.0,
        1.0,
        16,
        1e-8,
    )
    .expect("valid");
    assert!(none.is_none());
}

#[test]
fn brent_on_a_bracket_reaches_the_closed_form_minimum_to_its_tolerance() {
    // f(x) = cosh(x − 0.4) − x/3 has f'(x) = sinh(x − 0.4) − 1/3 = 0 at
    // x* = 0.4 + asinh(1/3), exactly. Brent from the bracket's left end must land within
    // its stopping rule's ±2·tol of x*: tol = 1e-7 absolute (well above the √ε·x* ≈ 1e-8
    // that limits locating a smooth minimum from its values), so 2e-7 is asserted.
    let x_star = 0.4 + (1.0f64 / 3.0).asinh();
    let f = |x: f64| (x - 0.4).cosh() - x / 3.0;
    let tol = 1e-7;
    let m = brent_minimum(
        &mut |x| Ok::<f64, TestError>(f(x)),
        0.0,
        2.0,
        (0.0, f(0.0)),
        tol,
    )
    .expect("bracket");
    assert!(
        (m.x - x_star).abs() <= 2.0 * tol,
        "x = {}, x* = {x_star}, error {:e}",
        m.x,
        (m.x - x_star).abs()
    );
    assert!(m.value <= f(0.0));
    assert!(m.evaluations < 30, "{} evaluations", m.evaluations);
}

#[test]
fn a_bracket_that_brackets_nothing_is_a_typed_error() {
    let mut f = |x: f64| Ok::<f64, TestError>(x * x);
    for (lo, hi, x0) in [
        (1.0, 0.0, 0.5),
        (0.0, 0.0, 0.0),
        (f64::NAN, 1.0, 0.5),
        (0.0, 1.0, 2.0),
    ] {
        match brent_minimum(&mut f, lo, hi, (x0, x0 * x0), 1e-8) {
            Err(TestError::Minimum(MinimumError::InvalidBracket { .. })) => {}
            other => panic!("[{lo}, {hi}] from {x0}: {other:?}"),
        }
    }
    assert!(matches!(
        scan_minimum(&mut f, 0.0, f64::INFINITY, 16, 1e-8),
        Err(TestError::Minimum(MinimumError::InvalidBracket { .. }))
    ));
    assert!(matches!(
        scan_minimum(&mut f, 0.0, 1.0, 1, 1e-8),
        Err(TestError::Minimum(MinimumError::InvalidSetting { .. }))
    ));
    assert!(matches!(
        brent_minimum(&mut f, 0.0, 1.0, (0.5, 0.25), 0.0),
        Err(TestError::Minimum(MinimumError::InvalidSetting { .. }))
    ));
    // The function's own error comes through.
    let mut failing = |_: f64| Err::<f64, TestError>(TestError::Function);
    assert!(matches!(
        scan_minimum(&mut failing, 0.0, 1.0, 16, 1e-8),
        Err(TestError::Function)
    ));
}
