//! `facegear dynamics`, `bifurcation` and `merge` through the binary: the files they write,
//! shards merged = the unsharded sweep, killed-and-resumed = uninterrupted, errors that name
//! the file and key or row without a panic.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// The `facegear` binary Cargo built for these tests (integration tests of the package that owns
/// the binary get it built first, in the same profile).
fn facegear_bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_facegear"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn config() -> PathBuf {
    root().join("examples/seed-helicopter.toml")
}

fn table() -> PathBuf {
    root().join("examples/seed-helicopter-stiffness-synthetic.csv")
}

fn facegear(args: &[&str]) -> Output {
    Command::new(facegear_bin())
        .args(args)
        .output()
        .expect("the facegear binary runs (build it with cargo build -p facegear-cli)")
}

fn ok(args: &[&str]) -> String {
    let out = facegear(args);
    assert!(
        out.status.success(),
        "facegear {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn p(path: &Path) -> &str {
    path.to_str().expect("utf-8 temp path")
}

fn sweep_args<'a>(out: &'a str, extra: &[&'a str], cfg: &'a str, tab: &'a str) -> Vec<&'a str> {
    sweep_args_n(out, "25", "150", extra, cfg, tab)
}

fn sweep_args_n<'a>(
    out: &'a str,
    steps: &'a str,
    transient: &'a str,
    extra: &[&'a str],
    cfg: &'a str,
    tab: &'a str,
) -> Vec<&'a str> {
    let mut a = vec![
        "bifurcation",
        "--config",
        cfg,
        "--table",
        tab,
        "--param",
        "speed-rpm",
        "--from",
        "5000",
        "--to",
        "11000",
        "--steps",
        steps,
        "--transient-periods",
        transient,
        "--record-periods",
        "50",
        "--out",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

#[test]
fn dynamics_writes_its_files_and_summary() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("run");
    let (cfg, tab) = (config(), table());
    ok(&[
        "dynamics",
        "--config",
        p(&cfg),
        "--table",
        p(&tab),
        "--speed-rpm",
        "6000",
        "--out",
        p(&out),
    ]);
    for f in [
        "timeseries.csv",
        "poincare.csv",
        "spectrum.csv",
        "summary.json",
        "time_history.png",
        "time_history.svg",
        "phase_plane.png",
        "phase_plane.svg",
        "poincare.png",
        "poincare.svg",
        "spectrum.png",
        "spectrum.svg",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let s: serde_json::Value = serde_json::from_str(&read(&out, "summary.json")).expect("json");
    assert_eq!(s["motion"], "P1");
    // f_m = 25 teeth · 6000 rpm / 60 = 2500 Hz; the override of the config's speed took effect.
    assert_eq!(s["mesh_frequency_hz"].as_f64(), Some(2500.0));
    for key in [
        "lyapunov_per_s",
        "lambda_mean_m",
        "lambda_rms_m",
        "contact_loss_fraction",
        "back_contact_fraction",
        "max_mesh_force_n",
        "dynamic_factor",
    ] {
        assert!(
            s[key].as_f64().is_some_and(f64::is_finite),
            "{key}: {}",
            s[key]
        );
    }
    // One row per recorded period, one per step of them (+ headers).
    assert_eq!(read(&out, "poincare.csv").lines().count(), 1 + 100);
    assert_eq!(read(&out, "timeseries.csv").lines().count(), 1 + 100 * 128);
    let header = read(&out, "timeseries.csv")
        .lines()
        .next()
        .expect("header")
        .to_string();
    assert_eq!(header.split(',').count(), 1 + 12 + 2);
}

#[test]
fn shards_merged_equal_the_unsharded_sweep() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (cfg, tab) = (config(), table());
    let whole = tmp.path().join("whole");
    ok(&sweep_args(p(&whole), &[], p(&cfg), p(&tab)));
    let mut dirs = Vec::new();
    for i in 0..3 {
        let d = tmp.path().join(format!("shard{i}"));
        let shard = format!("{i}/3");
        ok(&sweep_args(p(&d), &["--shard", &shard], p(&cfg), p(&tab)));
        dirs.push(d);
    }
    let merged = tmp.path().join("merged");
    let mut args = vec!["merge"];
    args.extend(dirs.iter().map(|d| p(d)));
    args.extend(["--out", p(&merged)]);
    ok(&args);
    for f in [
        "bifurcation.csv",
        "regimes.csv",
        "final_states.csv",
        "regime_intervals.csv",
    ] {
        let (a, b) = (read(&whole, f), read(&merged, f));
        assert_eq!(a.lines().count(), b.lines().count(), "{f}");
        assert_eq!(a, b, "{f}: merged shards differ from the unsharded sweep");
    }
    assert_eq!(read(&whole, "regimes.csv").lines().count(), 1 + 25);
    assert_eq!(read(&whole, "bifurcation.csv").lines().count(), 1 + 25 * 50);
    assert!(merged.join("bifurcation.png").exists() && merged.join("bifurcation.svg").exists());
    // The intervals cover the 25 values; a shard, whose values interleave with the others',
    // writes none.
    let covered: usize = read(&whole, "regime_intervals.csv")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("speed_rpm_from"))
        .map(|l| {
            l.rsplit(',')
                .next()
                .and_then(|v| v.parse::<usize>().ok())
                .expect("values")
        })
        .sum();
    assert_eq!(covered, 25);
    assert!(dirs
        .iter()
        .all(|d| !d.join("regime_intervals.csv").exists()));
}

fn rows(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("regimes.csv"))
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

fn killed_and_resumed(continuation: bool) {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (cfg, tab) = (config(), table());
    // Long transients so that each value takes a visible time (≈ 0.3 s) and the kill lands
    // mid-sweep.
    let extra: Vec<&str> = if continuation {
        vec!["--continuation"]
    } else {
        vec![]
    };
    let mk = |out: &str| -> Vec<String> {
        sweep_args_n(out, "12", "40000", &extra, p(&cfg), p(&tab))
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    let whole = tmp.path().join("whole");
    let a = mk(p(&whole));
    ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let cut = tmp.path().join("cut");
    let a = mk(p(&cut));
    let mut child = Command::new(facegear_bin())
        .args(&a)
        .spawn()
        .expect("spawn facegear");
    let start = Instant::now();
    while rows(&cut) < 3 && start.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("kill the sweep");
    let _ = child.wait();
    let at_kill = rows(&cut);
    assert!(
        (3..12).contains(&at_kill),
        "killed after {at_kill} of 12 values: not mid-sweep"
    );
    // A kill in the middle of a write leaves a partial line: simulate the worst case.
    for f in ["bifurcation.csv", "regimes.csv", "final_states.csv"] {
        let path = cut.join(f);
        let mut t = std::fs::read_to_string(&path).expect("file");
        t.push_str("7250.0,0.0000");
        std::fs::write(&path, t).expect("write");
    }
    let mut a = mk(p(&cut));
    a.push("--resume".into());
    let stdout = ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(stdout.contains("12 values"), "{stdout}");
    for f in ["bifurcation.csv", "regimes.csv", "final_states.csv"] {
        assert_eq!(
            read(&whole, f),
            read(&cut, f),
            "{f}: resumed ≠ uninterrupted"
        );
    }
}

#[test]
fn killed_and_resumed_sweep_equals_the_uninterrupted_one() {
    killed_and_resumed(false);
}

#[test]
fn killed_and_resumed_continuation_equals_the_uninterrupted_one() {
    killed_and_resumed(true);
}

fn err(args: &[&str]) -> String {
    let out = facegear(args);
    assert!(!out.status.success(), "facegear {args:?} should fail");
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!e.contains("panicked"), "panic: {e}");
    e
}

#[test]
fn bad_inputs_name_the_file_and_key_or_row() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(config()).expect("config");
    let bad_cfg = tmp.path().join("bad.toml");
    std::fs::write(
        &bad_cfg,
        text.replace("gear_mass_kg = 9.0", "gear_mass_kg = -9.0"),
    )
    .expect("write");
    let out = tmp.path().join("o");
    let (cfg, tab) = (config(), table());
    let e = err(&[
        "dynamics",
        "--config",
        p(&bad_cfg),
        "--table",
        p(&tab),
        "--out",
        p(&out),
    ]);
    assert!(
        e.contains("bad.toml") && e.contains("dynamics.gear_mass_kg") && e.contains("> 0"),
        "{e}"
    );
    std::fs::write(&bad_cfg, text.replace("half_backlash_m = 5.0e-5\n", "")).expect("write");
    let e = err(&[
        "dynamics",
        "--config",
        p(&bad_cfg),
        "--table",
        p(&tab),
        "--out",
        p(&out),
    ]);
    assert!(
        e.contains("bad.toml") && e.contains("[dynamics] half_backlash_m is missing"),
        "{e}"
    );
    let bad_tab = tmp.path().join("bad.csv");
    std::fs::write(
        &bad_tab,
        "# m\nmesh_phase,k_mesh_n_per_m\n0.0,1e8\n0.6,1e8\n0.4,1e8\n",
    )
    .expect("write");
    let e = err(&[
        "dynamics",
        "--config",
        p(&cfg),
        "--table",
        p(&bad_tab),
        "--out",
        p(&out),
    ]);
    assert!(
        e.contains("bad.csv") && e.contains("line 5 (data row 3)") && e.contains("mesh_phase"),
        "{e}"
    );
    let e = err(&[
        "dynamics",
        "--config",
        p(&cfg),
        "--table",
        p(&tab),
        "--speed-rpm=-3",
        "--out",
        p(&out),
    ]);
    assert!(
        e.contains("--speed-rpm") && e.contains("pinion_speed_rpm"),
        "{e}"
    );
    let e = err(&sweep_args(p(&out), &["--shard", "3/3"], p(&cfg), p(&tab)));
    assert!(e.contains("3/3") && e.contains("0-based"), "{e}");
}

