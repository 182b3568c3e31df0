//! ISO 6336-3 Method B (tooth-root stress σ_F0 with the form factor Y_F and the stress
//! correction factor Y_S, load at the outer point of single tooth contact) and ISO 6336-2 (the
//! nominal contact stress σ_H0 at the pitch point) for an external spur pair cut by a rack.
//!
//! # ISO 6336-3:2019 Method B (clause 6, external gears, no protuberance, β = 0)
//!
//! ```text
//! E     = π/4·m − h_fP tan α_n − (1 − sin α_n) ρ_fP / cos α_n
//! G     = ρ_fP/m − h_fP/m + x
//! H     = 2/z (π/2 − E/m) − π/3
//! ϑ     = 2G/z · tan ϑ − H                              (fixed point from ϑ = π/6)
//! s_Fn  = m [z sin(π/3 − ϑ) + √3 (G/cos ϑ − ρ_fP/m)]    (root chord at the 30° tangents)
//! ρ_F   = m [ρ_fP/m + 2G² / (cos ϑ (z cos²ϑ − 2G))]      (fillet radius there)
//! d_en  = 2 √( [√(r_a² − r_b²) − p_b (ε_α − 1)]² + r_b² ) (outer point of single contact)
//! α_en  = arccos(d_b / d_en),   γ_e = (π/2 + 2x tan α_n)/z + inv α_n − inv α_en
//! α_Fen = α_en − γ_e
//! h_Fe  = ½ m [(cos γ_e − sin γ_e tan α_Fen) d_en/m − z cos(π/3 − ϑ) − G/cos ϑ + ρ_fP/m]
//! Y_F   = 6 (h_Fe/m) cos α_Fen / ((s_Fn/m)² cos α_n)
//! Y_S   = (1.2 + 0.13 L) q_s^(1/(1.21 + 2.3/L)),   L = s_Fn/h_Fe,  q_s = s_Fn/(2ρ_F)   (1 ≤ q_s < 8)
//! σ_F0  = F_t/(b m) · Y_F Y_S Y_β Y_B Y_DT,   Y_β = Y_B = Y_DT = 1 (spur, solid rim, ε_α ≤ 2.05)
//! ```
//!
//! # ISO 6336-2:2019 (clause 5)
//!
//! ```text
//! σ_H0 = Z_H Z_E Z_ε √( F_t/(d_1 b) · (u + 1)/u )
//! Z_H  = √(2 cos α_wt / (cos² α_t sin α_wt)),   Z_E = √(1 / (π · 2(1 − ν²)/E)),   Z_ε = √((4 − ε_α)/3)
//! Z_B  = max(1, M_1),  M_1 = tan α_wt / √{[√(d_a1²/d_b1² − 1) − 2π/z_1][√(d_a2²/d_b2² − 1) − (ε_α − 1) 2π/z_2]}
//! ```
//!
//! Z_B carries σ_H from the pitch point to the pinion's inner point of single contact; F_t is the
//! nominal tangential force at the reference circle, F_t = 2 T_1 / d_1.
//!
//! Sources: ISO 6336-3:2019, Calculation of load capacity of spur and helical gears, Part 3:
//! Calculation of tooth bending strength, clauses 5–7 (eqs. for E, G, H, ϑ, s_Fn, ρ_F, d_en,
//! α_en, γ_e, α_Fen, h_Fe, Y_F, Y_S); ISO 6336-2:2019, Part 2: Calculation of surface durability
//! (pitting), clause 5 (σ_H0, Z_H, Z_E, Z_ε, Z_B).

use crate::error::FemError;
use geometry::{SpurGearDesign, SpurPair};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The intermediate and final values of ISO 6336-3 Method B for one gear.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RootFactors {
    /// ϑ (rad): the auxiliary angle of the 30° tangent construction.
    pub theta_rad: f64,
    /// s_Fn: tooth root chord at the critical section (m).
    pub root_chord_m: f64,
    /// ρ_F: fillet radius at the critical section (m).
    pub fillet_radius_m: f64,
    /// d_en: diameter of the outer point of single tooth contact (m).
    pub load_diameter_m: f64,
    /// α_Fen: load direction angle (rad).
    pub load_angle_rad: f64,
    /// h_Fe: bending moment arm (m).
    pub moment_arm_m: f64,
    /// Y_F: form factor (dimensionless).
    pub form_factor: f64,
    /// Y_S: stress correction factor (dimensionless).
    pub stress_correction_factor: f64,
    /// q_s = s_Fn/(2ρ_F), the notch parameter (dimensionless; Y_S is fitted for 1 ≤ q_s < 8).
    pub notch_parameter: f64,
}

