//! Issue 13, case 10 through the binary: at 200 rpm RK4's default 128 steps per mesh period are
//! unstable (h ω_max = 4.3 > 2.78); left out, the step count is raised to the stability need and
//! the run says so; given, the run is refused with the number to pass. (dopri5 at 1 rpm, the
//! other half of the case, is tested in the library: `dynamics/tests/low_speed.rs`, since one
//! labelled dopri5 run at 1 rpm takes 23 s of CPU.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

fn dynamics_at_200_rpm(out: &Path, extra: &[&str]) -> Output {
    let mut a: Vec<String> = [
        "dynamics",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
        "--speed-rpm",
        "200",
        // 30 periods (0.36 s) let the start from rest decay (≈ 240 1/s); short windows.
        "--transient-periods",
        "30",
        "--max-transient-periods",
        "30",
        "--record-periods",
        "4",
        "--out",
        &s(out),
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.extend(extra.iter().map(|x| x.to_string()));
    Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(a)
        .output()
        .expect("the facegear binary runs")
}

#[test]
fn rk4_at_200_rpm_raises_its_steps_and_says_so_or_names_the_number() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("auto");
    let o = dynamics_at_200_rpm(&out, &[]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{e}");
    // ω_max = 46305.1 rad/s, h ≤ 0.5·2.78/ω_max = 3.002e-5 s, T_m = 0.012 s: 400 steps.
    assert!(
        e.contains(
            "note: rk4 at 200 rpm: 128 steps per mesh period are beyond RK4's stability limit"
        ) && e.contains("ω_max = 46305.1 rad/s")
            && e.contains("ran with 400 steps per period"),
        "{e}"
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary");
    assert!(summary.contains("\"steps_per_period\": 400"), "{summary}");
    let refused = tmp.path().join("asked");
    let o = dynamics_at_200_rpm(&refused, &["--steps-per-period", "128"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("128 steps per mesh period at speed-rpm = 200")
            && e.contains("pass --steps-per-period 400 or more"),
        "{e}"
    );
    assert!(!refused.join("summary.json").exists());
}
