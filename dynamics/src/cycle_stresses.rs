//! The stresses a stiffness table carries over the mesh cycle, and their largest dynamic values
//! over the recorded window of a run: the tooth-root stress of both members and the contact
//! pressure.
//!
//! ```text
//! root stress (linear in the load, crate::dynamic_stress):
//!   σ_dyn(t) = s(φ)·F(t),           s(φ) = σ_root(φ) / W(φ)
//! contact pressure (Hertz, line contact):
//!   p_dyn(t) = q(φ)·√F(t),          q(φ) = p_max(φ) / √W(φ)    (F > 0; 0 when the teeth are apart)
//! φ = f_m·t mod C (the mesh phase, C the table's cycles); maxima over the recorded samples.
//! ```
//!
//! W(φ) is the table's `normal_force_n` at its own torque, σ_root and p_max its
//! `root_stress_*_pa` and `max_contact_pressure_pa` columns. The root stress is linear in the
//! contact forces (the FE is linear at a fixed contact pattern), so its scale is F/W. The contact
//! pressure is not: the Hertz peak pressure of two cylinders pressed together along a line of
//! length L is p₀ = √(F·E*/(π·L·R′)) (Johnson, *Contact Mechanics*, 1985, eq. 4.45), so at a fixed
//! contact length and curvature p ∝ √F, and the table's pressure at its own force W is scaled by
//! √(F/W). This is the spur pair's contact. The face gear's localized (point) contact would give
//! p₀ ∝ F^(1/3) (Johnson eq. 4.23) while its ellipse lies inside the face, and √F where the
//! face width truncates the ellipse into a line; √ is kept for both, which for a dynamic force
//! above the static one (the case that matters) overestimates a point contact's pressure: the
//! conservative side. Back-side contact (F < 0) loads the other flank, which the table does not
//! describe: it gives no pressure and no (tensile) root stress here.

use serde::{Deserialize, Serialize};
use table::{PeriodicLinear, StiffnessTable};

use crate::dynamic_stress::StressPerForce;
use crate::error::{DynamicsError, Result};

/// The table column of the peak contact pressure at each mesh position, Pa.
pub const CONTACT_PRESSURE_COLUMN: &str = "max_contact_pressure_pa";
/// The table column of the total normal mesh force at each mesh position, N.
pub const NORMAL_FORCE_COLUMN: &str = "normal_force_n";

/// The contact pressure per √newton over the mesh cycle, q(φ) = p_max(φ)/√W(φ) (module doc).
#[derive(Debug, Clone)]
pub struct PressurePerRootForce {
    per_root_force: PeriodicLinear,
    static_max_pa: f64,
}

impl PressurePerRootForce {
    /// From a table's `max_contact_pressure_pa` and `normal_force_n` columns; `Ok(None)` if it
    /// lacks either (the pressure scales with the force, so it needs both).
    ///
    /// # Errors
    /// [`DynamicsError::ConfigOutOfRange`] for a force not > 0 or a pressure not finite and ≥ 0.
    pub fn from_table(table: &StiffnessTable, source: &str) -> Result<Option<Self>> {
        let Some(p) = column(table, CONTACT_PRESSURE_COLUMN) else {
            return Ok(None);
        };
        // Without the force the pressure cannot be scaled (an analytic table has the pressure
        // and no force column): no dynamic pressure, which the output shows as empty.
        let Some(w) = column(table, NORMAL_FORCE_COLUMN) else {
            return Ok(None);
        };
        if let Some(bad) = w.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(out_of_range(
                source,
                NORMAL_FORCE_COLUMN,
                *bad,
                "> 0 in every row",
            ));
        }
        if let Some(bad) = p.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(out_of_range(
                source,
                CONTACT_PRESSURE_COLUMN,
                *bad,
                "finite and ≥ 0 in every row",
            ));
        }
        let q: Vec<f64> = p.iter().zip(w).map(|(p, w)| p / w.sqrt()).collect();
        let period = table.cycles()? as f64;
        Ok(Some(Self {
            per_root_force: PeriodicLinear::with_period(&table.mesh_phase, &q, period),
            static_max_pa: p.iter().copied().fold(0.0, f64::max),
        }))
    }

    /// The contact pressure at mesh phase `phase` under the normal mesh force `force_n`, Pa:
    /// q(φ)·√F for F > 0, zero otherwise (module doc).
    pub fn pressure_pa(&self, phase: f64, force_n: f64) -> f64 {
        if force_n > 0.0 {
            self.per_root_force.value(phase) * force_n.sqrt()
        } else {
            0.0
        }
    }
}

/// What a table carries of the stresses over the mesh cycle: the root stress per unit force
/// and the contact pressure per √newton, each where its columns are present.
#[derive(Debug, Clone)]
pub struct CycleStresses {
    root: Option<StressPerForce>,
    pressure: Option<PressurePerRootForce>,
}

/// The largest dynamic stresses over a run's recorded window (Pa); `None` where the table has
/// no column for it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicStressMax {
    /// max σ_dyn of the pinion's root (tension positive), Pa.
    pub root_stress_pinion_pa: Option<f64>,
    /// max σ_dyn of the face gear's (or spur gear's) root, Pa.
    pub root_stress_gear_pa: Option<f64>,
    /// max p_dyn, the peak contact pressure, Pa.
    pub contact_pressure_pa: Option<f64>,
}

