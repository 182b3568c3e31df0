//! The small case of a README command for `documented_commands` (its module doc says what each
//! command is reduced to and why): the words after `facegear` with their counts lowered, and the
//! scratch copy of `examples/` with coarser FE meshes.

use std::path::Path;

use crate::coarse_seed::COARSE_FEM_KEYS;

/// Sets `flag` to `value` (added when missing).
fn set(args: &mut Vec<String>, flag: &str, value: &str) {
    match args.iter().position(|a| a == flag) {
        Some(i) if i + 1 < args.len() => args[i + 1] = value.to_string(),
        _ => {
            args.push(flag.to_string());
            args.push(value.to_string());
        }
    }
}

/// A `FROM:TO:COUNT` grid flag reduced to its two ends (`FROM:TO:2`).
fn two_values(args: &mut [String], flag: &str) {
    if let Some(i) = args.iter().position(|a| a == flag) {
        if let Some((range, _)) = args.get(i + 1).and_then(|v| v.rsplit_once(':')) {
            args[i + 1] = format!("{range}:2");
        }
    }
}

/// A comma-separated list flag cut to its last two values where it has more.
fn last_two(args: &mut [String], flag: &str) {
    if let Some(i) = args.iter().position(|a| a == flag) {
        if let Some(v) = args.get(i + 1) {
            let values: Vec<&str> = v.split(',').collect();
            if values.len() > 2 {
                args[i + 1] = values[values.len() - 2..].join(",");
            }
        }
    }
}

/// Lowers the count `flag` to at most `max` where it is given.
fn at_most(args: &mut [String], flag: &str, max: usize) {
    if let Some(i) = args.iter().position(|a| a == flag) {
        if let Some(v) = args.get(i + 1).and_then(|v| v.parse::<usize>().ok()) {
            args[i + 1] = v.min(max).to_string();
        }
    }
}

/// The small case of a command (the module doc says why each is reduced as it is); `args` are
/// the words after `facegear`.
pub(crate) fn reduce(args: &mut Vec<String>) {
    let Some(cmd) = args.first().cloned() else {
        return;
    };
    match cmd.as_str() {
        "run" => {
            set(args, "--positions", "4");
            set(args, "--steps", "3");
            set(args, "--starts", "1");
        }
        // 8: the loaded-TE study of several torques needs more than 6 positions. A list of more
        // than two torques is cut to its last two: still a study over load (the LTE summary,
        // its plot, the least p-p), and the tables later commands read (400 N·m) are among them.
        "stiffness" => {
            set(args, "--positions", "8");
            last_two(args, "--torque-n-m");
        }
        // Two branches: the branch shot at `--from` and the one switched onto at its first
        // period doubling (branch switching still runs; the default 4 doubles the cost).
        "continue" => {
            if args.iter().any(|a| a == "--max-branches") {
                at_most(args, "--max-branches", 2);
            } else {
                set(args, "--max-branches", "2");
            }
        }
        "float-equilibrium" => set(args, "--positions", "8"),
        "bifurcation" => at_most(args, "--steps", 3),
        "regime-map" => {
            at_most(args, "--x-steps", 3);
            at_most(args, "--y-steps", 2);
            // The curves continue each row's branch over the whole x range: over the run's
            // 1000–12000 rpm that is many folds and tens of minutes (1000–2500 rpm: 116 s), so a
            // speed range wider than 1500 rpm is cut to its first 500 rpm (27 s; the curves'
            // numbers are checked by regime_map_cli and the dynamics tests; here the command is
            // run as written).
            let speed_x = args
                .iter()
                .position(|a| a == "--x")
                .is_some_and(|i| args.get(i + 1).is_some_and(|v| v == "speed-rpm"));
            if speed_x && args.iter().any(|a| a == "--curves") {
                let value = |flag: &str| {
                    args.iter()
                        .position(|a| a == flag)
                        .and_then(|i| args.get(i + 1))
                        .and_then(|v| v.parse::<f64>().ok())
                };
                if let (Some(from), Some(to)) = (value("--x-from"), value("--x-to")) {
                    if to - from > 1500.0 {
                        set(args, "--x-to", &format!("{}", from + 500.0));
                    }
                }
            }
        }
        // 4 sweep values and a 3 × 2 map (its 24 × 8 is 20 s of CI); the fixed single-core
        // timing stays.
        "bench" => {
            set(args, "--steps", "4");
            set(args, "--map-x-steps", "3");
            set(args, "--map-y-steps", "2");
        }
        // 2 × 2 cells at 8 positions (the loaded TE's harmonics need more than 6); the FE
        // compliance, computed once, is unchanged.
        "relief-map" => {
            two_values(args, "--amount-m");
            two_values(args, "--start-diameter-m");
            set(args, "--positions", "8");
        }
        _ => {}
    }
}

/// The comment that marks a [`COARSE_FEM_KEYS`] line in a scratch copy.
const COARSE_MARK: &str = "coarse mesh of the README-commands test";

/// `examples/` copied into `to`: each `.toml` with its `[fem]` counts set as [`COARSE_FEM_KEYS`]
/// says (comments and order kept, each line set marked), everything else linked.
pub(crate) fn copy_examples(to: &Path) {
    std::fs::create_dir(to).expect("examples folder");
    for entry in std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples"))
        .expect("examples/")
    {
        let path = entry.expect("entry").path();
        let target = to.join(path.file_name().expect("a name"));
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            std::os::unix::fs::symlink(&path, &target).expect("link");
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("example config");
        let mut doc: toml_edit::DocumentMut = text.parse().expect("example TOML");
        let fem = doc
            .entry("fem")
            .or_insert_with(toml_edit::table)
            .as_table_mut()
            .expect("[fem] is a table");
        for (key, coarse) in COARSE_FEM_KEYS {
            let value = match fem.get(key).and_then(|v| v.as_integer()) {
                Some(set) if (set + 1) / 2 > coarse => (set + 1) / 2,
                Some(set) if set <= coarse => continue,
                _ => coarse,
            };
            let mut item = toml_edit::value(value);
            if let Some(v) = item.as_value_mut() {
                v.decor_mut().set_suffix(format!("  # {COARSE_MARK}"));
            }
            fem.insert(key, item);
        }
        std::fs::write(&target, doc.to_string()).expect("copied config");
    }
}

/// A config a README `sed`/`printf` line wrote from a scratch copy, with each marked
/// [`COARSE_FEM_KEYS`] line dropped whose key the README line set itself (the line
/// `sed '/^\[fem\]$/a face_width_elements = 4' …` inserts beside the copy's own): the README's
/// value stands, as in the repository, and the file stays valid TOML.
pub(crate) fn drop_shadowed_coarse_keys(path: &Path) {
    let Ok(text) = std::fs::read_to_string(path) else {
        return;
    };
    let key = |l: &str| l.split('=').next().unwrap_or("").trim().to_string();
    let set: std::collections::HashSet<String> = text
        .lines()
        .filter(|l| l.contains('=') && !l.contains(COARSE_MARK))
        .map(key)
        .collect();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| !(l.contains(COARSE_MARK) && set.contains(&key(l))))
        .collect();
    if kept.len() != text.lines().count() {
        std::fs::write(path, kept.join("\n") + "\n").expect("rewrite the config");
    }
}
