//! The readers of a sweep folder (`--resume` and `merge`: [`cli::sweep_check::check_folder`],
//! [`cli::commands::bifurcation::read_sweep`] and `read_record`) fuzzed (issue 13): arbitrary
//! bytes and mutated copies of a real sweep folder give a verdict or an error naming the file —
//! never a panic or a hang — and whatever `check_folder` keeps is consistent: every kept value
//! on the grid, its one regimes row, `record_periods` points for a successful value.
//!
//! The base folder `cli/tests/data/sweep3/` was written by `facegear bifurcation --config
//! examples/seed-helicopter.toml --table examples/seed-helicopter-stiffness-synthetic.csv
//! --param speed-rpm --from 5000 --to 11000 --steps 3 --transient-periods 150
//! --record-periods 4` (data files only). 600 + 600 + 300 cases, a few seconds.

use std::path::Path;

use proptest::prelude::*;

/// The cases of each property: `default` in CI, `PROPTEST_CASES` for a longer run
/// (`PROPTEST_CASES=200000 cargo test --release …`).
fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    ProptestConfig::with_cases(n)
}

use cli::commands::bifurcation::{read_record, read_sweep};
use cli::sweep_check::check_folder;

const FILES: [(&str, &str); 4] = [
    ("regimes.csv", include_str!("data/sweep3/regimes.csv")),
    (
        "bifurcation.csv",
        include_str!("data/sweep3/bifurcation.csv"),
    ),
    (
        "final_states.csv",
        include_str!("data/sweep3/final_states.csv"),
    ),
    ("sweep.json", include_str!("data/sweep3/sweep.json")),
];
const GRID: [f64; 3] = [5000.0, 8000.0, 11000.0];
const RECORD_PERIODS: usize = 4;

/// Writes the base folder into `dir` with file `which` replaced by `bytes`.
fn folder(dir: &Path, which: usize, bytes: &[u8]) {
    for (i, (name, text)) in FILES.iter().enumerate() {
        let content = if i == which { bytes } else { text.as_bytes() };
        std::fs::write(dir.join(name), content).expect("write the fuzzed folder");
    }
}

/// Runs every reader on `dir` and checks what `check_folder` keeps.
fn read_all(dir: &Path) -> Result<(), TestCaseError> {
    let shown = dir.display().to_string();
    match check_folder(dir, &GRID, &[0, 1, 2], RECORD_PERIODS) {
        Ok(c) => {
            prop_assert!(c.done.keys().all(|&i| i < GRID.len()));
            prop_assert!(c.done.keys().all(|i| !c.untrusted.contains_key(i)));
            prop_assert_eq!(c.kept.regimes.len(), c.done.len());
            let ok_values = c.kept.regimes.iter().filter(|r| r.error.is_empty()).count();
            prop_assert_eq!(c.kept.bifurcation.len(), RECORD_PERIODS * ok_values);
            prop_assert_eq!(c.kept.final_states.len(), ok_values);
            prop_assert!(c
                .kept
                .bifurcation
                .iter()
                .all(|(p, _attractor, l)| GRID.contains(p) && l.is_finite()));
        }
        Err(e) => prop_assert!(format!("{e:#}").contains(&shown), "{:#}", e),
    }
    if let Err(e) = read_sweep(dir) {
        prop_assert!(format!("{e:#}").contains(&shown), "{:#}", e);
    }
    if let Err(e) = read_record(dir) {
        prop_assert!(format!("{e:#}").contains(&shown), "{:#}", e);
    }
    Ok(())
}

/// One to three edits of `text`: a byte replaced, inserted or deleted, a line repeated or
/// dropped, or the file cut (a kill).
fn mutate(text: &str, edits: &[(usize, u8, u8)]) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for &(at, byte, op) in edits {
        let i = at % bytes.len().max(1);
        match op {
            0 if !bytes.is_empty() => bytes[i] = byte,
            1 => bytes.insert(i.min(bytes.len()), byte),
            2 if !bytes.is_empty() => {
                bytes.remove(i);
            }
            3 | 4 => {
                let t = String::from_utf8_lossy(&bytes).into_owned();
                let mut lines: Vec<&str> = t.lines().collect();
                if !lines.is_empty() {
                    let j = at % lines.len();
                    if op == 3 {
                        lines.insert(j, lines[j]);
                    } else {
                        lines.remove(j);
                    }
                }
                bytes = (lines.join("\n") + "\n").into_bytes();
            }
            _ => bytes.truncate(i),
        }
    }
    bytes
}

proptest! {
    #![proptest_config(cases(600))]

    #[test]
    fn arbitrary_bytes_in_a_sweep_file_never_panic(
        which in 0usize..4,
        bytes in proptest::collection::vec(any::<u8>(), 0..600),
    ) {
        let tmp = tempfile::tempdir().expect("temp dir");
        folder(tmp.path(), which, &bytes);
        read_all(tmp.path())?;
    }

    #[test]
    fn mutated_sweep_files_never_panic(
        which in 0usize..4,
        edits in proptest::collection::vec((0usize..4000, any::<u8>(), 0u8..6), 1..4),
    ) {
        let tmp = tempfile::tempdir().expect("temp dir");
        folder(tmp.path(), which, &mutate(FILES[which].1, &edits));
        read_all(tmp.path())?;
    }
}

proptest! {
    #![proptest_config(cases(300))]

    /// The config file's entry point ([`config::ConfigFile::read`]) on arbitrary bytes
    /// and on mutated bundled configs: a config or an error naming the file.
    #[test]
    fn config_files_never_panic(
        arbitrary in any::<bool>(),
        bytes in proptest::collection::vec(any::<u8>(), 0..400),
        edits in proptest::collection::vec((0usize..20_000, any::<u8>(), 0u8..6), 1..4),
    ) {
        let tmp = tempfile::tempdir().expect("temp dir");
        let path = tmp.path().join("fuzz.toml");
        let content = if arbitrary {
            bytes
        } else {
            mutate(include_str!("../../examples/seed-helicopter.toml"), &edits)
        };
        std::fs::write(&path, content).expect("write the fuzzed config");
        if let Err(e) = config::ConfigFile::read(&path) {
            prop_assert!(format!("{e:#}").contains("fuzz.toml"), "{:#}", e);
        }
    }
}

#[test]
fn the_base_folder_is_trusted_whole() {
    let tmp = tempfile::tempdir().expect("temp dir");
    folder(tmp.path(), usize::MAX, b"");
    let c = check_folder(tmp.path(), &GRID, &[0, 1, 2], RECORD_PERIODS).expect("readable");
    assert_eq!(c.done.len(), 3, "{:?}", c.untrusted);
    assert!(c.stray_lines.is_empty(), "{:?}", c.stray_lines);
    assert_eq!(c.kept.bifurcation.len(), 12);
    read_record(tmp.path()).expect("the record reads");
}
