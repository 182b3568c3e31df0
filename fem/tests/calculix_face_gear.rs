//! The face-gear contact model of one mesh position written for CalculiX
//! (`fem::export_contact_face_gear`): the deck of the seed drive reads back with both bodies,
//! one contact pair per pinion tooth against the face gear's flanks and top lands, the rigid hub
//! turned in the loaded sense and the sector's base held; and, when `ccx` (CalculiX 2.20, Debian
//! `calculix-ccx`) is installed, CalculiX's k_m at one position agrees with facegear's on a
//! reduced mesh. Skipped, with the reason printed, without ccx.

use fem::export_ccx::{ccx_version, run_contact_deck};
use fem::export_contact::{ContactDeckSettings, ContactPosition};
use fem::export_contact_face_gear::{face_gear_contact_deck, loaded_sense, FacePlacement};
use fem::export_crosscheck::{face_crosscheck_reference, FACE_CENTRE_TOOTH};
use fem::material::Material;
use fem::mesh::settings::{BodyModel, MeshSettings};
use geometry::{Design, FaceGearDrive};

fn seed() -> FaceGearDrive {
    let text = include_str!("../../examples/seed-helicopter.toml");
    let Ok(Design::FaceGear(drive)) = Design::from_toml_str(text, "seed-helicopter.toml") else {
        panic!("seed-helicopter.toml is a face-gear drive");
    };
    drive
}

/// The reduced mesh of the CalculiX run (CI time): a 5-tooth pinion sector (the pairs −1..3
/// that come within the candidate window), the face gear's 5-tooth sector, both at the library's
/// default counts except across the face: 4 elements over the pinion's 36 mm face and 4 over the
/// face gear's 32 mm annulus.
fn reduced_mesh() -> MeshSettings {
    MeshSettings {
        model: BodyModel::Sector,
        sector_teeth: 5,
        fine_teeth: 5,
        face_width_elements: 4,
        face_radial_elements: 4,
        ..MeshSettings::default()
    }
}

#[test]
fn face_gear_contact_deck_reads_back() {
    let drive = seed();
    let mesh = reduced_mesh();
    let (a, _) = drive
        .engagement_interval(fem::face_gear_stiffness::LOADED_SIDE)
        .expect("engagement");
    let phi1 = a + 0.01;
    let phi2 = drive
        .solve_contact(fem::face_gear_stiffness::LOADED_SIDE, phi1, None, None)
        .expect("TCA")
        .phi2_rad;
    let sigma = loaded_sense(&drive, phi1, phi2).expect("a pair in contact");
    assert!(sigma == 1.0 || sigma == -1.0);
    let place = FacePlacement {
        at: ContactPosition {
            position: 0,
            positions: 8,
            unloaded_rotation_rad: 0.0,
            pinion_torque_n_m: 400.0,
        },
        pinion_angle_rad: phi1,
        face_gear_angle_rad: phi2,
        loaded_sense: sigma,
        centre: FACE_CENTRE_TOOTH,
    };
    let s = ContactDeckSettings::for_load(Material::steel(), 5e-4, 1e-3).expect("valid");
    let d = face_gear_contact_deck(&drive, &mesh, &place, &s).expect("writes");
    let mut block = String::new();
    let (mut nodes, mut elements) = (0usize, 0usize);
    let mut pairs: Vec<String> = Vec::new();
    let mut surfaces = std::collections::BTreeMap::<String, usize>::new();
    let mut surface = String::new();
    let mut lines = d.inp.lines();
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
                pairs.push(lines.next().expect("pair line").to_string());
            }
            continue;
        }
        if block.starts_with("*NODE,") {
            nodes += 1;
        } else if block.starts_with("*ELEMENT") {
            assert!(block.contains("TYPE=C3D8I"));
            elements += 1;
        } else if block.starts_with("*SURFACE, NAME=") {
            *surfaces.get_mut(&surface).expect("open surface") += 1;
        }
    }
    assert_eq!(nodes, d.n_nodes + 2);
    assert_eq!(elements, d.n_elements);
    // One pair per fine pinion tooth, numbered as the cycle's pairs about the centre tooth 1.
    let names = ["P_TOOTHM1", "P_TOOTH0", "P_TOOTH1", "P_TOOTH2", "P_TOOTH3"];
    let want: Vec<String> = names.iter().map(|n| format!("{n}, F_FLANKS")).collect();
    assert_eq!(pairs, want);
    assert_eq!(
        d.contact_pairs.iter().map(|p| p.0).collect::<Vec<_>>(),
        vec![-1, 0, 1, 2, 3]
    );
    // Each slave: its flank (flank_elements along the profile × face_width_elements) and its
    // top land (2 × half-width elements × face_width_elements).
    let per_tooth =
        (mesh.flank_elements + 2 * mesh.tooth_half_width_elements) * mesh.face_width_elements;
    for k in names {
        assert_eq!(surfaces[k], per_tooth, "{k}");
    }
    // The master: five face teeth's flanks and top lands across the annulus.
    let per_face_tooth =
        (mesh.flank_elements + 2 * mesh.tooth_half_width_elements) * mesh.face_radial_elements;
    assert_eq!(surfaces["F_FLANKS"], 5 * per_face_tooth);
    assert!(d.inp.contains(&format!(
        "*CLOAD\n{}, 3, {:.12e}\n",
        d.rotation_node,
        sigma * 400.0
    )));
    assert!(d.inp.contains("*BOUNDARY, OP=NEW\nF_BASE, 1, 3, 0.\n"));
    assert_eq!(d.loaded_sense, sigma);
    // A sense that is not ±1 is refused by name.
    let bad = FacePlacement {
        loaded_sense: 0.5,
        ..place
    };
    let e = face_gear_contact_deck(&drive, &mesh, &bad, &s).expect_err("refused");
    assert!(e.to_string().contains("loaded sense"), "{e}");
}

