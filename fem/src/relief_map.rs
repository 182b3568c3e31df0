//! Relief sizing: the peak-to-peak loaded transmission error on a grid of pinion tip-relief
//! amount × start diameter (× lead crowning), per pinion torque, from the flank compliance
//! computed once.
//!
//! # Why one compliance serves every cell
//!
//! The bodies are linear-elastic and the modification is a removal δ(t, z) of a few µm from the
//! nominal flank, far below the mesh size: it changes the initial gaps h_i of the contact
//! candidates (`fem::cycle`'s spur and face-gear gaps) and nothing of the compliance C. Each cell
//! of the map is therefore only the contact problem
//!
//! ```text
//! C·p = θ·a − h(δ),   p ≥ 0,  g ≥ 0,  p·g = 0,   Σ a_i p_i = T_p       (Conry & Seireg 1971)
//! ```
//!
//! re-solved at every mesh position with the cell's gaps, and its loaded TE e_m = r_b1·θ_m
//! reduced to the peak-to-peak Δe = max e − min e and the mesh harmonics of
//! [`crate::loaded_te::LteRow`].
//!
//! # The grid
//!
//! A cell is the design's own pinion modification with its tip relief replaced by a linear (or
//! parabolic) relief of amount C_a starting at the diameter d_sa (roll t_sa = √((d_sa/d_b)² − 1)),
//! full at the tip (ISO 21771:2007 §4.5; `geometry::modification`), and, where a crowning axis is
//! given, its lead crowning C_β replaced (the crown's centre kept); the root relief and the lead
//! slope stay as the design has them. The start is a diameter because that is what a drawing
//! states and what `[modification.pinion] tip_relief_start_diameter_m` takes. Each cell is
//! validated by `geometry`'s own [`ModificationConfig::validate`], so a map cell and the
//! `[modification.pinion]` written from it are the same flank.
//!
//! The map's minimum at a torque is the cell of least Δe; gear engineers size the relief at the
//! rated load that way (Harris 1958; Munro 1967; Smith, Gear Noise and Vibration, 2003, ch. 3).
//!
//! # The map's value is converged in the positions
//!
//! Δe over the N positions alone is not: a relief puts a kink in e(φ) where the relieved tip
//! stops touching, the maximum sits on it between positions, and the sampled Δe jumps as the
//! kink crosses a position (on the spur validation pair, 11.71, 13.04, 13.09, 13.14 µm at 16, 32,
//! 64, 128 positions for one cell). Each cell's Δe is therefore refined between the positions
//! by [`crate::lte_extrema`] (extra contact solves on the same compliance, `grid.peak_to_peak`)
//! until the bound on its error is within the stated tolerance, and that is the value the map's
//! minimum is taken on; the sampled Δe stays in [`ReliefPoint::row`].
//!
//! Sources: S. L. Harris, Proc. IMechE 172 (1958) 87–112; R. G. Munro, Proc. IMechE 1967;
//! J. D. Smith, Gear Noise and Vibration, 2nd ed., Marcel Dekker 2003; ISO 21771:2007 §4.5.

use rayon::prelude::*;

use crate::contact::FaceFlankCompliance;
use crate::contact::FlankCompliance;
use crate::cycle::face_gear::face_gear_positions;
use crate::cycle::spur::spur_positions;
use crate::cycle::CycleSettings;
use crate::cycle::PositionResult;
use crate::error::FemError;
use crate::loaded_te::{LteRow, HARMONICS};
use crate::lte_extrema::{refine_peak_to_peak, ConvergedPeakToPeak, ExtremaSettings};
use geometry::modification::{FlankLimits, MAX_AMOUNT_OVER_MODULE};
use geometry::{
    FaceGearDrive, FlankModification, ModificationConfig, ReliefShape, SpurGearDesign, SpurPair,
};

