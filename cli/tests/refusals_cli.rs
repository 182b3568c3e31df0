//! Issue 13, cases 4, 5, 7, 8 and 9 through the binary: each bad input is refused with exit
//! code 1 (never a panic or an abort), before any work and before any file is written, with a
//! message that names the flag or key, the value and what would be valid.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

fn seed() -> String {
    s(&root().join("examples/seed-helicopter.toml"))
}

fn spur() -> String {
    s(&root().join("examples/spur-validation.toml"))
}

fn table() -> String {
    s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv"))
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

/// Runs a command that must be refused: exit code 1, no panic; returns stderr and the seconds
/// it took.
fn refused(args: &[&str]) -> (String, f64) {
    let t0 = Instant::now();
    let o = run(args);
    let secs = t0.elapsed().as_secs_f64();
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "facegear {args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    (e, secs)
}

fn has_all(e: &str, parts: &[&str]) {
    for p in parts {
        assert!(e.contains(p), "missing `{p}` in: {e}");
    }
}

/// The files a refused run left in `dir` (none expected; the folder need not exist).
fn files_in(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

/// A copy of the seed config with `key = …` in `[section]` set to `value` (the key replaced
/// where the seed has it, else added under the section's header).
fn seed_with(dir: &Path, section: &str, key: &str, value: &str) -> String {
    let text = std::fs::read_to_string(seed()).expect("seed");
    let header = format!("[{section}]");
    let mut out = String::new();
    let mut current = String::new();
    let mut replaced = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            current = t.to_string();
        }
        if current == header && t.split('=').next().map(str::trim) == Some(key) {
            out.push_str(&format!("{key} = {value}\n"));
            replaced = true;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    if !replaced {
        assert!(out.contains(&header), "{header} not in the seed");
        out = out.replacen(&header, &format!("{header}\n{key} = {value}"), 1);
    }
    let path = dir.join(format!("{section}-{key}.toml"));
    std::fs::write(&path, out).expect("write config");
    s(&path)
}

#[test]
fn case4_a_run_that_would_not_fit_in_memory_is_refused_with_the_figure() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("o");
    let (e, _) = refused(&[
        "dynamics",
        "--config",
        &seed(),
        "--table",
        &table(),
        "--steps-per-period",
        "1000000000",
        "--transient-periods",
        "1",
        "--record-periods",
        "1",
        "--out",
        &s(&out),
    ]);
    has_all(
        &e,
        &[
            "--steps-per-period 1000000000",
            "600.0 GB",
            "--record-periods",
        ],
    );
    assert!(files_in(&out).is_empty(), "{:?}", files_in(&out));
}

#[test]
fn case9_negative_numbers_are_values_and_the_flag_is_named() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = s(&tmp.path().join("o"));
    let (e, _) = refused(&[
        "dynamics",
        "--config",
        &seed(),
        "--table",
        &table(),
        "--speed-rpm",
        "-100",
        "--out",
        &out,
    ]);
    assert!(!e.contains("unexpected argument"), "{e}");
    has_all(&e, &["--speed-rpm", "-100"]);
    let (e, _) = refused(&[
        "bifurcation",
        "--config",
        &seed(),
        "--table",
        &table(),
        "--param",
        "speed-rpm",
        "--from",
        "-5",
        "--to",
        "100",
        "--steps",
        "3",
        "--out",
        &out,
    ]);
    assert!(!e.contains("unexpected argument"), "{e}");
    has_all(&e, &["from", "-5"]);
    // A negative exponent: clap's own test for a negative number took `-1e-9` for the short
    // flags `-1`, `-e`, `-9` ("unexpected argument '-1'") before the flags took hyphen values.
    let (e, _) = refused(&[
        "dynamics",
        "--config",
        &seed(),
        "--table",
        &table(),
        "--rtol",
        "-1e-9",
        "--out",
        &out,
    ]);
    assert!(!e.contains("unexpected argument"), "{e}");
    has_all(&e, &["rtol", "-1e-9"]);
    // A count: clap's own usage error (exit code 2), naming the flag and the value.
    let o = run(&[
        "dynamics",
        "--config",
        &seed(),
        "--table",
        &table(),
        "--record-periods",
        "-3",
        "--out",
        &out,
    ]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    has_all(&e, &["invalid value '-3' for '--record-periods"]);
}

#[test]
fn case9_stiffness_positions_zero_names_the_flag_before_the_compliance() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("k");
    let (e, secs) = refused(&[
        "stiffness",
        "--config",
        &spur(),
        "--positions",
        "0",
        "--out",
        &s(&out),
    ]);
    has_all(&e, &["--positions 0", "at least 2"]);
    assert!(!e.contains("FE compliance"), "{e}");
    // The spur compliance takes 6–10 s; the refusal comes at once (generous for a loaded CI).
    assert!(secs < 5.0, "refused after {secs:.1} s");
    assert!(!out.exists());
}

