//! Tests of `cli::folder_outputs`.

use anyhow::{bail, Result};
use cli::folder_outputs::*;
use std::fs;
use std::path::Path;
use std::path::PathBuf;

/// Runs `facegear ARGS` in-process (the binary's own parser and commands).
fn facegear(args: &[&str]) -> Result<()> {
    use clap::Parser;
    let cli = cli::Cli::try_parse_from(std::iter::once("facegear").chain(args.iter().copied()))?;
    match cli.command {
        cli::Command::RegimeMap(a) => cli::commands::regime_map::run(a),
        cli::Command::Bifurcation(a) => cli::commands::bifurcation::run(a).map(|_| ()),
        other => bail!("not a command of this test: {other:?}"),
    }
}

/// The bundled synthetic table with smooth stress columns (normal force, root stresses,
/// contact pressure), so that the commands draw their stress pictures.
fn stress_table(dir: &Path) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = fs::read_to_string(root.join("examples/seed-helicopter-stiffness-synthetic.csv"))
        .expect("the synthetic table");
    let mut out = String::new();
    let mut header_seen = false;
    for line in text.lines() {
        if line.starts_with("# units:") {
            out += &format!("{line}, normal_force_n N, root_stress_pinion_pa Pa, root_stress_gear_pa Pa, max_contact_pressure_pa Pa\n");
        } else if line.starts_with('#') {
            out += &format!("{line}\n");
        } else if !header_seen {
            header_seen = true;
            out += &format!("{line},normal_force_n,root_stress_pinion_pa,root_stress_gear_pa,max_contact_pressure_pa\n");
        } else {
            let phi: f64 = line
                .split(',')
                .next()
                .and_then(|v| v.parse().ok())
                .expect("phase");
            let w = 1.4e4 * (1.0 + 0.1 * (std::f64::consts::TAU * phi).sin());
            out += &format!(
                "{line},{w:?},{:?},{:?},{:?}\n",
                3e4 * w,
                2.5e4 * w,
                1e7 * w.sqrt()
            );
        }
    }
    let path = dir.join("stress_table.csv");
    fs::write(&path, out).expect("write the stress table");
    path
}

/// The names in `dir` (the lock and hidden temporaries left out).
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .expect("read dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    v.sort();
    v
}

/// `regime-map` and `bifurcation` write nothing outside their list, in every colouring; and
/// `--force` leaves no file of the run before: the stress pictures of a map coloured by
/// the root stress are gone after a map coloured by class, and a sweep replacing a map (or
/// a sweep on a table with stresses) leaves none of its files.
#[test]
fn force_removes_every_file_a_command_wrote_and_nothing_is_written_outside_the_list() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let table = stress_table(tmp.path());
    let synthetic = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/seed-helicopter-stiffness-synthetic.csv");
    let cfg = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/seed-helicopter.toml");
    let (cfg, table, synthetic) = (
        cfg.to_str().expect("utf-8"),
        table.to_str().expect("utf-8").to_string(),
        synthetic.to_str().expect("utf-8"),
    );
    let dir = tmp.path().join("out");
    let out = dir.to_str().expect("utf-8");
    // Short runs: the test is about the files, not the labels.
    let short = [
        "--transient-periods",
        "30",
        "--max-transient-periods",
        "30",
        "--record-periods",
        "10",
    ];
    let map = |table: &str, colour: &str, extra: &[&str]| {
        let mut a = vec![
            "regime-map",
            "--config",
            cfg,
            "--table",
            table,
            "--x",
            "speed-rpm",
            "--x-from",
            "6000",
            "--x-to",
            "7000",
            "--x-steps",
            "2",
            "--y",
            "pinion-support-stiffness",
            "--y-from",
            "8e8",
            "--y-to",
            "1e9",
            "--y-steps",
            "2",
            "--colour-by",
            colour,
            "--out",
            out,
        ];
        a.extend(short);
        a.extend(extra);
        facegear(&a).expect("regime-map");
    };
    let map_files = REGIME_MAP_OUTPUTS.files();
    map(&table, "dynamic-root-stress", &[]);
    let first = listing(&dir);
    for f in [
        "regime_map_dynamic_root_stress_pinion.png",
        "regime_map_dynamic_factor.svg",
    ] {
        assert!(first.contains(&f.to_string()), "{f}: {first:?}");
    }
    map(&table, "dynamic-contact-pressure", &["--force"]);
    let second = listing(&dir);
    assert!(second.contains(&"regime_map_dynamic_contact_pressure.png".to_string()));
    assert!(
        !second.iter().any(|f| f.contains("root_stress")),
        "the root-stress pictures of the run before are gone: {second:?}"
    );
    for f in first.iter().chain(&second) {
        assert!(
            map_files.contains(f),
            "regime-map wrote {f}, not in REGIME_MAP_OUTPUTS"
        );
    }
    map(synthetic, "class", &["--force"]);
    let third = listing(&dir);
    assert!(!third.iter().any(|f| f.contains("pressure")), "{third:?}");

    // A sweep into the map's folder: refused without --force, and with it no map file is left.
    let sweep = |table: &str, extra: &[&str]| {
        let mut a = vec![
            "bifurcation",
            "--config",
            cfg,
            "--table",
            table,
            "--param",
            "speed-rpm",
            "--from",
            "6000",
            "--to",
            "7000",
            "--steps",
            "2",
            "--out",
            out,
        ];
        a.extend(short);
        a.extend(extra);
        facegear(&a)
    };
    let refused = sweep(&table, &[]).expect_err("a map folder without --force");
    assert!(
        format!("{refused:#}").contains("holds a regime map"),
        "{refused:#}"
    );
    sweep(&table, &["--force"]).expect("bifurcation --force");
    let swept = listing(&dir);
    let sweep_files = SWEEP_OUTPUTS.files();
    assert!(
        swept.contains(&"dynamic_stress.png".to_string()),
        "{swept:?}"
    );
    for f in &swept {
        assert!(
            sweep_files.contains(f),
            "bifurcation left or wrote {f}, not in SWEEP_OUTPUTS"
        );
    }
    // A sweep on a table without stresses draws no stress picture, and --force removed the
    // one before.
    sweep(synthetic, &["--force"]).expect("bifurcation --force");
    assert!(!listing(&dir).contains(&"dynamic_stress.png".to_string()));
    // And a map replacing the sweep leaves none of the sweep's files.
    map(&table, "class", &["--force"]);
    for f in listing(&dir) {
        assert!(map_files.contains(&f), "{f} left beside the map");
    }
}