/// The largest dynamic stresses of one run beside the table's static maxima (Pa) and their
/// ratios (dimensionless); `None` where the table has no column for it. The three dynamic values
/// are [`DynamicStressMax`]'s, the same numbers `bifurcation` and `regime-map` report as
/// `dynamic_root_stress_pinion_pa`, `dynamic_root_stress_gear_pa` and
/// `dynamic_contact_pressure_pa`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicStressRecord {
    /// max σ_dyn of the pinion's root over the record, Pa.
    pub dynamic_root_stress_pinion_pa: Option<f64>,
    /// max σ_dyn of the gear's root over the record, Pa.
    pub dynamic_root_stress_gear_pa: Option<f64>,
    /// max p_dyn over the record, Pa (q(φ)·√F, module doc).
    pub dynamic_contact_pressure_pa: Option<f64>,
    /// The table's largest static root stress of the pinion, Pa.
    pub static_root_stress_pinion_pa: Option<f64>,
    /// The table's largest static root stress of the gear, Pa.
    pub static_root_stress_gear_pa: Option<f64>,
    /// The table's largest static contact pressure, Pa.
    pub static_contact_pressure_pa: Option<f64>,
    /// dynamic / static root stress of the pinion (1).
    pub root_stress_factor_pinion: Option<f64>,
    /// dynamic / static root stress of the gear (1).
    pub root_stress_factor_gear: Option<f64>,
    /// dynamic / static contact pressure (1; about √ of the force's dynamic factor).
    pub contact_pressure_factor: Option<f64>,
}

impl CycleStresses {
    /// From a table; `Ok(None)` if it has neither the root-stress nor the pressure columns
    /// (a synthetic table, or one written before the stresses).
    ///
    /// # Errors
    /// Those of [`StressPerForce::from_table`] and [`PressurePerRootForce::from_table`].
    pub fn from_table(table: &StiffnessTable, source: &str) -> Result<Option<Self>> {
        // The normal force alone (a table with the pressure only) is no root-stress table.
        let has_root = ["root_stress_pinion_pa", "root_stress_gear_pa"]
            .iter()
            .any(|c| column(table, c).is_some());
        let root = if has_root {
            StressPerForce::from_table(table, source)?
        } else {
            None
        };
        let pressure = PressurePerRootForce::from_table(table, source)?;
        Ok((root.is_some() || pressure.is_some()).then_some(Self { root, pressure }))
    }

    /// Whether the table has the root-stress columns.
    pub fn has_root_stress(&self) -> bool {
        self.root.is_some()
    }

    /// Whether the table has the contact-pressure column.
    pub fn has_contact_pressure(&self) -> bool {
        self.pressure.is_some()
    }

    /// The largest dynamic stresses of a record ([`Self::dynamic_max`], the values a sweep and a
    /// map report) with the table's static maxima and their ratios: what `facegear dynamics`
    /// writes.
    pub fn record(
        &self,
        t_s: &[f64],
        force_n: &[f64],
        mesh_frequency_hz: f64,
    ) -> DynamicStressRecord {
        let d = self.dynamic_max(t_s, force_n, mesh_frequency_hz);
        let root = self.root.as_ref().map(StressPerForce::static_max_pa);
        let pressure = self.pressure.as_ref().map(|p| p.static_max_pa);
        let ratio = |a: Option<f64>, b: Option<f64>| Some(a? / b?);
        DynamicStressRecord {
            dynamic_root_stress_pinion_pa: d.root_stress_pinion_pa,
            dynamic_root_stress_gear_pa: d.root_stress_gear_pa,
            dynamic_contact_pressure_pa: d.contact_pressure_pa,
            static_root_stress_pinion_pa: root.map(|r| r[0]),
            static_root_stress_gear_pa: root.map(|r| r[1]),
            static_contact_pressure_pa: pressure,
            root_stress_factor_pinion: ratio(d.root_stress_pinion_pa, root.map(|r| r[0])),
            root_stress_factor_gear: ratio(d.root_stress_gear_pa, root.map(|r| r[1])),
            contact_pressure_factor: ratio(d.contact_pressure_pa, pressure),
        }
    }

    /// The largest dynamic stresses over a record of normal mesh forces `force_n` at times
    /// `t_s` (s; the phase is f_m·t), with the model's mesh frequency `mesh_frequency_hz`.
    pub fn dynamic_max(
        &self,
        t_s: &[f64],
        force_n: &[f64],
        mesh_frequency_hz: f64,
    ) -> DynamicStressMax {
        let root = self
            .root
            .as_ref()
            .map(|r| r.dynamic_max(t_s, force_n, mesh_frequency_hz).max_pa);
        let pressure = self.pressure.as_ref().map(|q| {
            t_s.iter()
                .zip(force_n)
                .map(|(&t, &f)| q.pressure_pa(t * mesh_frequency_hz, f))
                .fold(0.0, f64::max)
        });
        DynamicStressMax {
            root_stress_pinion_pa: root.map(|r| r[0]),
            root_stress_gear_pa: root.map(|r| r[1]),
            contact_pressure_pa: pressure,
        }
    }
}

fn column<'a>(table: &'a StiffnessTable, name: &str) -> Option<&'a [f64]> {
    table
        .extra_columns
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.as_slice())
}

fn out_of_range(source: &str, key: &str, value: f64, valid: &str) -> DynamicsError {
    DynamicsError::ConfigOutOfRange {
        file: source.to_string(),
        key: key.to_string(),
        value,
        valid: valid.to_string(),
    }
}
