//! ISO 6336-1 Method B ([`fem::reference::iso6336`]): the published spur case, ISO/TR 6336-30
//! example 1, scaling laws, the shifted pair's centre distance, input errors and the bundled
//! reference file.

use fem::error::FemError;

use approx::assert_relative_eq;
use fem::reference::iso6336::*;
use geometry::involute::inv;

fn spur_validation() -> Iso6336Pair {
    Iso6336Pair::from_shifts(
        0.004,
        [25, 40],
        [0.0, 0.0],
        20f64.to_radians(),
        0.0,
        0.020,
        [1.0, 1.0],
        [1.25, 1.25],
        206.0e9,
    )
    .expect("valid pair")
}

/// The spur validation case of the reference notes (m = 4 mm, z = 25/40, b = 20 mm).
/// Published values are rounded to 4-5 significant digits, so each tolerance is half a unit
/// of the last printed digit relative to the value (e.g. 13.02 → 0.005/13.02 ≈ 4e-4).
#[test]
fn spur_validation_case_matches_the_published_values() {
    let s = spur_validation().stiffness().expect("stiffness");
    assert_relative_eq!(
        s.q_prime_mm_um_per_n,
        0.059898,
        max_relative = 0.5e-6 / 0.059898
    );
    assert_relative_eq!(
        s.c_prime_th_n_per_mm_um,
        16.695,
        max_relative = 0.5e-3 / 16.695
    );
    assert_relative_eq!(s.basic_rack_factor, 0.975, max_relative = 1e-12);
    assert_relative_eq!(s.c_prime_n_per_mm_um, 13.02, max_relative = 0.005 / 13.02);
    assert_relative_eq!(
        s.transverse_contact_ratio,
        1.663,
        max_relative = 0.0005 / 1.663
    );
    // The published 19.49 was computed from the rounded c′ = 13.02 and ε_α = 1.663 (13.02 ×
    // 1.49725 = 19.494); from unrounded inputs it is 19.497: 5e-4 covers that.
    assert_relative_eq!(s.c_gamma_alpha_n_per_mm_um, 19.49, max_relative = 5e-4);
    assert_relative_eq!(
        s.single_stiffness_n_per_m,
        2.60e8,
        max_relative = 0.005 / 2.60
    );
    assert_relative_eq!(
        s.mesh_stiffness_n_per_m,
        3.90e8,
        max_relative = 0.005 / 3.90
    );
}

/// ISO/TR 6336-30:2017 Example 1: m_n = 8 mm, z = 17/103, α_n = 20°, β = 15.8°, b = 100 mm,
/// a_w = 500 mm, x = 0.145/0, basic rack D of ISO 53 (h_aP = 1.0 m, h_fP = 1.4 m).
/// Published: c′th = 17.856, c′ = 12.370, c_γα = 17.465 N/(mm·µm). Tolerance 3e-4 for c′th
/// and c′ (rounding of the 5-digit values plus rounding of the TR's intermediate values);
/// 2e-4 for c_γα: the TR carries ε_α rounded (1.549 vs our 1.5493).
#[test]
fn iso_tr_6336_30_example_1() {
    let beta = 15.8f64.to_radians();
    let alpha_n = 20f64.to_radians();
    let m_t = 0.008 / beta.cos();
    let pair = Iso6336Pair {
        normal_module_m: 0.008,
        teeth: [17, 103],
        profile_shift: [0.145, 0.0],
        normal_pressure_angle_rad: alpha_n,
        helix_angle_rad: beta,
        face_width_m: 0.100,
        centre_distance_m: 0.500,
        tip_diameter_m: [
            17.0 * m_t + 2.0 * 0.008 * (1.0 + 0.145),
            103.0 * m_t + 2.0 * 0.008 * 1.0,
        ],
        rack_dedendum_coefficient: [1.4, 1.4],
        youngs_modulus_pa: 206.0e9,
        blank_factor: 1.0,
        line_load_n_per_m: None,
    };
    let s = pair.stiffness().expect("stiffness");
    assert_relative_eq!(s.c_prime_th_n_per_mm_um, 17.856, max_relative = 3e-4);
    assert_relative_eq!(s.basic_rack_factor, 0.9, max_relative = 1e-12);
    assert_relative_eq!(s.c_prime_n_per_mm_um, 12.370, max_relative = 3e-4);
    assert_relative_eq!(s.c_gamma_alpha_n_per_mm_um, 17.465, max_relative = 2e-4);
}

