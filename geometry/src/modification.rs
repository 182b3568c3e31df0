//! Tooth modifications: profile tip and root relief, lead crowning and lead slope, as a normal
//! removal of material δ(t, z) ≥ 0 from an involute flank.
//!
//! # The modified flank (ISO 21771:2007 §4.5 "flank modifications"; Litvin & Fuentes 2004, §9.5)
//!
//! A modification moves each point of the nominal flank r(t, z) (roll angle t, axial position z
//! from the middle of the face width) along its outward unit normal n by −δ(t, z):
//!
//! ```text
//! r̃(t, z) = r(t, z) − δ(t, z)·n(t, z),     δ = δ_tip(t) + δ_root(t) + δ_crown(z) + δ_slope(z) ≥ 0
//!
//! tip relief:   δ_tip(t)  = C_a·τ^p,   τ = (t − t_sa)/(t_a − t_sa)   for t > t_sa, else 0
//! root relief:  δ_root(t) = C_f·τ^p,   τ = (t_sf − t)/(t_sf − t_f)   for t < t_sf, else 0
//! crowning:     δ_crown(z) = C_β·(2(z − z_c)/b)²
//! lead slope:   δ_slope(z) = f_Hβ·z/b + |f_Hβ|/2           (0 at one end, |f_Hβ| at the other)
//! ```
//!
//! with p = 1 ("linear": linear in the roll angle, i.e. in the roll length r_b·t along the line
//! of action, ISO 21771's linear profile modification) or p = 2 ("parabolic"); t_a the tip roll,
//! t_f the form roll (the start of the involute), t_sa and t_sf the starts, from a start
//! diameter d through t = √((d/d_b)² − 1). A relief removes material: every amount is a
//! positive length in metres along the flank normal. The crown's second derivative is
//! d²δ/dz² = 8·C_β/b², the curvature 1/R_c it adds to the relative curvature of the flanks in the
//! lead direction.
//!
//! The modified normal, to first order in the small slopes of δ (e_s the unit tangent along
//! the profile, s = ∫ r_b·t dt the arc length, e_z the axis):
//!
//! ```text
//! ñ = normalize(n + ∂δ/∂s·e_s + ∂δ/∂z·e_z)
//! ```
//!
//! Amounts are bounded by [`MAX_AMOUNT_OVER_MODULE`]·m: the modification is a perturbation of the
//! involute (its slopes ∂δ/∂s stay ≪ 1), which is what the first-order gap model of the TCA
//! ([`crate::modified_contact`]) assumes.

use serde::{Deserialize, Serialize};

use crate::error::{GeometryError, Result};

/// The largest modification amount, over the module (dimensionless): 5 % of the module (125 µm
/// on the seed design's 2.5 mm module; tip reliefs are typically 0.5–2 % of it).
pub const MAX_AMOUNT_OVER_MODULE: f64 = 0.05;

/// How a profile relief grows from its start to the tip (or to the form point).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ReliefShape {
    /// Linear in the roll angle (the default).
    #[default]
    Linear,
    /// Parabolic in the roll angle.
    Parabolic,
}

impl ReliefShape {
    fn exponent(self) -> i32 {
        match self {
            ReliefShape::Linear => 1,
            ReliefShape::Parabolic => 2,
        }
    }
}

