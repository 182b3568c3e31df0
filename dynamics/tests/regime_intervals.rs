//! The regime intervals of a sweep (dynamics::regime_intervals): equal regimes grouped in
//! parameter order, and their CSV.

use dynamics::output::RegimeRow;
use dynamics::{intervals_csv, regime_intervals};

fn row(param: f64, attractor: usize, motion: &str) -> RegimeRow {
    // Every optional number left out (None), as a row without a labelled run has them.
    let text = format!(
        "param = {param:?}\nattractor = {attractor}\nattractors = 2\nbasin_share = 1.0\nfound_from = \"zero\"\nmotion = \"{motion}\"\nerror = \"\"\n"
    );
    toml::from_str(&text).expect("a regime row")
}

#[test]
fn intervals_group_equal_regimes_in_parameter_order() {
    // Out of order, and two attractors at 3.
    let rows = [
        row(4.0, 0, "P2"),
        row(1.0, 0, "P1"),
        row(3.0, 1, "P2"),
        row(2.0, 0, "P1"),
        row(3.0, 0, "P1"),
        row(5.0, 0, "P2"),
    ];
    let v = regime_intervals(&rows);
    let got: Vec<(f64, f64, &str, usize)> = v
        .iter()
        .map(|r| (r.from, r.to, r.motion.as_str(), r.values))
        .collect();
    assert_eq!(
        got,
        vec![
            (1.0, 2.0, "P1", 2),
            (3.0, 3.0, "P1+P2", 1),
            (4.0, 5.0, "P2", 2)
        ]
    );
    let csv = intervals_csv("speed_rpm", &v);
    assert!(csv.contains("speed_rpm_from,speed_rpm_to,motion,values\n1,2,P1,2\n3,3,P1+P2,1\n"));
}
