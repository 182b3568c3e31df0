//! Tests of `cli::out_dir`.

use cli::out_dir::*;
use std::fs;

#[test]
fn a_second_lock_is_refused_and_a_dropped_lock_frees_the_folder() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let lock = OutDirLock::acquire(tmp.path()).expect("first lock");
    let err = OutDirLock::acquire(tmp.path()).expect_err("second lock refused");
    let msg = format!("{err:#}");
    assert!(
        msg.contains(&format!("pid {}", std::process::id())) && msg.contains("in use"),
        "{msg}"
    );
    drop(lock);
    assert!(!tmp.path().join(LOCK_FILE).exists());
    OutDirLock::acquire(tmp.path()).expect("free again");
}

#[test]
fn the_temporaries_of_every_writer_are_recognised() {
    assert_eq!(temporary_pid(".bifurcation.csv.tmp-4242.csv"), Some(4242));
    assert_eq!(temporary_pid(".a.png.tmp-17.png"), Some(17));
    assert_eq!(temporary_pid(".k_out.csv.4242.tmp"), Some(4242));
    assert_eq!(temporary_pid(".mesh.vtk.tmp4242"), Some(4242));
    assert_eq!(temporary_pid(LOCK_FILE), None);
    assert_eq!(temporary_pid("bifurcation.csv"), None);
    assert_eq!(temporary_pid(".notes.tmp"), None);
}

#[test]
fn the_lock_of_a_dead_process_is_taken_over() {
    let tmp = tempfile::tempdir().expect("temp dir");
    // A pid above the kernel's pid_max (at most 2^22) never runs.
    let dead = Owner {
        pid: 99_999_999,
        start_ticks: Some(1),
        command: "facegear bifurcation (killed)".into(),
    };
    fs::write(tmp.path().join(LOCK_FILE), dead.to_text()).expect("stale lock");
    let lock = OutDirLock::acquire(tmp.path()).expect("stale lock taken over");
    let text = fs::read_to_string(tmp.path().join(LOCK_FILE)).expect("lock");
    assert_eq!(Owner::parse(&text).map(|o| o.pid), Some(std::process::id()));
    drop(lock);
    // A recycled pid (alive, but started at another tick) is stale too.
    let recycled = Owner {
        pid: std::process::id(),
        start_ticks: start_ticks(std::process::id()).map(|t| t + 1),
        command: "an earlier facegear".into(),
    };
    fs::write(tmp.path().join(LOCK_FILE), recycled.to_text()).expect("stale lock");
    OutDirLock::acquire(tmp.path()).expect("recycled pid's lock taken over");
}
