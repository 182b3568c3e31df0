//! The one atomic file write of the workspace: every crate that writes a file (the geometry's
//! STL and CSV exports, the FE's VTK and CalculiX decks, the stiffness table, the CLI's outputs)
//! writes through [`write_atomic`], so a reader never sees a half-written file and a run killed
//! mid-write leaves the previous file intact.
//!
//! ```text
//! path = DIR/NAME.EXT   →   temporary DIR/.NAME.EXT.tmp-PID.EXT, written, synced, renamed to path
//! ```
//!
//! The temporary keeps the final extension, so writers that pick a format by extension (the
//! PNG encoder) can write to [`temp_sibling`] themselves and rename. A temporary whose process
//! has died is recognised by its `.tmp-PID` part and removed by the CLI's next run into the
//! folder.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{GeometryError, Result};

/// The temporary sibling a file is written to before it is renamed into place:
/// `a.png` → `.a.png.tmp-<pid>.png` (same folder, so the rename stays on one file system).
pub fn temp_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_string());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}{ext}", std::process::id()))
}

/// Writes `bytes` to `path` atomically: creates the folder as needed, writes and syncs the
/// [`temp_sibling`], then renames it onto `path`. On failure the temporary is removed.
///
/// # Errors
/// [`GeometryError::Write`] naming the file (folder not creatable, disk full, rename refused).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let err = |source| GeometryError::Write {
        file: path.display().to_string(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(err)?;
    }
    let tmp = temp_sibling(path);
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp); // no hidden temporary left behind
    }
    written.map_err(err)
}
