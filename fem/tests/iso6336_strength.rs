//! ISO 6336-3/-2 nominal stresses ([`fem::reference::iso6336_strength`]): the Method B
//! construction on the generated fillet and the contact factors of a steel pair.

use geometry::SpurPair;
use std::f64::consts::PI;

use fem::reference::iso6336_strength::*;
use geometry::ToothSide;
use nalgebra::Vector2;

fn spur_validation() -> SpurPair {
    let text = include_str!("../../examples/spur-validation.toml");
    match geometry::Design::from_toml_str(text, "spur-validation.toml") {
        Ok(geometry::Design::Spur(p)) => p,
        other => panic!("not a spur pair: {other:?}"),
    }
}

/// ISO's closed-form 30° tangent construction against the rack-generated fillet of
/// `geometry` (an independent construction of the same trochoid): the fillet point whose
/// tangent makes 30° with the tooth's centre line gives s_Fn = 2|x| and ρ_F (the circle
/// through three neighbouring points); the load line (the involute normal at d_en) meets
/// the centre line at h_Fe above that section, at α_Fen from the normal to it.
#[test]
fn method_b_construction_matches_the_generated_fillet() {
    let pair = spur_validation();
    let eps = pair.contact_ratio().expect("contact ratio");
    for g in [&pair.pinion, &pair.gear] {
        let f = root_factors(g, eps).expect("factors");
        let side = ToothSide::Right;
        // Tooth 0 is centred on +y: the tangent at 30° to y ⇔ the normal at 60° to y.
        let cos_to_y = |gamma: f64| g.fillet_point(side, gamma).1.y;
        let (mut lo, mut hi) = (1e-9, std::f64::consts::FRAC_PI_2 - g.pressure_angle_rad);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            // The normal turns from radial (cos 1) toward the involute's as γ grows.
            if (cos_to_y(mid) - 0.5) * (cos_to_y(lo) - 0.5) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let gamma = 0.5 * (lo + hi);
        let (p, _, _) = g.fillet_point(side, gamma);
        // s_Fn: 1e-9 relative is the bisection's and the closed form's round-off.
        assert!((2.0 * p.x.abs() / f.root_chord_m - 1.0).abs() < 1e-9);
        let dg = 1e-3;
        let (a, b, c) = (
            g.fillet_point(side, gamma - dg).0,
            p,
            g.fillet_point(side, gamma + dg).0,
        );
        let circ = |a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>| {
            let (ab, bc, ca) = ((b - a).norm(), (c - b).norm(), (a - c).norm());
            let cross = (b - a).perp(&(c - a)).abs();
            ab * bc * ca / (2.0 * cross)
        };
        // ρ_F: the three-point circle through points dγ = 1e-3 apart (sagitta ≈ 1e-9 m, its
        // round-off ≈ 1e-17 m / 1e-9 m; the curvature's change over dγ is second order).
        let rho = circ(a, b, c);
        assert!(
            (rho / f.fillet_radius_m - 1.0).abs() < 1e-5,
            "{rho} vs {}",
            f.fillet_radius_m
        );
        // The load line at d_en.
        let rb = g.base_radius_m();
        let roll = ((0.5 * f.load_diameter_m).powi(2) - rb * rb).sqrt() / rb;
        let (q, n) = g.involute_point(side, roll);
        let t = -q.x / n.x;
        let y_load = q.y + t * n.y;
        assert!((((y_load - p.y) / f.moment_arm_m) - 1.0).abs() < 1e-9);
        assert!((n.x.abs() - f.load_angle_rad.cos()).abs() < 1e-12);
        // Y_F and Y_S from those values (the formulas' own arithmetic).
        let m = g.module_m;
        let y_f = 6.0 * (f.moment_arm_m / m) * f.load_angle_rad.cos()
            / ((f.root_chord_m / m).powi(2) * g.pressure_angle_rad.cos());
        assert!((y_f / f.form_factor - 1.0).abs() < 1e-14);
    }
}

/// ISO 6336-2's factors for α = 20° spur gears on the standard centre distance, steel:
/// Z_H = √(2/(cos α sin α)) = 2/√(sin 2α) = 2.4946, Z_E = 189.81 √MPa (E = 206 GPa, ν = 0.3).
#[test]
fn contact_factors_of_a_standard_steel_pair() {
    let s = nominal_stresses(&spur_validation(), 500.0).expect("stresses");
    let a = 20f64.to_radians();
    // Exact closed forms for α_wt = α_t = 20°: round-off only.
    assert!((s.zone_factor - (2.0 / (a.cos() * a.sin())).sqrt()).abs() < 1e-12);
    let z_e = (206e9 / (2.0 * PI * (1.0 - 0.09))).sqrt();
    assert!((s.elasticity_factor_sqrt_pa / z_e - 1.0).abs() < 1e-14);
    assert!((s.elasticity_factor_sqrt_pa * 1e-3 - 189.81).abs() < 0.01);
    // F_t = 2 T / d_1 = 2 · 500 / 0.1 = 10 kN.
    assert!((s.tangential_force_n - 10_000.0).abs() < 1e-9);
}
