//! The contact model of one mesh position written for CalculiX (`fem::export_contact`): the
//! deck reads back with both bodies, the contact pairs and the hub's rigid body, and, when `ccx`
//! (CalculiX 2.20, Debian `calculix-ccx`) is installed, CalculiX's k_m agrees with facegear's on
//! the spur validation case. Skipped, with the reason printed, without ccx.

use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::export_ccx::{ccx_version, run_contact_deck};
use fem::export_contact::{spur_contact_deck, ContactDeckSettings, ContactPosition};
use fem::material::Material;
use fem::mesh::settings::{BodyModel, MeshSettings};
use geometry::Design;

fn spur() -> geometry::SpurPair {
    let text = include_str!("../../examples/spur-validation.toml");
    let Ok(Design::Spur(pair)) = Design::from_toml_str(text, "spur-validation.toml") else {
        panic!("spur-validation.toml is a spur pair");
    };
    pair
}

/// The reduced case: 5-tooth sectors of both spur bodies (the teeth that come within facegear's
/// gap window over a cycle),
/// one element across the face width (the contact is a uniform line along it), the flank
/// refined for CalculiX's contact (30 elements form point to tip, about 0.22 mm), the rest at
/// the library's defaults. About 7 400 nodes: a few minutes of ccx per position on two cores.
fn sector_mesh() -> MeshSettings {
    MeshSettings {
        model: BodyModel::Sector,
        sector_teeth: 5,
        fine_teeth: 5,
        face_width_elements: 1,
        flank_elements: 30,
        ..MeshSettings::default()
    }
}

const TORQUE_N_M: f64 = 500.0;
const POSITIONS: usize = 10;

#[test]
fn contact_deck_reads_back() {
    let pair = spur();
    let mesh = sector_mesh();
    let at = ContactPosition {
        position: 3,
        positions: POSITIONS,
        unloaded_rotation_rad: 1e-6,
        pinion_torque_n_m: TORQUE_N_M,
    };
    let s = ContactDeckSettings::for_load(Material::steel(), 2.2e-4, 1e-3).expect("valid");
    let d = spur_contact_deck(&pair, &mesh, &at, &s).expect("writes");
    // Read the deck back: count node and element lines per block, collect the keywords.
    let mut block = String::new();
    let (mut nodes, mut elements) = (0usize, 0usize);
    let mut max_node_in_elements = 0usize;
    let mut contact_pairs: Vec<String> = Vec::new();
    let mut rigid = Vec::new();
    let mut surfaces = std::collections::BTreeMap::<String, usize>::new();
    let mut surface = String::new();
    let mut lines = d.inp.lines().peekable();
    while let Some(l) = lines.next() {
        if l.starts_with("**") {
            continue;
        }
        if l.starts_with('*') {
            block = l.to_string();
            if let Some(rest) = l.strip_prefix("*SURFACE, NAME=") {
                surface = rest.split(',').next().expect("name").to_string();
                surfaces.insert(surface.clone(), 0);
            }
            if l.starts_with("*CONTACT PAIR") {
                assert!(l.contains("TYPE=SURFACE TO SURFACE"), "{l}");
                contact_pairs.push(lines.next().expect("pair line").to_string());
            }
            if l.starts_with("*RIGID BODY") {
                rigid.push(l.to_string());
            }
            continue;
        }
        if block.starts_with("*NODE,") {
            nodes += 1;
        } else if block.starts_with("*ELEMENT") {
            assert!(block.contains("TYPE=C3D8I"));
            let ids: Vec<usize> = l
                .split(',')
                .map(|t| t.trim().parse().expect("id"))
                .collect();
            assert_eq!(ids.len(), 9);
            max_node_in_elements = max_node_in_elements.max(*ids[1..].iter().max().expect("8"));
            elements += 1;
        } else if block.starts_with("*SURFACE, NAME=") {
            *surfaces.get_mut(&surface).expect("open surface") += 1;
        }
    }
    // Both bodies plus the reference and the rotation node.
    assert_eq!(nodes, d.n_nodes + 2);
    assert_eq!(elements, d.n_elements);
    assert_eq!(max_node_in_elements, d.n_nodes);
    assert_eq!(d.rotation_node, d.n_nodes + 2);
    // One pair per fine pinion tooth (5: teeth −2..2), each against the gear's flanks.
    let names = ["P_TOOTHM2", "P_TOOTHM1", "P_TOOTH0", "P_TOOTH1", "P_TOOTH2"];
    let want: Vec<String> = names.iter().map(|n| format!("{n}, G_FLANKS")).collect();
    assert_eq!(contact_pairs, want);
    // Every slave surface: 30 flank facets + 2 × 4 top-land facets per layer, one layer across
    // the face width; the master: five gear teeth of the same.
    let per_tooth = mesh.flank_elements + 2 * mesh.tooth_half_width_elements;
    for k in names {
        assert_eq!(surfaces[k], per_tooth, "{k}");
    }
    assert_eq!(surfaces["G_FLANKS"], 5 * per_tooth);
    assert_eq!(rigid.len(), 1);
    assert!(
        rigid[0].contains("NSET=P_HUB")
            && rigid[0].contains(&format!("ROT NODE={}", d.rotation_node))
    );
    assert!(
        d.inp.contains("*CLOAD\n")
            && d.inp
                .contains(&format!("{}, 3, 5.000000000000e2", d.rotation_node))
    );
    assert!(d.inp.contains("*BOUNDARY, OP=NEW\nG_HUB, 1, 3, 0.\n"));
    assert!(d
        .inp
        .contains("*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n"));
    // Out-of-range positions are refused with the flag's name.
    let bad = ContactPosition {
        position: POSITIONS,
        ..at
    };
    let e = spur_contact_deck(&pair, &mesh, &bad, &s).expect_err("refused");
    assert!(e.to_string().contains("--position"), "{e}");
}

