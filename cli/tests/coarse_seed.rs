//! The bundled seed drive with coarse FE meshes, for the tests that need a face-gear FE run of
//! the real design but not its converged numbers (a kill between tables, the VTK folders): the
//! same code paths in seconds instead of a minute.

use std::path::{Path, PathBuf};

/// `examples/seed-helicopter.toml` with about a fifth of its FE dofs (`[fem]` keys: 4 flank,
/// 2 half-width, 3 rim, 3 face-width and 4 radial elements, 4 coarse face-gear teeth a side) and
/// `extra` on top, written into `dir`; returns its path.
pub(crate) fn coarse_seed_config(dir: &Path, extra: &[(&str, i64)]) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("examples/seed-helicopter.toml"))
        .expect("the seed example");
    let mut value: toml::Value = toml::from_str(&text).expect("the seed example parses");
    let fem = value
        .get_mut("fem")
        .and_then(|v| v.as_table_mut())
        .expect("[fem]");
    let coarse = [
        ("flank_elements", 4),
        ("tooth_half_width_elements", 2),
        ("rim_elements", 3),
        ("face_width_elements", 3),
        ("face_radial_elements", 4),
        ("face_coarse_teeth", 4),
    ];
    for (k, v) in coarse.iter().chain(extra) {
        fem.insert(k.to_string(), (*v).into());
    }
    let path = dir.join("coarse-seed.toml");
    std::fs::write(&path, toml::to_string(&value).expect("serializes")).expect("config");
    path
}
