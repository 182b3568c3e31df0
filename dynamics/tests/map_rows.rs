//! The regime map's rows (dynamics::map_store): written and read back to the bit, with untrusted
//! rows named by their line and another map's header refused.

use std::collections::{BTreeMap, BTreeSet};

use dynamics::map_store::{map_file_text, map_header, map_row_line, read_map_rows, MapGrid};
use dynamics::{DynamicStressMax, DynamicsError, MapCell, Motion};

fn cell(index: usize, x: f64, y: f64) -> MapCell {
    MapCell {
        index,
        x,
        y,
        motion: Motion::Periodic(2),
        lyapunov_per_s: Some(-1.0 / 3.0),
        contact_loss_fraction: Some(0.0),
        dynamic_factor: Some(1.234_567_890_123_456_7),
        lambda_rms_m: Some(7.1e-5),
        accuracy_passed: Some(true),
        max_abs_multiplier: Some(0.9),
        error: Some("a, \"quoted\"\nerror".into()),
        dynamic_stress: Some(DynamicStressMax {
            root_stress_pinion_pa: Some(4.0e8),
            root_stress_gear_pa: None,
            contact_pressure_pa: None,
        }),
    }
}

/// The file's text reads back to its cells to the bit (the error's line break becomes a
/// space); a line cut by a kill, a cell off the grid, a cell out of the shard and a cell on
/// two rows are not trusted, each with its line number; another map's header is an error.
#[test]
fn map_rows_round_trip_and_untrusted_rows_are_named() {
    let xs = [6000.0, 7000.0 + 1.0 / 3.0];
    let ys = [1e9, 2e9];
    let shard: BTreeSet<usize> = [0, 1, 2].into();
    let grid = MapGrid {
        xs: &xs,
        ys: &ys,
        cells: &shard,
    };
    let header = map_header("speed_rpm", "pinion_support_stiffness_n_per_m");
    let cells: BTreeMap<usize, MapCell> = [cell(1, xs[1], ys[0]), cell(0, xs[0], ys[0])]
        .into_iter()
        .map(|c| (c.index, c))
        .collect();
    let text = map_file_text(&header, &cells);
    let (back, untrusted) = read_map_rows("m.csv", text.clone(), &header, grid).expect("rows");
    assert!(untrusted.is_empty(), "{untrusted:?}");
    let mut expected = cells.clone();
    for c in expected.values_mut() {
        c.error = Some("a, \"quoted\" error".into());
    }
    assert_eq!(back, expected);

    let off_grid = map_row_line(&cell(2, 6500.0, ys[1]));
    let out_of_shard = map_row_line(&cell(3, xs[1], ys[1]));
    let again = map_row_line(&cell(1, xs[1], ys[0]));
    let cut = "2,6000.0,2";
    let text = format!("{text}{off_grid}{out_of_shard}{again}{cut}");
    let (back, untrusted) = read_map_rows("m.csv", text, &header, grid).expect("rows");
    assert_eq!(back.keys().copied().collect::<Vec<_>>(), [0]);
    let lines: Vec<usize> = untrusted.iter().map(|u| u.0).collect();
    assert_eq!(lines, [7, 4, 5, 6], "{untrusted:?}");

    let other = map_header("speed_rpm", "mesh_damping_ratio");
    let err = read_map_rows("m.csv", map_file_text(&other, &cells), &header, grid)
        .expect_err("another map's header");
    assert!(matches!(err, DynamicsError::MapHeader { .. }), "{err}");
    assert!(read_map_rows("m.csv", String::new(), &header, grid)
        .expect("empty")
        .0
        .is_empty());
}
