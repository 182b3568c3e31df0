//! R_g, the face gear's radius at the load centre, from the stiffness table the model runs on.
//!
//! The FE's load centre moves out along the face with the pinion float (on the seed design from
//! 201.9 mm at float 0 to 206.2 mm at 0.1 mm, FE at 400 N·m, 32 positions), so R_g belongs to the table of that float, not to
//! the config: the float reaches the dynamics through R_g (the gear's inertia referred to the
//! line of action, I_g/R_g², and T_g = T_p·R_g/R_p) as well as through k_m. A table without a
//! load centre (the synthetic example, a user's table) takes `[dynamics]
//! gear_mean_contact_radius_m`, and the commands say which one they used.

use serde::{Deserialize, Serialize};

use crate::error::{DynamicsError, Result};
use crate::params::{check, DynamicsSection, Range};
use table::StiffnessTable;

/// Where R_g came from (for the run's output).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GearRadiusSource {
    /// The table's load centre (its `load_centre_radius_m` metadata, else the mean of that
    /// column over the mesh cycle).
    TableLoadCentre,
    /// `[dynamics] gear_mean_contact_radius_m`: the table has no load centre.
    Config,
}

/// R_g of the table the model runs on, m: its `load_centre_radius_m` metadata if it has one,
/// else the mean of its `load_centre_radius_m` column over the mesh cycle (the rows are
/// evenly spaced in mesh phase, so the row mean is the time mean), else `None`.
///
/// ```text
/// R_g = (1/n) Σ_i r_lc(φ_i)
/// ```
///
/// # Errors
/// [`DynamicsError::ConfigOutOfRange`] naming `source` if the table's load centre is not a
/// finite positive number (a row without contact has no load centre: a table with such a row
/// is refused rather than averaged around it).
pub fn gear_radius_from_table(table: &StiffnessTable, source: &str) -> Result<Option<f64>> {
    let key = "load_centre_radius_m";
    if let Some(v) = table.meta.load_centre_radius_m {
        check(source, key, v, Range::Positive)?;
        return Ok(Some(v));
    }
    let Some((_, col)) = table.extra_columns.iter().find(|(name, _)| name == key) else {
        return Ok(None);
    };
    if let Some(bad) = col.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        check(source, key, *bad, Range::Positive)?;
    }
    if col.is_empty() {
        return Ok(None);
    }
    Ok(Some(col.iter().sum::<f64>() / col.len() as f64))
}

/// R_g for a model on `table` and where it came from: the table's load centre
/// ([`gear_radius_from_table`]), else `[dynamics] gear_mean_contact_radius_m`.
///
/// # Errors
/// A bad load centre in the table; [`DynamicsError::ConfigMissing`] naming `file` when the
/// table has none and the section gives none.
pub fn gear_radius(
    table: &StiffnessTable,
    table_source: &str,
    section: &DynamicsSection,
    file: &str,
) -> Result<(f64, GearRadiusSource)> {
    if let Some(r) = gear_radius_from_table(table, table_source)? {
        return Ok((r, GearRadiusSource::TableLoadCentre));
    }
    match section.gear_mean_contact_radius_m {
        Some(r) => Ok((r, GearRadiusSource::Config)),
        None => Err(DynamicsError::ConfigMissing {
            file: file.into(),
            key: "dynamics.gear_mean_contact_radius_m".into(),
            valid: format!(
                "the table {table_source} has no load_centre_radius_m, so R_g must be given in metres, > 0"
            ),
        }),
    }
}
