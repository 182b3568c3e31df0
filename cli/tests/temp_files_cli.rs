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
    // `stiffness`: the table's path in the --out folder is a folder.
    let folder = tmp.path().join("k");
    let k = folder.join("k_mesh.csv");
    std::fs::create_dir_all(&k).expect("mkdir");
    let e = refused(&[
        "stiffness",
        "--config",
        &s(&root().join("examples/spur-validation.toml")),
        "--method",
        "analytic",
        "--out",
        &s(&folder),
    ]);
    assert!(
        e.contains("k_mesh.csv") && e.contains("Is a directory"),
        "{e}"
    );
    assert!(
        hidden(tmp.path()).is_empty(),
        "left {:?}",
        hidden(tmp.path())
    );
    assert!(hidden(&folder).is_empty(), "left {:?}", hidden(&folder));
    assert!(hidden(&k).is_empty(), "left {:?}", hidden(&k));
}

/// A pid that no process has: a child that has exited and been reaped (its pid could be reused
/// by a new process in between, which would only make the test fail, never pass wrongly).
fn dead_pid() -> u32 {
    let mut child = Command::new("true").spawn().expect("spawn `true`");
    let pid = child.id();
    child.wait().expect("wait");
    pid
}

#[test]
fn a_killed_stiffness_run_s_temporaries_are_removed_by_the_next_run_into_the_folder() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let s = |p: &Path| p.to_str().expect("utf-8").to_string();
    let out = tmp.path().join("k");
    std::fs::create_dir_all(&out).expect("mkdir");
    // What a `stiffness --float-mm 0,0.05` killed between the write and the rename of its
    // first table's plot leaves (the name the atomic writers give), plus a live process's
    // temporary, which must stay.
    let pid = dead_pid();
    let dead = format!(".k_mesh_float0mm_k_mesh.svg.tmp-{pid}.svg");
    let live = format!(".k_mesh_float0mm.csv.tmp-{}.csv", std::process::id());
    std::fs::write(out.join(&dead), "partial").expect("write");
    std::fs::write(out.join(&live), "being written").expect("write");
    let o = Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args([
            "stiffness",
            "--config",
            &s(&root().join("examples/seed-helicopter.toml")),
            "--method",
            "analytic",
            "--positions",
            "8",
            "--float-mm",
            "0,0.05",
            "--out",
            &s(&out),
        ])
        .output()
        .expect("the facegear binary runs");
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("removed") && e.contains(&dead), "{e}");
    assert_eq!(
        hidden(&out),
        vec![live],
        "the dead writer's temporary must go, the live one stay"
    );
    assert!(out.join("k_mesh_float0.05mm.csv").exists());
}
