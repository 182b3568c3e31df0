//! `facegear regime-map` through the binary: a cell runs the model at its own (x, y) (a row of
//! the map along the speed equals `bifurcation` at the same speeds, label and numbers), shards
//! merged and a resumed map with a corrupt, a cut and a missing row equal one uninterrupted run
//! byte for byte, a float axis from the tables' metadata, and the refusals (a folder holding the
//! map, x = y, a y value outside its range, a table without its float, a missing shard).
//!
//! The maps are small (6–8 cells, 150 + 50 periods on the synthetic table, well under a second
//! per cell).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_facegear"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

fn strings(a: &[&str]) -> Vec<String> {
    a.iter().map(|x| x.to_string()).collect()
}

const SPEEDS: [&str; 6] = ["--x-from", "5000", "--x-to", "11000", "--x-steps", "4"];
const PERIODS: [&str; 4] = ["--transient-periods", "150", "--record-periods", "50"];

/// A speed × mesh-damping map of 4 × 2 cells into `out`.
fn map(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a = strings(&[
        "regime-map",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
        "--x",
        "speed-rpm",
        "--y",
        "mesh-damping-ratio",
        "--y-from",
        "0.03",
        "--y-to",
        "0.06",
        "--y-steps",
        "2",
        "--out",
        &s(out),
    ]);
    a.extend(strings(&SPEEDS));
    a.extend(strings(&PERIODS));
    a.extend(strings(extra));
    a
}

