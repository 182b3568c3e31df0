//! The potential-energy mesh stiffness of an external spur pair over one mesh cycle.
//!
//! Each tooth is the cantilever of [`tooth_beam`](super::tooth_beam): from the root circle to
//! the base circle a section of constant thickness, the base-circle thickness 2 r_b sin ψ_b
//! (the straight-root approximation: Yang & Lin and Tian start the involute cantilever at the
//! base circle and ignore what lies below it; Ma et al. 2014 model the fillet curve instead;
//! here the part between the root and the base circle is kept, as a uniform section, so that
//! the tooth is clamped at the root circle where Sainsot's foundation term starts); above the
//! base circle the real involute, sampled along its roll angle (h and x exact at the stations,
//! linear between them). When the root circle lies above the base circle the involute starts
//! at the root circle.
//!
//! A pair in contact at distance s along the line of action has the compliance
//!
//! ```text
//! 1/k_pair = 1/k_h + Σ_{pinion, gear} (1/k_b + 1/k_s + 1/k_a + 1/k_f)
//! k_m(φ)   = Σ_{pairs in contact} k_pair
//! ```
//!
//! (Tian 2004; Ma, Song, Pang, Wen, Eng. Fail. Anal. 44 (2014) 179–194), with the load angle
//! α₁ = t − ψ_b at the contact point's roll angle t = tan α_r on each gear.
//!
//! # Mesh cycle and phase
//!
//! The pinion drives. Contact runs along the line of action from A (the gear's tip circle,
//! near the pinion root) to E (the pinion's tip circle), length g_α = ε_α·p_b. At mesh phase
//! φ ∈ [0, 1) the pairs in contact are those at s_k = (φ + k)·p_b ≤ g_α, k = 0, 1, …: φ = 0 is
//! the instant a new pair enters at A, so the cycle starts with the double-contact zone
//! (φ < ε_α − 1) and ends with the single one. Rigid teeth: the contact zones come from the
//! unloaded geometry (no early or late contact of loaded teeth).

use super::tooth_beam::{
    hertz_compliance_m_per_n, hertz_line_contact, BeamCompliance, BeamLoad, Elastic,
    FilletFoundation, ToothBeam,
};
use crate::error::FemError;
use geometry::{SpurGearDesign, SpurPair};
use serde::{Deserialize, Serialize};

/// Stations along the involute per tooth (the beam's h(x) is linear between them). The mesh
/// stiffness changes by < 1e-5 relative from 200 to 800 stations (test).
pub const INVOLUTE_STATIONS: usize = 400;

/// Which modulus the beam terms use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BeamModulus {
    /// E, as Yang & Lin, Tian and Sainsot write their formulas (plane stress, narrow faces).
    #[default]
    PlaneStress,
    /// E/(1 − ν²) for the bending, shear and compression terms (plane strain, wide faces).
    PlaneStrain,
}

/// Options of the potential-energy computation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpurOptions {
    /// Bore radius of the pinion over its root radius (Sainsot's r_int/r_f), dimensionless.
    pub pinion_bore_ratio: f64,
    /// Bore radius of the gear over its root radius, dimensionless.
    pub gear_bore_ratio: f64,
    /// Positions over one mesh cycle (≥ 4).
    pub positions: usize,
    /// Modulus of the beam terms.
    pub beam_modulus: BeamModulus,
    /// Include Sainsot's fillet-foundation term.
    pub fillet_foundation: bool,
    /// Pinion torque, N·m (only for the contact pressure and the load shares; the
    /// potential-energy stiffness does not depend on the load).
    pub pinion_torque_n_m: f64,
}

impl Default for SpurOptions {
    fn default() -> Self {
        Self {
            pinion_bore_ratio: 0.5,
            gear_bore_ratio: 0.5,
            positions: 200,
            beam_modulus: BeamModulus::PlaneStress,
            fillet_foundation: true,
            pinion_torque_n_m: 0.0,
        }
    }
}

/// One gear's tooth as the potential-energy method sees it.
#[derive(Debug, Clone)]
pub struct SpurTooth {
    beam: ToothBeam,
    fillet: FilletFoundation,
    base_radius_m: f64,
    half_angle_base_rad: f64,
    root_radius_m: f64,
}

impl SpurTooth {
    /// The tooth's cantilever: its stations x (m, from the root) and half thicknesses h (m).
    pub fn beam(&self) -> &ToothBeam {
        &self.beam
    }

    /// The tooth's cantilever, to rebuild it (e.g. with more stations along the involute).
    pub fn beam_mut(&mut self) -> &mut ToothBeam {
        &mut self.beam
    }

