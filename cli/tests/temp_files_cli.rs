//! Issue 13, case 6 through the binary: a result file that cannot be put in place (here its
//! name is taken by a folder, so the final rename fails) fails the run with exit code 1 and a
//! message naming the file, and leaves no hidden temporary (`.timeseries.csv.tmp-PID.csv`,
//! `.k.csv.PID.tmp`) behind. A killed sweep leaving none is `sweep_folder_cli.rs`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The hidden files left in `dir`.
fn hidden(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("list")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

fn refused(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs");
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

#[test]
fn a_result_that_cannot_be_renamed_into_place_fails_and_leaves_no_temporary() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let s = |p: &Path| p.to_str().expect("utf-8").to_string();
    // `dynamics`: timeseries.csv is a folder; the run writes its temporary, the rename fails.
    let out = tmp.path().join("d");
    std::fs::create_dir_all(out.join("timeseries.csv")).expect("mkdir");
    let e = refused(&[
        "dynamics",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
        "--transient-periods",
        "10",
        "--max-transient-periods",
        "10",
        "--record-periods",
        "4",
        "--out",
        &s(&out),
    ]);
    assert!(
        e.contains("timeseries.csv") && e.contains("Is a directory"),
        "{e}"
    );
    assert!(hidden(&out).is_empty(), "left {:?}", hidden(&out));
    // `stiffness`: the --out path is a folder.
    let k = tmp.path().join("k.csv");
    std::fs::create_dir_all(&k).expect("mkdir");
    let e = refused(&[
        "stiffness",
        "--config",
        &s(&root().join("examples/spur-validation.toml")),
        "--method",
        "analytic",
        "--out",
        &s(&k),
    ]);
    assert!(e.contains("k.csv") && e.contains("Is a directory"), "{e}");
    assert!(
        hidden(tmp.path()).is_empty(),
        "left {:?}",
        hidden(tmp.path())
    );
    assert!(hidden(&k).is_empty(), "left {:?}", hidden(&k));
}
