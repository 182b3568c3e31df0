//! Tests of `cli::io`.

use cli::io::*;
use std::fs;

#[test]
fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
    let dir = std::env::temp_dir().join(format!("facegear-io-{}", std::process::id()));
    let path = dir.join("a.csv");
    write_atomic(&path, b"one").expect("first write");
    write_atomic(&path, b"two").expect("second write");
    assert_eq!(fs::read_to_string(&path).expect("read back"), "two");
    let leftovers: Vec<_> = fs::read_dir(&dir)
        .expect("list")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn an_out_folder_refuses_a_file_name_and_says_which_folder_to_give() {
    let dir = std::env::temp_dir().join(format!("facegear-out-{}", std::process::id()));
    let err = out_folder(&dir.join("k.csv"), "k_mesh.csv").expect_err("a .csv is refused");
    let msg = err.to_string();
    assert!(msg.contains("not a .csv file"), "{msg}");
    assert!(
        msg.contains(&format!("--out {}", dir.join("k").display())),
        "{msg}"
    );
    let file = dir.join("a-file");
    write_atomic(&file, b"x").expect("a file");
    let msg = out_folder(&file, "k_mesh.csv")
        .expect_err("a file")
        .to_string();
    assert!(msg.contains("is a file"), "{msg}");
    let ok = out_folder(&dir.join("tables"), "k_mesh.csv").expect("a folder");
    assert!(ok.is_dir());
    fs::remove_dir_all(&dir).expect("clean up");
}
