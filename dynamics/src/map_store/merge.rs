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
