//! The dynamics' config sections and parameters (dynamics::params): the seed example reads with
//! the design quantities, every bad key names the file, the key and the range, and the model
//! requires the speed.

use approx::assert_relative_eq;
use dynamics::{DynamicsParams, DynamicsSections, MeshGeometry, OperatingSection, Result};

const SEED: &str = include_str!("../../examples/seed-helicopter.toml");

fn sections(text: &str) -> Result<DynamicsSections> {
    DynamicsSections::from_toml_str(text, "cfg.toml")
}

#[test]
fn reads_the_seed_example_with_the_design_quantities() {
    let p = dynamics::samples::seed_params().expect("valid seed config");
    assert_eq!(p.pinion_teeth, 25);
    assert_relative_eq!(p.mesh_angle_rad, 25f64.to_radians(), max_relative = 1e-15);
    // f_m = 25 teeth · n_p / 60.
    assert_relative_eq!(p.mesh_frequency_hz(), 25.0 * p.pinion_speed_rpm / 60.0);
}

fn replace(key: &str, value: &str) -> String {
    SEED.lines()
        .map(|l| {
            if l.trim_start().starts_with(&format!("{key} "))
                || l.trim_start().starts_with(&format!("{key}="))
            {
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn remove(key: &str) -> String {
    SEED.lines()
        .filter(|l| !l.trim_start().starts_with(&format!("{key} ")))
        .collect::<Vec<_>>()
        .join("\n")
}

fn err(text: &str) -> String {
    sections(text).expect_err("expected an error").to_string()
}

#[test]
fn every_bad_key_names_file_key_and_range() {
    for key in [
        "pinion_mass_kg",
        "gear_mass_kg",
        "pinion_inertia_kg_m2",
        "gear_inertia_kg_m2",
        "gear_mean_contact_radius_m",
        "pinion_support_stiffness_y_n_per_m",
        "pinion_support_stiffness_z_n_per_m",
        "gear_support_stiffness_y_n_per_m",
        "gear_support_stiffness_z_n_per_m",
        "pinion_speed_rpm",
        "pinion_torque_n_m",
    ] {
        for bad in ["0.0", "-1.0", "nan", "inf"] {
            let e = err(&replace(key, bad));
            assert!(
                e.contains("cfg.toml") && e.contains(key) && e.contains("> 0"),
                "{e}"
            );
        }
        let e = err(&replace(key, "\"fast\""));
        assert!(e.contains("cfg.toml") && e.contains("invalid type"), "{e}");
    }
    for key in ["pinion_mass_kg", "half_backlash_m", "pinion_torque_n_m"] {
        let e = err(&remove(key));
        assert!(e.contains("cfg.toml") && e.contains(key), "{e}");
    }
    for key in [
        "half_backlash_m",
        "support_damping_ratio",
        "mesh_damping_ratio",
    ] {
        let e = err(&replace(key, "-1e-6"));
        assert!(
            e.contains("cfg.toml") && e.contains(key) && e.contains("≥ 0"),
            "{e}"
        );
        // Zero is allowed for these.
        sections(&replace(key, "0.0")).expect("zero is valid");
    }
    let e = err("this is = = not toml");
    assert!(e.contains("cfg.toml") && e.contains("TOML"), "{e}");
    // An unknown key is refused, not ignored.
    let e = err(&SEED.replace("[dynamics]\n", "[dynamics]\ngear_mas_kg = 9.0\n"));
    assert!(e.contains("gear_mas_kg"), "{e}");
    let p = dynamics::samples::seed_params().expect("valid");
    let e = p
        .with_speed_rpm(-5.0, "command line")
        .expect_err("negative speed")
        .to_string();
    assert!(
        e.contains("command line") && e.contains("pinion_speed_rpm"),
        "{e}"
    );
    // The optional keys default to zero and to "from the table".
    let q = sections(&remove("static_te_amplitude_m")).expect("valid");
    assert_eq!(q.dynamics.static_te_amplitude_m, 0.0);
    let q = sections(&remove("gear_mean_contact_radius_m")).expect("valid");
    assert_eq!(q.dynamics.gear_mean_contact_radius_m, None);
}

#[test]
fn the_speed_is_required_by_the_model_and_the_design_values_are_checked() {
    let s = sections(SEED).expect("valid");
    let mesh = dynamics::samples::seed_mesh_geometry();
    let no_speed = OperatingSection {
        pinion_speed_rpm: None,
        ..s.operating
    };
    let e = DynamicsParams::new(&mesh, &no_speed, &s.dynamics, 0.2, "cfg.toml")
        .expect_err("no speed")
        .to_string();
    assert!(
        e.contains("cfg.toml") && e.contains("operating.pinion_speed_rpm"),
        "{e}"
    );
    let flat = MeshGeometry {
        mesh_angle_rad: std::f64::consts::FRAC_PI_2,
        ..mesh
    };
    assert!(DynamicsParams::new(&flat, &s.operating, &s.dynamics, 0.2, "c").is_err());
    assert!(DynamicsParams::new(&mesh, &s.operating, &s.dynamics, -0.2, "c").is_err());
}
