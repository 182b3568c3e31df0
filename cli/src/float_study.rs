//! The float study of `facegear stiffness --float-mm A,B,...`: one row per offset with the
//! measures a designer compares (`float_summary.csv` and its plots beside the tables).

use std::path::Path;

use anyhow::Result;
use table::StiffnessTable;

use crate::plot::Figure;

/// The summary of one offset's stiffness table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatRow {
    /// The float, mm (as typed).
    pub float_mm: f64,
    /// Mean of the k_m interpolant over the cycle, N/m.
    pub mean_n_per_m: f64,
    /// Peak-to-peak of k_m over the rows, N/m.
    pub peak_to_peak_n_per_m: f64,
    /// Share of the cycle with two or more pairs in contact (rows weighted by their phase
    /// interval), or `None` when the table has no `pairs_in_contact` column.
    pub two_pair_share: Option<f64>,
    /// Largest contact pressure over the cycle, Pa (`max_contact_pressure_pa` column).
    pub max_pressure_pa: Option<f64>,
    /// Mean, smallest and largest face-gear radius of the load centre over the cycle, m
    /// (`load_centre_radius_m` column).
    pub load_centre_radius_m: Option<(f64, f64, f64)>,
}

fn column<'a>(t: &'a StiffnessTable, name: &str) -> Option<&'a [f64]> {
    t.extra_columns
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.as_slice())
}

/// Summarizes one table.
pub fn summarize(float_mm: f64, t: &StiffnessTable) -> FloatRow {
    let k = &t.k_mesh_n_per_m;
    let (lo, hi) = k
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let n = t.mesh_phase.len();
    // Row i stands for the phase interval up to the next row (the last wraps to 1 + the first).
    let weight = |i: usize| {
        let next = if i + 1 < n {
            t.mesh_phase[i + 1]
        } else {
            1.0 + t.mesh_phase[0]
        };
        next - t.mesh_phase[i]
    };
    let two_pair_share = column(t, "pairs_in_contact")
        .map(|p| (0..n).filter(|&i| p[i] >= 2.0).map(weight).sum::<f64>());
    let max_pressure_pa =
        column(t, "max_contact_pressure_pa").map(|p| p.iter().copied().fold(0.0, f64::max));
    let load_centre_radius_m = column(t, "load_centre_radius_m").map(|r| {
        let mean = (0..n).map(|i| r[i] * weight(i)).sum::<f64>();
        let (a, b) = r
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        (mean, a, b)
    });
    FloatRow {
        float_mm,
        mean_n_per_m: t.mean_k_mesh_n_per_m(),
        peak_to_peak_n_per_m: hi - lo,
        two_pair_share,
        max_pressure_pa,
        load_centre_radius_m,
    }
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6e}")).unwrap_or_default()
}

/// Writes `float_summary.csv` and `float_summary_stiffness.png/.svg`,
/// `float_summary_contact.png/.svg` into `dir`.
///
/// # Errors
/// A file cannot be written.
pub fn write_summary(dir: &Path, method: &str, rows: &[FloatRow]) -> Result<()> {
    let mut s = format!(
        "# float study: one row per pinion float offset ({method})\n\
         # units: float_offset_m m, k N/m, two_pair_share 1 (share of the mesh cycle), pressure Pa, radius m\n\
         # an empty cell: the method's table has no such column\n\
         float_offset_m,mean_k_mesh_n_per_m,peak_to_peak_k_n_per_m,two_pair_share,max_contact_pressure_pa,\
         load_centre_radius_mean_m,load_centre_radius_min_m,load_centre_radius_max_m\n"
    );
    for r in rows {
        let (m, a, b) = match r.load_centre_radius_m {
            Some((m, a, b)) => (Some(m), Some(a), Some(b)),
            None => (None, None, None),
        };
        s.push_str(&format!(
            "{:.6e},{:.6e},{:.6e},{},{},{},{},{}\n",
            r.float_mm * 1e-3,
            r.mean_n_per_m,
            r.peak_to_peak_n_per_m,
            cell(r.two_pair_share),
            cell(r.max_pressure_pa),
            cell(m),
            cell(a),
            cell(b)
        ));
    }
    crate::io::write_atomic(&dir.join("float_summary.csv"), s.as_bytes())?;
    Figure::new(
        "Mesh stiffness against the pinion float",
        "float offset (mm)",
        "k_m (1e8 N/m)",
    )
    .line(
        "mean",
        rows.iter()
            .map(|r| (r.float_mm, r.mean_n_per_m * 1e-8))
            .collect(),
    )
    .line(
        "peak-to-peak",
        rows.iter()
            .map(|r| (r.float_mm, r.peak_to_peak_n_per_m * 1e-8))
            .collect(),
    )
    .save(&dir.join("float_summary_stiffness"))?;
    if rows.iter().all(|r| r.load_centre_radius_m.is_some()) {
        let pick = |f: fn((f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
            rows.iter()
                .filter_map(|r| r.load_centre_radius_m.map(|x| (r.float_mm, f(x) * 1e3)))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_weights_rows_by_their_phase_interval() {
        let t = StiffnessTable::new(
            table::TableMeta::default(),
            vec![0.0, 0.25, 0.5],
            vec![2e8, 4e8, 3e8],
            None,
            vec![
                ("pairs_in_contact".into(), vec![2.0, 1.0, 2.0]),
                ("max_contact_pressure_pa".into(), vec![1e9, 2e9, 1.5e9]),
            ],
        )
        .expect("table");
        let r = summarize(0.1, &t);
        // rows 0 and 2 have two pairs; they stand for 0.25 and 0.5 of the cycle.
        assert!((r.two_pair_share.expect("share") - 0.75).abs() < 1e-12);
        assert_eq!(r.peak_to_peak_n_per_m, 2e8);
        assert_eq!(r.max_pressure_pa, Some(2e9));
        assert_eq!(r.load_centre_radius_m, None);
    }
}