    /// Builds the cantilever of a spur gear's tooth (see the module doc) with the bore radius
    /// `bore_ratio`·r_f.
    ///
    /// # Errors
    /// [`FemError::InvalidInput`] for a bore ratio outside (0, 1);
    /// [`FemError::Degenerate`] if the root circle lies above the tip circle.
    pub fn new(gear: &SpurGearDesign, bore_ratio: f64) -> Result<Self, FemError> {
        if !(bore_ratio > 0.0 && bore_ratio < 1.0) {
            return Err(FemError::InvalidInput {
                key: "bore_radius_ratio",
                value: bore_ratio,
                valid: "in (0, 1)",
            });
        }
        let rb = gear.base_radius_m();
        let rf = gear.root_radius_m();
        let ra = gear.tip_radius_m();
        let psi_b = gear.half_thickness_angle_base_rad();
        if rf >= ra {
            return Err(FemError::Degenerate {
                what: "root radius not below the tip radius".into(),
                value: rf,
            });
        }
        let mut x = Vec::with_capacity(INVOLUTE_STATIONS + 2);
        let mut h = Vec::with_capacity(INVOLUTE_STATIONS + 2);
        let t_start = if rf < rb {
            let hb = rb * psi_b.sin();
            if hb >= rf {
                return Err(FemError::Degenerate {
                    what: "base-circle half thickness not below the root radius".into(),
                    value: hb,
                });
            }
            x.push((rf * rf - hb * hb).sqrt());
            h.push(hb);
            0.0
        } else {
            ((rf / rb).powi(2) - 1.0).sqrt()
        };
        let t_tip = ((ra / rb).powi(2) - 1.0).sqrt();
        for i in 0..=INVOLUTE_STATIONS {
            let t = t_start + (t_tip - t_start) * i as f64 / INVOLUTE_STATIONS as f64;
            let (xi, hi) = involute_station(rb, psi_b, t);
            if let Some(&last) = x.last() {
                if xi <= last {
                    continue;
                }
            }
            if hi <= 0.0 {
                return Err(FemError::Degenerate {
                    what: "tooth pointed below its tip circle".into(),
                    value: ra,
                });
            }
            x.push(xi);
            h.push(hi);
        }
        let h_root = h[0];
        Ok(Self {
            fillet: FilletFoundation {
                root_radius_m: rf,
                bore_radius_m: bore_ratio * rf,
                root_thickness_m: 2.0 * h_root,
                root_half_angle_rad: (h_root / rf).asin(),
            },
            beam: ToothBeam {
                x_m: x,
                half_thickness_m: h,
            },
            base_radius_m: rb,
            half_angle_base_rad: psi_b,
            root_radius_m: rf,
        })
    }

    /// Compliances of this tooth loaded at radius `contact_radius_m`: the beam terms and the
    /// fillet-foundation term (m/N).
    pub fn compliance(
        &self,
        contact_radius_m: f64,
        beam_elastic: &Elastic,
        foundation_elastic: &Elastic,
        with_fillet: bool,
    ) -> (BeamCompliance, f64) {
        let rb = self.base_radius_m;
        let t = ((contact_radius_m / rb).powi(2) - 1.0).max(0.0).sqrt();
        let (xc, hc) = involute_station(rb, self.half_angle_base_rad, t);
        let alpha1 = t - self.half_angle_base_rad;
        let load = BeamLoad {
            x_contact_m: xc,
            half_thickness_contact_m: hc,
            load_angle_rad: alpha1,
        };
        let beam = self.beam.compliance(&load, beam_elastic);
        let fillet = if with_fillet {
            let u_f = xc - hc * alpha1.tan() - self.root_radius_m;
            self.fillet
                .compliance_m_per_n(u_f, alpha1, foundation_elastic)
        } else {
            0.0
        };
        (beam, fillet)
    }
}

/// Centre-line station and half thickness of the involute point at roll angle t:
/// r = r_b √(1 + t²), θ = ψ_b − (t − atan t), x = r cos θ, h = r sin θ.
///
/// `rb` the base radius r_b (m), `psi_b` the half-thickness angle ψ_b at the base circle (rad),
/// `t` the roll angle (rad); returns (x, h) in m, x along the tooth's centre line from the gear
/// axis.
pub fn involute_station(rb: f64, psi_b: f64, t: f64) -> (f64, f64) {
    let r = rb * (1.0 + t * t).sqrt();
    let theta = psi_b - (t - t.atan());
    (r * theta.cos(), r * theta.sin())
}

/// The compliance terms of one tooth pair at one contact point, m/N.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PairCompliance {
    /// Hertzian contact 1/k_h.
    pub hertz_m_per_n: f64,
    /// Pinion beam terms.
    pub pinion: BeamCompliance,
    /// Gear beam terms.
    pub gear: BeamCompliance,
    /// Pinion fillet foundation 1/k_f.
    pub pinion_fillet_m_per_n: f64,
    /// Gear fillet foundation 1/k_f.
    pub gear_fillet_m_per_n: f64,
}

