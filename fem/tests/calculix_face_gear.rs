//! The face-gear contact model of one mesh position written for CalculiX
//! (`fem::export_contact_face_gear`): the deck of the seed drive reads back with both bodies,
//! one contact pair per pinion tooth against the face gear's flanks and top lands, the rigid hub
//! turned in the loaded sense and the sector's base held; and, when `ccx` (CalculiX 2.20, Debian
//! `calculix-ccx`) is installed, CalculiX's k_m and load shares at one phase of each float
//! against facegear's on a reduced mesh. Skipped, with the reason printed, without ccx.

use fem::export_ccx::{ccx_version, run_contact_deck};
use fem::export_contact::{ContactDeckSettings, ContactPosition};
use fem::export_contact_face_gear::{face_gear_contact_deck, loaded_sense, FacePlacement};
use fem::export_crosscheck::{face_crosscheck_reference, FACE_CENTRE_TOOTH};
use fem::material::Material;
use fem::mesh::settings::{BodyModel, MeshSettings};

use crate::example_designs::seed_drive as seed;

/// The reduced mesh of the CalculiX run (CI time): a 5-tooth pinion sector (the pairs −1..3
/// that come within the candidate window), the face gear's 5-tooth sector, both at the library's
/// default counts except across the face: 4 elements over the pinion's 36 mm face and 4 over the
/// face gear's 32 mm annulus.
fn reduced_mesh() -> MeshSettings {
    MeshSettings {
        model: BodyModel::Sector,
        face_gear_model: BodyModel::Sector,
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
        .engagement_interval(fem::fe_bodies::FACE_GEAR_LOADED_SIDE)
        .expect("engagement");
    let phi1 = a + 0.01;
    let phi2 = drive
        .solve_contact(fem::fe_bodies::FACE_GEAR_LOADED_SIDE, phi1, None, None)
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

/// One CI case of the cross-check: a float, a position of the 8-position cycle and the pinion
/// teeth that bear (share ≥ 1 %) in both codes there.
struct Case {
    float_offset_m: f64,
    position: usize,
    bearing: &'static [i32],
}

/// Phase 0.75 at float 0.1 mm (the pair −1 entering early at the pinion tip and the pair 1
/// leaving through the face gear's top edge bear beside the theoretical pair 0) and phase 0 at
/// float 0 (two pairs): one case per float (the second only with `FACEGEAR_TEST_CCX=1`, see the
/// test).
static CASES: [Case; 2] = [
    Case {
        float_offset_m: 1e-4,
        position: 6,
        bearing: &[-1, 0, 1],
    },
    Case {
        float_offset_m: 0.0,
        position: 0,
        bearing: &[0, 1],
    },
];

/// The band of k_m CalculiX / facegear − 1 on this CI-sized contact mesh (9 mm along the
/// contact's long axis, 0.47 mm along the profile). On it CalculiX is softer by its facet error
/// at every phase: measured −12.5 % to −16.2 % over the phases of both floats (README, CalculiX
/// section; −14.43 % and −13.48 % at the two cases here), falling with the axial element at
/// the observed order 1.54 to a limit within 5 % of facegear's converged k_m. The band is the
/// measured range widened by one point each side (the runs are deterministic: the same deck
/// gave −14.43 % with one and with two ccx threads). So this case checks that the placement,
/// surfaces, loaded sense and bearing pairs are right (a wrong placement or sense changes the
/// rotation by orders, a missed pair its share by more than 0.05) and that the coarse-mesh
/// difference stays where it was measured; the converged comparison is the README's table.
const BAND: [f64; 2] = [-0.172, -0.115];

fn run_case(case: &Case) -> String {
    let mut drive = seed();
    drive.misalignment.float_offset_m = case.float_offset_m;
    let t0 = std::time::Instant::now();
    // The contact mesh as `facegear crosscheck --flank-element-mm 0.5 --axial-element-mm 9`
    // refines the reduced mesh: 12 profile elements of 0.47 mm, 4 + 4 along the long axis.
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
    let r = &reference.facegear[case.position].base;
    let deck = reference.deck(case.position, 1.0).expect("deck");
    let dir = tempfile::tempdir().expect("temp dir");
    let c = run_contact_deck(&deck, TORQUE_N_M, dir.path(), "p", 1).expect("ccx");
    let diff = c.k_mesh_n_per_m / r.k_mesh_n_per_m - 1.0;
    let report = format!(
        "float {:.2} mm, position {} (phase {:.3}), {} nodes: k_m facegear {:.4e}, CalculiX {:.4e} N/m ({:+.2} %); facegear tooth forces {:?}; CalculiX shares {:?}; torque balance {:.4}; facegear {fg_s:.0} s, ccx {:.0} s",
        1e3 * case.float_offset_m,
        case.position,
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
    assert!((c.torque_balance - 1.0).abs() < 1e-3, "{report}");
    assert!(
        diff > BAND[0] && diff < BAND[1],
        "{report}: outside the measured coarse-mesh band {BAND:?}"
    );
    // The same pairs bear in both codes (share ≥ 1 %), with the same split within 0.05, the
    // issue's load-share tolerance.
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
    assert_eq!(bearing(&share_fg), case.bearing, "{report}");
    assert_eq!(bearing(&|k| c.load_share(k)), case.bearing, "{report}");
    for &(k, _) in &c.tooth_moment_n_m {
        let d = c.load_share(k) - share_fg(k);
        assert!(
            d.abs() < 0.05,
            "{report}: pinion tooth {k}: shares differ by {d:.3}"
        );
    }
    report
}

#[test]
fn seed_face_gear_k_mesh_matches_calculix() {
    let Some(version) = ccx_version() else {
        println!("SKIPPED: ccx (CalculiX, Debian calculix-ccx) is not on PATH");
        return;
    };
    println!("{version}");
    // CI runs the first case (three pairs bearing: the one the contact window is about) on one
    // ccx thread, the other core left to the other tests; FACEGEAR_TEST_CCX=1 (as for the
    // README's ccx steps) runs both cases side by side, one ccx thread each. The second case
    // cost 75 s of CPU in CI.
    let both = std::env::var("FACEGEAR_TEST_CCX").as_deref() == Ok("1");
    let cases = if both { &CASES[..] } else { &CASES[..1] };
    if !both {
        println!("case 2 (float 0, phase 0) skipped here: FACEGEAR_TEST_CCX=1 runs it");
    }
    let reports: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = cases.iter().map(|c| s.spawn(move || run_case(c))).collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    for r in reports {
        println!("{r}");
    }
}