/// ISO 6336-2/-3 nominal stresses of a spur pair at a pinion torque.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NominalStresses {
    /// F_t = 2T_1/d_1 (N).
    pub tangential_force_n: f64,
    /// Pinion (0) and gear (1) Method B factors.
    pub root: [RootFactors; 2],
    /// σ_F0 of pinion and gear (Pa).
    pub root_stress_pa: [f64; 2],
    /// Z_H (dimensionless).
    pub zone_factor: f64,
    /// Z_E (√Pa).
    pub elasticity_factor_sqrt_pa: f64,
    /// Z_ε (dimensionless).
    pub contact_ratio_factor: f64,
    /// Z_B, the pinion's single-pair factor (dimensionless).
    pub single_pair_factor: f64,
    /// σ_H0 (Pa) at the pitch point.
    pub contact_stress_pa: f64,
}

fn involute(a: f64) -> f64 {
    a.tan() - a
}

/// ISO 6336-3 Method B factors of gear `g` in a pair of transverse contact ratio `eps_alpha`.
///
/// # Errors
/// [`FemError::InvalidInput`] if the ϑ iteration does not converge, the construction is
/// degenerate (a non-positive chord, radius or arm) or q_s lies outside Y_S's range [1, 8).
pub fn root_factors(g: &SpurGearDesign, eps_alpha: f64) -> Result<RootFactors, FemError> {
    let m = g.module_m;
    let z = f64::from(g.teeth);
    let an = g.pressure_angle_rad;
    let x = g.profile_shift_coefficient;
    let hfp = g.dedendum_coefficient * m;
    let rfp = g.rack_tip_radius_m();
    let e = PI / 4.0 * m - hfp * an.tan() - (1.0 - an.sin()) * rfp / an.cos();
    let gg = rfp / m - hfp / m + x;
    let h = 2.0 / z * (PI / 2.0 - e / m) - PI / 3.0;
    let mut th = PI / 6.0;
    let mut converged = false;
    for _ in 0..200 {
        let next = 2.0 * gg / z * th.tan() - h;
        if (next - th).abs() < 1e-14 {
            th = next;
            converged = true;
            break;
        }
        th = next;
    }
    if !converged || !th.is_finite() {
        return Err(FemError::InvalidInput {
            key: "ISO 6336-3 theta iteration",
            value: th,
            valid: "a converging fixed point of theta = 2G/z tan(theta) - H",
        });
    }
    let s_fn = m * (z * (PI / 3.0 - th).sin() + 3f64.sqrt() * (gg / th.cos() - rfp / m));
    let rho_f = m * (rfp / m + 2.0 * gg * gg / (th.cos() * (z * th.cos().powi(2) - 2.0 * gg)));
    let (ra, rb) = (g.tip_radius_m(), g.base_radius_m());
    let roll = (ra * ra - rb * rb).sqrt() - g.base_pitch_m() * (eps_alpha - 1.0);
    let d_en = 2.0 * (roll * roll + rb * rb).sqrt();
    let a_en = (2.0 * rb / d_en).acos();
    let gamma_e = (PI / 2.0 + 2.0 * x * an.tan()) / z + involute(an) - involute(a_en);
    let a_fen = a_en - gamma_e;
    let h_fe = 0.5
        * m
        * ((gamma_e.cos() - gamma_e.sin() * a_fen.tan()) * d_en / m
            - z * (PI / 3.0 - th).cos()
            - gg / th.cos()
            + rfp / m);
    if !(s_fn > 0.0 && rho_f > 0.0 && h_fe > 0.0) {
        return Err(FemError::InvalidInput {
            key: "ISO 6336-3 critical section (s_Fn, rho_F, h_Fe)",
            value: s_fn.min(rho_f).min(h_fe),
            valid: "> 0",
        });
    }
    let y_f = 6.0 * (h_fe / m) * a_fen.cos() / ((s_fn / m).powi(2) * an.cos());
    let (y_s, q_s) = stress_correction_factor(s_fn, h_fe, rho_f)?;
    Ok(RootFactors {
        theta_rad: th,
        root_chord_m: s_fn,
        fillet_radius_m: rho_f,
        load_diameter_m: d_en,
        load_angle_rad: a_fen,
        moment_arm_m: h_fe,
        form_factor: y_f,
        stress_correction_factor: y_s,
        notch_parameter: q_s,
    })
}

