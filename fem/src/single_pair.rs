//! The single-pair mesh stiffness of a table: one definition for every command that reports
//! it (`stiffness`, `validate`), so both compare the same number with ISO 6336-1's c′·b.
//!
//! ISO 6336-1 defines the single stiffness c′ as the maximum stiffness of one tooth pair in
//! contact (for spur gears it is reached near the pitch point, inside the single-contact
//! zone). From a table, in this order:
//!
//! ```text
//! 1. metadata `pitch_point_pair_stiffness_n_per_m`   (the analytic method states it)
//! 2. max { k_m(φ) : pairs_in_contact(φ) = 1 }        (FE tables carry the pair count)
//! 3. max { k_m(φ) : k_m(φ) ≤ ½(k₁₀ + k₉₀) }           (a table with neither: the single-
//!                                                      contact zone below the midpoint of
//!                                                      the 10th and 90th percentiles)
//! ```

use table::StiffnessTable;

/// How a table's single-pair stiffness was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SinglePairSource {
    /// The table's metadata `pitch_point_pair_stiffness_n_per_m`.
    PitchPointMetadata,
    /// The maximum over the positions where the table's `pairs_in_contact` is 1.
    SinglePairPositions,
    /// The maximum below the midpoint of the 10th and 90th percentiles of k_m.
    PercentileZone,
}

impl SinglePairSource {
    /// The definition in words, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            Self::PitchPointMetadata => "pitch-point pair stiffness from the table's metadata",
            Self::SinglePairPositions => {
                "maximum of k_m over the positions with one pair in contact"
            }
            Self::PercentileZone => {
                "maximum of k_m below the midpoint of its 10th and 90th percentiles \
                 (the table has no pairs_in_contact column)"
            }
        }
    }
}

/// The single-pair stiffness \[N/m\] of `table` and how it was found; `None` when the table
/// has a `pairs_in_contact` column but no position with a single pair (a contact ratio ≥ 2
/// at the table's resolution).
pub fn single_pair_stiffness(table: &StiffnessTable) -> Option<(f64, SinglePairSource)> {
    if let Some(v) = table
        .meta
        .pitch_point_pair_stiffness_n_per_m
        .filter(|v| v.is_finite() && *v > 0.0)
    {
        return Some((v, SinglePairSource::PitchPointMetadata));
    }
    let k = &table.k_mesh_n_per_m;
    if let Some((_, pairs)) = table
        .extra_columns
        .iter()
        .find(|(name, _)| name == "pairs_in_contact")
    {
        let v = k
            .iter()
            .zip(pairs)
            .filter(|(_, &n)| (n - 1.0).abs() < 0.5)
            .map(|(&k, _)| k)
            .fold(f64::NEG_INFINITY, f64::max);
        return v
            .is_finite()
            .then_some((v, SinglePairSource::SinglePairPositions));
    }
    let mut s = k.clone();
    s.sort_by(f64::total_cmp);
    let n = s.len() as f64;
    let pct = |q: f64| s[((q * (n - 1.0)).round() as usize).min(s.len() - 1)];
    let threshold = 0.5 * (pct(0.1) + pct(0.9));
    let v = s
        .iter()
        .copied()
        .filter(|&k| k <= threshold)
        .fold(f64::NEG_INFINITY, f64::max);
    v.is_finite()
        .then_some((v, SinglePairSource::PercentileZone))
}