#[test]
fn a_diverging_value_is_recorded_as_failed_and_the_sweep_goes_on() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (cfg, tab) = (config(), table());
    let out = tmp.path().join("o");
    let stdout = ok(&[
        "bifurcation",
        "--config",
        p(&cfg),
        "--table",
        p(&tab),
        "--param",
        "speed-rpm",
        "--from",
        "2000",
        "--to",
        "60000",
        "--steps",
        "3",
        "--steps-per-period",
        "8",
        "--transient-periods",
        "50",
        "--record-periods",
        "20",
        "--out",
        p(&out),
    ]);
    assert!(stdout.contains("1 failed"), "{stdout}");
    let reg = read(&out, "regimes.csv");
    let failed = reg
        .lines()
        .find(|l| l.starts_with("2000"))
        .expect("row of 2000 rpm");
    assert!(
        failed.contains("failed") && failed.contains("speed-rpm = 2000"),
        "{failed}"
    );
    assert!(
        reg.lines()
            .any(|l| l.starts_with("60000") && !l.contains("failed")),
        "{reg}"
    );
}

#[test]
fn a_support_sweep_at_speed_rpm_equals_one_on_a_config_with_that_speed() {
    // `--speed-rpm 7000` on the bundled config must run exactly the sweep of a config copy whose
    // [operating] pinion_speed_rpm is 7000: the same regimes, byte for byte. And the flag is
    // refused on a speed sweep, whose speeds come from --from/--to.
    let tmp = tempfile::tempdir().expect("temp dir");
    let (cfg, tab) = (config(), table());
    let text = std::fs::read_to_string(&cfg).expect("config");
    assert!(
        text.contains("pinion_speed_rpm = 6000.0"),
        "the bundled speed moved"
    );
    let cfg7000 = tmp.path().join("at7000.toml");
    std::fs::write(
        &cfg7000,
        text.replacen("pinion_speed_rpm = 6000.0", "pinion_speed_rpm = 7000.0", 1),
    )
    .expect("write config");
    let sweep = |config: &Path, out: &Path, extra: &[&str]| {
        let mut a = vec![
            "bifurcation",
            "--config",
            p(config),
            "--table",
            p(&tab),
            "--param",
            "pinion-support-stiffness",
            "--from",
            "5e8",
            "--to",
            "2e9",
            "--steps",
            "4",
            "--steps-per-period",
            "32",
            "--transient-periods",
            "40",
            "--record-periods",
            "16",
            "--out",
            p(out),
        ];
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let (a, b) = (tmp.path().join("flag"), tmp.path().join("copy"));
    let args_a = sweep(&cfg, &a, &["--speed-rpm", "7000"]);
    ok(&args_a.iter().map(String::as_str).collect::<Vec<_>>());
    let args_b = sweep(&cfg7000, &b, &[]);
    ok(&args_b.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(read(&a, "regimes.csv"), read(&b, "regimes.csv"));
    // At 6000 rpm (no flag) the sweep differs: the flag did something.
    let c = tmp.path().join("default");
    let args_c = sweep(&cfg, &c, &[]);
    ok(&args_c.iter().map(String::as_str).collect::<Vec<_>>());
    assert_ne!(read(&a, "regimes.csv"), read(&c, "regimes.csv"));
    let refused = tmp.path().join("refused");
    let e = err(&sweep_args(
        p(&refused),
        &["--speed-rpm", "7000"],
        p(&cfg),
        p(&tab),
    ));
    assert!(
        e.contains("--speed-rpm") && e.contains("--from/--to"),
        "{e}"
    );
}

#[test]
fn a_store_written_before_labels_were_checked_is_refused_on_resume() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (cfg, tab) = (config(), table());
    let out = tmp.path().join("old");
    let args = sweep_args_n(p(&out), "3", "40", &[], p(&cfg), p(&tab));
    ok(&args);
    // The store as an earlier facegear wrote it: sweep.json without `regime`, regimes.csv
    // with the eight columns of then.
    let path = out.join("sweep.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&read(&out, "sweep.json")).expect("sweep.json parses");
    record.as_object_mut().expect("an object").remove("regime");
    std::fs::write(&path, record.to_string()).expect("write sweep.json");
    let mut resume = args.clone();
    resume.push("--resume");
    let res = facegear(&resume);
    assert!(!res.status.success(), "an old store must not be resumed");
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(
        err.contains("sweep.json") && err.contains("before labels were checked"),
        "{err}"
    );
    // The new regimes.csv columns carry the numbers behind each label.
    let reg = read(&out, "regimes.csv");
    let header = reg.lines().next().expect("header");
    for col in [
        "transient_periods_used",
        "recurrence_distance_m",
        "tolerance_m",
        "zero_one_k",
        "refined_motion",
        "accuracy_passed",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
}
