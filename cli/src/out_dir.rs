//! An output folder owned by one run: the lock file `.facegear.lock` that a command holds while it
//! writes into a folder.
//!
//! The lock is a file created with `create_new` (atomic: of two runs that try at once, exactly
//! one creates it). It holds the owner's pid, the owner's start time (field 22 of
//! `/proc/<pid>/stat`, clock ticks since boot, so that a recycled pid is not taken for the owner)
//! and the owner's command line. A second run into the folder is refused with that pid and
//! command. A lock whose owner is gone (a run killed with `kill -9`, a node that lost power) is
//! stale: the next run says so and takes it over. The lock is removed when the run ends, on
//! success and on error.
//!
//! Staleness is decided through `/proc`; where there is no `/proc` (not Linux), a lock is taken
//! as held and the message says which file to delete once no run is left.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// The lock file's name inside an output folder.
pub const LOCK_FILE: &str = ".facegear.lock";

/// The holder of an output folder; dropping it removes the lock file.
#[derive(Debug)]
pub struct OutDirLock {
    path: PathBuf,
    text: String,
}

/// What a lock file says about its owner.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Owner {
    /// The owner's process id.
    pub pid: u32,
    /// Its start time in clock ticks after boot (`/proc/PID/stat` field 22), which tells a
    /// recycled pid from the owner; `None` where /proc cannot say.
    pub start_ticks: Option<u64>,
    /// Its command line.
    pub command: String,
}

impl Owner {
    fn me() -> Owner {
        let pid = std::process::id();
        Owner {
            pid,
            start_ticks: start_ticks(pid),
            command: std::env::args().collect::<Vec<_>>().join(" "),
        }
    }

    /// The lock file's text: `pid`, `start` and `command` lines.
    pub fn to_text(&self) -> String {
        format!(
            "pid {}\nstart {}\ncommand {}\n",
            self.pid,
            self.start_ticks.map(|t| t.to_string()).unwrap_or_default(),
            self.command
        )
    }

    /// Parses a lock file; `None` when it is not one (empty, cut, or foreign).
    pub fn parse(text: &str) -> Option<Owner> {
        let mut pid = None;
        let mut start_ticks = None;
        let mut command = String::new();
        for line in text.lines() {
            if let Some(v) = line.strip_prefix("pid ") {
                pid = v.trim().parse().ok();
            } else if let Some(v) = line.strip_prefix("start ") {
                start_ticks = v.trim().parse().ok();
            } else if let Some(v) = line.strip_prefix("command ") {
                command = v.to_string();
            }
        }
        Some(Owner {
            pid: pid?,
            start_ticks,
            command,
        })
    }

    /// Whether the owner still runs: its pid exists and (where known) started at the same tick.
    fn alive(&self) -> bool {
        if !Path::new("/proc/self").exists() {
            return true; // no /proc: cannot tell, so the lock holds
        }
        if !Path::new(&format!("/proc/{}", self.pid)).exists() {
            return false;
        }
        match (self.start_ticks, start_ticks(self.pid)) {
            (Some(a), Some(b)) => a == b,
            _ => true,
        }
    }
}

/// Field 22 (`starttime`) of `/proc/<pid>/stat`: the process's start, in clock ticks since boot.
pub fn start_ticks(pid: u32) -> Option<u64> {
    let stat = fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: count after the last ')'.
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(19)?.parse().ok()
}

/// The lock's text staged under a name of this process; removed on every return.
struct Staged(PathBuf);

impl Drop for Staged {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.0);
    }
}

