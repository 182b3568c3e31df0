//! The mesh-cycle settings ([`fem::cycle::settings`]): each check names its key.

use fem::error::FemError;

use fem::cycle::settings::*;

/// Each check names its key, and a setting at its limit passes.
#[test]
fn check_names_the_key_out_of_range() {
    let key = |s: CycleSettings, min_axial| match s.check(min_axial) {
        Err(FemError::InvalidSetting { key, .. }) => key,
        other => panic!("expected an invalid setting, got {other:?}"),
    };
    let spur = CycleSettings::spur_defaults();
    assert_eq!(
        key(
            CycleSettings {
                positions: 1,
                ..spur
            },
            1
        ),
        "fem.positions"
    );
    assert_eq!(
        key(
            CycleSettings {
                pinion_torque_n_m: f64::NAN,
                ..spur
            },
            1
        ),
        "operating.pinion_torque_n_m"
    );
    assert_eq!(
        key(
            CycleSettings {
                profile_points: 2,
                ..spur
            },
            1
        ),
        "fem.contact_profile_points"
    );
    let one_strip = CycleSettings {
        axial_points: 1,
        ..CycleSettings::face_gear_defaults()
    };
    assert_eq!(key(one_strip, 2), "fem.contact_axial_points");
    assert!(one_strip.check(1).is_ok());
    assert!(CycleSettings {
        positions: 2,
        ..spur
    }
    .check(1)
    .is_ok());
}