impl PairCompliance {
    /// Total compliance of the pair (all terms in series), m/N.
    pub fn total_m_per_n(&self) -> f64 {
        self.hertz_m_per_n
            + self.pinion.total_m_per_n()
            + self.gear.total_m_per_n()
            + self.pinion_fillet_m_per_n
            + self.gear_fillet_m_per_n
    }
}

/// The spur pair prepared for the potential-energy method.
#[derive(Debug, Clone)]
pub struct SpurMeshModel {
    pinion: SpurTooth,
    gear: SpurTooth,
    beam_elastic: Elastic,
    foundation_elastic: Elastic,
    with_fillet: bool,
    base_pitch_m: f64,
    /// Distance from the pinion's base tangent point T1 to A (start of contact), m.
    start_m: f64,
    /// Length of the path of contact g_α, m.
    path_m: f64,
    /// T1T2, the line of action between the base tangent points, m.
    tangent_length_m: f64,
    pinion_base_radius_m: f64,
    gear_base_radius_m: f64,
}

/// k_m(φ) over one mesh cycle and what it is made of.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpurMeshStiffness {
    /// Mesh phase of each position, [0, 1).
    pub mesh_phase: Vec<f64>,
    /// Mesh stiffness k_m (normal force over normal approach), N/m.
    pub k_mesh_n_per_m: Vec<f64>,
    /// Tooth pairs in contact at each position.
    pub pairs_in_contact: Vec<u32>,
    /// Load share of pair k (k = 0 entered last) at each position: k_pair/k_m, 0 if not in contact.
    pub load_share: Vec<[f64; 3]>,
    /// Peak Hertz pressure over the pairs in contact at each position (pinion torque of the
    /// options), Pa; 0 when the torque is 0.
    pub max_contact_pressure_pa: Vec<f64>,
    /// Transverse contact ratio ε_α.
    pub contact_ratio: f64,
    /// Mean of k_m over the cycle (the mean of its periodic linear interpolant), N/m.
    pub mean_n_per_m: f64,
    /// Stiffness of one tooth pair in contact at the pitch point, N/m (compare ISO c′·b).
    pub pitch_point_pair_stiffness_n_per_m: f64,
    /// The terms at the pitch point, m/N.
    pub pitch_point_terms: PairCompliance,
}

impl SpurMeshModel {
    /// The pinion's and the gear's teeth (in that order), to rebuild their cantilevers.
    pub fn teeth_mut(&mut self) -> [&mut SpurTooth; 2] {
        [&mut self.pinion, &mut self.gear]
    }

    /// Prepares a pair.
    ///
    /// # Errors
    /// [`FemError::InvalidInput`] for bad options, [`FemError::Degenerate`] for a tooth
    /// that cannot be built or a path of contact that starts below a base circle.
    pub fn new(pair: &SpurPair, options: &SpurOptions) -> Result<Self, FemError> {
        if options.positions < 4 {
            return Err(FemError::InvalidInput {
                key: "positions",
                value: options.positions as f64,
                valid: ">= 4",
            });
        }
        let e = pair.material.youngs_modulus_pa;
        let nu = pair.material.poisson_ratio;
        let b = pair.pinion.face_width_m.min(pair.gear.face_width_m);
        let foundation_elastic = Elastic {
            youngs_modulus_pa: e,
            poisson_ratio: nu,
            width_m: b,
        };
        let beam_elastic = match options.beam_modulus {
            BeamModulus::PlaneStress => foundation_elastic,
            BeamModulus::PlaneStrain => Elastic {
                youngs_modulus_pa: e / (1.0 - nu * nu),
                ..foundation_elastic
            },
        };
        let alpha_w = pair.working_pressure_angle_rad()?;
        let a = pair.centre_distance_m()?;
        let rb1 = pair.pinion.base_radius_m();
        let rb2 = pair.gear.base_radius_m();
        let tangent = a * alpha_w.sin();
        let l2 = (pair.gear.tip_radius_m().powi(2) - rb2 * rb2).sqrt();
        let l1 = (pair.pinion.tip_radius_m().powi(2) - rb1 * rb1).sqrt();
        let start = tangent - l2;
        let path = l1 + l2 - tangent;
        if start <= 0.0 || path <= 0.0 {
            return Err(FemError::Degenerate {
                what: "path of contact starts below the pinion's base circle (interference)".into(),
                value: start,
            });
        }
        Ok(Self {
            pinion: SpurTooth::new(&pair.pinion, options.pinion_bore_ratio)?,
            gear: SpurTooth::new(&pair.gear, options.gear_bore_ratio)?,
            beam_elastic,
            foundation_elastic,
            with_fillet: options.fillet_foundation,
            base_pitch_m: pair.pinion.base_pitch_m(),
            start_m: start,
            path_m: path,
            tangent_length_m: tangent,
            pinion_base_radius_m: rb1,
            gear_base_radius_m: rb2,
        })
    }