/// The axes of a relief map.
#[derive(Debug, Clone, PartialEq)]
pub struct ReliefGrid {
    /// Tip-relief amounts C_a \[m\], increasing, each in [0, 5 % of the module] (0 is the
    /// unrelieved flank).
    pub amounts_m: Vec<f64>,
    /// Tip-relief start diameters d_sa \[m\], increasing, strictly between the pinion's form and
    /// tip diameters.
    pub start_diameters_m: Vec<f64>,
    /// Lead crownings C_β \[m\], increasing; `None` keeps the design's crowning.
    pub crownings_m: Option<Vec<f64>>,
    /// The relief's shape (linear or parabolic in the roll angle).
    pub shape: ReliefShape,
    /// Pinion torques T_p \[N·m\], each > 0 and given once.
    pub torques_n_m: Vec<f64>,
    /// How far each cell's peak-to-peak is refined between the cycle's positions
    /// ([`crate::lte_extrema`]): the map's value.
    pub peak_to_peak: ExtremaSettings,
}

/// `count` values equally spaced from `from` to `to` (both included; one value: `from`).
pub fn grid_values(from: f64, to: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![from],
        n => (0..n)
            .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
            .collect(),
    }
}

/// The pinion's diameter ↔ roll conversion and the limits of its modification.
fn pinion_limits(pinion: &SpurGearDesign) -> FlankLimits<'static> {
    FlankLimits {
        section: "modification.pinion",
        module_m: pinion.module_m,
        base_radius_m: pinion.base_radius_m(),
        form_roll_rad: pinion.form_roll_rad(),
        tip_roll_rad: pinion.tip_roll_rad(),
        face_width_m: pinion.face_width_m,
    }
}

/// d = 2·r_b·√(1 + t²) \[m\] of roll `roll_rad` on the pinion.
pub fn roll_to_diameter_m(pinion: &SpurGearDesign, roll_rad: f64) -> f64 {
    2.0 * pinion.base_radius_m() * (1.0 + roll_rad * roll_rad).sqrt()
}

/// t = √((d/d_b)² − 1) \[rad\] of diameter `diameter_m` on the pinion (0 inside the base circle).
pub fn diameter_to_roll_rad(pinion: &SpurGearDesign, diameter_m: f64) -> f64 {
    let q = diameter_m / (2.0 * pinion.base_radius_m());
    (q * q - 1.0).max(0.0).sqrt()
}

/// Checks that `values` is a grid axis: at least `min_count` values, finite, strictly
/// increasing, each in [lo, hi] (open at the ends where `open`).
fn check_axis(
    axis: &'static str,
    values: &[f64],
    min_count: usize,
    (lo, hi): (f64, f64),
    open: bool,
    unit: &str,
) -> Result<(), FemError> {
    if values.len() < min_count {
        return Err(FemError::InvalidGrid {
            axis,
            value: values.len() as f64,
            valid: format!("at least {min_count} values (a count of values was given)"),
        });
    }
    for (i, &v) in values.iter().enumerate() {
        let inside = if open {
            v > lo && v < hi
        } else {
            v >= lo && v <= hi
        };
        if !(v.is_finite() && inside) {
            let (a, b) = if open { ("(", ")") } else { ("[", "]") };
            return Err(FemError::InvalidGrid {
                axis,
                value: v,
                valid: format!("in {a}{lo:e}, {hi:e}{b} {unit}"),
            });
        }
        if i > 0 && v <= values[i - 1] {
            return Err(FemError::InvalidGrid {
                axis,
                value: v,
                valid: format!(
                    "values increasing from the first to the last (it follows {:e})",
                    values[i - 1]
                ),
            });
        }
    }
    Ok(())
}

