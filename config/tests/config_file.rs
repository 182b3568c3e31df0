//! The config reader's tests, driven from the schema: every section, whatever it is, refuses a
//! misspelled key with the real one suggested.

use config::schema::sections;
use config::{ConfigFile, Result};
use std::path::Path;

const SEED: &str = include_str!("../../examples/seed-helicopter.toml");

fn read(text: &str) -> Result<ConfigFile> {
    ConfigFile::from_text(text, Path::new("c.toml"))
}

fn err(text: &str) -> String {
    format!("{:#}", read(text).expect_err("refused"))
}

/// `text` with `line` added at the top of `[header]` (the header added at the end when absent).
fn with_line(text: &str, header: &str, line: &str) -> String {
    let h = format!("[{header}]\n");
    if text.contains(&h) {
        text.replacen(&h, &format!("{h}{line}\n"), 1)
    } else {
        format!("{text}\n{h}{line}\n")
    }
}

/// A misspelling of `key`: its last letter doubled (`positions` → `positionss`).
fn misspelled(key: &str) -> String {
    let last = key.chars().last().unwrap_or('x');
    format!("{key}{last}")
}

#[test]
fn every_bundled_example_reads_and_round_trips_unchanged() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).expect("examples") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        seen += 1;
        let c = ConfigFile::read(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
        let written = c.to_table().expect("writes");
        // Every key the user wrote is kept with its value...
        let original: toml::Table = toml::from_str(c.text()).expect("toml");
        for (name, sec) in &original {
            let out = written.get(name).unwrap_or_else(|| panic!("[{name}] lost"));
            assert_subset(sec, out, name);
        }
        // ...and reading the written file back gives the same sections.
        let again = ConfigFile::from_text(&toml::to_string(&written).expect("toml"), &path)
            .expect("the written file reads");
        assert_eq!(
            again.to_table().expect("writes"),
            written,
            "{}",
            path.display()
        );
    }
    assert!(seen >= 3, "the bundled examples: {seen}");
}

fn assert_subset(a: &toml::Value, b: &toml::Value, at: &str) {
    match (a, b) {
        (toml::Value::Table(ta), toml::Value::Table(tb)) => {
            for (k, v) in ta {
                let w = tb.get(k).unwrap_or_else(|| panic!("{at}.{k} lost"));
                assert_subset(v, w, &format!("{at}.{k}"));
            }
        }
        // An integer the user wrote for a real-valued key reads as that real.
        (toml::Value::Integer(i), toml::Value::Float(f)) => assert_eq!(*i as f64, *f, "{at}"),
        _ => assert_eq!(a, b, "{at}"),
    }
}

#[test]
fn every_section_refuses_a_misspelled_key_and_suggests_the_real_one() {
    // Driven from the schema (the owners' serde structs): a section or key added to a struct is
    // covered without touching this test.
    let mut checked = 0;
    for sec in sections() {
        let subs: Vec<(String, &'static str)> = if sec.subsections.is_empty() {
            sec.keys
                .iter()
                .map(|k| (sec.name.to_string(), *k))
                .collect()
        } else {
            sec.subsections
                .iter()
                .flat_map(|s| {
                    s.keys
                        .iter()
                        .map(move |k| (format!("{}.{}", sec.name, s.name), *k))
                })
                .collect()
        };
        assert!(!subs.is_empty(), "[{}] has no keys", sec.name);
        for (path, key) in subs {
            let bad = misspelled(key);
            let e = err(&with_line(SEED, &path, &format!("{bad} = 1")));
            let want = format!("unknown key `{bad}` in [{path}]; did you mean `{key}`?");
            assert!(
                e.contains("c.toml") && e.contains(&want),
                "[{path}] {key}: {e}"
            );
            checked += 1;
        }
    }
    // 13 sections and the two [modification] subsections: 94 keys today.
    assert!(checked > 90, "{checked} keys checked");
}

#[test]
fn an_unknown_section_is_refused_with_the_nearest_name() {
    let e = err(&SEED.replace("[misalignment]", "[misalignement]"));
    assert!(
        e.contains("c.toml")
            && e.contains("unknown section [misalignement]; did you mean [misalignment]?"),
        "{e}"
    );
    let e = err(&format!("{SEED}\n[plotting]\ndpi = 300\n"));
    assert!(
        e.contains("unknown section [plotting]") && !e.contains("did you mean"),
        "{e}"
    );
    let e = err(&format!("positions = 8\n{SEED}"));
    assert!(
        e.contains("key `positions` outside every section") && e.contains("[fem] positions"),
        "{e}"
    );
    let e = err(&format!("{SEED}\n[modification.gear]\ncrowning_m = 1e-6\n"));
    assert!(e.contains("unknown key `gear` in [modification]"), "{e}");
}

#[test]
fn the_issues_cases_are_refused() {
    let relieved = include_str!("../../examples/seed-helicopter-relieved.toml");
    for text in [SEED, relieved] {
        let e = err(&text.replace("positions = 32", "position = 8"));
        assert!(
            e.contains("unknown key `position` in [fem]; did you mean `positions`?"),
            "{e}"
        );
        let e = err(&with_line(text, "fem", "face_width_element = 3"));
        assert!(
            e.contains(
                "unknown key `face_width_element` in [fem]; did you mean `face_width_elements`?"
            ),
            "{e}"
        );
        let e = err(&text.replace("max_float_m = 1.5e-4", "max_float = 1e-4"));
        assert!(
            e.contains("unknown key `max_float` in [torque_split]; did you mean `max_float_m`?"),
            "{e}"
        );
    }
}