#[test]
fn stiffness_peak_to_peak_refinement_settings_are_checked_before_the_compliance() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("k");
    for (flag, value, valid) in [
        ("--pp-tolerance-m", "-1e-9", "finite and > 0"),
        ("--pp-max-levels", "17", "0 to 16"),
    ] {
        let (e, secs) = refused(&[
            "stiffness",
            "--config",
            &spur(),
            "--torque-n-m",
            "50,100",
            flag,
            value,
            "--out",
            &s(&out),
        ]);
        has_all(&e, &["--pp-tolerance-m / --pp-max-levels", valid]);
        assert!(!e.contains("FE compliance"), "{e}");
        assert!(secs < 5.0, "refused after {secs:.1} s");
        assert!(!out.exists());
    }
}

#[test]
fn case5_floats_off_the_face_are_refused_up_front_in_design_terms() {
    let tmp = tempfile::tempdir().expect("temp dir");
    // The float study that used to fail after 15 s of FE with partial tables.
    let out = tmp.path().join("study");
    let (e, secs) = refused(&[
        "stiffness",
        "--config",
        &seed(),
        "--float-mm",
        "0,0.1,-0.3",
        "--out",
        &s(&out),
    ]);
    has_all(
        &e,
        &[
            "--float-mm -0.3 moves the contact off the face",
            "R = 0.1840 m, below inner_radius_m = 0.19 m",
            "no tooth pair is in contact",
            "valid floats for this design are -0.1875 to 0.4102 mm",
        ],
    );
    assert!(secs < 10.0, "refused after {secs:.1} s");
    assert!(files_in(&tmp.path().join("study")).is_empty());
    // The config's own float: `geometry` refuses before writing its six surface files.
    let cfg = seed_with(tmp.path(), "misalignment", "float_offset_m", "-1.9e-4");
    let geo = tmp.path().join("geo");
    let (e, _) = refused(&["geometry", "--config", &cfg, "--out", &s(&geo)]);
    has_all(
        &e,
        &[
            "[misalignment] float_offset_m = -1.9e-4 m moves the contact off the face",
            "R = 0.1899 m, below inner_radius_m = 0.19 m",
            "contact ratio of 0.29 < 1",
            "valid floats for this design are -0.1875 to 0.4102 mm",
        ],
    );
    assert!(files_in(&geo).is_empty(), "{:?}", files_in(&geo));
    // Ns = N1 (inside the accepted range N1..=N1 + 10) with the seed's float.
    let cfg = seed_with(tmp.path(), "shaper", "teeth", "25");
    let (e, _) = refused(&["geometry", "--config", &cfg, "--out", &s(&geo)]);
    has_all(
        &e,
        &["[shaper] teeth = 25 = [pinion] teeth", "from 26 to 35"],
    );
    // The float-equilibrium search range.
    let cfg = seed_with(tmp.path(), "torque_split", "max_float_m", "0.01");
    let (e, _) = refused(&[
        "float-equilibrium",
        "--config",
        &cfg,
        "--out",
        &s(&tmp.path().join("feq")),
    ]);
    has_all(
        &e,
        &[
            "[torque_split] max_float_m = 0.01 m: the float search reaches -10.0000 mm",
            "valid floats for this design are -0.1874 to 0.4102 mm",
            "max_float_m ≤ 1.87",
        ],
    );
}

