//! Loaded transmission error over load: one row per pinion torque of a cycle solved with the
//! compliance computed once (the compliance of linear-elastic bodies does not depend on the
//! load; only the contact does), and the CSV that `facegear stiffness --torque-n-m` writes.
//!
//! # What a row holds
//!
//! The loaded TE of position m is e_m = r_b1·θ_m (along the line of action, the driven member
//! held where the nominal flanks touch; [`crate::cycle::spur`]): the unloaded TE of the
//! modified flanks plus the elastic approach. Over the N positions of one mesh cycle (phase
//! m/N):
//!
//! ```text
//! peak-to-peak   Δe = max_m e_m − min_m e_m
//! harmonic h     E_h = (2/N)·|Σ_m e_m·exp(−2πi·h·m/N)|      (h = 1, 2, 3; amplitude of the
//!                                                          h-th mesh harmonic, needs N > 2h)
//! ```
//!
//! The peak-to-peak over the positions alone misses an extreme between them (a relieved tip's
//! kink); `lte_summary.csv` reports it refined between the positions ([`LteSummaryRow`],
//! [`crate::lte_extrema`], computed by [`crate::job::lte_summary`]) with the sampled one beside it.
//!
//! For perfect flanks e_m = T_p/(r_b1·k_m(m)), so the peak-to-peak follows from k_m and the load
//! (the consistency of the two outputs); a profile relief sized for a load flattens e(t) there,
//! which is why gear engineers read it from the minimum of Δe against the torque (Harris 1958;
//! Munro 1967: the "Harris map").
//!
//! Sources: S. L. Harris, Proc. IMechE 172 (1958) 87–112; R. G. Munro, PhD thesis, Cambridge
//! 1962 and Proc. IMechE 1967; ISO 21771:2007 §4.5 (the modifications).

use std::f64::consts::PI;

use crate::cycle::PositionResult;
use crate::error::FemError;
use crate::lte_extrema::{ConvergedPeakToPeak, ExtremaSettings};

/// The mesh harmonics of the loaded TE that a row reports.
pub const HARMONICS: usize = 3;

/// One torque of a loaded-TE-over-load study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LteRow {
    /// Pinion torque T_p \[N·m\].
    pub torque_n_m: f64,
    /// Mean k_m over the cycle \[N/m\].
    pub mean_k_mesh_n_per_m: f64,
    /// Mean loaded TE \[m\].
    pub mean_loaded_te_m: f64,
    /// Peak-to-peak loaded TE \[m\].
    pub loaded_te_peak_to_peak_m: f64,
    /// Amplitudes of the first [`HARMONICS`] mesh harmonics of the loaded TE \[m\].
    pub loaded_te_harmonics_m: [f64; HARMONICS],
    /// Peak-to-peak unloaded TE of the same cycle \[m\] (it does not depend on the load).
    pub unloaded_te_peak_to_peak_m: f64,
    /// Share of the mesh cycle (of its positions) where two or more pairs carry load \[1\].
    pub two_pair_share: f64,
    /// Largest contact pressure over the cycle \[Pa\].
    pub max_contact_pressure_pa: f64,
}

/// max − min of a series (in the series' unit; −∞ for an empty one): the peak-to-peak of a
/// sampled TE curve.
pub fn peak_to_peak(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    hi - lo
}

/// The amplitude (2/N)·|Σ e_m exp(−2πi h m/N)| of harmonic h of N equally spaced samples of one
/// period.
pub fn harmonic_amplitude(samples: &[f64], harmonic: usize) -> f64 {
    let n = samples.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (m, &e) in samples.iter().enumerate() {
        let a = -2.0 * PI * harmonic as f64 * m as f64 / n;
        re += e * a.cos();
        im += e * a.sin();
    }
    2.0 * (re * re + im * im).sqrt() / n
}

impl LteRow {
    /// The row of a cycle solved at `torque_n_m` (positions equally spaced over one mesh cycle,
    /// or over the C mesh cycles of a pinion revolution, as
    /// [`crate::cycle::spur::spur_mesh_cycle`] and the face-gear cycle give them).
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] (`fem.positions`) when the cycle has 2·[`HARMONICS`]
    /// positions or fewer (the third harmonic needs N > 6), or a non-finite result.
    pub fn from_cycle(torque_n_m: f64, results: &[PositionResult]) -> Result<Self, FemError> {
        let n = results.len();
        if n <= 2 * HARMONICS {
            return Err(FemError::InvalidSetting {
                key: "fem.positions",
                value: n as f64,
                valid: "> 6 for the loaded TE's first three mesh harmonics",
            });
        }
        let lte: Vec<f64> = results.iter().map(|r| r.loaded_te_m).collect();
        let ute: Vec<f64> = results.iter().map(|r| r.unloaded_te_m).collect();
        // A cycle over a pinion revolution (manufacturing errors) holds C mesh cycles: mesh
        // harmonic h is its DFT line h·C.
        let cycles = results
            .last()
            .map_or(1, |r| r.mesh_phase.floor() as usize + 1);
        let mut harmonics = [0.0; HARMONICS];
        for (h, slot) in harmonics.iter_mut().enumerate() {
            *slot = harmonic_amplitude(&lte, (h + 1) * cycles);
        }
        let row = Self {
            torque_n_m,
            mean_k_mesh_n_per_m: results.iter().map(|r| r.k_mesh_n_per_m).sum::<f64>() / n as f64,
            mean_loaded_te_m: lte.iter().sum::<f64>() / n as f64,
            loaded_te_peak_to_peak_m: peak_to_peak(&lte),
            loaded_te_harmonics_m: harmonics,
            unloaded_te_peak_to_peak_m: peak_to_peak(&ute),
            two_pair_share: results.iter().filter(|r| r.pairs_in_contact >= 2).count() as f64
                / n as f64,
            max_contact_pressure_pa: results
                .iter()
                .map(|r| r.max_pressure_pa)
                .fold(0.0, f64::max),
        };
        let all = [
            row.mean_k_mesh_n_per_m,
            row.mean_loaded_te_m,
            row.loaded_te_peak_to_peak_m,
            row.unloaded_te_peak_to_peak_m,
        ];
        if all
            .iter()
            .chain(&row.loaded_te_harmonics_m)
            .any(|v| !v.is_finite())
        {
            return Err(FemError::InvalidContactProblem {
                position: 0,
                reason: format!("loaded TE at {torque_n_m} N·m is not finite: {row:?}"),
            });
        }
        Ok(row)
    }
}

