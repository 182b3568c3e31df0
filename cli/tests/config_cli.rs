//! Issue 10, item 2 through the binary: the config is read once and strictly. Each of the
//! issue's silently-accepted inputs is refused with exit code 1 and a message naming the file,
//! the section, the key and the nearest valid name, before any work and before any file is
//! written; `facegear config --defaults` prints a config that itself reads.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn facegear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

fn seed_text() -> String {
    std::fs::read_to_string(root().join("examples/seed-helicopter.toml")).expect("seed")
}

/// `facegear ARGS` must fail with exit code 1 and no panic; returns stderr.
fn refused(args: &[&str]) -> String {
    let o = facegear(args);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "facegear {args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// Writes `text` as `name` in `dir`.
fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write config");
    p
}

fn nothing_written(out: &Path) {
    let left: Vec<_> = std::fs::read_dir(out)
        .map(|r| r.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "a refused run wrote {left:?}");
}

#[test]
fn the_issues_silent_inputs_are_refused_by_every_command_that_reads_them() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let seed = seed_text();
    let out = tmp.path().join("out");
    let cases = [
        (
            "position.toml",
            seed.replace("positions = 32", "position = 8"),
            "unknown key `position` in [fem]; did you mean `positions`?",
        ),
        (
            "face_width_element.toml",
            seed.replace("positions = 32", "positions = 32\nface_width_element = 3"),
            "unknown key `face_width_element` in [fem]; did you mean `face_width_elements`?",
        ),
        (
            "misalignement.toml",
            seed.replace("[misalignment]", "[misalignement]"),
            "unknown section [misalignement]; did you mean [misalignment]?",
        ),
        (
            "max_float.toml",
            seed.replace("max_float_m = 1.5e-4", "max_float = 1e-4"),
            "unknown key `max_float` in [torque_split]; did you mean `max_float_m`?",
        ),
    ];
    let table = root().join("examples/seed-helicopter-stiffness-synthetic.csv");
    for (name, text, message) in cases {
        let cfg = write(tmp.path(), name, &text);
        let commands: Vec<Vec<&str>> = vec![
            vec!["config", "--check", s(&cfg)],
            vec!["geometry", "--config", s(&cfg), "--out", s(&out)],
            vec!["stiffness", "--config", s(&cfg), "--out", s(&out)],
            vec!["float-equilibrium", "--config", s(&cfg), "--out", s(&out)],
            vec![
                "dynamics",
                "--config",
                s(&cfg),
                "--table",
                s(&table),
                "--out",
                s(&out),
            ],
            vec!["run", "--config", s(&cfg), "--out", s(&out)],
        ];
        for args in commands {
            let e = refused(&args);
            assert!(e.contains(name) && e.contains(message), "{args:?}: {e}");
            nothing_written(&out);
        }
    }
}

#[test]
fn run_fails_on_a_missing_dynamics_key_before_writing_anything() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let cfg = write(
        tmp.path(),
        "no-backlash.toml",
        &seed_text().replace("half_backlash_m = 5.0e-5\n", ""),
    );
    let out = tmp.path().join("out");
    let t0 = std::time::Instant::now();
    let e = refused(&["run", "--config", s(&cfg), "--out", s(&out)]);
    assert!(
        e.contains("no-backlash.toml") && e.contains("[dynamics] half_backlash_m is missing"),
        "{e}"
    );
    nothing_written(&out);
    // Refused on reading, not after the FE stage (which takes about a minute).
    assert!(t0.elapsed().as_secs_f64() < 10.0, "{:?}", t0.elapsed());
    // The same with --pinion-torque-n-m, which writes a copy of the config: not even that.
    let e = refused(&[
        "run",
        "--config",
        s(&cfg),
        "--pinion-torque-n-m",
        "200",
        "--out",
        s(&out),
    ]);
    assert!(e.contains("half_backlash_m"), "{e}");
    nothing_written(&out);
}

#[test]
fn the_keys_the_design_fixes_are_refused_with_where_they_come_from_now() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let cfg = write(
        tmp.path(),
        "old.toml",
        &seed_text().replace(
            "[dynamics]\n",
            "[dynamics]\npinion_pitch_radius_m = 0.03125\n",
        ),
    );
    let e = refused(&["config", "--check", s(&cfg)]);
    assert!(
        e.contains("old.toml")
            && e.contains("[dynamics] pinion_pitch_radius_m is no longer read")
            && e.contains("from the design"),
        "{e}"
    );
}

#[test]
fn the_defaults_print_as_a_config_that_reads() {
    let o = facegear(&["config", "--defaults"]);
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8(o.stdout).expect("utf-8");
    for line in [
        "positions = 20  # default",
        "max_float_m = 0.0003  # default",
        "sweep_steps = 300  # default",
        "pinion_mass_kg = 1.6  # required",
    ] {
        assert!(text.contains(line), "`{line}` not in:\n{text}");
    }
    let tmp = tempfile::tempdir().expect("temp dir");
    let cfg = write(tmp.path(), "defaults.toml", &text);
    let o = facegear(&["config", "--check", s(&cfg)]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("valid face-gear drive"));
}

#[test]
fn every_bundled_config_checks() {
    for name in [
        "seed-helicopter.toml",
        "seed-helicopter-relieved.toml",
        "spur-validation.toml",
    ] {
        let path = root().join("examples").join(name);
        let o = facegear(&["config", "--check", s(&path)]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
