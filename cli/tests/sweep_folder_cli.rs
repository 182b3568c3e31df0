//! Issue 13, cases 1–3 and 6 through the binary: a sweep folder belongs to one run (lock, stale
//! lock, refusal of a folder holding a sweep), `--resume` checks every kept row, `merge` refuses
//! missing values, and no temporary file is left. Each case ends by comparing the folder with an
//! uninterrupted run of the same sweep, byte for byte.
//!
//! The sweeps are small (9 values, 150 + 50 periods, well under a second) except where two runs
//! must overlap in time (9 values × 10 000 transient periods) and where a run is killed
//! mid-sweep (12 values × 40 000 transient periods, about 0.3 s per value).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_facegear"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

/// The arguments of a speed sweep of `steps` values into `out`.
fn sweep(out: &Path, steps: usize, transient: usize, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "bifurcation",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
        "--param",
        "speed-rpm",
        "--from",
        "5000",
        "--to",
        "11000",
        "--steps",
        &steps.to_string(),
        "--transient-periods",
        &transient.to_string(),
        "--record-periods",
        "50",
        "--out",
        &s(out),
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.extend(extra.iter().map(|x| x.to_string()));
    a
}

fn run(args: &[String]) -> Output {
    Command::new(bin())
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

fn ok(args: &[String]) -> Output {
    let o = run(args);
    assert!(
        o.status.success(),
        "facegear {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The stderr of a run that must fail with exit code 1 (an error, not a panic or an abort).
fn refused(args: &[String]) -> String {
    let o = run(args);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "exit code of {args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

const DATA: [&str; 4] = [
    "sweep.json",
    "bifurcation.csv",
    "regimes.csv",
    "final_states.csv",
];

/// Asserts that two sweep folders hold the same data files, byte for byte, and that `b` holds
/// no temporary or lock file.
fn same_sweep(a: &Path, b: &Path) {
    for f in DATA {
        let (x, y) = (std::fs::read(a.join(f)), std::fs::read(b.join(f)));
        assert!(
            x.as_ref().ok() == y.as_ref().ok() && x.is_ok(),
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    for e in std::fs::read_dir(b).expect("list") {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        assert!(
            !name.starts_with('.'),
            "{} holds the hidden file {name}",
            b.display()
        );
    }
}

fn replace_line(path: &Path, line_no: usize, with: &str) -> String {
    let text = std::fs::read_to_string(path).expect("read");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let old = std::mem::replace(&mut lines[line_no - 1], with.to_string());
    std::fs::write(path, lines.join("\n") + "\n").expect("write");
    old
}

#[test]
fn two_runs_into_one_folder_one_succeeds_the_other_is_refused() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (whole, shared) = (tmp.path().join("whole"), tmp.path().join("shared"));
    // 9 values × 10 000 transient periods: a few tenths of a second, far longer than the
    // milliseconds between the two starts and the lock.
    ok(&sweep(&whole, 9, 10_000, &[]));
    let spawn = || {
        Command::new(bin())
            .args(sweep(&shared, 9, 10_000, &[]))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn")
    };
    let (a, b) = (spawn(), spawn());
    let (a, b) = (
        a.wait_with_output().expect("a"),
        b.wait_with_output().expect("b"),
    );
    let codes = [a.status.code(), b.status.code()];
    assert!(
        codes.contains(&Some(0)) && codes.contains(&Some(1)),
        "exit codes {codes:?}"
    );
    let loser = if a.status.success() { &b } else { &a };
    let e = String::from_utf8_lossy(&loser.stderr);
    assert!(
        e.contains("is in use by another facegear run (pid ") && e.contains("bifurcation"),
        "{e}"
    );
    same_sweep(&whole, &shared);
}

#[test]
fn a_stale_lock_and_a_dead_writer_s_temporary_are_taken_over() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (whole, d) = (tmp.path().join("whole"), tmp.path().join("d"));
    ok(&sweep(&whole, 9, 150, &[]));
    std::fs::create_dir_all(&d).expect("mkdir");
    // A pid above the kernel's pid_max (≤ 2^22) never runs: the lock of a killed run.
    std::fs::write(
        d.join(".facegear.lock"),
        "pid 99999999\nstart 1\ncommand facegear bifurcation (killed)\n",
    )
    .expect("lock");
    std::fs::write(d.join(".bifurcation.csv.tmp-99999999.csv"), "param,lam").expect("tmp");
    let o = ok(&sweep(&d, 9, 150, &[]));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("taking over the stale lock of pid 99999999"),
        "{e}"
    );
    assert!(e.contains(".bifurcation.csv.tmp-99999999.csv"), "{e}");
    same_sweep(&whole, &d);
}

#[test]
fn a_killed_run_leaves_no_temporary_and_resumes_to_the_uninterrupted_result() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (whole, d) = (tmp.path().join("whole"), tmp.path().join("d"));
    ok(&sweep(&whole, 12, 40_000, &[]));
    let mut child = Command::new(bin())
        .args(sweep(&d, 12, 40_000, &[]))
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    let rows = |d: &Path| {
        std::fs::read_to_string(d.join("regimes.csv"))
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0)
    };
    let t0 = Instant::now();
    while rows(&d) < 3 && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("kill -9"); // SIGKILL: no destructor runs
    let _ = child.wait();
    assert!(rows(&d) < 12, "the kill came after the end");
    for e in std::fs::read_dir(&d).expect("list") {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        assert!(
            !name.contains(".tmp"),
            "the killed run left the temporary {name}"
        );
    }
    // The lock stays behind (nothing runs at a SIGKILL); the next run takes it over.
    assert!(d.join(".facegear.lock").exists());
    let e = refused(&sweep(&d, 12, 40_000, &[]));
    assert!(
        e.contains("already holds this sweep") && e.contains("--resume"),
        "{e}"
    );
    ok(&sweep(&d, 12, 40_000, &["--resume"]));
    same_sweep(&whole, &d);
}

#[test]
fn resume_re_runs_the_values_whose_rows_cannot_be_trusted_and_says_which() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let whole = tmp.path().join("whole");
    ok(&sweep(&whole, 9, 150, &[]));
    let d = tmp.path().join("d");
    std::fs::create_dir_all(&d).expect("mkdir");
    for f in DATA {
        std::fs::copy(whole.join(f), d.join(f)).expect("copy");
    }
    // A corrupt Poincaré row (the issue's `12x4.5,zz`): 9 values × 50 points, line 220 is a
    // point of value 4 (value k holds lines 2 + 50k ..= 51 + 50k), 5000 + 4·750 = 8000 rpm.
    let old = replace_line(&d.join("bifurcation.csv"), 220, "12x4.5,zz");
    assert!(old.starts_with("8000.0,"), "{old}");
    // A value written twice (the race of two writers): value 7 = 10250 rpm's regimes row again.
    let reg = std::fs::read_to_string(d.join("regimes.csv")).expect("regimes");
    let twice = reg
        .lines()
        .find(|l| l.starts_with("10250.0,"))
        .expect("row of 10250 rpm")
        .to_string();
    std::fs::write(d.join("regimes.csv"), format!("{reg}{twice}\n")).expect("write");
    // A final state that does not parse: value 1 = 5750 rpm (line 3).
    replace_line(&d.join("final_states.csv"), 3, "5750.0,nan?,0");
    // A regimes row off the grid.
    let reg = std::fs::read_to_string(d.join("regimes.csv")).expect("regimes");
    std::fs::write(d.join("regimes.csv"), format!("{reg}5001.0,P1,,,,,,\n")).expect("write");
    let o = ok(&sweep(&d, 9, 150, &["--resume"]));
    let e = String::from_utf8_lossy(&o.stderr);
    for want in [
        "6 of 9 values kept, 3 re-run because their rows cannot be trusted, 0 not run yet",
        "re-run speed-rpm = 8000: bifurcation.csv holds 49 Poincaré points, 50 expected",
        "re-run speed-rpm = 10250: 2 regimes rows, 1 expected",
        "re-run speed-rpm = 5750: final_states.csv line 3 does not parse",
        "line 220 (`12x4.5,zz`): parameter `12x4.5` is not a number",
        "(`5001.0,P1,,,,,,`): parameter 5001 is not on the sweep's grid",
    ] {
        assert!(e.contains(want), "missing `{want}` in:\n{e}");
    }
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("9 values (3 run now"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    same_sweep(&whole, &d);
}

#[test]
fn a_folder_holding_a_sweep_is_refused_unless_resume_or_force() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let d = tmp.path().join("d");
    ok(&sweep(&d, 9, 150, &[]));
    let before: Vec<Vec<u8>> = DATA
        .iter()
        .map(|f| std::fs::read(d.join(f)).expect("file"))
        .collect();
    let e = refused(&sweep(&d, 5, 150, &[]));
    assert!(
        e.contains("already holds another sweep (speed-rpm from 5000 to 11000 in 9 values)")
            && e.contains("--force"),
        "{e}"
    );
    let e = refused(&sweep(&d, 5, 150, &["--resume"]));
    assert!(e.contains("holds a different sweep"), "{e}");
    let after: Vec<Vec<u8>> = DATA
        .iter()
        .map(|f| std::fs::read(d.join(f)).expect("file"))
        .collect();
    assert!(before == after, "a refused run changed the folder");
    let o = ok(&sweep(&d, 5, 150, &["--force"]));
    assert!(String::from_utf8_lossy(&o.stderr).contains("replacing the sweep it holds"));
    let fresh = tmp.path().join("fresh");
    ok(&sweep(&fresh, 5, 150, &[]));
    same_sweep(&fresh, &d);
}

