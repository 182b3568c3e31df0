//! Manufacturing errors (`[errors]`): single pitch deviations of each tooth of either member and
//! the runout (eccentricity) of either member, as the rigid-body rotation each implies for the
//! tooth pairs of the mesh.
//!
//! # Pitch deviations (ISO 1328-1:2013, the single pitch deviation f_p)
//!
//! The single pitch deviation of tooth k is the error of the spacing from the loaded flank of
//! tooth k − 1 to that of tooth k (indices modulo N). Here it is given **along the line of
//! action** (in the transverse plane, normal to the involute): ISO measures f_p on the reference
//! circle, and its component along the line of action is f_p·cos α_t. A positive deviation puts
//! flank k further ahead, in the member's sense of rotation. The flank of tooth k then lies
//!
//! ```text
//! F_k = Σ_{i=1..k} f_pt,i        (F_0 = 0; Σ_{i=0..N−1} f_pt,i = 0: the circle closes)
//! ```
//!
//! ahead of its nominal place. A flank offset F along the line of action is the member turned
//! by F/ρ, with ρ the flank offset per radian: the base radius r_b of an involute member, and
//! r_bs/m_s2 = r_bs·N2/Ns for the face gear (every face-gear flank point has
//! n_2·(z × r_2) = r_bs/m_s2, `crate::modified_contact`).
//!
//! # Runout (eccentricity)
//!
//! A member whose teeth are centred a distance e off its axis of rotation carries its flanks
//! displaced by the vector d(Φ) = e·(cos(Φ + ψ)·û + sin(Φ + ψ)·v̂) at its rotation angle Φ: û
//! the centre line (from the member's axis toward the mesh), v̂ the direction in which its pitch
//! point moves, ψ the eccentricity's angle from û at Φ = 0, in the sense of rotation. A
//! translated involute moves along its normal n by n·d; with n = cos α_t·v̂ + sin α_t·û on the
//! pinion (its drive flank's outward normal, the line of action), the separation of the flanks
//! changes by
//!
//! ```text
//! pinion:             −n·d₁ = −e₁·sin(Φ₁ + ψ₁ + α_t)
//! spur gear (driven): +n·d₂ = +e₂·sin(Φ₂ + ψ₂ − α_t)     (û₂ = −û, v̂₂ = v̂)
//! face gear:          +n·d₂ = +e₂·cos α_t·sin(Φ₂ + ψ₂)   (û₂ along the pinion's axis, n ⊥ û₂)
//! ```
//!
//! to first order in e/r: a once-per-revolution TE of amplitude e (e·cos α_t for the face gear:
//! its shift along the spur pinion's axis slides the teeth along each other). With the
//! eccentricity on the centre line (Φ + ψ = 0) the pinion's part is e·sin α_t, the centre-line
//! component; the tangential component adds e·cos α_t at Φ + ψ = π/2. The equivalent rotation
//! of the member is the offset over ρ, as for a pitch deviation.
//!
//! # A seeded random sample of an ISO 1328-1:2013 flank tolerance class
//!
//! ```text
//! f_pT = (0.001·d + 0.4·m_n + 5)·(√2)^(A − 5)   µm,   d, m_n in mm, A = 1..11  (ISO 1328-1:2013)
//! ```
//!
//! d is the reference diameter (m·N; the face gear's m·N2, the diameter at which its pitch is
//! π·m). The tolerance is used unrounded. Each f_p,k is drawn uniformly in [−f_pT, f_pT]
//! (SplitMix64 from the seed, a fixed stream: the same seed gives the same teeth on every
//! machine), the mean is removed so that the circle closes, and the set is scaled down if a
//! deviation then exceeds f_pT; the sample is converted to the line of action by cos α_t.

use serde::{Deserialize, Serialize};

use crate::error::{GeometryError, Result};

/// `[errors]` as written: every key optional (an absent section: perfect teeth).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErrorsConfig {
    /// Single pitch deviation of each pinion tooth along the line of action, metres (N1 values,
    /// summing to zero; module doc).
    #[serde(default)]
    pub pinion_pitch_deviations_m: Option<Vec<f64>>,
    /// The same for the driven member (the face gear, or the spur pair's gear): N2 values.
    #[serde(default)]
    pub gear_pitch_deviations_m: Option<Vec<f64>>,
    /// Or: a random sample of this ISO 1328-1:2013 flank tolerance class (1..=11) for both
    /// members' pitch deviations.
    #[serde(default)]
    pub iso_1328_class: Option<u32>,
    /// The seed of that sample (default 1).
    #[serde(default)]
    pub seed: Option<u64>,
    /// The pinion's eccentricity e₁, metres (≥ 0).
    #[serde(default)]
    pub pinion_runout_m: f64,
    /// Its phase ψ₁, rad (module doc).
    #[serde(default)]
    pub pinion_runout_phase_rad: f64,
    /// The driven member's eccentricity e₂, metres (≥ 0).
    #[serde(default)]
    pub gear_runout_m: f64,
    /// Its phase ψ₂, rad.
    #[serde(default)]
    pub gear_runout_phase_rad: f64,
}

