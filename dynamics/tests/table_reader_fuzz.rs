//! The stiffness-table reader fuzzed (issue 13): arbitrary bytes and mutated valid tables give
//! a table that passes [`StiffnessTable::validate`] or an error naming the file — never a panic
//! or a hang. 1500 + 1500 cases, about a second in release mode.

use dynamics::StiffnessTable;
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

/// The bundled synthetic table as the writer prints it, cut to 12 rows (short, so that one
/// mutation of a few bytes is a large share of the file).
fn valid() -> String {
    let full = dynamics::samples::SyntheticMeshStiffness::bundled_example()
        .table()
        .expect("valid synthetic table");
    let n = 12;
    let t = StiffnessTable::new(
        full.meta.clone(),
        full.mesh_phase[..n].to_vec(),
        full.k_mesh_n_per_m[..n].to_vec(),
        None,
        vec![],
    )
    .expect("a prefix of a valid table is valid");
    t.to_csv_string()
}

/// What a table that was read must satisfy.
fn check(t: &StiffnessTable, name: &str) -> Result<(), TestCaseError> {
    prop_assert!(t.validate(name).is_ok(), "{:?}", t.validate(name));
    prop_assert!(t.mesh_phase.len() >= 2);
    prop_assert!(t.k_mesh_n_per_m.iter().all(|k| k.is_finite() && *k > 0.0));
    Ok(())
}

proptest! {
    #![proptest_config(cases(1500))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let text = String::from_utf8_lossy(&bytes);
        match StiffnessTable::from_csv_str(&text, "fuzz.csv") {
            Ok(t) => check(&t, "fuzz.csv")?,
            Err(e) => prop_assert!(e.to_string().contains("fuzz.csv"), "{}", e),
        }
    }

    /// One to three edits of a valid table (a byte replaced, inserted or deleted, or a line
    /// repeated or dropped): a valid table or an error naming the file.
    #[test]
    fn mutated_valid_tables_never_panic(
        edits in proptest::collection::vec((0usize..4000, any::<u8>(), 0u8..5), 1..4)
    ) {
        let mut bytes = valid().into_bytes();
        for (at, byte, op) in edits {
            let i = at % bytes.len().max(1);
            match op {
                0 if !bytes.is_empty() => bytes[i] = byte,
                1 => bytes.insert(i.min(bytes.len()), byte),
                2 if !bytes.is_empty() => {
                    bytes.remove(i);
                }
                _ => {
                    let text = String::from_utf8_lossy(&bytes).into_owned();
                    let mut lines: Vec<&str> = text.lines().collect();
                    if lines.is_empty() {
                        continue;
                    }
                    let j = at % lines.len();
                    if op == 3 {
                        lines.insert(j, lines[j]);
                    } else {
                        lines.remove(j);
                    }
                    bytes = (lines.join("\n") + "\n").into_bytes();
                }
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        match StiffnessTable::from_csv_str(&text, "mutated.csv") {
            Ok(t) => check(&t, "mutated.csv")?,
            Err(e) => prop_assert!(e.to_string().contains("mutated.csv"), "{}", e),
        }
    }
}

#[test]
fn the_base_of_the_mutations_is_read_back_unchanged() {
    let text = valid();
    let t = StiffnessTable::from_csv_str(&text, "valid.csv").expect("valid");
    assert_eq!(t.mesh_phase.len(), 12);
    assert_eq!(t.to_csv_string(), text);
}
