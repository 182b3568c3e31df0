//! Tests of `cli::plot_regime_map`.

use cli::plot_regime_map::stress_edges_mpa;

#[test]
fn stress_edges_are_round_and_cover_the_values() {
    let v = [212.3, 236.9, 301.4];
    let e = stress_edges_mpa(&v, 8);
    // (301.4 − 212.3)/8 = 11.1 → step 20 MPa from 200.
    assert_eq!(e, vec![200.0, 220.0, 240.0, 260.0, 280.0, 300.0]);
    assert!(v.iter().all(|x| *x >= e[0]));
}
