//! The design reader (`Design::from_toml_str`, what every command reads its design sections
//! with) fuzzed (issue 13): arbitrary bytes and mutated copies of the bundled configs give a
//! design or an error naming the file — never a panic or a hang. 1000 + 1000 cases.

use geometry::Design;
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

const SEED: &str = include_str!("../../examples/seed-helicopter.toml");
const SPUR: &str = include_str!("../../examples/spur-validation.toml");

fn read(text: &str, name: &str) -> Result<(), TestCaseError> {
    if let Err(e) = Design::from_toml_str(text, name) {
        prop_assert!(e.to_string().contains(name), "{}", e);
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(1000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        read(&String::from_utf8_lossy(&bytes), "fuzz.toml")?;
    }

    /// One to three edits of a bundled config: a byte replaced, inserted or deleted, or a
    /// number replaced by an extreme one (0, −1, 1e308, nan, inf, a huge integer).
    #[test]
    fn mutated_bundled_configs_never_panic(
        spur in any::<bool>(),
        edits in proptest::collection::vec((0usize..20_000, any::<u8>(), 0u8..4, 0usize..7), 1..4)
    ) {
        let mut text = if spur { SPUR } else { SEED }.to_string();
        for (at, byte, op, which) in edits {
            let mut bytes = text.into_bytes();
            let i = at % bytes.len().max(1);
            match op {
                0 if !bytes.is_empty() => bytes[i] = byte,
                1 => bytes.insert(i.min(bytes.len()), byte),
                2 if !bytes.is_empty() => {
                    bytes.remove(i);
                }
                _ => {
                    // The value of the n-th `key = number` line.
                    let t = String::from_utf8_lossy(&bytes).into_owned();
                    let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
                    let numeric: Vec<usize> = (0..lines.len())
                        .filter(|&j| {
                            lines[j].split_once('=').is_some_and(|(_, v)| {
                                v.split('#').next().is_some_and(|v| v.trim().parse::<f64>().is_ok())
                            })
                        })
                        .collect();
                    if let Some(&j) = numeric.get(at % numeric.len().max(1)) {
                        let key = lines[j].split_once('=').map(|(k, _)| k.to_string()).unwrap_or_default();
                        let v = ["0", "-1", "1e308", "nan", "inf", "99999999999999999", "-0.0"][which];
                        lines[j] = format!("{key}= {v}");
                    }
                    bytes = (lines.join("\n") + "\n").into_bytes();
                }
            }
            text = String::from_utf8_lossy(&bytes).into_owned();
        }
        read(&text, "mutated.toml")?;
    }
}

#[test]
fn the_bases_of_the_mutations_are_valid_designs() {
    Design::from_toml_str(SEED, "seed").expect("the seed config is a valid design");
    Design::from_toml_str(SPUR, "spur").expect("the spur config is a valid design");
}
