//! The dynamic tooth-root stress: the root stress per unit mesh force over the mesh cycle (from
//! an FE stiffness table's stress columns) times the dynamic mesh force of a run.
//!
//! ```text
//! s(φ)       = σ_root(φ) / W(φ)           (table columns root_stress_*_pa over normal_force_n,
//!                                          periodic piecewise-linear in the mesh phase φ)
//! σ_dyn(t)   = s(f_m t mod C) · F(t)     (F the run's mesh force, f_m the mesh frequency, C the table's cycles)
//! σ_dyn,max  = max over the recorded samples
//! ```
//!
//! The FE stress is linear in the contact forces, so at a fixed load distribution s(φ) is the
//! stress per newton at that phase; using it at the dynamic force keeps the static load sharing
//! of the table's torque (the dynamic force changes the sharing only through the deflection, a
//! second-order effect for forces near the static one). The ratio σ_dyn,max / max_φ σ_root(φ) is
//! the dynamic factor of the root stress.

use crate::error::{DynamicsError, Result};
use serde::{Deserialize, Serialize};
use table::PeriodicLinear;
use table::StiffnessTable;

/// The root stress per unit mesh force of both members over the mesh cycle.
#[derive(Debug, Clone)]
pub struct StressPerForce {
    pinion: PeriodicLinear,
    gear: PeriodicLinear,
    static_max_pa: [f64; 2],
}

/// The largest dynamic root stress of a record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicRootStress {
    /// Largest σ_dyn of the pinion and of the gear (Pa, tension positive).
    pub max_pa: [f64; 2],
    /// The table's largest static root stress of each (Pa).
    pub static_max_pa: [f64; 2],
    /// σ_dyn,max / static max of each (dimensionless).
    pub dynamic_factor: [f64; 2],
}

impl StressPerForce {
    /// From a table with the columns `root_stress_pinion_pa`, `root_stress_gear_pa` and
    /// `normal_force_n`; `Ok(None)` if it has none of them (an analytic or synthetic table).
    ///
    /// # Errors
    /// [`DynamicsError::TableMissingColumn`] if only some of the three are present;
    /// [`DynamicsError::ConfigOutOfRange`] for a row whose `normal_force_n` is not > 0.
    pub fn from_table(table: &StiffnessTable, source: &str) -> Result<Option<Self>> {
        let col = |name: &str| {
            table
                .extra_columns
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| v.as_slice())
        };
        let names = [
            "root_stress_pinion_pa",
            "root_stress_gear_pa",
            "normal_force_n",
        ];
        let cols: Vec<Option<&[f64]>> = names.iter().map(|n| col(n)).collect();
        if cols.iter().all(Option::is_none) {
            return Ok(None);
        }
        if let Some(i) = cols.iter().position(Option::is_none) {
            return Err(DynamicsError::TableMissingColumn {
                file: source.to_string(),
                column: names[i].to_string(),
                header: "(the table has the other root-stress columns)".to_string(),
            });
        }
        let [p, g, w] = [cols[0], cols[1], cols[2]].map(|c| c.unwrap_or_default());
        if let Some(bad) = w.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(DynamicsError::ConfigOutOfRange {
                file: source.to_string(),
                key: "normal_force_n".to_string(),
                value: *bad,
                valid: "> 0 in every row (the root stress per unit force divides by it)".into(),
            });
        }
        let per = |s: &[f64]| -> Vec<f64> { s.iter().zip(w).map(|(a, b)| a / b).collect() };
        let max = |s: &[f64]| s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // Periodic over the table's cycles (one pinion revolution for a table with errors).
        let period = table.cycles()? as f64;
        Ok(Some(Self {
            pinion: PeriodicLinear::with_period(&table.mesh_phase, &per(p), period),
            gear: PeriodicLinear::with_period(&table.mesh_phase, &per(g), period),
            static_max_pa: [max(p), max(g)],
        }))
    }

    /// The table's largest static root stress of the pinion and the gear (Pa).
    pub fn static_max_pa(&self) -> [f64; 2] {
        self.static_max_pa
    }

    /// s(φ) of the pinion and the gear (Pa/N).
    pub fn at_phase(&self, phase: f64) -> [f64; 2] {
        [self.pinion.value(phase), self.gear.value(phase)]
    }

    /// The largest dynamic root stress over a record of mesh forces `force_n` at times `t_s`
    /// (the module doc), with the model's mesh frequency.
    pub fn dynamic_max(
        &self,
        t_s: &[f64],
        force_n: &[f64],
        mesh_frequency_hz: f64,
    ) -> DynamicRootStress {
        let mut max_pa = [f64::NEG_INFINITY; 2];
        for (&t, &f) in t_s.iter().zip(force_n) {
            // The interpolants wrap the phase f_m·t by their period (the table's cycles).
            let s = self.at_phase(t * mesh_frequency_hz);
            for k in 0..2 {
                max_pa[k] = max_pa[k].max(s[k] * f);
            }
        }
        DynamicRootStress {
            max_pa,
            static_max_pa: self.static_max_pa,
            dynamic_factor: [
                max_pa[0] / self.static_max_pa[0],
                max_pa[1] / self.static_max_pa[1],
            ],
        }
    }
}