#[test]
fn the_keys_the_design_fixes_are_refused_with_where_they_come_from() {
    let e = err(&with_line(
        SEED,
        "dynamics",
        "pinion_pitch_radius_m = 0.03125",
    ));
    assert!(
        e.contains("[dynamics] pinion_pitch_radius_m is no longer read")
            && e.contains("comes from the design"),
        "{e}"
    );
    let e = err(&with_line(SEED, "dynamics", "mesh_angle_deg = 25.0"));
    assert!(
        e.contains("mesh_angle_deg") && e.contains("pressure angle"),
        "{e}"
    );
}

#[test]
fn missing_keys_wrong_types_and_ranges_name_the_section_and_key() {
    let e = err(&SEED.replace("half_backlash_m = 5.0e-5\n", ""));
    assert!(
        e.contains("c.toml") && e.contains("[dynamics] half_backlash_m is missing"),
        "{e}"
    );
    let e = err(&SEED.replace("gear_mass_kg = 9.0", "gear_mass_kg = \"heavy\""));
    // A wrong type is located in the user's text: the line and the key as written.
    assert!(
        e.contains("[dynamics]")
            && e.contains("invalid type")
            && e.contains("gear_mass_kg = \"heavy\"")
            && e.contains("line "),
        "{e}"
    );
    let e = err(&SEED.replace("teeth = 160", "teeth = 160.5"));
    assert!(
        e.contains("[face_gear]") && e.contains("teeth = 160.5"),
        "{e}"
    );
    let e = err(&SEED.replace("gear_mass_kg = 9.0", "gear_mass_kg = -9.0"));
    assert!(
        e.contains("dynamics.gear_mass_kg") && e.contains("> 0"),
        "{e}"
    );
    let e = err(&SEED.replace("positions = 32", "positions = 1"));
    assert!(e.contains("fem.positions"), "{e}");
    let e = err(&SEED.replace("module_m = 0.0025\n", ""));
    assert!(e.contains("[tooth] module_m is missing"), "{e}");
    let e = err(&SEED.replace("pinion_torque_n_m = 400.0", "pinion_torque_n_m = 0.0"));
    assert!(e.contains("operating.pinion_torque_n_m"), "{e}");
    let e = err(&format!(
        "{SEED}\n[run]\nspeed_from_rpm = 5000.0\nspeed_to_rpm = 4000.0\n"
    ));
    assert!(e.contains("[run] speed_from_rpm"), "{e}");
    let e = err(&format!("run = 3\n{SEED}"));
    assert!(e.contains("[run] must be a table"), "{e}");
}

#[test]
fn the_dynamics_takes_the_design_quantities() {
    let c = read(SEED).expect("valid");
    let m = c.mesh_geometry();
    // The dynamics crate's own tests use samples::seed_mesh_geometry: the same numbers as the
    // geometry derives from the file (R_p = m·N/2 = 31.25 mm, γ = 25°).
    let s = dynamics::samples::seed_mesh_geometry();
    assert_eq!(m.pinion_teeth, s.pinion_teeth);
    // Rounding: m·N/2 and the degree conversion in either order, a few ulps.
    assert!((m.pinion_pitch_radius_m / s.pinion_pitch_radius_m - 1.0).abs() < 1e-14);
    assert!((m.mesh_angle_rad / s.mesh_angle_rad - 1.0).abs() < 1e-14);
    assert!(c.require_dynamics().is_ok());
    let no_speed = read(&SEED.replace("pinion_speed_rpm = 6000.0\n", "")).expect("valid");
    let e = format!("{:#}", no_speed.require_dynamics().expect_err("no speed"));
    assert!(e.contains("pinion_speed_rpm"), "{e}");
}

#[test]
fn the_face_gear_blank_refuses_an_unknown_key_and_a_hub_outside_the_ring() {
    let e = err(&SEED.replace("web_hub_radius_m = 0.170", "web_hub_radius = 0.170"));
    assert!(
        e.contains(
            "unknown key `web_hub_radius` in [face_gear_blank]; did you mean `web_hub_radius_m`?"
        ),
        "{e}"
    );
    // The hub must lie inside the annulus' inner radius (0.190 m): the typed error names the
    // key, the value and the range.
    let e = err(&SEED.replace("web_hub_radius_m = 0.170", "web_hub_radius_m = 0.200"));
    assert!(
        e.contains("[face_gear_blank]")
            && e.contains("face_gear_blank.web_hub_radius_m = 0.2")
            && e.contains("face_gear.inner_radius_m"),
        "{e}"
    );
    // The seed's blank reaches the face gear's FE body with the mesh settings.
    let cfg = read(SEED).expect("seed");
    assert_eq!(cfg.fem.mesh.face_gear_blank.web_hub_radius_m, 0.170);
    assert_eq!(cfg.fem.mesh.face_gear_blank.held_radius_m, 0.160);
}

#[test]
fn the_error_names_the_key_it_is_about() {
    let key = |t: &str| read(t).expect_err("refused").key();
    assert_eq!(
        key(&with_line(SEED, "fem", "position = 8")).as_deref(),
        Some("fem.position")
    );
    assert_eq!(
        key(&format!("{SEED}\n[misalignement]\nfloat_offset_m = 1e-4\n")).as_deref(),
        Some("misalignement")
    );
    assert_eq!(
        key(&SEED.replacen("teeth = 25", "teeth = 0", 1)).as_deref(),
        Some("pinion.teeth")
    );
    let no_mass: String = SEED
        .lines()
        .filter(|l| !l.starts_with("pinion_mass_kg"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(key(&no_mass).as_deref(), Some("dynamics.pinion_mass_kg"));
    // The message is the chain the CLI prints, naming the file.
    let e = read(&with_line(SEED, "fem", "position = 8")).expect_err("refused");
    let line = config::error::chain_message(&e);
    assert!(
        line.starts_with("c.toml: unknown key `position` in [fem]; did you mean `positions`?"),
        "{line}"
    );
}