/// c′ scales with E (ISO: c′·E/E_st) and a light line load lowers it by (w/100)^0.25.
#[test]
fn modulus_and_line_load_scaling() {
    let base = spur_validation().stiffness().expect("stiffness");
    let mut p = spur_validation();
    p.youngs_modulus_pa = 103.0e9;
    let half = p.stiffness().expect("stiffness");
    assert_relative_eq!(
        half.c_prime_n_per_mm_um,
        0.5 * base.c_prime_n_per_mm_um,
        max_relative = 1e-12
    );
    p.youngs_modulus_pa = 206.0e9;
    p.line_load_n_per_m = Some(0.0625e5); // 6.25 N/mm → factor 0.0625^0.25 = 0.5
    let light = p.stiffness().expect("stiffness");
    assert_relative_eq!(
        light.c_prime_n_per_mm_um,
        0.5 * base.c_prime_n_per_mm_um,
        max_relative = 1e-12
    );
}

#[test]
fn shifted_pair_centre_distance_from_the_involute_equation() {
    // Positive shift sum opens the centre distance: check inv α_w against its definition.
    let p = Iso6336Pair::from_shifts(
        0.004,
        [25, 40],
        [0.3, 0.2],
        20f64.to_radians(),
        0.0,
        0.02,
        [1.0, 1.0],
        [1.25, 1.25],
        206e9,
    )
    .expect("valid");
    let cos_w = 0.5 * 0.004 * 65.0 * 20f64.to_radians().cos() / p.centre_distance_m;
    let inv_w = inv(cos_w.acos());
    let expected = inv(20f64.to_radians()) + 2.0 * 20f64.to_radians().tan() * 0.5 / 65.0;
    assert_relative_eq!(inv_w, expected, max_relative = 1e-10);
    assert!(p.centre_distance_m > 0.130);
}

#[test]
fn invalid_input_names_the_key() {
    let mut p = spur_validation();
    p.face_width_m = -1.0;
    match p.stiffness() {
        Err(FemError::InvalidInput { key, .. }) => assert_eq!(key, "face_width_m"),
        other => panic!("expected InvalidInput, got {other:?}"),
    }
}

/// The bundled reference file carries the same numbers as this test module and a source.
#[test]
fn bundled_reference_file_matches_the_implementation() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/reference/iso6336_spur_validation.csv"
    );
    let text = std::fs::read_to_string(path).expect("reference file");
    assert!(text
        .lines()
        .any(|l| l.starts_with("# source:") && l.contains("ISO 6336-1")));
    let value = |name: &str| -> f64 {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .find_map(|l| {
                let mut f = l.split(',');
                (f.next() == Some(name)).then(|| f.next().and_then(|v| v.parse().ok()))?
            })
            .unwrap_or_else(|| panic!("{name} in {path}"))
    };
    let s = spur_validation().stiffness().expect("stiffness");
    // Same rounding tolerances as spur_validation_case_matches_the_published_values.
    assert_relative_eq!(s.q_prime_mm_um_per_n, value("q_prime"), max_relative = 1e-5);
    assert_relative_eq!(s.c_prime_n_per_mm_um, value("c_prime"), max_relative = 4e-4);
    assert_relative_eq!(
        s.c_gamma_alpha_n_per_mm_um,
        value("c_gamma_alpha"),
        max_relative = 5e-4
    );
    assert_relative_eq!(
        s.mesh_stiffness_n_per_m,
        value("c_gamma_alpha_times_b"),
        max_relative = 2e-3
    );
    assert_relative_eq!(
        s.single_stiffness_n_per_m,
        value("c_prime_times_b"),
        max_relative = 2e-3
    );
}
