//! The test suite's coarse FE mesh: the counts the README-commands test gives the example
//! configs, and the bundled seed drive meshed with them for the tests that need a face-gear FE
//! run of the real design but not its converged numbers (a kill between tables, the VTK
//! folders): the same code paths in seconds instead of a minute.

use std::path::{Path, PathBuf};

/// The mesh counts the scratch copies of the example configs get in the README-commands test
/// (`[fem]` keys; the library's defaults are 8, 4, 6, 3, 2, 2, 8, 10 and 8). Where an example
/// sets none: the seed's pinion and whole face gear get 11 k + 54 k dofs, a fifth of their
/// default 75 k + 254 k and a third of that test's earlier mesh (5 flank, 3 half-width, 4 rim
/// elements), 2.6 × faster than that one (`stiffness --positions 8` at three torques: 21.3 s →
/// 8.2 s on the idle 2-core machine, mean k_m at 400 N·m 2.9715e8 against 2.9137e8 N/m). A count
/// an example sets is halved (rounded up), never below these: the spur validation pair's 10
/// flank and 6 face-width elements become 5 and 3, 15.1 s → 1.9 s, and its `validate` against
/// ISO 6336-1 still passes (+1.8 % mean, +15.1 % single pair). So the README's FE commands fit
/// CI's time; the body models stay as written, and a README block that inserts one of these keys
/// itself overrides the copy's ([`crate::documented_reduce::drop_shadowed_coarse_keys`]).
pub(crate) const COARSE_FEM_KEYS: [(&str, i64); 9] = [
    ("flank_elements", 4),
    ("tooth_half_width_elements", 2),
    ("rim_elements", 3),
    ("fillet_elements", 2),
    ("lower_fillet_elements", 2),
    ("root_land_elements", 2),
    ("face_width_elements", 3),
    ("face_radial_elements", 4),
    ("face_coarse_teeth", 4),
];

/// `examples/seed-helicopter.toml` with its `[fem]` counts set to [`COARSE_FEM_KEYS`] (about a
/// fifth of its FE dofs) and `extra` on top, written into `dir`; returns its path.
pub(crate) fn coarse_seed_config(dir: &Path, extra: &[(&str, i64)]) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("examples/seed-helicopter.toml"))
        .expect("the seed example");
    let mut value: toml::Value = toml::from_str(&text).expect("the seed example parses");
    let fem = value
        .get_mut("fem")
        .and_then(|v| v.as_table_mut())
        .expect("[fem]");
    for (k, v) in COARSE_FEM_KEYS.iter().chain(extra) {
        fem.insert(k.to_string(), (*v).into());
    }
    let path = dir.join("coarse-seed.toml");
    std::fs::write(&path, toml::to_string(&value).expect("serializes")).expect("config");
    path
}
