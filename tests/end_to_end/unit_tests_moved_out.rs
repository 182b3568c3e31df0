//! The workspace's libraries compile once, for the binary and the tests alike: every member's
//! library and binary has `test = false` in its Cargo.toml, so `cargo test` never builds it a
//! second time in test mode (README, "build once"). A unit test left in a `src/` folder would then
//! never run, silently; this test refuses one, and a member whose library is tested in test mode
//! again.

use std::path::{Path, PathBuf};

/// The members with a library or binary of their own code (`tests/` itself holds none).
const MEMBERS: [&str; 6] = ["geometry", "table", "fem", "dynamics", "config", "cli"];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) => panic!("{}: {e}", dir.display()),
    };
    for entry in entries {
        let path = match entry {
            Ok(e) => e.path(),
            Err(e) => panic!("{}: {e}", dir.display()),
        };
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
}

/// The `[lib]` and `[[bin]]` sections of a manifest, each as its lines.
fn target_sections(manifest: &str) -> Vec<(String, Vec<String>)> {
    let mut sections = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            sections.push((line.to_string(), Vec::new()));
        } else if let Some((_, lines)) = sections.last_mut() {
            lines.push(line.to_string());
        }
    }
    sections
        .into_iter()
        .filter(|(h, _)| h == "[lib]" || h == "[[bin]]")
        .collect()
}

#[test]
fn no_library_keeps_unit_tests_and_none_is_built_in_test_mode() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for member in MEMBERS {
        let manifest_path = root.join(member).join("Cargo.toml");
        let manifest = match std::fs::read_to_string(&manifest_path) {
            Ok(t) => t,
            Err(e) => panic!("{}: {e}", manifest_path.display()),
        };
        let sections = target_sections(&manifest);
        assert!(
            sections.iter().any(|(h, _)| h == "[lib]"),
            "{}: no [lib] section",
            manifest_path.display()
        );
        for (header, lines) in &sections {
            assert!(
                lines.iter().any(|l| l.replace(' ', "") == "test=false"),
                "{}: {header} has no `test = false`, so cargo test compiles it again in test mode",
                manifest_path.display()
            );
        }
        let mut files = Vec::new();
        rust_files(&root.join(member).join("src"), &mut files);
        assert!(!files.is_empty(), "{member}/src has no Rust file");
        for file in files {
            let text = match std::fs::read_to_string(&file) {
                Ok(t) => t,
                Err(e) => panic!("{}: {e}", file.display()),
            };
            for (i, line) in text.lines().enumerate() {
                let t = line.trim();
                assert!(
                    !(t.starts_with("#[test]") || t.starts_with("#[cfg(test)]")),
                    "{}:{}: a unit test in a library that is never built in test mode \
                     (move it to {member}/tests/)",
                    file.display(),
                    i + 1
                );
            }
        }
    }
}
