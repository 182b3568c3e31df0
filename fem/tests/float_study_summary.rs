//! The float study's summary ([`fem::job::float_study`]): rows weighted by their phase
//! interval.

use table::StiffnessTable;

use fem::job::float_study::*;

/// Rows 0 and 2 have two pairs and stand for 0.25 and 0.5 of the cycle: a share of 0.75.
#[test]
fn the_summary_weights_rows_by_their_phase_interval() {
    let t = StiffnessTable::new(
        table::TableMeta::default(),
        vec![0.0, 0.25, 0.5],
        vec![2e8, 4e8, 3e8],
        None,
        vec![
            ("pairs_in_contact".into(), vec![2.0, 1.0, 2.0]),
            ("max_contact_pressure_pa".into(), vec![1e9, 2e9, 1.5e9]),
            ("load_centre_radius_m".into(), vec![0.2, 0.21, 0.22]),
        ],
    )
    .expect("table");
    let r = FloatRow::of_table(1e-4, &t);
    assert!((r.two_pair_share.expect("share") - 0.75).abs() < 1e-12);
    assert_eq!(r.peak_to_peak_n_per_m, 2e8);
    assert_eq!(r.max_pressure_pa, Some(2e9));
    // 0.25·0.2 + 0.25·0.21 + 0.5·0.22 = 0.2125 (to rounding of the sums).
    let (mean, lo, hi) = r.load_centre_radius_m.expect("radius");
    assert!((mean - 0.2125).abs() < 1e-15, "{mean}");
    assert_eq!((lo, hi), (0.2, 0.22));
    let text = float_summary_csv("FE contact", &[r]);
    let last = text.lines().last().expect("a row");
    assert_eq!(
        last,
        "1.000000e-4,2.875000e8,2.000000e8,7.500000e-1,2.000000e9,2.125000e-1,2.000000e-1,2.200000e-1"
    );
    let bare = StiffnessTable::new(
        table::TableMeta::default(),
        vec![0.0, 0.5],
        vec![2e8, 4e8],
        None,
        Vec::new(),
    )
    .expect("table");
    let r = FloatRow::of_table(0.0, &bare);
    assert_eq!(
        (r.two_pair_share, r.max_pressure_pa, r.load_centre_radius_m),
        (None, None, None)
    );
    assert!(float_summary_csv("analytic slices", &[r])
        .ends_with("0.000000e0,3.000000e8,2.000000e8,,,,,\n"));
}
