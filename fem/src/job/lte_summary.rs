//! The loaded-TE-over-load rows of a stiffness job over several torques: each torque's cycle
//! reduced to its [`LteRow`] and its peak-to-peak refined between the positions on the job's one
//! compliance ([`crate::lte_extrema`], the same refinement as the relief map's cells).
//!
//! ```text
//! Δe_refined = max e − min e over the N sampled positions and the refinement's extra ones,
//!              true Δe − Δe_refined ≤ pp_error_bound_m  (module doc of crate::lte_extrema)
//! ```
//!
//! The extra positions are solved with the design's own flanks at the case's float and torque
//! ([`ReliefCase::loaded_te_at`]), so a refined position on the sampled grid is the sampled
//! position itself.

use geometry::Design;

use crate::cycle::CycleSettings;
use crate::cycle::PositionResult;
use crate::error::FemError;
use crate::job::stiffness::FeBodies;
use crate::loaded_te::{LteRow, LteSummaryRow};
use crate::lte_extrema::{refine_peak_to_peak, ExtremaSettings};
use crate::relief_map::ReliefCase;

/// The summary row of one (float, torque) case: `cycle` is the case's solved cycle of
/// `positions` per mesh cycle (over the table's cycles), on `bodies`' compliance.
///
/// # Errors
/// [`FemError::InvalidSetting`] for a cycle too short for the harmonics or bad settings,
/// bodies of another design, and the contact errors of the extra positions.
pub fn lte_summary_row(
    bodies: &FeBodies,
    design: &Design,
    float_offset_m: f64,
    torque_n_m: f64,
    positions: usize,
    cycle: &[PositionResult],
    settings: &ExtremaSettings,
) -> Result<LteSummaryRow, FemError> {
    let row = LteRow::from_cycle(torque_n_m, cycle)?;
    let samples: Vec<f64> = cycle.iter().map(|r| r.loaded_te_m).collect();
    let refine = |case: &ReliefCase<'_>| {
        let m = *case.base_modification();
        refine_peak_to_peak(&samples, positions, settings, &|n, idx| {
            case.loaded_te_at(m, torque_n_m, n, idx)
        })
    };
    let peak_to_peak = match (bodies, design) {
        (FeBodies::Spur(b), Design::Spur(pair)) => refine(&ReliefCase::Spur {
            pair,
            pinion: &b.pinion_flank,
            gear: &b.gear_flank,
            settings: CycleSettings {
                positions,
                pinion_torque_n_m: torque_n_m,
                ..CycleSettings::spur_defaults()
            },
        })?,
        (FeBodies::FaceGear(b), Design::FaceGear(drive)) => {
            let mut d = drive.clone();
            d.misalignment.float_offset_m = float_offset_m;
            refine(&ReliefCase::FaceGear {
                drive: &d,
                pinion: &b.pinion_flank,
                face: &b.face_flank,
                settings: CycleSettings {
                    positions,
                    pinion_torque_n_m: torque_n_m,
                    ..CycleSettings::face_gear_defaults()
                },
            })?
        }
        _ => {
            return Err(FemError::InvalidSetting {
                key: "FE bodies",
                value: 0.0,
                valid: "the bodies of the request's design",
            })
        }
    };
    Ok(LteSummaryRow { row, peak_to_peak })
}