/// `[modification.pinion]` or `[modification.shaper]` as written: every key optional, amounts
/// default to zero (an unmodified flank).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModificationConfig {
    /// Tip relief C_a at the tip, metres (≥ 0).
    #[serde(default)]
    pub tip_relief_m: f64,
    /// Diameter at which the tip relief starts, metres (between the form and tip diameters).
    #[serde(default)]
    pub tip_relief_start_diameter_m: Option<f64>,
    /// Or: the roll angle t_sa at which the tip relief starts, rad.
    #[serde(default)]
    pub tip_relief_start_roll_rad: Option<f64>,
    /// `"linear"` (in the roll angle, default) or `"parabolic"`.
    #[serde(default)]
    pub tip_relief_shape: ReliefShape,
    /// Root relief C_f at the form point, metres (≥ 0).
    #[serde(default)]
    pub root_relief_m: f64,
    /// Diameter at which the root relief starts (it grows toward the form point), metres.
    #[serde(default)]
    pub root_relief_start_diameter_m: Option<f64>,
    /// Or: the roll angle t_sf at which the root relief starts, rad.
    #[serde(default)]
    pub root_relief_start_roll_rad: Option<f64>,
    /// `"linear"` (default) or `"parabolic"`.
    #[serde(default)]
    pub root_relief_shape: ReliefShape,
    /// Lead crowning C_β: the removal at a face end of a symmetric crown, metres (≥ 0).
    #[serde(default)]
    pub crowning_m: f64,
    /// The crown's centre z_c from the middle of the face width, metres (|z_c| < b/2).
    #[serde(default)]
    pub crowning_offset_m: f64,
    /// Lead slope f_Hβ: the removal at the +z face end (negative: at the −z end), metres.
    #[serde(default)]
    pub lead_slope_m: f64,
}

/// `[modification]`: the pinion's flank and the shaper's (which the face gear carries through
/// the envelope; see [`crate::modified_contact`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModificationSection {
    /// `[modification.pinion]`.
    #[serde(default)]
    pub pinion: Option<ModificationConfig>,
    /// `[modification.shaper]` (face-gear drives only).
    #[serde(default)]
    pub shaper: Option<ModificationConfig>,
}

/// One profile relief: its amount, the roll where it starts, the roll where it is full (the tip
/// for a tip relief, the form point for a root relief) and its shape.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProfileRelief {
    /// The amount at the end, metres.
    pub amount_m: f64,
    /// The roll angle where the relief starts (δ = 0), rad.
    pub start_roll_rad: f64,
    /// The roll angle where the relief is full (δ = amount), rad.
    pub end_roll_rad: f64,
    /// Linear or parabolic in the roll angle.
    pub shape: ReliefShape,
}

impl ProfileRelief {
    /// δ(t) and dδ/dt at roll `roll_rad` (m, m/rad); zero on the unrelieved side of the start,
    /// and continued past the end (a point beyond the tip or below the form point is not
    /// material, but the continuation keeps the function smooth for the solvers).
    pub fn removal_and_slope(&self, roll_rad: f64) -> (f64, f64) {
        let span = self.end_roll_rad - self.start_roll_rad;
        let tau = (roll_rad - self.start_roll_rad) / span;
        if tau <= 0.0 {
            return (0.0, 0.0);
        }
        let p = self.shape.exponent();
        let d = self.amount_m * tau.powi(p);
        let dd = self.amount_m * f64::from(p) * tau.powi(p - 1) / span;
        (d, dd)
    }
}

/// A validated flank modification of one member (all zero: the nominal flank).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct FlankModification {
    /// Tip relief, if any.
    pub tip_relief: Option<ProfileRelief>,
    /// Root relief, if any.
    pub root_relief: Option<ProfileRelief>,
    /// Crowning C_β, metres.
    pub crowning_m: f64,
    /// The crown's centre z_c, metres from the middle of the face width.
    pub crowning_centre_m: f64,
    /// Lead slope f_Hβ, metres (signed: the end it removes from).
    pub lead_slope_m: f64,
    /// The face width b the crown and the slope are spread over, metres.
    pub face_width_m: f64,
}

/// What [`FlankModification::removal`] returns: δ and its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Removal {
    /// δ(t, z) ≥ 0, metres.
    pub removal_m: f64,
    /// ∂δ/∂t, metres per radian of roll.
    pub d_roll_m_per_rad: f64,
    /// ∂δ/∂z (dimensionless).
    pub d_axial: f64,
}

impl FlankModification {
    /// Whether every amount is zero (the nominal flank: every δ is exactly 0).
    pub fn is_none(&self) -> bool {
        self.tip_relief.is_none()
            && self.root_relief.is_none()
            && self.crowning_m == 0.0
            && self.lead_slope_m == 0.0
    }

