//! The merge of a regime map's shards (dynamics::map_store::merge): two shards make the whole map,
//! and missing cells, another map, a shared cell and untrusted rows are refused naming the shard.

use dynamics::map_store::{merge_shards, MapRecord, MergedMap, ShardRows};
use dynamics::{
    DynamicsError, IntegratorSettings, MapAxis, MapCell, Motion, RegimeSettings, Result,
};

/// A 3 × 2 map over speed × damping.
fn record(shard: Option<&str>) -> MapRecord {
    MapRecord {
        x_param: "speed-rpm".into(),
        x: MapAxis {
            from: 1000.0,
            to: 3000.0,
            steps: 3,
        },
        y_param: "mesh-damping-ratio".into(),
        y: Some(MapAxis {
            from: 0.02,
            to: 0.04,
            steps: 2,
        }),
        tables: Vec::new(),
        table: Some("t.csv".into()),
        shard: shard.map(str::to_string),
        settings: IntegratorSettings::default(),
        regime: RegimeSettings::default(),
        colour_by: None,
    }
}

fn cell(index: usize) -> MapCell {
    MapCell {
        index,
        x: 1000.0 * (1 + index % 3) as f64,
        y: 0.02 * (1 + index / 3) as f64,
        motion: Motion::Periodic(1),
        lyapunov_per_s: None,
        contact_loss_fraction: Some(0.0),
        dynamic_factor: Some(1.1),
        lambda_rms_m: Some(1e-5),
        accuracy_passed: Some(true),
        max_abs_multiplier: Some(0.5),
        error: None,
        dynamic_stress: None,
    }
}

fn shard(name: &str, spec: &str, cells: &[usize]) -> ShardRows {
    ShardRows {
        name: name.into(),
        record: record(Some(spec)),
        rows: (cells.iter().map(|&c| (c, cell(c))).collect(), Vec::new()),
    }
}

fn refusal(r: Result<MergedMap>) -> (String, String) {
    match r {
        Err(DynamicsError::MapMerge { shard, reason }) => (shard, reason),
        other => panic!("expected a refused merge, got {other:?}"),
    }
}

#[test]
fn two_shards_make_the_whole_map_without_a_shard() {
    let m = merge_shards(
        vec![shard("a", "0/2", &[0, 2, 4]), shard("b", "1/2", &[1, 3, 5])],
        false,
    )
    .expect("merges");
    assert_eq!(
        m.cells.keys().copied().collect::<Vec<_>>(),
        [0, 1, 2, 3, 4, 5]
    );
    assert_eq!((m.grid_cells, m.missing.len()), (6, 0));
    assert_eq!(m.record, record(None));
}

#[test]
fn missing_cells_are_refused_unless_allowed_and_then_listed() {
    let (who, why) = refusal(merge_shards(vec![shard("a", "0/2", &[0, 2, 4])], false));
    assert_eq!(who, "merge");
    assert!(
        why.starts_with("3 of 6 cells are in none of the shards (cells 1, 3, 5)"),
        "{why}"
    );
    let m = merge_shards(vec![shard("a", "0/2", &[0, 2, 4])], true).expect("allowed");
    assert_eq!(m.missing, [1, 3, 5]);
}

#[test]
fn another_map_a_shared_cell_and_untrusted_rows_are_refused_naming_the_shard() {
    let mut other = shard("b", "1/2", &[1, 3, 5]);
    other.record.x.to = 4000.0;
    let (who, why) = refusal(merge_shards(vec![shard("a", "0/2", &[0]), other], false));
    assert_eq!(who, "b");
    assert!(why.contains("a different regime map than a"), "{why}");
    let (who, why) = refusal(merge_shards(
        vec![shard("a", "0/2", &[0, 2]), shard("b", "1/2", &[2])],
        false,
    ));
    assert_eq!(
        (who.as_str(), why.as_str()),
        ("b", "cell 2 is also in another shard")
    );
    let mut bad = shard("b", "1/2", &[1]);
    bad.rows.1 = vec![(3, "x is not the grid's".into())];
    let (who, why) = refusal(merge_shards(vec![shard("a", "0/2", &[0]), bad], false));
    assert_eq!(who, "b");
    assert!(
        why.starts_with("1 row(s) cannot be trusted (line 3: x is not the grid's)"),
        "{why}"
    );
    assert_eq!(refusal(merge_shards(Vec::new(), true)).0, "merge");
}
