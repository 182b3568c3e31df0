//! The sweep's store (dynamics::sweep_store): the grid index finds what a scan finds, and the
//! sweep's files round-trip to the bit with a cut last line left out.

use dynamics::output::RegimeRow;
use dynamics::sweep_store::{GridIndex, SweepData, BIFURCATION, FINAL_STATES, REGIMES};
use dynamics::NSTATE;

/// The index finds what a scan of the grid finds, up- and down-sweeps, exact and rounded.
#[test]
fn the_grid_index_finds_what_a_scan_finds() {
    let scan = |values: &[f64], v: f64| {
        values.iter().position(|&x| x == v).or_else(|| {
            values
                .iter()
                .position(|&x| (x - v).abs() <= 1e-12 * x.abs().max(v.abs()))
        })
    };
    let up: Vec<f64> = (0..301)
        .map(|i| 1000.0 + i as f64 * 11000.0 / 300.0)
        .collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    for values in [&up, &down] {
        let grid = GridIndex::new(values);
        for &x in values.iter() {
            for v in [x, x * (1.0 + 4e-13), x * (1.0 - 4e-13), x * (1.0 + 1e-9)] {
                assert_eq!(grid.find(v), scan(values, v), "{v}");
            }
        }
        for v in [0.0, 999.0, 12000.5] {
            assert_eq!(grid.find(v), None, "{v}");
        }
        // Where the scan matched ∞ to the first value (|x − ∞| ≤ 1e-12·∞), nothing is found.
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(grid.find(v), None, "{v}");
        }
    }
    // A one-value grid repeated (from = to): the first index, as a scan.
    let same = [5000.0; 3];
    assert_eq!(GridIndex::new(&same).find(5000.0), Some(0));
}

/// Written sorted and read back, a sweep's data is what it was (numbers to the bit), and a
/// last line cut by a kill is left out.
#[test]
fn sweep_files_round_trip_and_drop_a_cut_line() {
    let row = |param: f64, attractor: usize| -> RegimeRow {
        toml::from_str(&format!(
            "param = {param:?}\nattractor = {attractor}\nattractors = 1\nbasin_share = 1.0\nfound_from = \"zero\"\nmotion = \"P1\"\nerror = \"\"\nlambda_rms_m = 1.2345678901234567e-5\ndynamic_root_stress_gear_pa = 3.0e8\n"
        ))
        .expect("a row")
    };
    let mut data = SweepData {
        bifurcation: vec![(7000.0, 0, 2.5e-5), (6000.0, 0, 1.0 / 3.0)],
        regimes: vec![row(7000.0, 0), row(6000.0, 0)],
        final_states: vec![(6000.0, 0, [0.1; NSTATE])],
    };
    let files = data.sorted_files().expect("text");
    let text = |name: &'static str| {
        files
            .iter()
            .find(|f| f.0 == name)
            .map(move |f| (name, f.1.clone()))
    };
    let (cut_name, mut cut) = text(REGIMES).expect("regimes");
    cut.push_str("8000.0,0,1,1.0,ze");
    let (back, ignored) =
        SweepData::from_texts(Some((cut_name, cut)), text(BIFURCATION), text(FINAL_STATES))
            .expect("read back");
    assert!(ignored.is_empty());
    assert_eq!(back.regimes, data.regimes);
    assert_eq!(back.bifurcation, data.bifurcation);
    assert_eq!(back.final_states, data.final_states);
    assert_eq!(back.bifurcation[0].2.to_bits(), (1.0f64 / 3.0).to_bits());
}
