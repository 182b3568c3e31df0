//! The `[errors]` section on its own (geometry::errors): the ISO 1328-1:2013 single-pitch
//! tolerance formula, the seeded ISO sample's closure and bound, one pitch deviation moving one
//! flank, and every bad value refused with its key, value and range.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use approx::assert_relative_eq;
use geometry::errors::{iso_1328_single_pitch_tolerance_m, DrivenMember, ErrorsGeometry};
use geometry::ErrorsConfig;

fn geometry() -> ErrorsGeometry {
    ErrorsGeometry {
        pinion_teeth: 20,
        gear_teeth: 50,
        module_m: 0.004,
        pressure_angle_rad: 20f64.to_radians(),
        pinion_offset_per_rad_m: 0.0375,
        gear_offset_per_rad_m: 0.094,
        driven: DrivenMember::SpurGear,
    }
}

#[test]
fn iso_tolerance_follows_the_2013_formula() {
    // d = 100 mm, m = 4 mm, class 5: 0.1 + 1.6 + 5 = 6.7 µm; each class multiplies by √2.
    assert_relative_eq!(
        iso_1328_single_pitch_tolerance_m(0.1, 0.004, 5),
        6.7e-6,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        iso_1328_single_pitch_tolerance_m(0.1, 0.004, 7),
        13.4e-6,
        max_relative = 1e-12
    );
}

#[test]
fn iso_sample_closes_stays_within_the_tolerance_and_repeats_with_its_seed() {
    let c = ErrorsConfig {
        iso_1328_class: Some(6),
        seed: Some(42),
        ..Default::default()
    };
    let e = c.validate(&geometry()).unwrap();
    let s = e.iso_sample.unwrap();
    let cos_a = 20f64.to_radians().cos();
    for (f, tol, n) in [
        (&e.pinion.pitch_deviations_m, s.pinion_tolerance_m, 20),
        (&e.gear.pitch_deviations_m, s.gear_tolerance_m, 50),
    ] {
        assert_eq!(f.len(), n);
        let sum: f64 = f.iter().sum();
        assert!(sum.abs() < 1e-18, "sum {sum}");
        let max = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        // Along the line of action: within f_pT·cos α_t, and a uniform sample of 20 or more
        // teeth reaches beyond half of it.
        assert!(max <= tol * cos_a * (1.0 + 1e-12) && max > 0.5 * tol * cos_a);
    }
    assert_eq!(c.validate(&geometry()).unwrap(), e);
    let other = ErrorsConfig {
        seed: Some(43),
        ..c.clone()
    };
    assert_ne!(other.validate(&geometry()).unwrap(), e);
}

#[test]
fn a_pitch_deviation_and_its_compensation_move_one_flank() {
    let mut f = vec![0.0; 20];
    f[3] = 5e-6;
    f[4] = -5e-6;
    let e = ErrorsConfig {
        pinion_pitch_deviations_m: Some(f),
        ..Default::default()
    }
    .validate(&geometry())
    .unwrap();
    for k in 0..20 {
        let want = if k == 3 { 5e-6 } else { 0.0 };
        assert_eq!(e.pinion_offset_m(k, 0.3), want);
        // Tooth numbering is modulo N1.
        assert_eq!(e.pinion_offset_m(k - 20, 0.3), want);
    }
    assert_relative_eq!(e.pinion_rotation_rad(3, 1.0), 5e-6 / 0.0375);
    assert_eq!(e.gear_rotation_rad(3, 1.0), 0.0);
}

#[test]
fn bad_values_are_refused_with_the_key_the_value_and_the_range() {
    let bad = |c: ErrorsConfig| c.validate(&geometry()).unwrap_err().to_string();
    let e = bad(ErrorsConfig {
        pinion_pitch_deviations_m: Some(vec![0.0; 19]),
        ..Default::default()
    });
    assert!(
        e.contains("errors.pinion_pitch_deviations_m") && e.contains("20"),
        "{e}"
    );
    let mut f = vec![0.0; 50];
    f[0] = 1e-6;
    let e = bad(ErrorsConfig {
        gear_pitch_deviations_m: Some(f),
        ..Default::default()
    });
    assert!(
        e.contains("gear_pitch_deviations_m") && e.contains("sum of 0"),
        "{e}"
    );
    let e = bad(ErrorsConfig {
        iso_1328_class: Some(12),
        ..Default::default()
    });
    assert!(e.contains("iso_1328_class") && e.contains("1..=11"), "{e}");
    let e = bad(ErrorsConfig {
        iso_1328_class: Some(5),
        pinion_pitch_deviations_m: Some(vec![0.0; 20]),
        ..Default::default()
    });
    assert!(e.contains("both given"), "{e}");
    let e = bad(ErrorsConfig {
        seed: Some(3),
        ..Default::default()
    });
    assert!(e.contains("iso_1328_class"), "{e}");
    let e = bad(ErrorsConfig {
        pinion_runout_m: -1e-6,
        ..Default::default()
    });
    assert!(
        e.contains("errors.pinion_runout_m") && e.contains("-1e-6"),
        "{e}"
    );
    assert!(ErrorsConfig::default()
        .validate(&geometry())
        .unwrap()
        .is_none());
}
