//! Resource limits checked before a run allocates: a run that would need more memory than half
//! of the machine's is refused with the figure and the flags that set it.

use anyhow::{bail, Result};

/// Bytes a `dynamics` run holds per recorded time-series sample: the 15 recorded values (t, the
/// 12 states, λ, the mesh force) as f64, the same row as CSV text (≈ 25 characters per value),
/// and the spectrum's complex input of λ — an upper estimate, rounded up to 600.
pub const BYTES_PER_SAMPLE: u64 = 600;

/// The share of the machine's memory a run may plan to use.
pub const MEMORY_SHARE: f64 = 0.5;

/// The machine's total memory in bytes (`MemTotal` of `/proc/meminfo`), `None` where unknown.
pub fn total_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Refuses a time series of `steps_per_period × record_periods` samples that would need more
/// than [`MEMORY_SHARE`] of `total_bytes`.
///
/// # Errors
/// The estimate exceeds the limit: the message gives both figures and the flags to lower.
pub fn check_timeseries(
    steps_per_period: usize,
    record_periods: usize,
    total_bytes: Option<u64>,
) -> Result<()> {
    let Some(total) = total_bytes else {
        return Ok(());
    };
    let samples = (steps_per_period as u128) * (record_periods as u128);
    let need = samples * u128::from(BYTES_PER_SAMPLE);
    let limit = (total as f64 * MEMORY_SHARE) as u128;
    if need > limit {
        let max_samples = limit / u128::from(BYTES_PER_SAMPLE);
        bail!(
            "--steps-per-period {steps_per_period} × --record-periods {record_periods} = {samples} time-series samples would need about {:.1} GB ({BYTES_PER_SAMPLE} bytes each), more than {:.0} % of this machine's {:.1} GB; lower --steps-per-period or --record-periods (their product at most {max_samples})",
            need as f64 / 1e9,
            MEMORY_SHARE * 100.0,
            total as f64 / 1e9
        );
    }
    Ok(())
}