impl ReliefGrid {
    /// Checks every axis against the pinion and its design modification `base`: at least two
    /// amounts and two starts (a map has two axes), amounts and crownings in
    /// [0, [`MAX_AMOUNT_OVER_MODULE`]·m], starts strictly between the form and tip diameters and
    /// above the design's root-relief start, torques finite, positive and increasing.
    ///
    /// # Errors
    /// [`FemError::InvalidGrid`] naming the axis, the value and what is valid.
    pub fn check(&self, pinion: &SpurGearDesign, base: &FlankModification) -> Result<(), FemError> {
        let max = MAX_AMOUNT_OVER_MODULE * pinion.module_m;
        let amount_unit = format!("m (0 to 5 % of the module {} m)", pinion.module_m);
        check_axis(
            "amount_m",
            &self.amounts_m,
            2,
            (0.0, max),
            false,
            &amount_unit,
        )?;
        let mut d_lo = roll_to_diameter_m(pinion, pinion.form_roll_rad());
        let d_hi = roll_to_diameter_m(pinion, pinion.tip_roll_rad());
        let mut what = "m (between the pinion's form and tip diameters)".to_string();
        if let Some(root) = &base.root_relief {
            d_lo = roll_to_diameter_m(pinion, root.start_roll_rad);
            what = "m (above the design's root-relief start, below the tip diameter)".to_string();
        }
        check_axis(
            "start_diameter_m",
            &self.start_diameters_m,
            2,
            (d_lo, d_hi),
            true,
            &what,
        )?;
        if let Some(c) = &self.crownings_m {
            check_axis("crowning_m", c, 1, (0.0, max), false, &amount_unit)?;
        }
        check_axis(
            "torque_n_m",
            &self.torques_n_m,
            1,
            (0.0, f64::INFINITY),
            true,
            "N·m",
        )?;
        Ok(())
    }

    /// The crownings of the map: the axis, or the design's crowning alone.
    pub fn crownings(&self, base: &FlankModification) -> Vec<f64> {
        self.crownings_m
            .clone()
            .unwrap_or_else(|| vec![base.crowning_m])
    }

    /// The number of cells (amount × start × crowning); each is solved at every torque.
    pub fn cells(&self) -> usize {
        self.amounts_m.len()
            * self.start_diameters_m.len()
            * self.crownings_m.as_ref().map_or(1, Vec::len)
    }
}

/// The pinion modification of one cell: `base` with its tip relief replaced by amount
/// `amount_m` from `start_diameter_m` (no tip relief for a zero amount) and, when given, its
/// crowning by `crowning_m`; validated by `geometry` as `[modification.pinion]` is.
///
/// # Errors
/// [`FemError::Geometry`] with `geometry`'s message (key, value, valid range).
pub fn cell_modification(
    pinion: &SpurGearDesign,
    base: &FlankModification,
    shape: ReliefShape,
    amount_m: f64,
    start_diameter_m: f64,
    crowning_m: f64,
) -> Result<FlankModification, FemError> {
    let config = ModificationConfig {
        tip_relief_m: amount_m,
        tip_relief_start_diameter_m: Some(start_diameter_m),
        tip_relief_shape: shape,
        crowning_m,
        crowning_offset_m: base.crowning_centre_m,
        ..ModificationConfig::default()
    };
    let cell = config
        .validate(&pinion_limits(pinion))
        .map_err(|e| FemError::Geometry(e.to_string()))?;
    Ok(FlankModification {
        tip_relief: cell.tip_relief,
        crowning_m: cell.crowning_m,
        crowning_centre_m: cell.crowning_centre_m,
        // The face width the crown and the slope are spread over, as `geometry` sets it for
        // any `[modification.pinion]` (an unmodified design's default carries 0).
        face_width_m: cell.face_width_m,
        ..*base
    })
}

/// The design and its flank compliances, computed once, that every cell re-solves the contact
/// on.
#[derive(Debug, Clone, Copy)]
pub enum ReliefCase<'a> {
    /// A spur pair ([`crate::cycle::spur::spur_mesh_cycle`]).
    Spur {
        /// The design (its pinion modification is the map's base).
        pair: &'a SpurPair,
        /// The pinion's flank compliance.
        pinion: &'a FlankCompliance,
        /// The gear's flank compliance.
        gear: &'a FlankCompliance,
        /// The cycle's settings (the torque is each job's).
        settings: CycleSettings,
    },
    /// A face-gear drive ([`crate::cycle::face_gear::face_gear_mesh_cycle`]).
    FaceGear {
        /// The design (its pinion modification is the map's base).
        drive: &'a FaceGearDrive,
        /// The pinion's flank compliance.
        pinion: &'a FlankCompliance,
        /// The face-gear sector's flank compliance.
        face: &'a FaceFlankCompliance,
        /// The cycle's settings (the torque is each job's).
        settings: CycleSettings,
    },
}

