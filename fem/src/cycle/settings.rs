//! The settings of a mesh cycle's position loop: one type for both cycles ([`super::spur`],
//! [`super::face_gear`]), with each cycle's defaults and the checks both make.
//!
//! The candidate points of a position are `profile_points` across the contact of each pair,
//! within ±`window_half_widths` Hertz half-widths of the pair's closest line, in `axial_points`
//! strips over the face width b (Δz = b / `axial_points`); the cycle solves N = `positions`
//! positions over one mesh cycle under the pinion torque T_p = `pinion_torque_n_m`.

use crate::contact::ContactSettings;
use crate::error::FemError;

/// Settings of the mesh-position loop of either cycle.
#[derive(Debug, Clone, Copy)]
pub struct CycleSettings {
    /// Positions N over one mesh cycle (one pinion pitch), ≥ 2.
    pub positions: usize,
    /// Pinion torque T_p [N·m], > 0.
    pub pinion_torque_n_m: f64,
    /// Candidate points across the contact of each pair (profile direction), ≥ 3.
    pub profile_points: usize,
    /// Candidate strips over the pinion's face width (Δz = b / `axial_points`); ≥ 1 for a spur
    /// pair, ≥ 2 for a face-gear drive.
    pub axial_points: usize,
    /// Half-width of the profile window in Hertz half-widths (of the whole load on one pair).
    pub window_half_widths: f64,
    /// The first candidate window on the clearance along the line of action \[m\]
    /// ([`crate::contact::candidate_window`]): it widens until nothing left out can touch, so
    /// the answer does not depend on it; about twice the loaded approach saves a second solve.
    pub initial_window_m: f64,
    /// Apply the half-space near-field correction to the interpolated coarse compliance
    /// (default). `false` uses the interpolated coarse compliance alone: the comparison that
    /// shows why the correction is needed.
    pub near_field_correction: bool,
    /// Contact-solver settings.
    pub contact: ContactSettings,
}

impl CycleSettings {
    /// The spur cycle's defaults: 20 positions at 500 N·m, 21 profile points in 16 strips, a
    /// first window of 150 µm, the contact solver's own 16 points joining per step.
    pub fn spur_defaults() -> Self {
        Self {
            positions: 20,
            pinion_torque_n_m: 500.0,
            profile_points: 21,
            axial_points: 16,
            window_half_widths: 3.0,
            initial_window_m: 150e-6,
            near_field_correction: true,
            // With the active block's factor updated as points join and leave
            // (crate::contact::solve_contact), a join costs O(m²) each, and the 64 this cycle
            // took when every step refactorized joined ~50 points per step that left at once
            // (51 000 joins for the 130–160 active points of 20 positions of the spur
            // validation pair, against 3 900 with 16; the solution is unique, the tables agree
            // to 1e-14).
            contact: ContactSettings::default(),
        }
    }

    /// The face-gear cycle's defaults: 32 positions at 400 N·m, 11 profile points in 36 strips,
    /// a first window of 60 µm (the seed's loaded approach is 21–31 µm at 400 N·m), 64 points
    /// joining per contact step.
    pub fn face_gear_defaults() -> Self {
        Self {
            positions: 32,
            pinion_torque_n_m: 400.0,
            profile_points: 11,
            axial_points: 36,
            initial_window_m: 60e-6,
            contact: ContactSettings {
                max_additions_per_step: 64,
                ..ContactSettings::default()
            },
            ..Self::spur_defaults()
        }
    }

    /// The checks every mesh-cycle loop makes on its settings: at least two positions, a
    /// positive finite torque, at least three profile points and `min_axial` axial ones.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] naming the key, the value and what is valid.
    pub fn check(&self, min_axial: usize) -> Result<(), FemError> {
        if self.positions < 2 {
            return Err(FemError::InvalidSetting {
                key: "fem.positions",
                value: self.positions as f64,
                valid: ">= 2",
            });
        }
        if !(self.pinion_torque_n_m.is_finite() && self.pinion_torque_n_m > 0.0) {
            return Err(FemError::InvalidSetting {
                key: "operating.pinion_torque_n_m",
                value: self.pinion_torque_n_m,
                valid: "finite and > 0",
            });
        }
        if self.profile_points < 3 {
            return Err(FemError::InvalidSetting {
                key: "fem.contact_profile_points",
                value: self.profile_points as f64,
                valid: ">= 3",
            });
        }
        if self.axial_points < min_axial {
            return Err(FemError::InvalidSetting {
                key: "fem.contact_axial_points",
                value: self.axial_points as f64,
                valid: if min_axial <= 1 { ">= 1" } else { ">= 2" },
            });
        }
        Ok(())
    }
}
