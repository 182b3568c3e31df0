//! `facegear bifurcation --starts K` through the binary (issue 9, item 3): one row per value and
//! attractor, the `attractor` column in every data file, and shards, merge and resume byte for
//! byte equal to one run.
//!
//! The sweep: 7600–7800 rpm in 5 values on the bundled seed config and synthetic table, 4 starts,
//! 150 + 50 periods, transient limit 2000 (about 1 s of CPU per run). At 7700 and 7750 rpm a P1
//! without contact loss (from rest and the up-sweep) coexists with a P1 with 34 % contact loss
//! (from the down-sweep): the backlash hysteresis.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_facegear"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

fn sweep(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "bifurcation",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
        "--param",
        "speed-rpm",
        "--from",
        "7600",
        "--to",
        "7800",
        "--steps",
        "5",
        "--starts",
        "4",
        "--transient-periods",
        "150",
        "--record-periods",
        "50",
        "--max-transient-periods",
        "2000",
        "--out",
        &s(out),
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.extend(extra.iter().map(|x| x.to_string()));
    a
}

fn ok(args: &[String]) -> Output {
    let o = Command::new(bin())
        .args(args)
        .output()
        .expect("the facegear binary runs");
    assert!(
        o.status.success(),
        "facegear {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

const DATA: [&str; 3] = ["bifurcation.csv", "regimes.csv", "final_states.csv"];

fn same(a: &Path, b: &Path, what: &str) {
    for f in DATA {
        assert_eq!(read(a, f), read(b, f), "{f}: {what}");
    }
}

/// The regimes.csv rows as header-named fields.
fn rows(dir: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let text = read(dir, "regimes.csv");
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let h = r.headers().expect("header").clone();
    r.records()
        .map(|rec| {
            let rec = rec.expect("row");
            h.iter()
                .zip(rec.iter())
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn starts_report_each_attractor_and_shards_merge_and_resume_equal_one_run() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let whole = tmp.path().join("whole");
    let o = ok(&sweep(&whole, &[]));
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    eprintln!("{stdout}");
    assert!(stdout.contains("5 values"), "{stdout}");

    // One row per value and attractor; the shares of a value sum to 1; the attractors of
    // 7700 rpm: P1 without contact loss from rest, P1 with contact loss from the down-sweep.
    let reg = rows(&whole);
    for r in &reg {
        eprintln!(
            "{} rpm attractor {}/{}: {} basin {} from {} contact loss {} max|μ| {}",
            r["param"],
            r["attractor"],
            r["attractors"],
            r["motion"],
            r["basin_share"],
            r["found_from"],
            r["contact_loss_fraction"],
            r["max_abs_multiplier"]
        );
    }
    let at = |v: &str| -> Vec<&std::collections::BTreeMap<String, String>> {
        reg.iter().filter(|r| r["param"] == v).collect()
    };
    for v in ["7600.0", "7650.0", "7700.0", "7750.0", "7800.0"] {
        let share: f64 = at(v)
            .iter()
            .map(|r| r["basin_share"].parse::<f64>().expect("share"))
            .sum();
        assert!((share - 1.0).abs() < 1e-12, "{v}: shares sum to {share}");
    }
    let a = at("7700.0");
    assert_eq!(a.len(), 2, "two attractors at 7700 rpm");
    assert_eq!(
        (a[0]["motion"].as_str(), a[1]["motion"].as_str()),
        ("P1", "P1")
    );
    assert!(a[0]["found_from"].split(';').any(|k| k == "zero"));
    assert_eq!(a[1]["found_from"], "down");
    let loss = |r: &std::collections::BTreeMap<String, String>| -> f64 {
        r["contact_loss_fraction"].parse().expect("loss")
    };
    assert!(
        loss(a[0]) == 0.0 && loss(a[1]) > 0.2,
        "{} {}",
        loss(a[0]),
        loss(a[1])
    );
    for r in &a {
        assert_eq!(r["floquet_check"], "stable");
        assert_eq!(r["floquet_stable"], "true");
        assert!(r["max_abs_multiplier"]
            .parse::<f64>()
            .is_ok_and(|m| m < 1.0));
        assert_eq!(r["floquet_multipliers"].split(';').count(), 10);
    }
    // bifurcation.csv: 50 points per value and attractor, tagged with the attractor.
    let bif = read(&whole, "bifurcation.csv");
    assert_eq!(bif.lines().next(), Some("param,attractor,lambda_m"));
    assert_eq!(bif.lines().count(), 1 + 50 * reg.len());
    assert_eq!(
        bif.lines().filter(|l| l.starts_with("7700.0,1,")).count(),
        50
    );
    assert_eq!(
        read(&whole, "final_states.csv").lines().count(),
        1 + reg.len()
    );
    assert!(whole.join("bifurcation.png").exists());

    // Shards (each computes the up and down chains over the whole grid) merged = one run.
    let mut dirs = Vec::new();
    for i in 0..3 {
        let d = tmp.path().join(format!("shard{i}"));
        ok(&sweep(&d, &["--shard", &format!("{i}/3")]));
        dirs.push(s(&d));
    }
    let merged = tmp.path().join("merged");
    let mut args = vec!["merge".to_string()];
    args.extend(dirs);
    args.extend(["--out".to_string(), s(&merged)]);
    ok(&args);
    same(&whole, &merged, "merged shards ≠ one run");

    // A run cut between the two attractors of 7750 rpm (its attractor-1 regimes row lost):
    // resume re-runs that value and ends equal to one run.
    let cut = tmp.path().join("cut");
    ok(&sweep(&cut, &[]));
    let text = read(&cut, "regimes.csv");
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with("7750.0,1,"))
        .collect();
    assert_eq!(kept.len() + 1, text.lines().count());
    std::fs::write(cut.join("regimes.csv"), kept.join("\n") + "\n").expect("write");
    let o = ok(&sweep(&cut, &["--resume"]));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("re-run speed-rpm = 7750: 1 regimes rows, 2 expected"),
        "{e}"
    );
    same(&whole, &cut, "resumed ≠ one run");

    // A store written before attractors were numbered (no `starts` in sweep.json) is refused on
    // resume, naming the reason.
    let path = whole.join("sweep.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&read(&whole, "sweep.json")).expect("sweep.json parses");
    record.as_object_mut().expect("an object").remove("starts");
    std::fs::write(&path, record.to_string()).expect("write sweep.json");
    let o = Command::new(bin())
        .args(sweep(&whole, &["--resume"]))
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("before attractors were numbered"), "{e}");

    // --starts with --continuation is refused at the flag.
    let o = Command::new(bin())
        .args(sweep(&tmp.path().join("bad"), &["--continuation"]))
        .output()
        .expect("runs");
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("--starts") && e.contains("--continuation"),
        "{e}"
    );
}