impl ReliefCase<'_> {
    /// The pinion of the design.
    pub fn pinion(&self) -> &SpurGearDesign {
        match self {
            ReliefCase::Spur { pair, .. } => &pair.pinion,
            ReliefCase::FaceGear { drive, .. } => &drive.pinion,
        }
    }

    /// The design's own pinion modification (the map's base).
    pub fn base_modification(&self) -> &FlankModification {
        match self {
            ReliefCase::Spur { pair, .. } => &pair.pinion_modification,
            ReliefCase::FaceGear { drive, .. } => &drive.pinion_modification,
        }
    }

    /// Positions per mesh cycle.
    pub fn positions(&self) -> usize {
        match self {
            ReliefCase::Spur { settings, .. } => settings.positions,
            ReliefCase::FaceGear { settings, .. } => settings.positions,
        }
    }

    /// The loaded TE \[m\] at positions `indices` of a cycle of `positions` per mesh cycle, for
    /// pinion modification `m` at torque `torque_n_m` (the refinement's extra solves).
    ///
    /// # Errors
    /// The cycle's errors.
    pub fn loaded_te_at(
        &self,
        m: FlankModification,
        torque_n_m: f64,
        positions: usize,
        indices: &[usize],
    ) -> Result<Vec<f64>, FemError> {
        let res = self.solve_positions(m, torque_n_m, positions, indices)?;
        Ok(res.iter().map(|r| r.loaded_te_m).collect())
    }

    /// The cycle of the design with pinion modification `m` at torque `torque_n_m`: every
    /// position of the case's settings, over one pinion revolution where the design has
    /// manufacturing errors.
    ///
    /// # Errors
    /// The cycle's errors.
    pub fn cycle(
        &self,
        m: FlankModification,
        torque_n_m: f64,
    ) -> Result<Vec<PositionResult>, FemError> {
        let cycles = match self {
            ReliefCase::Spur { pair, .. } => pair.errors.table_cycles(),
            ReliefCase::FaceGear { drive, .. } => drive.errors.table_cycles(),
        };
        let positions = self.positions();
        let all: Vec<usize> = (0..positions * cycles).collect();
        self.solve_positions(m, torque_n_m, positions, &all)
    }

    /// The contact at positions `indices` (of `positions` per mesh cycle) of the design with
    /// pinion modification `m` at torque `torque_n_m`, on the case's one compliance.
    fn solve_positions(
        &self,
        m: FlankModification,
        torque_n_m: f64,
        positions: usize,
        indices: &[usize],
    ) -> Result<Vec<PositionResult>, FemError> {
        match *self {
            ReliefCase::Spur {
                pair,
                pinion,
                gear,
                settings,
            } => {
                let mut p = pair.clone();
                p.pinion_modification = m;
                let s = CycleSettings {
                    pinion_torque_n_m: torque_n_m,
                    positions,
                    ..settings
                };
                let (e, nu) = (p.material.youngs_modulus_pa, p.material.poisson_ratio);
                spur_positions(&p, pinion, gear, e, nu, &s, indices, &|| {})
            }
            ReliefCase::FaceGear {
                drive,
                pinion,
                face,
                settings,
            } => {
                let mut d = drive.clone();
                d.pinion_modification = m;
                let s = CycleSettings {
                    pinion_torque_n_m: torque_n_m,
                    positions,
                    ..settings
                };
                Ok(face_gear_positions(&d, pinion, face, &s, indices, &|| {})?
                    .into_iter()
                    .map(|r| r.base)
                    .collect())
            }
        }
    }
}

