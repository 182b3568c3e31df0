//! `facegear stiffness --vtk DIR` through the binary: a coarse spur sector model writes both
//! meshes with their fields at every position, the contact points, and the ParaView series.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn facegear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_facegear"))
        .args(args)
        .output()
        .expect("the facegear binary runs")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// The counts a legacy VTK unstructured grid declares and the lengths it holds: (points,
/// cells, [displacement vectors, pressure, force and stress scalars, the tooth index]); every
/// number finite.
fn parse_counts(path: &Path) -> (usize, usize, Vec<(String, usize)>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "# vtk DataFile Version 3.0");
    assert!(lines[1].contains("units"), "title {:?}", lines[1]);
    assert_eq!(lines[3], "DATASET UNSTRUCTURED_GRID");
    let (mut np, mut nc, mut arrays) = (0usize, 0usize, Vec::new());
    let mut i = 4;
    let finite = |l: &str| {
        l.split_whitespace()
            .all(|w| w.parse::<f64>().is_ok_and(f64::is_finite))
    };
    while i < lines.len() {
        let w: Vec<&str> = lines[i].split_whitespace().collect();
        match w[0] {
            "POINTS" => {
                np = w[1].parse().expect("count");
                assert!(lines[i + 1..=i + np].iter().all(|l| finite(l)));
                i += np + 1;
            }
            "CELLS" => {
                nc = w[1].parse().expect("count");
                i += nc + 1;
            }
            "CELL_TYPES" => i += nc + 1,
            "POINT_DATA" | "CELL_DATA" => i += 1,
            "VECTORS" => {
                let block = &lines[i + 1..=i + np];
                assert!(block
                    .iter()
                    .all(|l| finite(l) && l.split_whitespace().count() == 3));
                arrays.push((w[1].to_string(), block.len()));
                i += np + 1;
            }
            "SCALARS" => {
                // Point scalars come before CELL_DATA; cell scalars have one value per cell.
                let is_cell = lines[..i].iter().any(|l| l.starts_with("CELL_DATA"));
                let n = if is_cell { nc } else { np };
                let block = &lines[i + 2..i + 2 + n];
                assert!(block.iter().all(|l| finite(l)));
                arrays.push((w[1].to_string(), block.len()));
                i += n + 2;
            }
            other => panic!("{}: unexpected {other:?}", path.display()),
        }
    }
    (np, nc, arrays)
}

#[test]
fn stiffness_vtk_writes_both_meshes_with_fields_at_every_position() {
    let tmp = tempfile::tempdir().expect("temp dir");
    // The spur validation pair as a 5-tooth sector model at half the default element counts:
    // the same code path as the whole bodies, in a few seconds.
    let text =
        std::fs::read_to_string(root().join("examples/spur-validation.toml")).expect("example");
    let mut value: toml::Value = toml::from_str(&text).expect("example parses");
    let fem = value
        .get_mut("fem")
        .and_then(|v| v.as_table_mut())
        .expect("[fem]");
    for (k, v) in [
        ("model", toml::Value::from("sector")),
        ("sector_teeth", 5.into()),
        ("fine_teeth", 3.into()),
        ("positions", 3.into()),
        ("face_width_elements", 3.into()),
        ("rim_elements", 3.into()),
        ("tooth_half_width_elements", 2.into()),
        ("flank_elements", 4.into()),
        ("fillet_elements", 2.into()),
        ("lower_fillet_elements", 1.into()),
        ("root_land_elements", 1.into()),
    ] {
        fem.insert(k.to_string(), v);
    }
    let text = toml::to_string(&value).expect("serializes");
    let cfg = tmp.path().join("coarse-sector.toml");
    std::fs::write(&cfg, text).expect("config");
    let vtk = tmp.path().join("vtk");
    let out = tmp.path().join("k");
    let o = facegear(&[
        "stiffness",
        "--config",
        s(&cfg),
        "--vtk",
        s(&vtk),
        "--out",
        s(&out),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{}\n{stdout}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("VTK: 6 mesh files and 2 series"),
        "{stdout}"
    );
    for body in ["pinion", "gear"] {
        let series =
            std::fs::read_to_string(vtk.join(format!("{body}.vtk.series"))).expect("series");
        let json: serde_json::Value = serde_json::from_str(&series).expect("series is JSON");
        let files = json["files"].as_array().expect("files");
        assert_eq!(files.len(), 3);
        for (m, f) in files.iter().enumerate() {
            assert_eq!(f["name"], format!("{body}_{m:03}.vtk"));
            // time = mesh phase m/N
            let t = f["time"].as_f64().expect("time");
            assert!((t - m as f64 / 3.0).abs() < 1e-9, "time {t}");
            let (np, nc, arrays) = parse_counts(&vtk.join(format!("{body}_{m:03}.vtk")));
            assert!(np > 500 && nc > 200, "{np} points, {nc} cells");
            let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).collect();
            assert_eq!(
                names,
                [
                    "displacement_m",
                    "contact_pressure_pa",
                    "contact_force_n",
                    "stress_max_principal_pa",
                    "stress_min_principal_pa",
                    "stress_von_mises_pa",
                    "tooth"
                ]
            );
            // Point data: displacement, pressure, force and the three stress fields; the tooth
            // index is cell data.
            for a in &arrays[..6] {
                assert_eq!(a.1, np, "{}", a.0);
            }
            assert_eq!(arrays[6].1, nc);
        }
    }
    for m in 0..3 {
        assert!(vtk.join(format!("contact_{m:03}.vtk")).exists());
    }
    assert!(vtk.join("contact.vtk.series").exists());
}

/// The face-gear drive with two floats: one subfolder per float, each with the pinion's and
/// the face-gear sector's meshes at every position and their series.
#[test]
fn stiffness_vtk_writes_one_folder_per_float_for_the_face_gear() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let cfg = crate::coarse_seed::coarse_seed_config(tmp.path(), &[("positions", 2)]);
    let vtk = tmp.path().join("vtk");
    let o = facegear(&[
        "stiffness",
        "--config",
        s(&cfg),
        "--float-mm",
        "0,0.1",
        "--vtk",
        s(&vtk),
        "--out",
        s(&tmp.path().join("k")),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{}\n{stdout}",
        String::from_utf8_lossy(&o.stderr)
    );
    for sub in ["float0mm", "float0.1mm"] {
        let d = vtk.join(sub);
        for body in ["pinion", "face_gear"] {
            assert!(
                d.join(format!("{body}.vtk.series")).exists(),
                "{sub} {body}"
            );
            for m in 0..2 {
                let (np, nc, arrays) = parse_counts(&d.join(format!("{body}_{m:03}.vtk")));
                assert!(np > 100 && nc > 50, "{np} points, {nc} cells");
                assert_eq!(arrays[0], ("displacement_m".to_string(), np));
                assert_eq!(arrays[1], ("contact_pressure_pa".to_string(), np));
            }
        }
        assert!(d.join("contact_001.vtk").exists());
    }
}