/// The kind of driven member, for the direction its runout acts in (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum DrivenMember {
    /// The gear of an external spur pair.
    #[default]
    SpurGear,
    /// A face gear driven by a spur pinion.
    FaceGear,
}

/// What the design tells the errors: tooth counts, sizes and how a flank offset turns a member.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct ErrorsGeometry {
    /// Pinion teeth N1.
    pub pinion_teeth: u32,
    /// Driven member's teeth N2.
    pub gear_teeth: u32,
    /// Module, metres.
    pub module_m: f64,
    /// Transverse pressure angle α_t, rad.
    pub pressure_angle_rad: f64,
    /// The pinion's flank offset per radian, its base radius r_b1, metres.
    pub pinion_offset_per_rad_m: f64,
    /// The driven member's flank offset per radian (r_b2, or r_bs/m_s2), metres.
    pub gear_offset_per_rad_m: f64,
    /// Which driven member.
    pub driven: DrivenMember,
}

/// One member's validated errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct MemberErrors {
    /// Single pitch deviations f_pt,k along the line of action, metres (empty: none).
    pub pitch_deviations_m: Vec<f64>,
    /// Flank positions F_k = Σ_{i=1..k} f_pt,i, metres (empty: none).
    pub flank_positions_m: Vec<f64>,
    /// Eccentricity e, metres.
    pub runout_m: f64,
    /// Its phase ψ, rad.
    pub runout_phase_rad: f64,
}

impl MemberErrors {
    fn is_none(&self) -> bool {
        self.flank_positions_m.iter().all(|&f| f == 0.0) && self.runout_m == 0.0
    }

    fn flank_position_m(&self, tooth: i64) -> f64 {
        let n = self.flank_positions_m.len() as i64;
        if n == 0 {
            0.0
        } else {
            self.flank_positions_m[tooth.rem_euclid(n) as usize]
        }
    }
}

/// The validated `[errors]` of a design (the default: perfect teeth).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct ManufacturingErrors {
    /// The pinion's.
    pub pinion: MemberErrors,
    /// The driven member's.
    pub gear: MemberErrors,
    /// The ISO class sampled, if any, with f_pT of the pinion and of the driven member (metres,
    /// on the reference circle) and the seed.
    pub iso_sample: Option<IsoSample>,
    /// The design quantities the rotations use.
    pub geometry: ErrorsGeometry,
}

/// A sampled ISO 1328-1:2013 class.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IsoSample {
    /// Flank tolerance class A.
    pub class: u32,
    /// The seed.
    pub seed: u64,
    /// f_pT of the pinion, metres (reference circle).
    pub pinion_tolerance_m: f64,
    /// f_pT of the driven member, metres.
    pub gear_tolerance_m: f64,
}

/// The single pitch tolerance f_pT of ISO 1328-1:2013 (module doc), metres, for reference
/// diameter `diameter_m`, normal module `module_m` and class `class`.
pub fn iso_1328_single_pitch_tolerance_m(diameter_m: f64, module_m: f64, class: u32) -> f64 {
    let (d, m) = (diameter_m * 1e3, module_m * 1e3);
    (0.001 * d + 0.4 * m + 5.0) * 2f64.sqrt().powi(class as i32 - 5) * 1e-6
}

/// SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable stream of 64-bit numbers.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [−1, 1).
    fn symmetric(&mut self) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        2.0 * u - 1.0
    }
}

/// A closed random sample of N single pitch deviations within ±`tolerance_m` (module doc).
fn sample_pitch_deviations(rng: &mut SplitMix64, n: usize, tolerance_m: f64) -> Vec<f64> {
    let mut f: Vec<f64> = (0..n).map(|_| tolerance_m * rng.symmetric()).collect();
    let mean = f.iter().sum::<f64>() / n as f64;
    f.iter_mut().for_each(|v| *v -= mean);
    let max = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if max > tolerance_m {
        let s = tolerance_m / max;
        f.iter_mut().for_each(|v| *v *= s);
    }
    f
}