    /// δ(t, z) and its derivatives at roll `roll_rad` and axial position `axial_m` (from the
    /// middle of the face width), by the module doc's formulas.
    pub fn removal(&self, roll_rad: f64, axial_m: f64) -> Removal {
        let mut d = 0.0;
        let mut dt = 0.0;
        if let Some(r) = &self.tip_relief {
            let (a, b) = r.removal_and_slope(roll_rad);
            d += a;
            dt += b;
        }
        if let Some(r) = &self.root_relief {
            let (a, b) = r.removal_and_slope(roll_rad);
            d += a;
            dt += b;
        }
        let mut dz = 0.0;
        let b = self.face_width_m;
        if self.crowning_m != 0.0 && b > 0.0 {
            let w = 2.0 * (axial_m - self.crowning_centre_m) / b;
            d += self.crowning_m * w * w;
            dz += self.crowning_m * 4.0 * w / b;
        }
        if self.lead_slope_m != 0.0 && b > 0.0 {
            d += self.lead_slope_m * axial_m / b + 0.5 * self.lead_slope_m.abs();
            dz += self.lead_slope_m / b;
        }
        Removal {
            removal_m: d,
            d_roll_m_per_rad: dt,
            d_axial: dz,
        }
    }

    /// δ(t, z) alone, metres.
    pub fn removal_m(&self, roll_rad: f64, axial_m: f64) -> f64 {
        self.removal(roll_rad, axial_m).removal_m
    }
}

/// What a member offers for validating its modification: the names and the ranges.
#[derive(Debug, Clone, Copy)]
pub struct FlankLimits<'a> {
    /// The section, as `modification.pinion`.
    pub section: &'a str,
    /// The module, metres (the amounts' bound is a fraction of it).
    pub module_m: f64,
    /// The base radius, metres (diameter → roll).
    pub base_radius_m: f64,
    /// The roll angle of the form point (the involute's start), rad.
    pub form_roll_rad: f64,
    /// The roll angle of the tip, rad.
    pub tip_roll_rad: f64,
    /// The face width the crown and the slope are spread over, metres.
    pub face_width_m: f64,
}

impl FlankLimits<'_> {
    fn diameter(&self, roll: f64) -> f64 {
        2.0 * self.base_radius_m * (1.0 + roll * roll).sqrt()
    }
    fn roll(&self, diameter: f64) -> f64 {
        let q = diameter / (2.0 * self.base_radius_m);
        (q * q - 1.0).max(0.0).sqrt()
    }
}