fn run(args: &[String]) -> Output {
    Command::new(bin())
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

fn ok(args: &[String]) -> Output {
    let o = run(args);
    assert!(
        o.status.success(),
        "facegear {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn refused(args: &[String]) -> String {
    let o = run(args);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "exit code of {args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The data rows of a CSV as field vectors.
fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn a_row_of_the_map_is_the_bifurcation_sweep_at_the_same_values() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (m, b) = (tmp.path().join("map"), tmp.path().join("sweep"));
    // y = the config's own mesh damping ratio (0.03), one row: the cells must be the sweep's
    // values run with nothing else changed.
    let mut a = map(&m, &[]);
    let i = a.iter().position(|x| x == "--y-from").expect("y-from");
    a[i + 1] = "0.03".into();
    a[i + 3] = "0.03".into();
    a[i + 5] = "1".into();
    ok(&a);
    let mut sweep = strings(&[
        "bifurcation",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
        "--param",
        "speed-rpm",
        "--from",
        "5000",
        "--to",
        "11000",
        "--steps",
        "4",
        "--out",
        &s(&b),
    ]);
    sweep.extend(strings(&PERIODS));
    ok(&sweep);
    let config = read(&root().join("examples/seed-helicopter.toml"));
    assert!(
        config.contains("mesh_damping_ratio = 0.03"),
        "the test assumes the seed's mesh damping ratio is 0.03"
    );
    let cells = rows(&read(&m.join("regime_map.csv")));
    let regimes = rows(&read(&b.join("regimes.csv")));
    assert_eq!(cells.len(), 4);
    assert_eq!(regimes.len(), 4);
    let header = read(&b.join("regimes.csv"));
    let cols: Vec<&str> = header.lines().next().expect("header").split(',').collect();
    let col = |name: &str| cols.iter().position(|c| *c == name).expect(name);
    for (c, r) in cells.iter().zip(&regimes) {
        // x, the label, and λ_rms and the contact loss to the last bit.
        let num = |t: &str| t.parse::<f64>().unwrap_or_else(|e| panic!("`{t}`: {e}"));
        assert_eq!(num(&c[1]), num(&r[col("param")]));
        assert_eq!(c[3], r[col("motion")], "label at {} rpm", c[1]);
        assert_eq!(
            num(&c[8]),
            num(&r[col("lambda_rms_m")]),
            "λ_rms at {} rpm",
            c[1]
        );
        assert_eq!(
            num(&c[6]),
            num(&r[col("contact_loss_fraction")]),
            "at {} rpm",
            c[1]
        );
    }
    // The damping moves the motion: a map over two dampings does not repeat its rows.
    let two = tmp.path().join("two");
    ok(&map(&two, &[]));
    let cells = rows(&read(&two.join("regime_map.csv")));
    assert_eq!(cells.len(), 8);
    assert_ne!(
        cells[0][8], cells[4][8],
        "ζ_m = 0.03 and 0.06 give the same λ_rms"
    );
    for f in ["map.json", "regime_map.png", "regime_map.svg"] {
        assert!(two.join(f).exists(), "{f} missing");
    }
}

#[test]
fn shards_merged_and_a_repaired_resume_equal_one_run() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let whole = tmp.path().join("whole");
    ok(&map(&whole, &[]));
    let reference = read(&whole.join("regime_map.csv"));
    // Three shards (cells interleave over both axes), merged.
    let shards: Vec<PathBuf> = (0..3).map(|i| tmp.path().join(format!("s{i}"))).collect();
    for (i, d) in shards.iter().enumerate() {
        ok(&map(d, &["--shard", &format!("{i}/3")]));
    }
    let merged = tmp.path().join("merged");
    let mut m = vec!["merge".to_string()];
    m.extend(shards.iter().map(|d| s(d)));
    m.extend(strings(&["--out", &s(&merged)]));
    ok(&m);
    assert_eq!(read(&merged.join("regime_map.csv")), reference);
    assert_eq!(
        read(&merged.join("map.json")),
        read(&whole.join("map.json"))
    );
    // A shard missing: refused, naming the cells.
    let mut partial = vec!["merge".to_string(), s(&shards[0]), s(&shards[1])];
    partial.extend(strings(&["--out", &s(&tmp.path().join("partial"))]));
    let e = refused(&partial);
    assert!(e.contains("cells are in none of the shards"), "{e}");
    // A resumed map: one row corrupt, one missing, the last cut by a kill.
    let resumed = tmp.path().join("resumed");
    ok(&map(&resumed, &[]));
    let text = read(&resumed.join("regime_map.csv"));
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[2] = lines[2].replacen(',', ",12x4.5,", 1);
    lines.remove(4);
    let last = lines.pop().expect("a last row");
    let mut broken = lines.join("\n");
    broken.push('\n');
    broken.push_str(&last[..last.len() / 2]);
    std::fs::write(resumed.join("regime_map.csv"), broken).expect("write");
    let e = refused(&map(&resumed, &[]));
    assert!(e.contains("pass --resume"), "{e}");
    let o = ok(&map(&resumed, &["--resume"]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("cannot be trusted")
            && err.contains("line 3")
            && err.contains("cut by a kill"),
        "{err}"
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("8 cells (3 run now)"), "{out}");
    assert_eq!(read(&resumed.join("regime_map.csv")), reference);
}

#[test]
fn a_float_axis_from_the_tables_and_the_refusals() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let synthetic = read(&root().join("examples/seed-helicopter-stiffness-synthetic.csv"));
    assert!(!synthetic.contains("float_offset_m"));
    let t0 = tmp.path().join("t0.csv");
    let t1 = tmp.path().join("t1.csv");
    std::fs::write(&t0, format!("# float_offset_m: 0\n{synthetic}")).expect("write");
    std::fs::write(&t1, format!("# float_offset_m: 1e-4\n{synthetic}")).expect("write");
    let base = |out: &Path, tables: &str| {
        let mut a = strings(&[
            "regime-map",
            "--config",
            &s(&root().join("examples/seed-helicopter.toml")),
            "--tables",
            tables,
            "--x",
            "speed-rpm",
            "--out",
            &s(out),
        ]);
        a.extend(strings(&SPEEDS));
        a.extend(strings(&PERIODS));
        a
    };
    let out = tmp.path().join("floats");
    ok(&base(&out, &format!("{}, {}", s(&t1), s(&t0))));
    let text = read(&out.join("regime_map.csv"));
    assert!(
        text.starts_with("cell,speed_rpm,float_offset_m,motion,"),
        "{text}"
    );
    let r = rows(&text);
    assert_eq!(r.len(), 8);
    // Sorted by float; both tables have the same k_m, so both rows of the map agree.
    assert_eq!(r[0][2], "0.0");
    assert_eq!(r[4][2], "0.0001");
    for i in 0..4 {
        assert_eq!(r[i][3..], r[i + 4][3..], "cell {i}");
    }
    // Refusals, each before any run.
    let e = refused(&base(
        &tmp.path().join("r1"),
        &s(&root().join("examples/seed-helicopter-stiffness-synthetic.csv")),
    ));
    assert!(e.contains("float_offset_m"), "{e}");
    let e = refused(&base(
        &tmp.path().join("r2"),
        &format!("{},{}", s(&t0), s(&t0)),
    ));
    assert!(e.contains("the same float_offset_m"), "{e}");
    let mut same = map(&tmp.path().join("r3"), &[]);
    let i = same
        .iter()
        .position(|x| x == "mesh-damping-ratio")
        .expect("y");
    same[i] = "speed-rpm".into();
    let e = refused(&same);
    assert!(e.contains("--x and --y are both speed-rpm"), "{e}");
    let mut negative = map(&tmp.path().join("r4"), &[]);
    let i = negative
        .iter()
        .position(|x| x == "--y-from")
        .expect("y-from");
    negative[i + 1] = "-0.1".into();
    let e = refused(&negative);
    assert!(
        e.contains("--y mesh-damping-ratio") && e.contains("≥ 0"),
        "{e}"
    );
    assert!(!tmp.path().join("r4").join("regime_map.csv").exists());
    // A folder holding a bifurcation sweep is not a map's.
    let sweep = tmp.path().join("sweep");
    let mut b = strings(&[
        "bifurcation",
        "--config",
        &s(&root().join("examples/seed-helicopter.toml")),
        "--table",
        &s(&t0),
        "--param",
        "speed-rpm",
        "--from",
        "5000",
        "--to",
        "6000",
        "--steps",
        "2",
        "--out",
        &s(&sweep),
    ]);
    b.extend(strings(&PERIODS));
    ok(&b);
    let e = refused(&map(&sweep, &[]));
    assert!(e.contains("holds a bifurcation sweep"), "{e}");
}

/// `--curves` on a whole map: the located points of `bifurcation_curves.csv` each lie inside
/// the x interval on a y row of the map and carry their type; on the row e_a = 24 µm the P1
/// branch period-doubles between 7700 and 8000 rpm (the PD lies at 7800 rpm for e_a* =
/// 24.38 µm and at 7744.8 rpm for 24.02 µm, `dynamics/tests/bifurcation_curves.rs`: it moves
/// down in speed as e_a falls, so 24 µm puts it just below 7744.8); with `--shard` the flag is
/// refused.
#[test]
fn curves_are_located_points_on_the_map_rows() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let m = tmp.path().join("curves");
    let mut a = map(&m, &["--curves"]);
    // Speeds 7600–8000 at two static-TE amplitudes, where the P1 branch period-doubles.
    for (flag, v) in [
        ("--x-from", "7600"),
        ("--x-to", "8000"),
        ("--x-steps", "5"),
        ("--y-from", "2.2e-5"),
        ("--y-to", "2.4e-5"),
    ] {
        let i = a.iter().position(|x| x == flag).expect(flag);
        a[i + 1] = v.into();
    }
    let i = a.iter().position(|x| x == "mesh-damping-ratio").expect("y");
    a[i] = "static-te-amplitude-m".into();
    ok(&a);
    let text = read(&m.join("bifurcation_curves.csv"));
    let header = text.lines().find(|l| !l.starts_with('#')).expect("header");
    assert_eq!(
        header,
        "curve,kind,test,period_mesh_cycles,speed_rpm,static_te_amplitude_m,bracket_x,max_abs_multiplier,test_residual,source"
    );
    let points: Vec<Vec<String>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert!(!points.is_empty(), "{text}");
    let num = |t: &str| t.parse::<f64>().unwrap_or_else(|e| panic!("`{t}`: {e}"));
    for p in &points {
        let (x, y) = (num(&p[4]), num(&p[5]));
        assert!((7600.0..=8000.0).contains(&x), "{p:?}");
        // Row points on the rows; the two-parameter curves' points anywhere in the box.
        match p[9].as_str() {
            "row" => assert!(y == 2.2e-5 || y == 2.4e-5, "{p:?}"),
            _ => assert!(
                (2.2e-5..=2.4e-5).contains(&y) && p[9] == "continued",
                "{p:?}"
            ),
        }
        assert!(
            ["fold", "period-doubling", "neimark-sacker", "grazing"].contains(&p[1].as_str()),
            "{p:?}"
        );
    }
    let pd = points
        .iter()
        .find(|p| p[1] == "period-doubling" && num(&p[5]) == 2.4e-5 && p[9] == "row")
        .expect("a period doubling on the row e_a = 24 µm");
    eprintln!("PD at {} rpm, e_a = {} m", pd[4], pd[5]);
    let x = num(&pd[4]);
    assert!(x > 7700.0 && x < 7744.8, "PD at {x} rpm");
    assert!(m.join("regime_map.png").exists());
    // clap refuses the pair (a usage error, exit code 2) before any work.
    let o = run(&map(&tmp.path().join("s"), &["--curves", "--shard", "0/2"]));
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("--curves") && e.contains("--shard"), "{e}");
    assert!(!tmp.path().join("s").exists());
}
