//! The atomic file write every output goes through (geometry::atomic_write): new folders made,
//! the file replaced, no temporary left, and a folder in the way an error naming the file.

use geometry::{temp_sibling, write_atomic};
use std::path::{Path, PathBuf};

#[test]
fn writes_into_new_folders_replaces_and_leaves_no_temporary() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("new").join("folder").join("a.csv");
    write_atomic(&path, b"one").expect("first write");
    write_atomic(&path, b"two").expect("second write");
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "two");
    let names: Vec<String> = std::fs::read_dir(path.parent().expect("parent"))
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["a.csv".to_string()]);
    assert_eq!(
        temp_sibling(Path::new("d/a.png")),
        PathBuf::from(format!("d/.a.png.tmp-{}.png", std::process::id()))
    );
}

#[test]
fn a_folder_in_the_way_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("taken");
    std::fs::create_dir_all(path.join("x")).expect("a folder where the file goes");
    let e = write_atomic(&path, b"x").expect_err("cannot replace a folder");
    assert!(e.to_string().contains("taken"), "{e}");
    assert_eq!(std::fs::read_dir(dir.path()).expect("list").count(), 1);
}
