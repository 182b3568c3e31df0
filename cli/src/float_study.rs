//! The float study of `facegear stiffness --float-mm A,B,...` on disk: `float_summary.csv`
//! ([`fem::job::float_study`]: one row per offset with the measures a designer compares) and its
//! plots beside the tables.

use std::path::Path;

use anyhow::Result;
use fem::job::float_study::{float_summary_csv, FloatRow};

use crate::plot::Figure;

/// Writes `float_summary.csv` and `float_summary_stiffness.png/.svg`,
/// `float_summary_contact.png/.svg` into `dir`.
///
/// # Errors
/// A file cannot be written.
pub fn write_summary(dir: &Path, method: &str, rows: &[FloatRow]) -> Result<()> {
    let s = float_summary_csv(method, rows);
    crate::io::write_atomic(&dir.join("float_summary.csv"), s.as_bytes())?;
    Figure::new(
        "Mesh stiffness against the pinion float",
        "float offset (mm)",
        "k_m (1e8 N/m)",
    )
    .line(
        "mean",
        rows.iter()
            .map(|r| (r.float_offset_m * 1e3, r.mean_n_per_m * 1e-8))
            .collect(),
    )
    .line(
        "peak-to-peak",
        rows.iter()
            .map(|r| (r.float_offset_m * 1e3, r.peak_to_peak_n_per_m * 1e-8))
            .collect(),
    )
    .save(&dir.join("float_summary_stiffness"))?;
    if rows.iter().all(|r| r.load_centre_radius_m.is_some()) {
        let pick = |f: fn((f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
            rows.iter()
                .filter_map(|r| {
                    r.load_centre_radius_m
                        .map(|x| (r.float_offset_m * 1e3, f(x) * 1e3))
                })
                .collect()
        };
        Figure::new(
            "Where the load sits on the face width, against the float",
            "float offset (mm)",
            "face-gear radius of the load centre (mm)",
        )
        .line("mean", pick(|x| x.0))
        .line("smallest", pick(|x| x.1))
        .line("largest", pick(|x| x.2))
        .save(&dir.join("float_summary_contact"))?;
    }
    Ok(())
}
