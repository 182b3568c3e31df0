//! What a regime-map folder holds (`map.json`): everything that must agree to resume a map or
//! merge its shards, beside the sweep's record ([`crate::sweep_store::SweepRecord`]).
//!
//! ```text
//! grid:   xs = x.values(),  ys = y.values() or the tables' float_offset_m
//! cells:  c = i_y·n_x + i_x ∈ [0, n_x·n_y);  shard I/N holds c ≡ I (mod N)
//! ```

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::bifurcation::Shard;
use crate::error::Result;
use crate::regime::RegimeSettings;
use crate::regime_map::MapAxis;
use crate::simulation::IntegratorSettings;

/// What a map's pictures are coloured by besides the class and the dynamic factor (recorded
/// for the pictures only; not a part of what must agree to resume or merge).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapColouring {
    /// The class of each cell (`regime_map.png`), always drawn.
    Class,
    /// The dynamic factor K_v (`regime_map_dynamic_factor.png`), always drawn.
    DynamicFactor,
    /// The largest dynamic root stress of the pinion and of the gear.
    DynamicRootStress,
    /// The largest dynamic contact pressure.
    DynamicContactPressure,
}

impl MapColouring {
    /// Whether the colouring needs a table's stress columns.
    pub fn needs_stress(self) -> bool {
        matches!(self, Self::DynamicRootStress | Self::DynamicContactPressure)
    }
}

/// A table of a float axis, as `map.json` records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapTableFile {
    /// The file as given.
    pub path: String,
    /// Its `float_offset_m`, m.
    pub float_offset_m: f64,
}

/// The record of a map folder (`map.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapRecord {
    /// The x parameter's command-line name.
    pub x_param: String,
    /// The x axis.
    pub x: MapAxis,
    /// The y parameter's name, or `float-offset` for a table axis.
    pub y_param: String,
    /// The y axis of a parameter (null for tables).
    pub y: Option<MapAxis>,
    /// The tables of a float axis (empty for a parameter axis).
    pub tables: Vec<MapTableFile>,
    /// The table of a parameter axis (null for tables).
    pub table: Option<String>,
    /// The shard, `I/N`, or null for a whole map.
    pub shard: Option<String>,
    /// The integration settings.
    pub settings: IntegratorSettings,
    /// How labels were checked.
    pub regime: RegimeSettings,
    /// The stress pictures drawn besides the classes and the dynamic factor (`--colour-by`);
    /// absent for none. Not a part of what must agree to resume or merge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colour_by: Option<MapColouring>,
}

impl MapRecord {
    /// Whether two records describe the same map (any shard, any colouring).
    pub fn same_map(&self, other: &MapRecord) -> bool {
        let strip = |r: &MapRecord| MapRecord {
            shard: None,
            colour_by: None,
            ..r.clone()
        };
        strip(self) == strip(other)
    }

    /// (x values, y values).
    ///
    /// # Errors
    /// [`crate::DynamicsError::Setting`] for an axis with no values or non-finite ends.
    pub fn grid(&self) -> Result<(Vec<f64>, Vec<f64>)> {
        let xs = self.x.values("x axis")?;
        let ys = match &self.y {
            Some(axis) => axis.values("y axis")?,
            None => self.tables.iter().map(|t| t.float_offset_m).collect(),
        };
        Ok((xs, ys))
    }

    /// The cells of the record's shard.
    ///
    /// # Errors
    /// As [`MapRecord::grid`]; [`crate::DynamicsError::Shard`] for a shard that does not parse.
    pub fn shard_cells(&self) -> Result<BTreeSet<usize>> {
        let (xs, ys) = self.grid()?;
        let shard: Option<Shard> = self.shard.as_deref().map(str::parse).transpose()?;
        let (i0, n) = shard.map_or((0, 1), |s| (s.index, s.count));
        Ok((i0..xs.len() * ys.len()).step_by(n).collect())
    }

    /// The CSV column names of x and y, with their units.
    pub fn columns(&self) -> (String, String) {
        (column(&self.x_param), column(&self.y_param))
    }
}

/// The CSV column of a parameter name, with its unit (`speed-rpm` → `speed_rpm`).
pub fn column(name: &str) -> String {
    match name {
        "speed-rpm" => "speed_rpm".into(),
        "pinion-support-stiffness" => "pinion_support_stiffness_n_per_m".into(),
        "float-offset" => "float_offset_m".into(),
        other => other.replace('-', "_"),
    }
}