#[test]
fn case8_options_that_would_be_ignored_are_refused() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let k = s(&tmp.path().join("k"));
    for method in ["fe", "analytic"] {
        let (e, _) = refused(&[
            "stiffness",
            "--config",
            &spur(),
            "--method",
            method,
            "--float-mm",
            "0.1",
            "--out",
            &k,
        ]);
        has_all(&e, &["--float-mm", "spur pair"]);
    }
    let v = tmp.path().join("v");
    let (e, _) = refused(&[
        "validate",
        "--config",
        &spur(),
        "--float-mm",
        "0.1",
        "--out",
        &s(&v),
    ]);
    has_all(&e, &["--float-mm 0.1", "spur pair"]);
    assert!(files_in(&v).is_empty());
    // --no-iso leaves out the only comparison a spur pair has without a reference curve.
    let (e, secs) = refused(&["validate", "--config", &spur(), "--no-iso", "--out", &s(&v)]);
    has_all(
        &e,
        &["--no-iso without --reference", "nothing would be compared"],
    );
    assert!(secs < 5.0, "refused after {secs:.1} s (before the FE)");
    assert!(files_in(&v).is_empty());
    let (e, _) = refused(&[
        "mesh",
        "--config",
        &spur(),
        "--solve",
        "--format",
        "inp",
        "--out",
        &s(&tmp.path().join("m")),
    ]);
    has_all(&e, &["--solve", "--format inp", "ignored"]);
}

/// A reference curve file: `# source:` and `mesh_phase,k_mesh_n_per_m` rows.
fn reference(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write reference");
    s(&p)
}

fn curve_rows(n: usize, last_phase_one: Option<f64>) -> String {
    let mut t = String::from("# source: a test curve\nmesh_phase,k_mesh_n_per_m\n");
    for i in 0..n {
        let p = i as f64 / n as f64;
        t.push_str(&format!(
            "{p},{}\n",
            4e8 + 1e8 * (std::f64::consts::TAU * p).cos()
        ));
    }
    if let Some(k) = last_phase_one {
        t.push_str(&format!("1.0,{k}\n"));
    }
    t
}

#[test]
fn case7_validate_checks_its_inputs_before_it_writes() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let v = tmp.path().join("v");
    // A bad tolerance and a bad reference: refused with nothing written.
    let good = reference(tmp.path(), "good.csv", &curve_rows(40, None));
    let (e, _) = refused(&[
        "validate",
        "--config",
        &spur(),
        "--method",
        "analytic",
        "--reference",
        &good,
        "--tolerance-pct",
        "-5",
        "--out",
        &s(&v),
    ]);
    has_all(&e, &["--tolerance-pct -5"]);
    let bad = reference(
        tmp.path(),
        "bad.csv",
        "# source: x\nmesh_phase,k_mesh_n_per_m\n0,4e8\n0.5,zz\n",
    );
    let (e, _) = refused(&[
        "validate",
        "--config",
        &spur(),
        "--method",
        "analytic",
        "--reference",
        &bad,
        "--out",
        &s(&v),
    ]);
    has_all(&e, &["bad.csv", "zz"]);
    assert!(files_in(&v).is_empty(), "{:?}", files_in(&v));
    // A row at phase 1.0 that does not repeat phase 0.
    let rep = reference(tmp.path(), "rep.csv", &curve_rows(40, Some(9e8)));
    let (e, _) = refused(&[
        "validate",
        "--config",
        &spur(),
        "--method",
        "analytic",
        "--reference",
        &rep,
        "--out",
        &s(&v),
    ]);
    has_all(&e, &["rep.csv: line 43", "one mesh cycle after the first"]);
    // A face-gear design with nothing to compare with.
    let (e, _) = refused(&[
        "validate",
        "--config",
        &seed(),
        "--computed",
        &table(),
        "--out",
        &s(&v),
    ]);
    has_all(&e, &["face-gear design", "--reference"]);
    assert!(files_in(&v).is_empty(), "{:?}", files_in(&v));
    // A reference with a UTF-8 BOM and CRLF line ends reads as the plain file: both runs write
    // the same comparison.
    let plain = curve_rows(40, Some(5e8));
    let bom = reference(
        tmp.path(),
        "bom.csv",
        &format!("\u{feff}{}", plain.replace('\n', "\r\n")),
    );
    let plain = reference(tmp.path(), "plain.csv", &plain);
    let mut aligned = Vec::new();
    for (name, r) in [("a", &plain), ("b", &bom)] {
        let out = tmp.path().join(name);
        let o = run(&[
            "validate",
            "--config",
            &spur(),
            "--method",
            "analytic",
            "--positions",
            "40",
            "--reference",
            r,
            "--tolerance-pct",
            "1000",
            "--out",
            &s(&out),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(out.join("comparison.csv")).expect("comparison");
        aligned.push(text.lines().skip(1).collect::<Vec<_>>().join("\n"));
    }
    assert_eq!(aligned[0], aligned[1], "BOM + CRLF changed the comparison");
}
