//! One analytic `facegear run` of the seed drive, shared by the tests that read a whole run's
//! folder: its stages and index page (`jobs_cli`) and its links and pictures in Chromium
//! (`report_browser`). Run once per test binary (a minute of CI each time otherwise), into the
//! test build's scratch folder.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Values of each of the run's sweeps (`--steps`).
pub(crate) const SWEEP_VALUES: usize = 4;

/// The folder of the run: `run --method analytic --positions 12 --steps 4
/// --transient-periods 30 --record-periods 10` of `examples/seed-helicopter.toml`; panics,
/// with the run's error output, if it fails.
pub(crate) fn analytic_run() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        let scratch = Path::new(env!("CARGO_TARGET_TMPDIR"));
        // The folders of earlier test processes that are gone (a static is never dropped, so
        // each test binary leaves its run behind).
        for entry in std::fs::read_dir(scratch).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if let Some(pid) = name.strip_prefix("analytic-run-") {
                if !Path::new("/proc").join(pid).exists() {
                    let _ = std::fs::remove_dir_all(entry.path());
                }
            }
        }
        let out = scratch.join(format!("analytic-run-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/seed-helicopter.toml");
        let steps = SWEEP_VALUES.to_string();
        let o = Command::new(env!("CARGO_BIN_EXE_facegear"))
            .args(["run", "--config"])
            .arg(&config)
            .args([
                "--method",
                "analytic",
                "--positions",
                "12",
                "--steps",
                &steps,
                "--transient-periods",
                "30",
                "--record-periods",
                "10",
                "--out",
            ])
            .arg(&out)
            .output()
            .expect("facegear runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    })
}
