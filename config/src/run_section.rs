//! `[run]`: the sweeps of `facegear run`, owned by the CLI (the command that uses them).

use anyhow::anyhow;

use crate::Result;
use serde::{Deserialize, Serialize};

/// `[run]`: the bifurcation sweeps, the continuation and the regime maps of `facegear run`
/// (defaults: the seed study).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunSection {
    /// Values per sweep, ≥ 2.
    pub sweep_steps: usize,
    /// First pinion speed of the speed sweep, rpm.
    pub speed_from_rpm: f64,
    /// Last pinion speed of the speed sweep, rpm.
    pub speed_to_rpm: f64,
    /// First pinion support stiffness of the support sweep, N/m.
    pub support_stiffness_from_n_per_m: f64,
    /// Last pinion support stiffness of the support sweep, N/m.
    pub support_stiffness_to_n_per_m: f64,
    /// The pinion speed of the support sweep, rpm.
    pub support_sweep_speed_rpm: f64,
    /// Speeds of the regime maps (speed × support stiffness, speed × float), ≥ 2; 0: no maps.
    pub map_speed_steps: usize,
    /// Support stiffnesses of the speed × support-stiffness map, ≥ 2.
    pub map_support_steps: usize,
    /// Whether `run` continues the P1 branch over the speed range on both tables.
    pub continuation: bool,
}

impl Default for RunSection {
    fn default() -> Self {
        Self {
            sweep_steps: 300,
            speed_from_rpm: 1000.0,
            speed_to_rpm: 12000.0,
            support_stiffness_from_n_per_m: 5e8,
            support_stiffness_to_n_per_m: 2e9,
            support_sweep_speed_rpm: 3000.0,
            map_speed_steps: 24,
            map_support_steps: 8,
            continuation: true,
        }
    }
}

impl RunSection {
    /// Checks the ranges: at least 2 steps, every value finite and > 0, each sweep from a
    /// smaller to a larger value.
    ///
    /// # Errors
    /// The first key out of range, with `file`, its value and what is valid.
    pub fn validate(&self, file: &str) -> Result<()> {
        if self.sweep_steps < 2 {
            return Err(anyhow!(
                "{file}: [run] sweep_steps = {} must be a whole number >= 2",
                self.sweep_steps
            )
            .into());
        }
        if self.map_speed_steps == 1 || (self.map_speed_steps > 0 && self.map_support_steps < 2) {
            return Err(anyhow!(
                "{file}: [run] map_speed_steps = {} and map_support_steps = {} must be whole numbers >= 2 (map_speed_steps = 0: no maps)",
                self.map_speed_steps,
                self.map_support_steps
            ).into());
        }
        for (key, v) in [
            ("speed_from_rpm", self.speed_from_rpm),
            ("speed_to_rpm", self.speed_to_rpm),
            (
                "support_stiffness_from_n_per_m",
                self.support_stiffness_from_n_per_m,
            ),
            (
                "support_stiffness_to_n_per_m",
                self.support_stiffness_to_n_per_m,
            ),
            ("support_sweep_speed_rpm", self.support_sweep_speed_rpm),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(
                    anyhow!("{file}: [run] {key} = {v} must be a finite number > 0").into(),
                );
            }
        }
        if self.speed_from_rpm >= self.speed_to_rpm {
            return Err(anyhow!(
                "{file}: [run] speed_from_rpm = {} must be below speed_to_rpm = {}",
                self.speed_from_rpm,
                self.speed_to_rpm
            )
            .into());
        }
        if self.support_stiffness_from_n_per_m >= self.support_stiffness_to_n_per_m {
            return Err(anyhow!(
                "{file}: [run] support_stiffness_from_n_per_m = {:e} must be below support_stiffness_to_n_per_m = {:e}",
                self.support_stiffness_from_n_per_m,
                self.support_stiffness_to_n_per_m
            ).into());
        }
        Ok(())
    }
}
