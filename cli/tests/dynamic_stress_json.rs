//! `facegear dynamics`' `dynamic_stress.json` reports the three dynamic quantities a sweep row
//! reports (root stress of both members and contact pressure, keys with their units), and they
//! are the sweep's numbers at the same speed: the same labelled run, the same scaling
//! (σ ∝ F, p ∝ √F; `dynamics::cycle_stresses`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn ok(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs");
    assert!(
        out.status.success(),
        "facegear {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn p(path: &Path) -> &str {
    path.to_str().expect("utf-8 temp path")
}

const TAU: f64 = std::f64::consts::TAU;

/// The bundled synthetic table with smooth periodic stress columns added (normal force W,
/// root stresses σ = s·W, peak pressure p = q·√W at each row's phase); returns its path and
/// the largest pressure of its rows.
fn stress_table(dir: &Path) -> (PathBuf, f64) {
    let text =
        std::fs::read_to_string(root().join("examples/seed-helicopter-stiffness-synthetic.csv"))
            .expect("the synthetic table");
    let mut out = String::new();
    let mut header_seen = false;
    let mut p_max = 0.0f64;
    for line in text.lines() {
        if line.starts_with("# units:") {
            out.push_str(&format!("{line}, normal_force_n N, root_stress_pinion_pa Pa, root_stress_gear_pa Pa, max_contact_pressure_pa Pa\n"));
        } else if line.starts_with('#') {
            out.push_str(&format!("{line}\n"));
        } else if !header_seen {
            header_seen = true;
            out.push_str(&format!(
                "{line},normal_force_n,root_stress_pinion_pa,root_stress_gear_pa,max_contact_pressure_pa\n"
            ));
        } else {
            let phi: f64 = line
                .split(',')
                .next()
                .expect("phase")
                .parse()
                .expect("phase");
            let w = 1.4e4 * (1.0 + 0.1 * (TAU * phi).sin());
            let s = 3.0e4 * (1.0 + 0.3 * (TAU * phi).cos());
            let q = 1.2e9 / 1.4e4f64.sqrt() * (1.0 + 0.2 * (2.0 * TAU * phi).sin());
            let pr = q * w.sqrt();
            p_max = p_max.max(pr);
            out.push_str(&format!(
                "{line},{w:?},{:?},{:?},{pr:?}\n",
                s * w,
                2.5e4 * w
            ));
        }
    }
    let path = dir.join("stress_table.csv");
    std::fs::write(&path, out).expect("write the stress table");
    (path, p_max)
}

/// Short runs: the test compares the stresses of whatever orbit both commands reach.
const SHORT: [&str; 4] = ["--transient-periods", "60", "--record-periods", "20"];

#[test]
fn the_dynamics_json_holds_the_sweeps_three_stresses_at_the_same_speed() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (table, p_max) = stress_table(tmp.path());
    let cfg = root().join("examples/seed-helicopter.toml");
    let sweep = tmp.path().join("sweep");
    let mut args = vec![
        "bifurcation",
        "--config",
        p(&cfg),
        "--table",
        p(&table),
        "--param",
        "speed-rpm",
        "--from",
        "6000",
        "--to",
        "7000",
        "--steps",
        "2",
        "--out",
        p(&sweep),
    ];
    args.extend(SHORT);
    ok(&args);
    let text = std::fs::read_to_string(sweep.join("regimes.csv")).expect("regimes.csv");
    let body: String = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let mut reader = csv::Reader::from_reader(body.as_bytes());
    let header = reader.headers().expect("header").clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("regimes.csv has no {name}"))
    };
    for speed in [6000.0, 7000.0] {
        let dir = tmp.path().join(format!("dyn{speed}"));
        let s = speed.to_string();
        let mut a = vec![
            "dynamics",
            "--config",
            p(&cfg),
            "--table",
            p(&table),
            "--speed-rpm",
            &s,
            "--out",
            p(&dir),
        ];
        a.extend(SHORT);
        ok(&a);
        assert!(!dir.join("dynamic_root_stress.json").exists());
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("dynamic_stress.json")).expect("dynamic_stress.json"),
        )
        .expect("json");
        let key = |k: &str| {
            json[k]
                .as_f64()
                .unwrap_or_else(|| panic!("dynamic_stress.json: {k} is not a number: {json}"))
        };
        let row = rows
            .iter()
            .find(|r| r[col("param")].parse::<f64>().expect("param") == speed)
            .expect("the sweep's row at this speed");
        let sweep_value = |k: &str| row[col(k)].parse::<f64>().expect("a number");
        for k in [
            "dynamic_root_stress_pinion_pa",
            "dynamic_root_stress_gear_pa",
            "dynamic_contact_pressure_pa",
        ] {
            // The same run and the same formula: both files print the shortest round-trip
            // form; serde_json's default parser may land one ulp off it (measured: 1 ulp at
            // 7000 rpm), so 4e-16 relative, far below any difference of runs or formulas.
            let (j, w) = (key(k), sweep_value(k));
            assert!(
                (j / w - 1.0).abs() <= 4e-16,
                "{speed} rpm {k}: json {j:?}, sweep {w:?}"
            );
        }
        // The static pressure is the table's largest, and the factor their ratio.
        let p_static = key("static_contact_pressure_pa");
        assert!((p_static / p_max - 1.0).abs() < 1e-12, "{p_static} {p_max}");
        let factor = key("contact_pressure_factor");
        assert!((factor - key("dynamic_contact_pressure_pa") / p_static).abs() < 1e-12);
        let kv = sweep_value("dynamic_factor");
        println!(
            "{speed} rpm: p_dyn {:.1} MPa (sweep {:.1} MPa), static {:.1} MPa, factor {factor:.4}, K_v {kv:.4}",
            key("dynamic_contact_pressure_pa") * 1e-6,
            sweep_value("dynamic_contact_pressure_pa") * 1e-6,
            p_static * 1e-6
        );
    }
}
