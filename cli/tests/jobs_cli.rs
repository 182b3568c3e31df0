//! The user jobs of issue 5 through the binary: `float-equilibrium` and the whole chain `run`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn facegear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn seed() -> String {
    root()
        .join("examples/seed-helicopter.toml")
        .display()
        .to_string()
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn float_equilibrium_floats_toward_the_softer_lower_path_and_balances_the_loads() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("feq");
    let cfg = tmp.path().join("floated.toml");
    let o = facegear(&[
        "float-equilibrium",
        "--config",
        &seed(),
        "--samples",
        "5",
        "--positions",
        "12",
        "--write-config",
        s(&cfg),
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("float_equilibrium.json")).expect("report"),
    )
    .expect("json");
    let z = report["equilibrium"]["float_offset_m"]
        .as_f64()
        .expect("float");
    // The seed's lower path (2.5e6 N·m/rad) is softer than the upper (4e6): the pinion moves
    // toward the lower face gear, by tens of µm (hand estimate with constant stiffness:
    // F·R_g²cos²α·(1/K_l − 1/K_u)/(2 sin α) = 7061.6·0.034856·1.5e-7/0.84524 = 4.37e-5 m; the
    // stiffness rising with the float pulls it back a little).
    assert!(z > 1e-5 && z < 4.37e-5, "float {z}");
    assert!(report["equilibrium"]["residual_m"].as_f64().expect("res") < 1e-10);
    // The written config carries the float for `facegear stiffness`.
    let text = std::fs::read_to_string(&cfg).expect("config copy");
    let v: toml::Value = toml::from_str(
        &text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .collect::<Vec<_>>()
            .join("\n"),
    )
    .expect("toml");
    let written = v["misalignment"]["float_offset_m"].as_float().expect("key");
    assert!((written - z).abs() < 1e-15);
    assert!(out.join("float_stiffness.png").exists() && out.join("float_stiffness.svg").exists());
}

#[test]
fn float_equilibrium_names_the_missing_key() {
    let o = facegear(&[
        "float-equilibrium",
        "--config",
        s(&root().join("examples/spur-validation.toml")),
        "--out",
        "unused",
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("spur pair"), "{err}");
    let tmp = tempfile::tempdir().expect("temp dir");
    let cfg = tmp.path().join("no-split.toml");
    let text = std::fs::read_to_string(seed()).expect("seed");
    let cut: String = text
        .lines()
        .filter(|l| !l.starts_with("lower_path_torsional"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&cfg, cut).expect("write");
    let o = facegear(&["float-equilibrium", "--config", s(&cfg), "--out", "unused"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("[torque_split] lower_path_torsional_stiffness_n_m_per_rad is missing")
            && err.contains("no-split.toml"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn run_writes_every_stage_and_an_index_that_shows_them() {
    let out = crate::analytic_run::analytic_run();
    for f in [
        "geometry/report.json",
        "stiffness/k_mesh_float0mm.csv",
        "stiffness/k_mesh_float0.1mm.csv",
        "dynamics/summary.json",
        "bifurcation-speed-floated/regime_intervals.csv",
        "bifurcation-speed-standard/bifurcation.png",
        "bifurcation-support-floated/regimes.csv",
        "bifurcation-support-standard/bifurcation.svg",
        "index.html",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    // Every PNG of the run is on the page, and every picture the page names exists.
    let page = std::fs::read_to_string(out.join("index.html")).expect("index");
    let mut shown = 0;
    for part in page.split("<img src=\"").skip(1) {
        let src = part.split('"').next().expect("src");
        assert!(out.join(src).exists(), "index.html shows a missing {src}");
        shown += 1;
    }
    let mut pngs = 0;
    for dir in std::fs::read_dir(out).expect("out") {
        let dir = dir.expect("entry").path();
        if dir.is_dir() {
            pngs += std::fs::read_dir(&dir)
                .expect("dir")
                .filter(|e| {
                    e.as_ref()
                        .map(|e| e.path().extension().is_some_and(|x| x == "png"))
                        .unwrap_or(false)
                })
                .count();
        }
    }
    assert_eq!(shown, pngs, "every PNG is on the page once");
    // The intervals cover every value of the sweep.
    let iv = std::fs::read_to_string(out.join("bifurcation-speed-floated/regime_intervals.csv"))
        .expect("intervals");
    let total: usize = iv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("speed_rpm_from"))
        .map(|l| {
            l.rsplit(',')
                .next()
                .expect("values")
                .parse::<usize>()
                .expect("count")
        })
        .sum();
    assert_eq!(total, crate::analytic_run::SWEEP_VALUES);
}
