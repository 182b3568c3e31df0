//! Drive or coast: which flanks of a drive carry the load. One name, shared by the geometry's
//! reports, the FE contact, its CalculiX decks and the Python package, so that they all load
//! and describe the same flank.
//!
//! A tooth pair bears on one flank of each member and runs free on the other; the two flanks
//! are mirror images on an aligned drive, but not under an offset error ΔE or a shaft-angle
//! error Δγ, which move the contact along the face in opposite senses on the two flanks (ΔE
//! enters the right flank's contact as +ΔE and the left's as −ΔE, [`crate::tca`]). facegear
//! loads the *drive* flanks:
//!
//! - **face-gear drive**: the right flanks ([`ToothSide::Right`], the +y side of each tooth
//!   seen from outside) of the pinion and of the face gear, which close when the pinion turns
//!   in −φ1 about x_f (on them ∂g/∂φ1 > 0: the gap opens as φ1 grows). The left flanks are the
//!   coast flanks, driven by a pinion turning +φ1.
//! - **spur pair**: the pinion's left flank against the gear's left flank (the gear's pose turns
//!   its frame by π + π/N₂, so the flank that faces the pinion's left flank is the gear's left).
//!
//! Which sense the real drive turns in is a choice of the design, not of the tooth form: a
//! design whose loaded flanks are the other ones is the mirror drive (y → −y: φ1 → −φ1 and
//! ΔE → −ΔE, Δγ → −Δγ), and its results are those of this one with ΔE and Δγ negated.

use crate::spur::ToothSide;
use serde::{Deserialize, Serialize};

/// Drive (loaded) or coast (free) flank.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Flank {
    /// The flanks that carry the torque.
    Drive,
    /// The flanks that run free (loaded only on a torque reversal, across the backlash).
    Coast,
}

impl Flank {
    /// The tooth side of this flank on both members of a face-gear drive.
    pub const fn face_gear_side(self) -> ToothSide {
        match self {
            Flank::Drive => ToothSide::Right,
            Flank::Coast => ToothSide::Left,
        }
    }

    /// The tooth side of this flank on the pinion of a spur pair.
    pub const fn spur_pinion_side(self) -> ToothSide {
        match self {
            Flank::Drive => ToothSide::Left,
            Flank::Coast => ToothSide::Right,
        }
    }

    /// The tooth side of this flank on the gear of a spur pair, in the gear's own frame.
    pub const fn spur_gear_side(self) -> ToothSide {
        match self {
            Flank::Drive => ToothSide::Left,
            Flank::Coast => ToothSide::Right,
        }
    }

    /// The face-gear drive's flank on `side`.
    pub const fn of_face_gear_side(side: ToothSide) -> Self {
        match side {
            ToothSide::Right => Flank::Drive,
            ToothSide::Left => Flank::Coast,
        }
    }

    /// `"drive"` or `"coast"`, as the reports and file columns write it.
    pub const fn name(self) -> &'static str {
        match self {
            Flank::Drive => "drive",
            Flank::Coast => "coast",
        }
    }
}