/// ISO 6336-3's stress correction factor Y_S = (1.2 + 0.13L) q_s^(1/(1.21 + 2.3/L)) for a root
/// chord s_F, moment arm h_F and fillet radius ρ_F (L = s_F/h_F, q_s = s_F/(2ρ_F)); returns
/// (Y_S, q_s).
///
/// # Errors
/// [`FemError::InvalidInput`] for q_s outside [1, 8), where the formula is not fitted.
pub fn stress_correction_factor(
    chord_m: f64,
    arm_m: f64,
    fillet_radius_m: f64,
) -> Result<(f64, f64), FemError> {
    let l = chord_m / arm_m;
    let q_s = chord_m / (2.0 * fillet_radius_m);
    if !(1.0..8.0).contains(&q_s) {
        return Err(FemError::InvalidInput {
            key: "ISO 6336-3 notch parameter q_s",
            value: q_s,
            valid: "1 <= q_s < 8 (the range Y_S is fitted for)",
        });
    }
    Ok(((1.2 + 0.13 * l) * q_s.powf(1.0 / (1.21 + 2.3 / l)), q_s))
}

/// σ_F0 (ISO 6336-3) of both gears and σ_H0 (ISO 6336-2) of a spur pair at pinion torque
/// `torque_n_m` (the module doc).
///
/// # Errors
/// [`FemError::Geometry`] for the pair's contact ratio or working angle; as [`root_factors`].
pub fn nominal_stresses(pair: &SpurPair, torque_n_m: f64) -> Result<NominalStresses, FemError> {
    let geo = |e: geometry::GeometryError| FemError::Geometry(e.to_string());
    let eps = pair.contact_ratio().map_err(geo)?;
    let a_wt = pair.working_pressure_angle_rad().map_err(geo)?;
    let (p, g) = (&pair.pinion, &pair.gear);
    let ft = torque_n_m / p.pitch_radius_m();
    let b = p.face_width_m.min(g.face_width_m);
    let root = [root_factors(p, eps)?, root_factors(g, eps)?];
    let sigma_f = root.map(|r| ft / (b * p.module_m) * r.form_factor * r.stress_correction_factor);
    let at = p.pressure_angle_rad;
    let z_h = (2.0 * a_wt.cos() / (at.cos().powi(2) * a_wt.sin())).sqrt();
    let (e_pa, nu) = (pair.material.youngs_modulus_pa, pair.material.poisson_ratio);
    let z_e = (1.0 / (PI * 2.0 * (1.0 - nu * nu) / e_pa)).sqrt();
    let z_eps = ((4.0 - eps) / 3.0).sqrt();
    let u = f64::from(g.teeth) / f64::from(p.teeth);
    let d1 = 2.0 * p.pitch_radius_m();
    let sigma_h = z_h * z_e * z_eps * (ft / (d1 * b) * (u + 1.0) / u).sqrt();
    let ratio = |s: &SpurGearDesign| (s.tip_radius_m() / s.base_radius_m()).powi(2) - 1.0;
    let (z1, z2) = (f64::from(p.teeth), f64::from(g.teeth));
    let m1 = a_wt.tan()
        / ((ratio(p).sqrt() - 2.0 * PI / z1) * (ratio(g).sqrt() - (eps - 1.0) * 2.0 * PI / z2))
            .sqrt();
    Ok(NominalStresses {
        tangential_force_n: ft,
        root,
        root_stress_pa: sigma_f,
        zone_factor: z_h,
        elasticity_factor_sqrt_pa: z_e,
        contact_ratio_factor: z_eps,
        single_pair_factor: m1.max(1.0),
        contact_stress_pa: sigma_h,
    })
}