impl ModificationConfig {
    /// Validates the section against the member's limits: amounts in [0, 5 % of the module]
    /// ([`MAX_AMOUNT_OVER_MODULE`]), each start given once (as a diameter or a roll angle) and
    /// strictly between the form and tip diameters (rolls), the root relief's start below the tip
    /// relief's, |crowning offset| < b/2, |lead slope| ≤ 5 % of the module.
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] naming `section.key`, the value and the valid range;
    /// [`GeometryError::MissingKey`] for a relief without a start;
    /// [`GeometryError::ConflictingKeys`] for a start given both ways.
    pub fn validate(&self, lim: &FlankLimits<'_>) -> Result<FlankModification> {
        let key = |k: &str| format!("{}.{k}", lim.section);
        let max = MAX_AMOUNT_OVER_MODULE * lim.module_m;
        let amount_range = format!(
            "in [0, {max:e}] m (0 to {} % of the module {} m)",
            100.0 * MAX_AMOUNT_OVER_MODULE,
            lim.module_m
        );
        for (k, v) in [
            ("tip_relief_m", self.tip_relief_m),
            ("root_relief_m", self.root_relief_m),
            ("crowning_m", self.crowning_m),
        ] {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(GeometryError::OutOfRange {
                    key: key(k),
                    value: v,
                    valid: amount_range.clone(),
                });
            }
        }
        if !(self.lead_slope_m.is_finite() && self.lead_slope_m.abs() <= max) {
            return Err(GeometryError::OutOfRange {
                key: key("lead_slope_m"),
                value: self.lead_slope_m,
                valid: format!("in [{:e}, {max:e}] m (±5 % of the module)", -max),
            });
        }
        let half = 0.5 * lim.face_width_m;
        if !(self.crowning_offset_m.is_finite() && self.crowning_offset_m.abs() < half) {
            return Err(GeometryError::OutOfRange {
                key: key("crowning_offset_m"),
                value: self.crowning_offset_m,
                valid: format!("in ({:e}, {half:e}) m (inside the face width)", -half),
            });
        }
        let start = |amount: f64,
                     amount_key: &str,
                     dia: Option<f64>,
                     dia_key: &str,
                     roll: Option<f64>,
                     roll_key: &str|
         -> Result<Option<f64>> {
            let t = match (dia, roll) {
                (Some(_), Some(_)) => {
                    return Err(GeometryError::ConflictingKeys {
                        first: key(dia_key),
                        second: key(roll_key),
                    })
                }
                (Some(d), None) => {
                    let (lo, hi) = (
                        lim.diameter(lim.form_roll_rad),
                        lim.diameter(lim.tip_roll_rad),
                    );
                    if !(d.is_finite() && d > lo && d < hi) {
                        return Err(GeometryError::OutOfRange {
                            key: key(dia_key),
                            value: d,
                            valid: format!(
                                "in ({lo:e}, {hi:e}) m (between the form and the tip diameters)"
                            ),
                        });
                    }
                    lim.roll(d)
                }
                (None, Some(t)) => {
                    let (lo, hi) = (lim.form_roll_rad, lim.tip_roll_rad);
                    if !(t.is_finite() && t > lo && t < hi) {
                        return Err(GeometryError::OutOfRange {
                            key: key(roll_key),
                            value: t,
                            valid: format!(
                                "in ({lo}, {hi}) rad (between the form and the tip roll angles)"
                            ),
                        });
                    }
                    t
                }
                (None, None) if amount > 0.0 => {
                    return Err(GeometryError::MissingKey {
                        key: key(dia_key),
                        needed_for: format!("{} > 0 (or give {})", key(amount_key), key(roll_key)),
                    })
                }
                (None, None) => return Ok(None),
            };
            Ok((amount > 0.0).then_some(t))
        };
        let tip_start = start(
            self.tip_relief_m,
            "tip_relief_m",
            self.tip_relief_start_diameter_m,
            "tip_relief_start_diameter_m",
            self.tip_relief_start_roll_rad,
            "tip_relief_start_roll_rad",
        )?;
        let root_start = start(
            self.root_relief_m,
            "root_relief_m",
            self.root_relief_start_diameter_m,
            "root_relief_start_diameter_m",
            self.root_relief_start_roll_rad,
            "root_relief_start_roll_rad",
        )?;
        if let (Some(ta), Some(tf)) = (tip_start, root_start) {
            if tf >= ta {
                return Err(GeometryError::OutOfRange {
                    key: key("root_relief_start_diameter_m"),
                    value: lim.diameter(tf),
                    valid: format!(
                        "< the tip relief's start diameter {:e} m (the reliefs must not overlap)",
                        lim.diameter(ta)
                    ),
                });
            }
        }
        Ok(FlankModification {
            tip_relief: tip_start.map(|t| ProfileRelief {
                amount_m: self.tip_relief_m,
                start_roll_rad: t,
                end_roll_rad: lim.tip_roll_rad,
                shape: self.tip_relief_shape,
            }),
            root_relief: root_start.map(|t| ProfileRelief {
                amount_m: self.root_relief_m,
                start_roll_rad: t,
                end_roll_rad: lim.form_roll_rad,
                shape: self.root_relief_shape,
            }),
            crowning_m: self.crowning_m,
            crowning_centre_m: self.crowning_offset_m,
            lead_slope_m: self.lead_slope_m,
            face_width_m: lim.face_width_m,
        })
    }
}