/// F_k = Σ_{i=1..k} f_i (F_0 = 0).
fn flank_positions(f: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(f.len());
    let mut acc = 0.0;
    for (k, v) in f.iter().enumerate() {
        if k > 0 {
            acc += v;
        }
        out.push(acc);
    }
    out
}

/// The largest pitch deviation accepted, as a fraction of the module (0.1·m = 250 µm on the
/// seed design: far beyond ISO class 11, still a perturbation of the involute).
pub const MAX_DEVIATION_OVER_MODULE: f64 = 0.1;

impl ErrorsConfig {
    /// Validates the section against the design.
    ///
    /// # Errors
    /// [`GeometryError::OutOfRange`] naming `errors.<key>`: a list whose length is not the
    /// member's tooth count, whose sum is not zero (the circle must close), or with an entry
    /// beyond ±0.1 module; a class outside 1..=11; a negative or non-finite runout or a runout
    /// beyond 0.1 module; a non-finite phase. [`GeometryError::ConflictingKeys`] for a list and
    /// a class both given, [`GeometryError::MissingKey`] for a seed without a class.
    pub fn validate(&self, g: &ErrorsGeometry) -> Result<ManufacturingErrors> {
        let max = MAX_DEVIATION_OVER_MODULE * g.module_m;
        let list = |key: &str, v: &[f64], n: u32| -> Result<Vec<f64>> {
            if v.len() != n as usize {
                return Err(GeometryError::OutOfRange {
                    key: format!("errors.{key}"),
                    value: v.len() as f64,
                    valid: format!("a list of {n} values (one per tooth of the member)"),
                });
            }
            for &x in v {
                if !(x.is_finite() && x.abs() <= max) {
                    return Err(GeometryError::OutOfRange {
                        key: format!("errors.{key}"),
                        value: x,
                        valid: format!("entries in [{:e}, {max:e}] m (±0.1 module)", -max),
                    });
                }
            }
            let sum: f64 = v.iter().sum();
            let scale: f64 = v.iter().map(|x| x.abs()).sum();
            if sum.abs() > 1e-15 + 1e-9 * scale {
                return Err(GeometryError::OutOfRange {
                    key: format!("errors.{key}"),
                    value: sum,
                    valid: "a sum of 0 (the pitch deviations around a closed circle cancel)".into(),
                });
            }
            Ok(v.to_vec())
        };
        let mut pinion_f = self
            .pinion_pitch_deviations_m
            .as_deref()
            .map(|v| list("pinion_pitch_deviations_m", v, g.pinion_teeth))
            .transpose()?;
        let mut gear_f = self
            .gear_pitch_deviations_m
            .as_deref()
            .map(|v| list("gear_pitch_deviations_m", v, g.gear_teeth))
            .transpose()?;
        let mut iso_sample = None;
        match (self.iso_1328_class, self.seed) {
            (Some(class), seed) => {
                if !(1..=11).contains(&class) {
                    return Err(GeometryError::OutOfRange {
                        key: "errors.iso_1328_class".into(),
                        value: f64::from(class),
                        valid: "an ISO 1328-1:2013 flank tolerance class in 1..=11".into(),
                    });
                }
                for (given, key) in [
                    (pinion_f.is_some(), "errors.pinion_pitch_deviations_m"),
                    (gear_f.is_some(), "errors.gear_pitch_deviations_m"),
                ] {
                    if given {
                        return Err(GeometryError::ConflictingKeys {
                            first: key.into(),
                            second: "errors.iso_1328_class".into(),
                        });
                    }
                }
                let seed = seed.unwrap_or(1);
                let m = g.module_m;
                let tp = iso_1328_single_pitch_tolerance_m(m * f64::from(g.pinion_teeth), m, class);
                let tg = iso_1328_single_pitch_tolerance_m(m * f64::from(g.gear_teeth), m, class);
                let mut rng = SplitMix64(seed);
                let c = g.pressure_angle_rad.cos();
                let along = |v: Vec<f64>| v.into_iter().map(|x| x * c).collect::<Vec<_>>();
                pinion_f = Some(along(sample_pitch_deviations(
                    &mut rng,
                    g.pinion_teeth as usize,
                    tp,
                )));
                gear_f = Some(along(sample_pitch_deviations(
                    &mut rng,
                    g.gear_teeth as usize,
                    tg,
                )));
                iso_sample = Some(IsoSample {
                    class,
                    seed,
                    pinion_tolerance_m: tp,
                    gear_tolerance_m: tg,
                });
            }
            (None, Some(_)) => {
                return Err(GeometryError::MissingKey {
                    key: "errors.iso_1328_class".into(),
                    needed_for: "errors.seed (the seed of the ISO class's random sample)".into(),
                })
            }
            (None, None) => {}
        }
        let runout = |key: &str, e: f64, phase_key: &str, phase: f64| -> Result<()> {
            if !(e.is_finite() && (0.0..=max).contains(&e)) {
                return Err(GeometryError::OutOfRange {
                    key: format!("errors.{key}"),
                    value: e,
                    valid: format!("in [0, {max:e}] m (0.1 module)"),
                });
            }
            if !phase.is_finite() {
                return Err(GeometryError::OutOfRange {
                    key: format!("errors.{phase_key}"),
                    value: phase,
                    valid: "a finite angle in rad".into(),
                });
            }
            Ok(())
        };
        runout(
            "pinion_runout_m",
            self.pinion_runout_m,
            "pinion_runout_phase_rad",
            self.pinion_runout_phase_rad,
        )?;
        runout(
            "gear_runout_m",
            self.gear_runout_m,
            "gear_runout_phase_rad",
            self.gear_runout_phase_rad,
        )?;
        let member = |f: Option<Vec<f64>>, e: f64, psi: f64| {
            let f = f.unwrap_or_default();
            MemberErrors {
                flank_positions_m: flank_positions(&f),
                pitch_deviations_m: f,
                runout_m: e,
                runout_phase_rad: psi,
            }
        };
        Ok(ManufacturingErrors {
            pinion: member(pinion_f, self.pinion_runout_m, self.pinion_runout_phase_rad),
            gear: member(gear_f, self.gear_runout_m, self.gear_runout_phase_rad),
            iso_sample,
            geometry: *g,
        })
    }
}

