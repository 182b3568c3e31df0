//! The run report's summaries (dynamics::run_report): map classes counted in index order, and an
//! empty continuation's stable share.

use std::collections::BTreeMap;

use dynamics::{class_counts, ContinuationSummary, MapCell, Motion};

fn cell(index: usize, motion: Motion) -> MapCell {
    MapCell {
        index,
        x: index as f64,
        y: 0.0,
        motion,
        lyapunov_per_s: None,
        contact_loss_fraction: None,
        dynamic_factor: None,
        lambda_rms_m: None,
        accuracy_passed: None,
        max_abs_multiplier: None,
        error: None,
        dynamic_stress: None,
    }
}

/// The classes come in the order of their first cell by index, whatever order the cells
/// were inserted in (the map's workers finish in any order), and every cell is counted once.
#[test]
fn classes_are_counted_in_index_order() {
    let cells: BTreeMap<usize, MapCell> = [
        (4, Motion::Periodic(1)),
        (1, Motion::Chaotic),
        (0, Motion::Periodic(2)),
        (3, Motion::Chaotic),
        (2, Motion::Periodic(2)),
    ]
    .into_iter()
    .map(|(i, m)| (i, cell(i, m)))
    .collect();
    let counts = class_counts(&cells);
    let got: Vec<(&str, usize)> = counts.iter().map(|c| (c.class.as_str(), c.cells)).collect();
    assert_eq!(got, [("P2", 2), ("chaotic", 2), ("P1", 1)]);
    assert_eq!(counts.iter().map(|c| c.cells).sum::<usize>(), cells.len());
    assert!(class_counts(&BTreeMap::new()).is_empty());
}

/// No branch: no point, a stable share of 0 (not 0/0).
#[test]
fn an_empty_continuation_has_a_share_of_zero() {
    let s = ContinuationSummary::of(&[]);
    assert_eq!(s.branches, 0);
    assert!(s.points.is_empty());
    assert_eq!(s.stable_share, 0.0);
}
