//! The tooth cantilever and Hertz terms of the analytic model
//! ([`fem::reference::analytic::tooth_beam`]) against their closed forms and hand values.

use approx::assert_relative_eq;
use fem::reference::analytic::tooth_beam::*;

fn steel(width_m: f64) -> Elastic {
    Elastic {
        youngs_modulus_pa: 206e9,
        poisson_ratio: 0.3,
        width_m,
    }
}

fn uniform(length_m: f64, half_m: f64, stations: usize) -> ToothBeam {
    ToothBeam {
        x_m: (0..stations)
            .map(|i| length_m * i as f64 / (stations - 1) as f64)
            .collect(),
        half_thickness_m: vec![half_m; stations],
    }
}

/// Constant thickness, tip load perpendicular to the axis: L³/(3EI) and 1.2 L/(GA), exact
/// (Gauss-4 integrates the quadratic moment exactly), so the tolerance is round-off.
#[test]
fn uniform_cantilever_reduces_to_the_closed_forms() {
    let el = steel(0.02);
    let (l, h) = (0.009, 0.003);
    for stations in [2, 7] {
        let beam = uniform(l, h, stations);
        let load = BeamLoad {
            x_contact_m: l,
            half_thickness_contact_m: h,
            load_angle_rad: 0.0,
        };
        let c = beam.compliance(&load, &el);
        let inertia = (2.0 * h).powi(3) * el.width_m / 12.0;
        let area = 2.0 * h * el.width_m;
        assert_relative_eq!(
            c.bending_m_per_n,
            l.powi(3) / (3.0 * 206e9 * inertia),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            c.shear_m_per_n,
            1.2 * l / (el.shear_modulus_pa() * area),
            max_relative = 1e-12
        );
        assert_eq!(c.axial_m_per_n, 0.0);
    }
}

/// A load inside the span (x_c < L) only strains the part below it: L → x_c; and an
/// inclined load on a uniform beam gives the closed form of a rod in compression
/// x_c sin²α/(EA) and bending ∫(cos α (x_c − x) − sin α h)²/(EI) dx in closed form.
#[test]
fn inclined_load_inside_the_span_matches_the_closed_form() {
    let el = steel(0.01);
    let (l, h, xc, a) = (0.01, 0.002, 0.006, 0.35f64);
    let beam = uniform(l, h, 11);
    let load = BeamLoad {
        x_contact_m: xc,
        half_thickness_contact_m: h,
        load_angle_rad: a,
    };
    let c = beam.compliance(&load, &el);
    let e = 206e9;
    let inertia = (2.0 * h).powi(3) * el.width_m / 12.0;
    let area = 2.0 * h * el.width_m;
    // ∫₀^xc (c(xc − x) − s h)² dx = c² xc³/3 − c s h xc² + s² h² xc
    let (s, co) = a.sin_cos();
    let bend =
        (co * co * xc.powi(3) / 3.0 - co * s * h * xc * xc + s * s * h * h * xc) / (e * inertia);
    assert_relative_eq!(c.bending_m_per_n, bend, max_relative = 1e-12);
    assert_relative_eq!(
        c.axial_m_per_n,
        s * s * xc / (e * area),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        c.shear_m_per_n,
        1.2 * co * co * xc / (el.shear_modulus_pa() * area),
        max_relative = 1e-12
    );
}

/// Yang & Lin's contact stiffness for steel, b = 20 mm: π E b / (4 (1 − ν²)) = 3.5562e9 N/m.
#[test]
fn hertz_compliance_value() {
    let k = 1.0 / hertz_compliance_m_per_n(&steel(0.02));
    assert_relative_eq!(
        k,
        std::f64::consts::PI * 206e9 * 0.02 / (4.0 * 0.91),
        max_relative = 1e-14
    );
    assert_relative_eq!(k, 3.5562e9, max_relative = 1e-4);
}

/// Hertz line contact: the semi-elliptic pressure p₀√(1 − (x/a)²) integrates to F
/// (π a b p₀ / 2 = F), and p₀ = √(F E*/(π R b)); equal cylinders of R = 10 mm, F = 10 kN,
/// b = 10 mm: E* = 113.19 GPa, R = 5 mm, p₀ = √(1e4·1.1319e11/(π·0.005·0.01)) = 2.6846 GPa.
#[test]
fn hertz_line_contact_closed_form() {
    let el = steel(0.01);
    let (a, p0) = hertz_line_contact(1.0e4, 0.01, 0.01, &el);
    assert_relative_eq!(
        std::f64::consts::PI * a * el.width_m * p0 / 2.0,
        1.0e4,
        max_relative = 1e-12
    );
    let e_star = 206e9 / (2.0 * 0.91);
    assert_relative_eq!(
        p0,
        (1.0e4 * e_star / (std::f64::consts::PI * 0.005 * 0.01)).sqrt(),
        max_relative = 1e-12
    );
    assert_relative_eq!(p0, 2.6846e9, max_relative = 1e-4);
}

/// The polynomials evaluated term by term at h_f = 2, θ_f = 0.1 rad (hand calculation:
/// L* = −5.574e-3 − 7.9944e-3 − 4.603e-3 + 4.7702e-2 + 0.0542 + 6.8045 = 6.888230...).
#[test]
fn sainsot_polynomials_hand_value() {
    let [l, m, p, q] = sainsot_polynomials(2.0, 0.1);
    assert_relative_eq!(
        l,
        -5.574e-3 - 7.9944e-3 - 4.6030e-3 + 4.7702e-2 + 0.0542 + 6.8045,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        m,
        60.111e-3 + 0.1124 - 0.166862 - 0.099256 + 0.3248 + 0.9086,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        p,
        -50.952e-3 + 0.742 + 0.0001076 + 0.533 + 0.579 + 0.9236,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        q,
        -6.2042e-3 + 0.0363556 - 0.0081928 + 0.078297 - 0.2944 + 0.6904,
        max_relative = 1e-12
    );
}
