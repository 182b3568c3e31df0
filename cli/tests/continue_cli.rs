//! `facegear continue` through the binary: the files it writes, their columns and what they
//! say about each other, and a refused flag that names itself.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn facegear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn inputs() -> (String, String) {
    let config = root().join("examples/seed-helicopter.toml");
    let table = root().join("examples/seed-helicopter-stiffness-synthetic.csv");
    (
        config.to_str().expect("utf-8").into(),
        table.to_str().expect("utf-8").into(),
    )
}

#[test]
fn continue_writes_the_branch_its_bifurcation_points_and_the_plot() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("cont");
    let (config, table) = inputs();
    // 7200–7700 rpm: 20 points, two Neimark–Sacker points and a grazing (about 2 s).
    let run = facegear(&[
        "continue",
        "--config",
        &config,
        "--table",
        &table,
        "--param",
        "speed-rpm",
        "--from",
        "7200",
        "--to",
        "7700",
        "--period",
        "1",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(
        run.status.success(),
        "facegear continue failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let csv = read(&out.join("branches.csv"));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some(
            "param,branch,period,stable,max_abs_multiplier,lambda_min_m,lambda_max_m,\
             lambda_rms_m,dynamic_factor"
        )
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert!(rows.len() >= 10, "{} rows", rows.len());
    let num = |r: &Vec<String>, i: usize| r[i].parse::<f64>().expect("number");
    assert_eq!(num(&rows[0], 0), 7200.0);
    assert_eq!(num(&rows[rows.len() - 1], 0), 7700.0);
    for r in &rows {
        assert_eq!(r.len(), 9);
        assert_eq!(r[1], "0");
        assert_eq!(r[2], "1");
        // stable ⇔ max |μ| < 1
        assert_eq!(r[3] == "true", num(r, 4) < 1.0, "{r:?}");
        assert!(num(r, 5) <= num(r, 7) && num(r, 7) <= num(r, 6), "{r:?}");
        assert!(num(r, 8) >= 1.0, "dynamic factor {r:?}");
    }

    let points = read(&out.join("bifurcation_points.csv"));
    let mut lines = points.lines();
    assert_eq!(
        lines.next(),
        Some(
            "type,param,branch,period,detail,bracket,max_abs_multiplier,lambda_min_m,lambda_max_m"
        )
    );
    let pts: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let kinds: Vec<&str> = pts.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(kinds, ["neimark-sacker", "neimark-sacker", "grazing"]);
    // Each point lies between two branch rows whose stability (NS) or λ_min − b (grazing)
    // differ: the files agree with each other.
    let b = 50e-6;
    for p in &pts {
        let v = num(p, 1);
        let below = rows
            .iter()
            .rev()
            .find(|r| num(r, 0) < v)
            .expect("row below");
        let above = rows.iter().find(|r| num(r, 0) > v).expect("row above");
        if p[0] == "grazing" {
            assert!((num(below, 5) - b) * (num(above, 5) - b) < 0.0);
            assert!((num(p, 7) - b).abs() <= 1e-9);
        } else {
            assert_ne!(below[3], above[3]);
            assert!((num(p, 6) - 1.0).abs() <= 1e-4);
        }
        assert!(num(p, 5) <= 1e-6 * v, "bracket {p:?}");
    }
    for f in ["branches.png", "branches.svg"] {
        assert!(out.join(f).metadata().expect(f).len() > 1000, "{f}");
    }
}

#[test]
fn continue_refuses_a_zero_start_naming_the_flag() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (config, table) = inputs();
    let run = facegear(&[
        "continue",
        "--config",
        &config,
        "--table",
        &table,
        "--param",
        "speed-rpm",
        "--from",
        "0",
        "--to",
        "7700",
        "--out",
        tmp.path().to_str().expect("utf-8"),
    ]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("--from") && err.contains("= 0.0 is out of range"),
        "{err}"
    );
}

/// `--over-sweep`: a speed sweep's Poincaré points under the branches' (same quantity), and a
/// sweep of another parameter refused with both names.
#[test]
fn continue_draws_over_a_brute_force_sweep_of_the_same_parameter_only() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (config, table) = inputs();
    let sweep = tmp.path().join("sweep");
    let s = sweep.to_str().expect("utf-8");
    let run = facegear(&[
        "bifurcation",
        "--config",
        &config,
        "--table",
        &table,
        "--param",
        "speed-rpm",
        "--from",
        "7200",
        "--to",
        "7700",
        "--steps",
        "6",
        "--transient-periods",
        "100",
        "--record-periods",
        "50",
        "--out",
        s,
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let out = tmp.path().join("cont");
    let o = out.to_str().expect("utf-8");
    let run = facegear(&[
        "continue",
        "--config",
        &config,
        "--table",
        &table,
        "--param",
        "speed-rpm",
        "--from",
        "7200",
        "--to",
        "7700",
        "--period",
        "1",
        "--over-sweep",
        s,
        "--out",
        o,
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for f in [
        "branches_poincare.png",
        "branches_poincare.svg",
        "branch_summary.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let summary = read(&out.join("branch_summary.csv"));
    assert!(
        summary.starts_with("branch,period,parent_branch,switched_at,points"),
        "{summary}"
    );
    let out2 = tmp.path().join("cont2");
    let run = facegear(&[
        "continue",
        "--config",
        &config,
        "--table",
        &table,
        "--param",
        "pinion-support-stiffness",
        "--from",
        "6e8",
        "--to",
        "7e8",
        "--over-sweep",
        s,
        "--out",
        out2.to_str().expect("utf-8"),
    ]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("speed-rpm") && err.contains("pinion-support-stiffness"),
        "{err}"
    );
    assert!(!out2.join("branches.csv").exists());
}