const TORQUE_N_M: f64 = 400.0;
const POSITIONS: usize = 8;
/// Phase 0.75: in the last third of the cycle, where the pair entering early at the pinion tip
/// and the pair leaving through the face gear's top edge bear beside the theoretical one.
const POSITION: usize = 6;
/// Bound on |k_m CalculiX / facegear − 1| at this reduced contact mesh: CalculiX meets the
/// flanks as facets, and with 9 mm facets along the contact's long axis (4 across the pinion's
/// face, 4 across the annulus) it is softer by 13.3 % at phase 0 and 14.4 % at phase 0.75
/// (measured); halving the axial elements (8 and 10, `facegear mesh --position 0
/// --axial-element-mm 4.5`) brings phase 0 to −3.7 %, so the difference is the contact mesh's,
/// falling about as h². The bound is the measured 14.4 % plus 2.6 points: what this CI-sized
/// case checks is the placement, the surfaces, the loaded sense and the bearing pairs (a wrong
/// placement or sense changes the rotation by orders, a missed pair its share by more than
/// 0.05), not the contact model to the 5 % the finer mesh shows.
const TOLERANCE: f64 = 0.17;

#[test]
fn seed_face_gear_k_mesh_matches_calculix() {
    let Some(version) = ccx_version() else {
        println!("SKIPPED: ccx (CalculiX, Debian calculix-ccx) is not on PATH");
        return;
    };
    println!("{version}");
    let drive = seed();
    let t0 = std::time::Instant::now();
    // The contact mesh as `facegear crosscheck` refines it, here to 0.5 mm profile elements
    // (12 along the profile) and 9 mm along the contact's long axis (the 4 + 4 of the reduced
    // mesh): coarse for CI, its error measured against a finer mesh (TOLERANCE, README).
    let reference = face_crosscheck_reference(
        &drive,
        &reduced_mesh(),
        [5e-4, 9e-3],
        POSITIONS,
        TORQUE_N_M,
        &|| {},
    )
    .expect("facegear cycle");
    let fg_s = t0.elapsed().as_secs_f64();
    let r = &reference.facegear[POSITION].base;
    let deck = reference.deck(POSITION, 1.0).expect("deck");
    let dir = tempfile::tempdir().expect("temp dir");
    let c = run_contact_deck(&deck, TORQUE_N_M, dir.path(), "p", 2).expect("ccx");
    let diff = c.k_mesh_n_per_m / r.k_mesh_n_per_m - 1.0;
    println!(
        "position {POSITION} (phase {:.3}), {} nodes: k_m facegear {:.4e}, CalculiX {:.4e} N/m ({:+.2} %); facegear tooth forces {:?}; CalculiX shares {:?}; torque balance {:.4}; facegear {fg_s:.0} s, ccx {:.0} s",
        r.mesh_phase,
        deck.n_nodes,
        r.k_mesh_n_per_m,
        c.k_mesh_n_per_m,
        100.0 * diff,
        r.tooth_force_n,
        c.tooth_moment_n_m.iter().map(|t| (t.0, c.load_share(t.0))).collect::<Vec<_>>(),
        c.torque_balance,
        c.wall_s
    );
    // CalculiX's equilibrium: the tooth moments carry T_p.
    assert!((c.torque_balance - 1.0).abs() < 1e-3);
    assert!(diff.abs() < TOLERANCE, "{:+.2} %", 100.0 * diff);
    // The same pairs bear in both codes (share ≥ 1 %: at this phase the early pair −1 at the
    // pinion tip, the theoretical pair 0 and the leaving pair 1), with the same split: measured
    // within 0.041 on this mesh; bound 0.05, the load-share tolerance.
    let total: f64 = r.tooth_force_n.iter().map(|t| t.1).sum();
    let share_fg = |k: i32| {
        r.tooth_force_n
            .iter()
            .find(|t| t.0 == k)
            .map_or(0.0, |t| t.1 / total)
    };
    let bearing = |f: &dyn Fn(i32) -> f64| {
        c.tooth_moment_n_m
            .iter()
            .filter(|t| f(t.0) >= 0.01)
            .map(|t| t.0)
            .collect::<Vec<_>>()
    };
    assert_eq!(bearing(&share_fg), vec![-1, 0, 1]);
    assert_eq!(bearing(&|k| c.load_share(k)), vec![-1, 0, 1]);
    for &(k, _) in &c.tooth_moment_n_m {
        let d = c.load_share(k) - share_fg(k);
        assert!(d.abs() < 0.05, "pinion tooth {k}: shares differ by {d:.3}");
    }
}