/// One torque of `lte_summary.csv`: the cycle's row over its positions and the peak-to-peak
/// refined between them ([`crate::lte_extrema`]), the study's value.
///
/// The sampled Δe over N positions misses an extreme that lies between them (the kink where a
/// relieved tip stops touching, or a pair's entry): it is below the true peak-to-peak by up to
/// |e′|·Δφ, and it jumps as the load moves the kink across a position. The refined value is the
/// one the summary reports, plots and takes its least over the torques on; the sampled one stays
/// beside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LteSummaryRow {
    /// The cycle's loaded TE over its positions.
    pub row: LteRow,
    /// The peak-to-peak refined between the positions.
    pub peak_to_peak: ConvergedPeakToPeak,
}

impl LteSummaryRow {
    /// The summary's value: the refined peak-to-peak loaded TE \[m\].
    pub fn value_m(&self) -> f64 {
        self.peak_to_peak.peak_to_peak_m
    }
}

/// The `lte_summary.csv` text of a study: a `#` header with the units and the refinement's
/// settings, then one row per torque.
pub fn lte_summary_csv(rows: &[LteSummaryRow], settings: &ExtremaSettings, design: &str) -> String {
    let mut s = format!(
        "# loaded transmission error over load: one row per pinion torque, compliance computed once ({design})\n\
         # units: torque N m, k N/m, TE m (along the line of action), two_pair_share 1 (share of the mesh cycle's positions), pressure Pa, pp_extra_solves count\n\
         # loaded_te_h<k>_m: amplitude of the k-th mesh harmonic of the loaded TE over the positions\n\
         # peak_to_peak_loaded_te_m: the extremes refined between the positions (fem::lte_extrema; tolerance {:e} m within {} halvings of the position step), pp_error_bound_m the bound on its remaining error, pp_converged 1 when the bound is within the tolerance; sampled_peak_to_peak_loaded_te_m: over the positions alone\n\
         pinion_torque_n_m,mean_k_mesh_n_per_m,mean_loaded_te_m,peak_to_peak_loaded_te_m,pp_error_bound_m,pp_converged,pp_extra_solves,sampled_peak_to_peak_loaded_te_m,loaded_te_h1_m,loaded_te_h2_m,loaded_te_h3_m,peak_to_peak_unloaded_te_m,two_pair_share,max_contact_pressure_pa\n",
        settings.tolerance_m, settings.max_levels
    );
    for LteSummaryRow {
        row: r,
        peak_to_peak: pp,
    } in rows
    {
        s.push_str(&format!(
            "{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n",
            r.torque_n_m,
            r.mean_k_mesh_n_per_m,
            r.mean_loaded_te_m,
            pp.peak_to_peak_m,
            pp.error_bound_m,
            u8::from(pp.converged),
            pp.extra_solves,
            r.loaded_te_peak_to_peak_m,
            r.loaded_te_harmonics_m[0],
            r.loaded_te_harmonics_m[1],
            r.loaded_te_harmonics_m[2],
            r.unloaded_te_peak_to_peak_m,
            r.two_pair_share,
            r.max_contact_pressure_pa
        ));
    }
    s
}

/// The torque at which the peak-to-peak loaded TE over the positions is least, and whether
/// that minimum is interior (both neighbours larger): `None` for no rows.
pub fn least_peak_to_peak(rows: &[LteRow]) -> Option<(f64, bool)> {
    least_of(
        rows.iter()
            .map(|r| (r.torque_n_m, r.loaded_te_peak_to_peak_m)),
    )
}

/// [`least_peak_to_peak`] on the refined peak-to-peak of a summary.
pub fn least_refined_peak_to_peak(rows: &[LteSummaryRow]) -> Option<(f64, bool)> {
    least_of(rows.iter().map(|r| (r.row.torque_n_m, r.value_m())))
}

/// The torque of the least value of (torque, value) pairs in torque order, and whether it is
/// interior.
fn least_of(values: impl Iterator<Item = (f64, f64)>) -> Option<(f64, bool)> {
    let v: Vec<(f64, f64)> = values.collect();
    let (i, _) = v
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?;
    Some((v[i].0, i > 0 && i + 1 < v.len()))
}