#[test]
fn merge_with_a_missing_shard_fails_and_lists_the_values() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let whole = tmp.path().join("whole");
    ok(&sweep(&whole, 9, 150, &[]));
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| {
            let d = tmp.path().join(format!("shard{i}"));
            ok(&sweep(&d, 9, 150, &["--shard", &format!("{i}/3")]));
            d
        })
        .collect();
    let merged = tmp.path().join("merged");
    let mut args = vec!["merge".to_string(), s(&shards[0]), s(&shards[2])];
    args.extend(["--out".to_string(), s(&merged)]);
    let e = refused(&args);
    // Shard 1/3 holds values 1, 4, 7: 5750, 8000, 10250 rpm.
    assert!(
        e.contains("3 of 9 values are in none of the shards: 5750 (index 1), 8000 (index 4), 10250 (index 7)")
            && e.contains("shard 1/3")
            && e.contains("--allow-partial"),
        "{e}"
    );
    assert!(
        !merged.exists(),
        "a refused merge wrote {}",
        merged.display()
    );
    let mut partial = args.clone();
    partial.push("--allow-partial".into());
    let o = ok(&partial);
    assert!(String::from_utf8_lossy(&o.stderr).contains("3 of 9 values are in none"));
    // The whole merge into the same folder must replace the partial one explicitly.
    let mut all = vec!["merge".to_string()];
    all.extend(shards.iter().map(|d| s(d)));
    all.extend(["--out".to_string(), s(&merged)]);
    let e = refused(&all);
    assert!(e.contains("already holds") && e.contains("--force"), "{e}");
    all.push("--force".into());
    ok(&all);
    same_sweep(&whole, &merged);
    // A shard with a corrupt row is refused, naming the value.
    replace_line(&shards[1].join("bifurcation.csv"), 10, "8000.0,zz");
    let mut again = vec!["merge".to_string()];
    again.extend(shards.iter().map(|d| s(d)));
    again.extend(["--out".to_string(), s(&tmp.path().join("m2"))]);
    let e = refused(&again);
    assert!(
        e.contains("cannot be trusted") && e.contains("speed-rpm = 5750") && e.contains("--resume"),
        "{e}"
    );
}