impl OutDirLock {
    /// Creates `dir` (and its parents) and takes its lock.
    ///
    /// # Errors
    /// The folder cannot be created, or another live run holds it (the error gives its pid, its
    /// command and the lock file).
    pub fn acquire(dir: &Path) -> Result<OutDirLock> {
        crate::io::ensure_dir(dir)?;
        let path = dir.join(LOCK_FILE);
        let me = Owner::me();
        let text = me.to_text();
        // The lock appears complete or not at all: its text is written to a file of this
        // process first and then hard-linked to the lock's name, which fails when the name
        // exists (so a second run never reads a lock that is still being written).
        let staged = Staged(dir.join(format!(".facegear.lock.{}.staged", std::process::id())));
        fs::write(&staged.0, text.as_bytes())
            .and_then(|_| fs::File::open(&staged.0).and_then(|f| f.sync_all()))
            .with_context(|| format!("writing the lock {}", staged.0.display()))?;
        // Two rounds: the second follows the removal of a stale lock.
        for _ in 0..2 {
            match fs::hard_link(&staged.0, &path) {
                Ok(()) => {
                    remove_stale_temporaries(dir);
                    return Ok(OutDirLock { path, text });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let held = fs::read_to_string(&path).unwrap_or_default();
                    match Owner::parse(&held) {
                        Some(owner) if owner.alive() => bail!(
                            "{} is in use by another facegear run (pid {}: `{}`); wait for it to \
                             end or choose another output folder (delete {} only if that process \
                             is not a facegear run)",
                            dir.display(),
                            owner.pid,
                            owner.command,
                            path.display()
                        ),
                        Some(owner) => {
                            eprintln!(
                                "note: {}: taking over the stale lock of pid {} (`{}`), which no longer runs",
                                dir.display(),
                                owner.pid,
                                owner.command
                            );
                            take_stale(&path, &held)?;
                        }
                        None if held.is_empty() && lock_is_fresh(&path) => bail!(
                            "{} is being locked by another facegear run at this moment; choose another output folder or retry",
                            dir.display()
                        ),
                        None => {
                            eprintln!(
                                "note: {}: taking over a lock file that names no process ({})",
                                dir.display(),
                                path.display()
                            );
                            take_stale(&path, &held)?;
                        }
                    }
                }
                Err(e) => {
                    return Err(e).with_context(|| format!("creating the lock {}", path.display()))
                }
            }
        }
        bail!(
            "{}: another run took the folder's lock while this one removed a stale lock; choose another output folder or retry",
            dir.display()
        )
    }
}

/// The pid in the name of a hidden temporary file that facegear's atomic writers leave when
/// killed between write and rename: `.NAME.tmp-PID.EXT` (cli), `.NAME.PID.tmp` (geometry,
/// dynamics), `.NAME.tmpPID` (fem).
pub fn temporary_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    if let Some(i) = rest.rfind(".tmp-") {
        let digits: String = rest[i + 5..]
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        return digits.parse().ok();
    }
    if let Some(stem) = rest.strip_suffix(".tmp") {
        return stem.rsplit('.').next()?.parse().ok();
    }
    let i = rest.rfind(".tmp")?;
    rest[i + 4..].parse().ok()
}

/// Removes the temporaries of dead writers in `dir` (a run killed between write and rename),
/// saying which; the temporaries of live processes are left alone. Taking a folder's lock does
/// it; a command that writes files into a folder it does not lock (`stiffness`, whose folder
/// may be a locked `run`'s) calls it before writing.
pub fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_pid(&name) else {
            continue;
        };
        let dead = Path::new("/proc/self").exists() && !Path::new(&format!("/proc/{pid}")).exists();
        if dead && fs::remove_file(e.path()).is_ok() {
            eprintln!(
                "note: removed {}, left by process {pid} that no longer runs",
                e.path().display()
            );
        }
    }
}

/// A lock file written less than a second ago (its owner may still be writing its pid).
fn lock_is_fresh(path: &Path) -> bool {
    fs::metadata(path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.elapsed().ok())
        .is_some_and(|age| age.as_secs_f64() < 1.0)
}

/// Removes a stale lock whose text was `held`, unless another run replaced it in the meantime.
///
/// The lock is first renamed to a name of this process (atomic: of two runs that take over the
/// same stale lock, one renames it); the renamed file is removed if it still says `held`, and put
/// back otherwise (it was a live run's fresh lock).
fn take_stale(path: &Path, held: &str) -> Result<()> {
    let aside = path.with_file_name(format!("{LOCK_FILE}.stale-{}", std::process::id()));
    match fs::rename(path, &aside) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => {
            return Err(e).with_context(|| format!("moving the stale lock {}", path.display()))
        }
    }
    let now = fs::read_to_string(&aside).unwrap_or_default();
    if now != held {
        // Someone's fresh lock: restore it if its place is still free.
        let _ = fs::hard_link(&aside, path);
    }
    fs::remove_file(&aside).with_context(|| format!("removing {}", aside.display()))
}

impl Drop for OutDirLock {
    fn drop(&mut self) {
        // Remove only our own lock (a user may have deleted and another run re-taken it).
        if fs::read_to_string(&self.path).is_ok_and(|t| t == self.text) {
            let _ = fs::remove_file(&self.path);
        }
    }
}
