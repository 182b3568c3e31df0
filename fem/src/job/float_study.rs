//! The float study: the stiffness job ([`super::stiffness::run_stiffness`]) at several pinion
//! floats, summarized one row per case with the measures a designer compares, and the text of
//! `float_summary.csv`. `facegear stiffness --float-mm A,B,…` writes it beside the tables and
//! draws its plots; the end-to-end tests call the same functions.
//!
//! Row i of a table stands for the phase interval up to the next row (the last wraps to
//! C + φ₀, C the table's cycles):
//!
//! ```text
//! w_i              = φ_{i+1} − φ_i                       (Σ w_i = C)
//! two_pair_share   = Σ_{i: pairs_i ≥ 2} w_i               (of one mesh cycle, C = 1)
//! mean load radius = Σ_i w_i r_i                          (the weighted mean, C = 1)
//! mean k_m         = (1/C) ∫ k_m(φ) dφ of the periodic piecewise-linear interpolant
//! peak-to-peak k_m = max_i k_i − min_i k_i
//! ```

use table::columns::{LOAD_CENTRE_RADIUS, MAX_CONTACT_PRESSURE, PAIRS_IN_CONTACT};
use table::StiffnessTable;

use super::stiffness::StiffnessRun;

/// The summary of one case's stiffness table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatRow {
    /// The pinion float, m.
    pub float_offset_m: f64,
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

impl FloatRow {
    /// Summarizes the table of the float `float_offset_m` (module doc).
    pub fn of_table(float_offset_m: f64, t: &StiffnessTable) -> Self {
        let k = &t.k_mesh_n_per_m;
        let (lo, hi) = k
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let n = t.mesh_phase.len();
        let weight = |i: usize| {
            let next = if i + 1 < n {
                t.mesh_phase[i + 1]
            } else {
                1.0 + t.mesh_phase[0]
            };
            next - t.mesh_phase[i]
        };
        let two_pair_share = column(t, PAIRS_IN_CONTACT.name)
            .map(|p| (0..n).filter(|&i| p[i] >= 2.0).map(weight).sum::<f64>());
        let max_pressure_pa =
            column(t, MAX_CONTACT_PRESSURE.name).map(|p| p.iter().copied().fold(0.0, f64::max));
        let load_centre_radius_m = column(t, LOAD_CENTRE_RADIUS.name).map(|r| {
            let mean = (0..n).map(|i| r[i] * weight(i)).sum::<f64>();
            let (a, b) = r
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            (mean, a, b)
        });
        Self {
            float_offset_m,
            mean_n_per_m: t.mean_k_mesh_n_per_m(),
            peak_to_peak_n_per_m: hi - lo,
            two_pair_share,
            max_pressure_pa,
            load_centre_radius_m,
        }
    }
}

/// The float study of a stiffness run: one row per case (floats outer, torques inner, as the
/// run holds them), or `None` when the run's cases are at one float only (no study to draw).
pub fn float_study(run: &StiffnessRun) -> Option<Vec<FloatRow>> {
    let first = run.cases.first()?.float_offset_m;
    if run.cases.iter().all(|c| c.float_offset_m == first) {
        return None;
    }
    Some(
        run.cases
            .iter()
            .map(|c| FloatRow::of_table(c.float_offset_m, &c.table))
            .collect(),
    )
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6e}")).unwrap_or_default()
}

/// The text of `float_summary.csv`: a header stating the units, one row per [`FloatRow`] at 7
/// significant digits; an empty cell where the method's table has no such column. `method`
/// names the method in the first line (`FE contact`, `analytic slices`).
pub fn float_summary_csv(method: &str, rows: &[FloatRow]) -> String {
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
            r.float_offset_m,
            r.mean_n_per_m,
            r.peak_to_peak_n_per_m,
            cell(r.two_pair_share),
            cell(r.max_pressure_pa),
            cell(m),
            cell(a),
            cell(b)
        ));
    }
    s
}