impl ManufacturingErrors {
    /// Whether the teeth are perfect (every offset exactly 0: tables stay one mesh cycle).
    pub fn is_none(&self) -> bool {
        self.pinion.is_none() && self.gear.is_none()
    }

    /// The mesh cycles a stiffness table of the design spans: 1 for perfect teeth, N1 (one
    /// pinion revolution) with errors.
    pub fn table_cycles(&self) -> usize {
        if self.is_none() {
            1
        } else {
            self.geometry.pinion_teeth as usize
        }
    }

    /// The pinion's flank offset along the line of action for its tooth `tooth` (the member's
    /// own numbering, taken modulo N1) at pinion angle `pinion_angle_rad` (the true angle,
    /// not reduced to a mesh cycle): F_k + n·d₁, metres, positive toward the mate (module doc).
    pub fn pinion_offset_m(&self, tooth: i64, pinion_angle_rad: f64) -> f64 {
        let p = &self.pinion;
        let mut f = p.flank_position_m(tooth);
        if p.runout_m != 0.0 {
            f += p.runout_m
                * (pinion_angle_rad + p.runout_phase_rad + self.geometry.pressure_angle_rad).sin();
        }
        f
    }

    /// The driven member's flank offset for its tooth `tooth` at its angle `gear_angle_rad`:
    /// F_k − n·d₂, metres, positive ahead in its sense of rotation, i.e. away from the pinion.
    pub fn gear_offset_m(&self, tooth: i64, gear_angle_rad: f64) -> f64 {
        let g = &self.gear;
        let mut f = g.flank_position_m(tooth);
        if g.runout_m != 0.0 {
            let a = self.geometry.pressure_angle_rad;
            let x = gear_angle_rad + g.runout_phase_rad;
            f += g.runout_m
                * match self.geometry.driven {
                    DrivenMember::SpurGear => (x - a).sin(),
                    DrivenMember::FaceGear => a.cos() * x.sin(),
                };
        }
        f
    }

    /// The pinion's rigid rotation that carries its tooth's errors, rad (added to φ₁ for that
    /// tooth): [`ManufacturingErrors::pinion_offset_m`] / r_b1.
    pub fn pinion_rotation_rad(&self, tooth: i64, pinion_angle_rad: f64) -> f64 {
        if self.pinion.is_none() {
            return 0.0;
        }
        self.pinion_offset_m(tooth, pinion_angle_rad) / self.geometry.pinion_offset_per_rad_m
    }

    /// The driven member's rigid rotation for its tooth, rad, in its own sense of rotation
    /// (added to φ₂): [`ManufacturingErrors::gear_offset_m`] / ρ₂.
    pub fn gear_rotation_rad(&self, tooth: i64, gear_angle_rad: f64) -> f64 {
        if self.gear.is_none() {
            return 0.0;
        }
        self.gear_offset_m(tooth, gear_angle_rad) / self.geometry.gear_offset_per_rad_m
    }
}