    /// Contact ratio ε_α = g_α/p_b.
    pub fn contact_ratio(&self) -> f64 {
        self.path_m / self.base_pitch_m
    }

    /// The compliance terms of a pair in contact at distance `s_m` from A along the line of
    /// action (0 ≤ s ≤ g_α), m/N.
    pub fn pair_compliance(&self, s_m: f64) -> PairCompliance {
        let rho1 = self.start_m + s_m;
        let rho2 = self.tangent_length_m - rho1;
        let r1 = (self.pinion_base_radius_m.powi(2) + rho1 * rho1).sqrt();
        let r2 = (self.gear_base_radius_m.powi(2) + rho2 * rho2).sqrt();
        let (p_beam, p_fillet) = self.pinion.compliance(
            r1,
            &self.beam_elastic,
            &self.foundation_elastic,
            self.with_fillet,
        );
        let (g_beam, g_fillet) = self.gear.compliance(
            r2,
            &self.beam_elastic,
            &self.foundation_elastic,
            self.with_fillet,
        );
        PairCompliance {
            hertz_m_per_n: hertz_compliance_m_per_n(&self.foundation_elastic),
            pinion: p_beam,
            gear: g_beam,
            pinion_fillet_m_per_n: p_fillet,
            gear_fillet_m_per_n: g_fillet,
        }
    }

    /// k_m(φ) at `positions` equally spaced phases, with the pinion torque for the pressures.
    pub fn mesh_stiffness(&self, positions: usize, pinion_torque_n_m: f64) -> SpurMeshStiffness {
        let pb = self.base_pitch_m;
        let force_total = pinion_torque_n_m.abs() / self.pinion_base_radius_m;
        let mut phase = Vec::with_capacity(positions);
        let mut k = Vec::with_capacity(positions);
        let mut pairs = Vec::with_capacity(positions);
        let mut shares = Vec::with_capacity(positions);
        let mut pressure = Vec::with_capacity(positions);
        for i in 0..positions {
            let phi = i as f64 / positions as f64;
            let mut ks = [0.0; 3];
            let mut n = 0;
            let mut radii = [(0.0, 0.0); 3];
            for (j, kj) in ks.iter_mut().enumerate() {
                let s = (phi + j as f64) * pb;
                if s <= self.path_m * (1.0 + 1e-12) {
                    *kj = 1.0 / self.pair_compliance(s).total_m_per_n();
                    n += 1;
                    let rho1 = self.start_m + s;
                    radii[j] = (rho1, self.tangent_length_m - rho1);
                }
            }
            let total: f64 = ks.iter().sum();
            let share = [ks[0] / total, ks[1] / total, ks[2] / total];
            let mut p_max: f64 = 0.0;
            for j in 0..3 {
                if share[j] > 0.0 && force_total > 0.0 {
                    let (_, p0) = hertz_line_contact(
                        force_total * share[j],
                        radii[j].0,
                        radii[j].1,
                        &self.foundation_elastic,
                    );
                    p_max = p_max.max(p0);
                }
            }
            phase.push(phi);
            k.push(total);
            pairs.push(n);
            shares.push(share);
            pressure.push(p_max);
        }
        let mean = k.iter().sum::<f64>() / k.len() as f64;
        let s_pitch = self.tangent_length_m * self.pinion_base_radius_m
            / (self.pinion_base_radius_m + self.gear_base_radius_m)
            - self.start_m;
        let pitch_terms = self.pair_compliance(s_pitch);
        SpurMeshStiffness {
            mesh_phase: phase,
            k_mesh_n_per_m: k,
            pairs_in_contact: pairs,
            load_share: shares,
            max_contact_pressure_pa: pressure,
            contact_ratio: self.contact_ratio(),
            mean_n_per_m: mean,
            pitch_point_pair_stiffness_n_per_m: 1.0 / pitch_terms.total_m_per_n(),
            pitch_point_terms: pitch_terms,
        }
    }
}

/// The potential-energy mesh stiffness of a spur pair over one mesh cycle (the entry point of
/// `facegear stiffness --method analytic` for spur pairs).
///
/// # Errors
/// As [`SpurMeshModel::new`].
pub fn spur_mesh_stiffness(
    pair: &SpurPair,
    options: &SpurOptions,
) -> Result<SpurMeshStiffness, FemError> {
    let model = SpurMeshModel::new(pair, options)?;
    Ok(model.mesh_stiffness(options.positions, options.pinion_torque_n_m))
}
