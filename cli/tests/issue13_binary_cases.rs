//! Issue 13, cases 10 and 11 through the binary: dopri5 at 1 rpm gives the quasi-static motion
//! (a dynamic factor of 1), and the diagram of a 20 000-value sweep stays a bounded SVG.
//!
//! Case 11 does not integrate 20 000 values (minutes): a real 2-value sweep gives the rows' form,
//! a folder of 20 000 values × 100 Poincaré points is written from it on the sweep's own grid,
//! and `facegear merge` (which checks every row and redraws the diagram) draws it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

fn ok(args: &[&str]) -> Output {
    let o = run(args);
    assert!(
        o.status.success(),
        "facegear {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

#[test]
fn case10_dopri5_at_1_rpm_runs_and_is_quasi_static() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("d");
    // One mesh period is 2.4 s at 1 rpm: two transient and two recorded periods (23 s of CPU).
    ok(&[
        "dynamics",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
        "--speed-rpm",
        "1",
        "--integrator",
        "dopri5",
        "--transient-periods",
        "2",
        "--max-transient-periods",
        "2",
        "--record-periods",
        "2",
        "--out",
        &s(&out),
    ]);
    let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&summary).expect("JSON");
    let factor = v["dynamic_factor"].as_f64().expect("dynamic_factor");
    // At 1 rpm the mesh force follows the static one: a dynamic factor of 1 within 1 %.
    assert!(
        (factor - 1.0).abs() < 0.01,
        "dynamic factor {factor}: {summary}"
    );
    let motion = v["motion"].as_str().expect("motion");
    assert_eq!(motion, "P1", "{summary}");
}

#[test]
fn case11_the_diagram_of_a_20000_value_sweep_is_a_bounded_svg() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let template = tmp.path().join("t");
    let (from, to) = (5000.0f64, 11000.0f64);
    ok(&[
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
        "2",
        "--transient-periods",
        "150",
        "--record-periods",
        "100",
        "--out",
        &s(&template),
    ]);
    let read = |f: &str| std::fs::read_to_string(template.join(f)).expect(f);
    let (regimes, bif, fin) = (
        read("regimes.csv"),
        read("bifurcation.csv"),
        read("final_states.csv"),
    );
    let record = read("sweep.json").replace("\"steps\": 2,", "\"steps\": 20000,");
    assert!(record.contains("\"steps\": 20000,"), "{record}");
    // The first value's rows, with its parameter replaced by each value of the 20 000-value grid
    // (the sweep's own formula: from + i·(to − from)/(steps − 1), the last value `to`).
    let first = |text: &str| -> (String, Vec<String>) {
        let mut lines = text.lines();
        let header = lines.next().expect("header").to_string();
        let rows = lines
            .filter(|l| l.starts_with("5000.0,"))
            .map(|l| l["5000.0".len()..].to_string())
            .collect();
        (header, rows)
    };
    let n = 20000usize;
    let d = (to - from) / (n - 1) as f64;
    let grid: Vec<f64> = (0..n)
        .map(|i| if i + 1 == n { to } else { from + i as f64 * d })
        .collect();
    let big = tmp.path().join("big");
    std::fs::create_dir_all(&big).expect("mkdir");
    std::fs::write(big.join("sweep.json"), &record).expect("write");
    for (name, text) in [
        ("regimes.csv", &regimes),
        ("bifurcation.csv", &bif),
        ("final_states.csv", &fin),
    ] {
        let (header, rows) = first(text);
        assert!(!rows.is_empty(), "{name}: no rows of 5000 rpm");
        let mut out = String::with_capacity(n * rows.len() * 40);
        out.push_str(&header);
        out.push('\n');
        for v in &grid {
            for r in &rows {
                out.push_str(&format!("{v:?}{r}\n"));
            }
        }
        std::fs::write(big.join(name), out).expect("write");
    }
    let merged = tmp.path().join("merged");
    ok(&["merge", &s(&big), "--out", &s(&merged)]);
    let svg = std::fs::metadata(merged.join("bifurcation.svg"))
        .expect("bifurcation.svg")
        .len();
    let points = std::fs::read_to_string(merged.join("bifurcation.csv"))
        .expect("bifurcation.csv")
        .lines()
        .count()
        - 1;
    eprintln!("{points} Poincaré points: bifurcation.svg is {svg} bytes");
    assert_eq!(points, 20000 * 100);
    // 2 million dots thinned to one per dot-sized cell of the picture: under 16 MB (the issue
    // measured 184 MB before the thinning).
    assert!(svg < 16_000_000, "bifurcation.svg is {svg} bytes");
}

#[test]
fn an_interrupted_float_study_keeps_the_floats_that_finished() {
    use std::time::{Duration, Instant};
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("k");
    // FE on the seed drive meshed coarse, 8 positions per float: each float's contact cycle
    // takes about a second after the compliance, so the run is killed between the first table
    // and the second.
    let config = crate::coarse_seed::coarse_seed_config(tmp.path(), &[]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args([
            "stiffness",
            "--config",
            &s(&config),
            "--positions",
            "8",
            "--float-mm",
            "0,0.05,0.1",
            "--out",
            &s(&out),
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn facegear");
    let first = out.join("k_mesh_float0mm.csv");
    let t0 = Instant::now();
    while !first.exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(600),
            "no first table after 600 s"
        );
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the study ended ({status}) before its first table");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().expect("kill -9");
    child.wait().expect("wait");
    // The finished float is whole (written to a temporary and renamed into place): all of its
    // 8 positions and its metadata; the unfinished ones and the study's summary are absent.
    let text = std::fs::read_to_string(&first).expect("the first table");
    let rows = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .filter(|l| !l.is_empty())
        .count();
    assert_eq!(rows, 8, "{text}");
    assert!(text.contains("# float_offset_m: 0\n"), "{text}");
    assert!(!out.join("float_summary.csv").exists());
    assert!(!out.join("k_mesh_float0.1mm.csv").exists());
}
