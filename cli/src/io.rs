//! File input and output for the commands: atomic writes, reads with the file named in the error.

use anyhow::{Context, Result};
use std::fs;
use std::path::{Path, PathBuf};

/// The temporary sibling a file is written to before the rename (`geometry::temp_sibling`).
pub use geometry::temp_sibling;

/// Writes `bytes` to `path` through the workspace's one atomic write
/// (`geometry::write_atomic`: a temporary file in the same folder, synced, then renamed, so a
/// reader never sees a half-written file and an interrupted run leaves the old file intact).
///
/// # Errors
/// The folder cannot be created, or the file cannot be written or renamed (the error names it).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(geometry::write_atomic(path, bytes)?)
}

/// Serializes `value` as pretty JSON and writes it atomically.
///
/// # Errors
/// Serialization or the write fails.
pub fn write_json_atomic<T: serde::Serialize>(path: &Path, value: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)
        .with_context(|| format!("serializing {}", path.display()))?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Reads a whole text file, naming it in the error.
///
/// # Errors
/// The file is missing or not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
}

/// Creates the output folder (and its parents).
///
/// # Errors
/// The folder cannot be created.
pub fn ensure_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("creating output folder {}", dir.display()))
}

/// The extensions a user who still passes a file to `--out` would give (`--out k.csv`).
const FILE_EXTENSIONS: [&str; 6] = ["csv", "inp", "vtk", "json", "png", "svg"];

/// Checks an `--out` folder of a command that writes fixed file names into it (`names`, e.g.
/// `k_mesh.csv`), creates it, and returns it. Every command's `--out` is a folder; a path that
/// names an existing file, or ends in a file extension (the spelling of earlier versions'
/// `stiffness --out k.csv`), is refused with the folder to give instead.
///
/// # Errors
/// `--out` is an existing file or looks like a file name; the folder cannot be created.
pub fn out_folder(out: &Path, names: &str) -> Result<PathBuf> {
    if out.is_file() {
        anyhow::bail!(
            "--out {}: is a file; --out is the folder the command writes {names} into",
            out.display()
        );
    }
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if !out.is_dir() && FILE_EXTENSIONS.contains(&ext.as_str()) {
        let folder = out.with_extension("");
        anyhow::bail!(
            "--out {}: --out is a folder (the command writes {names} into it), not a .{ext} file; give e.g. --out {}",
            out.display(),
            folder.display()
        );
    }
    ensure_dir(out)?;
    Ok(out.to_path_buf())
}
