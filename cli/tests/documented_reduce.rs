//! The small case of a README command for `documented_commands` (its module doc says what each
//! command is reduced to and why): the words after `facegear` with their counts lowered.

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
        // 8: the loaded-TE study of several torques needs more than 6 positions.
        "stiffness" => set(args, "--positions", "8"),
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
        "bench" => set(args, "--steps", "4"),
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
