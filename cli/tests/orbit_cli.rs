//! `facegear orbit` through the binary: the files it writes and their columns, and a refused
//! flag that names itself.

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

#[test]
fn orbit_writes_the_orbit_its_multipliers_and_the_phase_plane() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("orbit");
    let config = root().join("examples/seed-helicopter.toml");
    let table = root().join("examples/seed-helicopter-stiffness-synthetic.csv");
    // A short transient keeps the test fast; Newton converges from there all the same.
    let run = facegear(&[
        "orbit",
        "--config",
        config.to_str().expect("utf-8"),
        "--table",
        table.to_str().expect("utf-8"),
        "--speed-rpm",
        "6000",
        "--transient-periods",
        "60",
        "--samples-per-period",
        "64",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(
        run.status.success(),
        "facegear orbit failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );

    let csv = read(&out.join("orbit.csv"));
    let mut lines = csv.lines();
    let header = lines.next().expect("header");
    assert_eq!(
        header,
        "t_s,y_p_m,z_p_m,w_p_m,y_g_m,z_g_m,w_g_m,v_y_p_m_per_s,v_z_p_m_per_s,v_w_p_m_per_s,\
         v_y_g_m_per_s,v_z_g_m_per_s,v_w_g_m_per_s,lambda_m,lambda_rate_m_per_s,mesh_force_n"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();

    let json: serde_json::Value =
        serde_json::from_str(&read(&out.join("orbit.json"))).expect("orbit.json is JSON");
    let n = json["period_mesh_cycles"].as_u64().expect("period") as usize;
    assert_eq!(n, 1);
    // One period of 64 samples, each row 16 finite numbers, t from 0 in steps of T_m/64.
    assert_eq!(rows.len(), 64 * n);
    let tm = json["mesh_period_s"].as_f64().expect("mesh period");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 16);
        assert!(r.iter().all(|v| v.is_finite()));
        assert!((r[0] - i as f64 * tm / 64.0).abs() <= 1e-12 * tm);
    }
    for key in [
        "max_abs_multiplier",
        "newton_residual",
        "lambda_min_m",
        "lambda_max_m",
        "contact_loss_fraction",
        "dynamic_factor",
    ] {
        assert!(json[key].as_f64().is_some_and(f64::is_finite), "{key}");
    }
    assert_eq!(json["stable"].as_bool(), Some(true));
    assert!(json["newton_residual"].as_f64().expect("residual") <= 1e-10);
    // λ range of the json = the range of the csv's λ column.
    let lam_min = rows.iter().map(|r| r[13]).fold(f64::INFINITY, f64::min);
    // (serde_json's default float parser may be off by one ulp, hence 1e-15 relative.)
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs();
    assert!(close(
        json["lambda_min_m"].as_f64().expect("λ min"),
        lam_min
    ));

    let floquet = read(&out.join("floquet.csv"));
    let mut lines = floquet.lines();
    assert_eq!(lines.next(), Some("re,im,abs"));
    let mu: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    assert_eq!(mu.len(), 10);
    for m in &mu {
        assert!((m[0].hypot(m[1]) - m[2]).abs() <= 1e-15);
    }
    assert!(close(
        json["max_abs_multiplier"].as_f64().expect("max |μ|"),
        mu[0][2]
    ));
    for f in ["phase_plane.png", "phase_plane.svg"] {
        assert!(out.join(f).metadata().expect(f).len() > 1000, "{f}");
    }
}

#[test]
fn orbit_refuses_a_zero_period_naming_the_flag() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let config = root().join("examples/seed-helicopter.toml");
    let table = root().join("examples/seed-helicopter-stiffness-synthetic.csv");
    let run = facegear(&[
        "orbit",
        "--config",
        config.to_str().expect("utf-8"),
        "--table",
        table.to_str().expect("utf-8"),
        "--period",
        "0",
        "--out",
        tmp.path().to_str().expect("utf-8"),
    ]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("--period = 0"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
