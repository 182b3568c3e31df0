//! The shards of one regime map merged into the whole map (`facegear merge`): every shard must
//! be the same map ([`MapRecord::same_map`]), every one of its rows trusted
//! ([`super::read_map_rows`]), no cell may be in two shards, and every cell of the grid must be
//! in one unless a partial map is allowed.
//!
//! ```text
//! cells(merged) = ⋃ cells(shard s),   cells(s) ∩ cells(s') = ∅ for s ≠ s'
//! missing = [0, n_x·n_y) \ cells(merged)      (refused unless allow_partial)
//! ```

use std::collections::BTreeMap;

use super::record::MapRecord;
use super::MapRows;
use crate::error::{DynamicsError, Result};
use crate::regime_map::MapCell;

/// How many rows or cells a message lists before "… and N more".
pub const SHOWN: usize = 10;

/// One shard folder as read: its name (for messages), its record and its rows.
#[derive(Debug, Clone)]
pub struct ShardRows {
    /// The folder, as the messages name it.
    pub name: String,
    /// Its `map.json`.
    pub record: MapRecord,
    /// Its rows that check, and those that do not (line, why).
    pub rows: MapRows,
}

/// The whole map merged from its shards.
#[derive(Debug, Clone)]
pub struct MergedMap {
    /// The first shard's record without a shard.
    pub record: MapRecord,
    /// Every cell of every shard, by index.
    pub cells: BTreeMap<usize, MapCell>,
    /// The cells of the grid in no shard (empty unless a partial map was allowed).
    pub missing: Vec<usize>,
    /// The grid's cells, n_x·n_y.
    pub grid_cells: usize,
}

/// The untrusted rows of a map file in one line (`line 3: …; line 9: …; … and 4 more`).
pub fn untrusted_list(untrusted: &[(usize, String)]) -> String {
    let mut s: Vec<String> = untrusted
        .iter()
        .take(SHOWN)
        .map(|(line, why)| format!("line {line}: {why}"))
        .collect();
    if untrusted.len() > SHOWN {
        s.push(format!("… and {} more", untrusted.len() - SHOWN));
    }
    s.join("; ")
}

/// Merges `shards` (at least one) into the whole map.
///
/// # Errors
/// [`DynamicsError::MapMerge`] for no shard, a shard of another map, a shard with a row that
/// cannot be trusted, a cell in two shards, or cells in none (unless `allow_partial`); the
/// record's grid errors.
pub fn merge_shards(shards: Vec<ShardRows>, allow_partial: bool) -> Result<MergedMap> {
    let refuse = |shard: &str, reason: String| DynamicsError::MapMerge {
        shard: shard.to_string(),
        reason,
    };
    let Some(first) = shards.first() else {
        return Err(refuse("merge", "no shard folder given".into()));
    };
    let (first_name, mut record) = (first.name.clone(), first.record.clone());
    let mut cells: BTreeMap<usize, MapCell> = BTreeMap::new();
    for s in shards {
        if !s.record.same_map(&record) {
            return Err(refuse(
                &s.name,
                format!(
                    "a different regime map than {first_name} (axes, tables or settings differ)"
                ),
            ));
        }
        let (kept, untrusted) = s.rows;
        if !untrusted.is_empty() {
            return Err(refuse(
                &s.name,
                format!(
                    "{} row(s) cannot be trusted ({}); run `facegear regime-map … --resume` on that shard first",
                    untrusted.len(),
                    untrusted_list(&untrusted)
                ),
            ));
        }
        for (c, cell) in kept {
            if cells.insert(c, cell).is_some() {
                return Err(refuse(
                    &s.name,
                    format!("cell {c} is also in another shard"),
                ));
            }
        }
    }
    let (xs, ys) = record.grid()?;
    let grid_cells = xs.len() * ys.len();
    let missing: Vec<usize> = (0..grid_cells).filter(|c| !cells.contains_key(c)).collect();
    if !missing.is_empty() && !allow_partial {
        let shown: Vec<String> = missing.iter().take(SHOWN).map(usize::to_string).collect();
        return Err(refuse(
            "merge",
            format!(
                "{} of {grid_cells} cells are in none of the shards (cells {}{}); run or resume the missing shards, or pass --allow-partial",
                missing.len(),
                shown.join(", "),
                if missing.len() > SHOWN { ", …" } else { "" }
            ),
        ));
    }
    record.shard = None;
    Ok(MergedMap {
        record,
        cells,
        missing,
        grid_cells,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::classify::Motion;
    use crate::regime::RegimeSettings;
    use crate::regime_map::MapAxis;
    use crate::simulation::IntegratorSettings;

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
}
