//! The `[modification]` section on its own (geometry::modification): the relief, crowning and
//! lead-slope removal against their closed forms, and every bad value refused with its key, value
//! and range.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use approx::assert_relative_eq;
use geometry::modification::FlankLimits;
use geometry::{ModificationConfig, ReliefShape};

fn limits() -> FlankLimits<'static> {
    FlankLimits {
        section: "modification.pinion",
        module_m: 0.004,
        base_radius_m: 0.04,
        form_roll_rad: 0.2,
        tip_roll_rad: 0.6,
        face_width_m: 0.02,
    }
}

#[test]
fn relief_removal_follows_the_closed_forms() {
    let c = ModificationConfig {
        tip_relief_m: 2e-5,
        tip_relief_start_roll_rad: Some(0.4),
        root_relief_m: 1e-5,
        root_relief_start_roll_rad: Some(0.3),
        root_relief_shape: ReliefShape::Parabolic,
        crowning_m: 5e-6,
        crowning_offset_m: 0.002,
        lead_slope_m: -4e-6,
        ..Default::default()
    };
    let m = c.validate(&limits()).unwrap();
    // Tip: linear, half way from 0.4 to 0.6 gives half the amount; slope C_a/(t_a − t_s).
    let r = m.removal(0.5, 0.002);
    // The slope −4 µm adds −4e-6·z/b + 2e-6 = 1.6 µm at z = 2 mm.
    assert_relative_eq!(r.removal_m, 1e-5 + 1.6e-6, max_relative = 1e-12);
    assert_relative_eq!(r.d_roll_m_per_rad, 2e-5 / 0.2, max_relative = 1e-12);
    // Root: parabolic from 0.3 to the form roll 0.2: at 0.25, τ = 1/2, δ = C_f/4.
    let r = m.removal(0.25, 0.002);
    assert_relative_eq!(r.removal_m, 2.5e-6 + 1.6e-6, max_relative = 1e-12);
    // Crown at its centre adds nothing; at the −z end: C_β·(2·(−0.01 − 0.002)/0.02)².
    assert_relative_eq!(m.removal_m(0.35, 0.002), 1.6e-6, max_relative = 1e-12);
    let end = 5e-6 * (2.0 * (-0.012) / 0.02_f64).powi(2);
    // Slope −4 µm removes 4 µm at the −z end, nothing at +z.
    assert_relative_eq!(m.removal_m(0.35, -0.01), end + 4e-6, max_relative = 1e-12);
    assert_relative_eq!(
        m.removal_m(0.35, 0.01),
        5e-6 * (2.0 * 0.008 / 0.02_f64).powi(2),
        max_relative = 1e-12
    );
    // The crown's second derivative is 8·C_β/b² (difference quotient of ∂δ/∂z).
    let h = 1e-4;
    let k = (m.removal(0.35, h).d_axial - m.removal(0.35, -h).d_axial) / (2.0 * h);
    assert_relative_eq!(k, 8.0 * 5e-6 / 0.02_f64.powi(2), max_relative = 1e-9);
}

#[test]
fn bad_values_are_refused_with_the_key_the_value_and_the_range() {
    let bad = |c: ModificationConfig| c.validate(&limits()).unwrap_err().to_string();
    let e = bad(ModificationConfig {
        tip_relief_m: -1e-6,
        ..Default::default()
    });
    assert!(
        e.contains("modification.pinion.tip_relief_m") && e.contains("-1e-6"),
        "{e}"
    );
    assert!(e.contains("2e-4"), "{e}");
    let e = bad(ModificationConfig {
        tip_relief_m: 1e-5,
        ..Default::default()
    });
    assert!(e.contains("tip_relief_start_diameter_m"), "{e}");
    // A diameter below the form diameter 2·r_b·√(1 + t_f²).
    let e = bad(ModificationConfig {
        tip_relief_m: 1e-5,
        tip_relief_start_diameter_m: Some(0.08),
        ..Default::default()
    });
    assert!(
        e.contains("tip_relief_start_diameter_m") && e.contains("0.08"),
        "{e}"
    );
    let e = bad(ModificationConfig {
        tip_relief_m: 1e-5,
        tip_relief_start_diameter_m: Some(0.085),
        tip_relief_start_roll_rad: Some(0.5),
        ..Default::default()
    });
    assert!(e.contains("tip_relief_start_roll_rad"), "{e}");
    let e = bad(ModificationConfig {
        crowning_offset_m: 0.01,
        ..Default::default()
    });
    assert!(e.contains("crowning_offset_m"), "{e}");
    let e = bad(ModificationConfig {
        tip_relief_m: 1e-5,
        tip_relief_start_roll_rad: Some(0.3),
        root_relief_m: 1e-5,
        root_relief_start_roll_rad: Some(0.35),
        ..Default::default()
    });
    assert!(e.contains("root_relief_start_diameter_m"), "{e}");
    assert!(ModificationConfig::default()
        .validate(&limits())
        .unwrap()
        .is_none());
}