/// One point of the map: a cell at one torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReliefPoint {
    /// Index into [`ReliefGrid::torques_n_m`].
    pub torque_index: usize,
    /// Indices into the amount, start and crowning axes.
    pub cell: [usize; 3],
    /// Tip-relief amount C_a \[m\].
    pub amount_m: f64,
    /// Tip-relief start diameter d_sa \[m\].
    pub start_diameter_m: f64,
    /// Its roll angle t_sa \[rad\].
    pub start_roll_rad: f64,
    /// Lead crowning C_β \[m\].
    pub crowning_m: f64,
    /// The loaded TE of the cycle over its positions (its torque is `row.torque_n_m`).
    pub row: LteRow,
    /// The peak-to-peak refined between the positions: the map's value.
    pub peak_to_peak: ConvergedPeakToPeak,
}

impl ReliefPoint {
    /// The map's value: the refined peak-to-peak loaded TE \[m\].
    pub fn value_m(&self) -> f64 {
        self.peak_to_peak.peak_to_peak_m
    }
}

/// A solved relief map: its grid and every point, ordered by torque, crowning, start, amount.
#[derive(Debug, Clone)]
pub struct ReliefMap {
    /// The axes.
    pub grid: ReliefGrid,
    /// The crowning axis as solved (the design's crowning alone when the grid has none).
    pub crownings_m: Vec<f64>,
    /// Every point.
    pub points: Vec<ReliefPoint>,
}

impl ReliefMap {
    /// The point of least (refined) peak-to-peak loaded TE at torque index `torque_index`
    /// (`None` past the torques).
    pub fn minimum(&self, torque_index: usize) -> Option<&ReliefPoint> {
        self.points
            .iter()
            .filter(|p| p.torque_index == torque_index)
            .min_by(|a, b| a.value_m().total_cmp(&b.value_m()))
    }

    /// The point at a torque and a cell.
    pub fn at(&self, torque_index: usize, cell: [usize; 3]) -> Option<&ReliefPoint> {
        self.points
            .iter()
            .find(|p| p.torque_index == torque_index && p.cell == cell)
    }
}

/// Solves the map: every cell at every torque, in parallel (rayon; each cycle's positions run in
/// parallel inside, the contact solves are sequential dense algebra), calling `on_point` from
/// the threads as each point is done (to write it and count it).
///
/// # Errors
/// [`FemError::InvalidGrid`] for a bad grid, [`FemError::InvalidSetting`] when the cycle has too
/// few positions for the harmonics (more than 2·[`HARMONICS`]), a cell that `geometry` refuses,
/// and the contact cycle's errors, with the cell's values in the message.
pub fn relief_map(
    case: &ReliefCase<'_>,
    grid: &ReliefGrid,
    on_point: &(dyn Fn(&ReliefPoint) + Sync),
) -> Result<ReliefMap, FemError> {
    let base = *case.base_modification();
    let pinion = case.pinion();
    grid.check(pinion, &base)?;
    grid.peak_to_peak.check()?;
    if case.positions() <= 2 * HARMONICS {
        return Err(FemError::InvalidSetting {
            key: "fem.positions",
            value: case.positions() as f64,
            valid: "> 6 for the loaded TE's first three mesh harmonics",
        });
    }
    let crownings = grid.crownings(&base);
    let mut jobs = Vec::new();
    for t in 0..grid.torques_n_m.len() {
        for c in 0..crownings.len() {
            for s in 0..grid.start_diameters_m.len() {
                for a in 0..grid.amounts_m.len() {
                    jobs.push((t, [a, s, c]));
                }
            }
        }
    }
    // Every cell's modification is checked before any contact is solved.
    for &(_, [a, s, c]) in jobs.iter().filter(|j| j.0 == 0) {
        cell_modification(
            pinion,
            &base,
            grid.shape,
            grid.amounts_m[a],
            grid.start_diameters_m[s],
            crownings[c],
        )?;
    }
    let points = jobs
        .into_par_iter()
        .map(|(t, [a, s, c])| {
            let (amount_m, d_m, crowning_m) =
                (grid.amounts_m[a], grid.start_diameters_m[s], crownings[c]);
            let torque = grid.torques_n_m[t];
            let cell = |e: FemError| {
                FemError::Geometry(format!(
                    "relief map cell tip relief {amount_m:e} m from d = {d_m:e} m, crowning {crowning_m:e} m, at {torque} N·m: {e}"
                ))
            };
            let m = cell_modification(pinion, &base, grid.shape, amount_m, d_m, crowning_m)?;
            let res = case.cycle(m, torque).map_err(cell)?;
            let lte: Vec<f64> = res.iter().map(|r| r.loaded_te_m).collect();
            let peak_to_peak = refine_peak_to_peak(
                &lte,
                case.positions(),
                &grid.peak_to_peak,
                &|n, idx| case.loaded_te_at(m, torque, n, idx),
            )
            .map_err(cell)?;
            let point = ReliefPoint {
                torque_index: t,
                cell: [a, s, c],
                amount_m,
                start_diameter_m: d_m,
                start_roll_rad: diameter_to_roll_rad(pinion, d_m),
                crowning_m,
                row: LteRow::from_cycle(torque, &res).map_err(cell)?,
                peak_to_peak,
            };
            on_point(&point);
            Ok(point)
        })
        .collect::<Result<Vec<_>, FemError>>()?;
    Ok(ReliefMap {
        grid: grid.clone(),
        crownings_m: crownings,
        points,
    })
}