#[test]
fn spur_sector_k_mesh_matches_calculix() {
    let Some(version) = ccx_version() else {
        println!("SKIPPED: ccx (CalculiX, Debian calculix-ccx) is not on PATH");
        return;
    };
    println!("{version}");
    let pair = spur();
    let mesh = sector_mesh();
    let material =
        Material::new(pair.material.youngs_modulus_pa, pair.material.poisson_ratio).expect("steel");
    let bodies = fem::fe_bodies::spur_fe_bodies(&pair, &mesh, [1, 1]).expect("FE bodies");
    let settings = CycleSettings {
        positions: POSITIONS,
        pinion_torque_n_m: TORQUE_N_M,
        ..CycleSettings::spur_defaults()
    };
    let res = spur_mesh_cycle(
        &pair,
        &bodies.pinion_flank,
        &bodies.gear_flank,
        material.youngs_modulus_pa,
        material.poisson_ratio,
        &settings,
    )
    .expect("facegear cycle");
    let rb = pair.pinion.base_radius_m();
    let dir = tempfile::tempdir().expect("temp dir");
    let flank_len =
        rb * (pair.pinion.tip_roll_rad().powi(2) - pair.pinion.form_roll_rad().powi(2)) / 2.0;
    let h = flank_len / mesh.flank_elements as f64;
    // A two-pair position (0) and the first single-pair one facegear finds, so that both
    // regimes of the cycle are cross-checked.
    let single = res
        .iter()
        .position(|r| r.pairs_in_contact == 1)
        .expect("the cycle has a single-pair zone (contact ratio < 2)");
    for m in [0usize, single] {
        let r = &res[m];
        let at = ContactPosition {
            position: m,
            positions: POSITIONS,
            unloaded_rotation_rad: r.unloaded_te_m / rb,
            pinion_torque_n_m: TORQUE_N_M,
        };
        let expected = TORQUE_N_M / (rb * rb * r.k_mesh_n_per_m);
        let s = ContactDeckSettings::for_load(material, h, expected).expect("valid");
        let deck = spur_contact_deck(&pair, &mesh, &at, &s).expect("deck");
        let c = run_contact_deck(&deck, TORQUE_N_M, dir.path(), &format!("p{m}"), 2).expect("ccx");
        println!(
            "position {m} (phase {:.2}): k_m facegear {:.4e}, CalculiX {:.4e} N/m ({:+.2} %); pairs facegear {}, shares ccx {:?}; torque balance {:.4}; ccx {:.0} s",
            r.mesh_phase, r.k_mesh_n_per_m, c.k_mesh_n_per_m, 100.0 * (c.k_mesh_n_per_m / r.k_mesh_n_per_m - 1.0), r.pairs_in_contact,
            c.tooth_moment_n_m.iter().map(|t| (t.0, c.load_share(t.0))).collect::<Vec<_>>(),
            c.torque_balance, c.wall_s
        );
        println!("  facegear tooth forces {:?}", r.tooth_force_n);
        // Equilibrium of CalculiX's solution: the tooth moments carry T_p (measured 1.0000).
        assert!((c.torque_balance - 1.0).abs() < 1e-3);
        // What differs between the two codes: (a) CalculiX meets the flanks as facets, chords
        // that lie inside the material by the sagitta h²/8·(1/ρ₁ + 1/ρ₂); at the pitch point
        // (ρ = r·sin α: 17.1 and 27.4 mm) and h = L_flank/30 = 0.26 mm that is 0.78 µm, 1.4 % of
        // the loaded approach (56 µm on these sectors), an upper bound since the contact band
        // spans about two facets; (b) the penalty, p/K ≈ 1.3 GPa / 8e16 Pa/m = 0.02 µm, 0.03 %;
        // (c) the near field, resolved by two elements across the 0.5 mm band in CalculiX and
        // by Love's half space in facegear. Measured −0.74 % (two pairs, phase 0) and −0.54 %
        // (phase 0.5), CalculiX the softer as (a) predicts: bound 2 % = (a) + 0.6 % for (c).
        let diff = c.k_mesh_n_per_m / r.k_mesh_n_per_m - 1.0;
        assert!(diff.abs() < 0.02, "position {m}: {:+.2} %", 100.0 * diff);
        // Load shares: measured within 0.004 of facegear's; bound 0.02 (the same 2 % on the
        // split of the load between two pairs).
        let total: f64 = r.tooth_force_n.iter().map(|t| t.1).sum();
        for &(k, _) in &c.tooth_moment_n_m {
            let f = r
                .tooth_force_n
                .iter()
                .find(|t| t.0 == k)
                .map_or(0.0, |t| t.1);
            let d = c.load_share(k) - f / total;
            assert!(
                d.abs() < 0.02,
                "position {m}, pinion tooth {k}: share differs by {d:.4}"
            );
        }
        assert!((c.torque_balance - 1.0).abs() < 1e-3);
    }
}
