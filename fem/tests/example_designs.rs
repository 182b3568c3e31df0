//! The bundled designs the tests of several files start from, read or built once here.

use geometry::{Design, FaceGearDrive, Material, SpurGearDesign, SpurPair};

/// The bundled seed face-gear drive, `examples/seed-helicopter.toml`.
pub(crate) fn seed_drive() -> FaceGearDrive {
    let text = include_str!("../../examples/seed-helicopter.toml");
    match Design::from_toml_str(text, "seed-helicopter.toml") {
        Ok(Design::FaceGear(d)) => d,
        other => panic!("seed-helicopter.toml is not a face-gear drive: {other:?}"),
    }
}

/// The spur validation pair built in code: 25 and 40 teeth, module 4 mm, 20°, face width 20 mm,
/// standard addendum and dedendum, steel.
pub(crate) fn spur_validation_pair() -> SpurPair {
    let gear = |teeth| SpurGearDesign {
        teeth,
        module_m: 0.004,
        pressure_angle_rad: 20f64.to_radians(),
        face_width_m: 0.020,
        addendum_coefficient: 1.0,
        dedendum_coefficient: 1.25,
        rack_tip_radius_coefficient: 0.38,
        profile_shift_coefficient: 0.0,
    };
    let material = Material {
        youngs_modulus_pa: 206e9,
        poisson_ratio: 0.3,
        density_kg_m3: 7850.0,
    };
    match SpurPair::new(gear(25), gear(40), material) {
        Ok(p) => p,
        Err(e) => panic!("validation pair: {e}"),
    }
}