/// The `#` header of `relief_map.csv` (units, what a row is) and its column names.
pub fn relief_map_csv_header(design: &str) -> String {
    format!(
        "# relief map: peak-to-peak loaded transmission error per pinion tip relief (amount x start diameter x crowning) and torque, compliance computed once ({design})\n\
         # units: torque N m, amounts and diameters m, roll rad, TE m (along the line of action), k N/m, two_pair_share 1, pressure Pa\n\
         # a cell is the design's [modification.pinion] with its tip relief (and crowning, where mapped) replaced; loaded_te_h<k>_m: amplitude of the k-th mesh harmonic\n\
         # peak_to_peak_loaded_te_m: the map's value, the extremes refined between the positions (bound on its error pp_error_bound_m, pp_converged 1 when within the tolerance); sampled_peak_to_peak_loaded_te_m: over the positions alone\n\
         pinion_torque_n_m,tip_relief_m,tip_relief_start_diameter_m,tip_relief_start_roll_rad,crowning_m,peak_to_peak_loaded_te_m,pp_error_bound_m,pp_converged,pp_extra_solves,sampled_peak_to_peak_loaded_te_m,loaded_te_h1_m,loaded_te_h2_m,loaded_te_h3_m,mean_loaded_te_m,peak_to_peak_unloaded_te_m,mean_k_mesh_n_per_m,two_pair_share,max_contact_pressure_pa\n"
    )
}

/// One row of `relief_map.csv` (with its newline).
pub fn relief_map_csv_row(p: &ReliefPoint) -> String {
    let r = &p.row;
    format!(
        "{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n",
        r.torque_n_m,
        p.amount_m,
        p.start_diameter_m,
        p.start_roll_rad,
        p.crowning_m,
        p.peak_to_peak.peak_to_peak_m,
        p.peak_to_peak.error_bound_m,
        u8::from(p.peak_to_peak.converged),
        p.peak_to_peak.extra_solves,
        r.loaded_te_peak_to_peak_m,
        r.loaded_te_harmonics_m[0],
        r.loaded_te_harmonics_m[1],
        r.loaded_te_harmonics_m[2],
        r.mean_loaded_te_m,
        r.unloaded_te_peak_to_peak_m,
        r.mean_k_mesh_n_per_m,
        r.two_pair_share,
        r.max_contact_pressure_pa
    )
}
