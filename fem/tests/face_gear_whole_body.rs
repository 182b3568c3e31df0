//! The whole face gear on its blank against the held-base sector: what the whole body adds to
//! the flank compliance is the ring and the web, and with the ring's back face held (the web
//! made rigid) it is the sector again.
//!
//! Bodies (the seed design, reduced as the test says):
//! - W: the whole face gear on the default blank (ring 6 modules deep), held at its bore;
//! - W_rigid: the same mesh held on the ring's back face z = z_b (node set `ring_back`);
//! - S: a 9-tooth sector on a rim 6 modules deep (t_rim / m), its base held: the loaded tooth
//!   0 lies 4 pitches (31 mm) from the free cut faces, and the sector holds the whole region
//!   the flank load strains.
//!
//! The compliance is that of tooth 0's loaded flank facets (the grid of the FE cycle).

use fem::boundary::Constraints;
use fem::contact::face_flank_fe::face_flank_compliance;
use fem::element::Formulation;
use fem::fe_bodies::FACE_GEAR_LOADED_SIDE;
use fem::material::Material;
use fem::mesh::blank::FaceGearBlank;
use fem::mesh::face_gear::face_gear_sector;
use fem::mesh::face_gear_whole::face_gear_whole;
use fem::mesh::settings::{BodyModel, CoarseTeeth, MeshSettings};
use fem::mesh::HexMesh;
use fem::solve::FactorizedBody;
use nalgebra::DMatrix;

use crate::example_designs::seed_drive as drive;

fn factorize(mesh: &HexMesh, held: &str) -> FactorizedBody {
    let mut cons = Constraints::free(mesh.n_nodes());
    cons.hold_set(mesh, held).expect("held set");
    FactorizedBody::new(
        mesh.clone(),
        Material::steel(),
        Formulation::Incompatible,
        &cons,
        faer::Par::Seq,
    )
    .expect("held: positive definite")
}

/// Mean of the diagonal and the local part of a compliance: the diagonal minus the mean of its
/// profile neighbours (rows r ± 1 of the same radial column), where the ring's and the web's
/// share (smooth over the tooth) cancels.
fn diag_and_local(c: &DMatrix<f64>, rows: usize) -> (f64, Vec<f64>) {
    let n = c.nrows();
    let diag = (0..n).map(|a| c[(a, a)]).sum::<f64>() / n as f64;
    let mut local = Vec::new();
    for a in 0..n {
        let r = a % rows;
        if r == 0 || r + 1 == rows {
            continue;
        }
        local.push(c[(a, a)] - 0.5 * (c[(a, a - 1)] + c[(a, a + 1)]));
    }
    (diag, local)
}

#[test]
fn whole_face_gear_adds_the_ring_and_web_and_a_rigid_web_recovers_the_sector() {
    let d = drive();
    let m = d.shaper.module_m;
    // The default blank (ring 6 modules deep); one fine tooth with two coarse ones either side
    // and 6 radial sections instead of 10, so the three factorizations stay near 40 s on two
    // cores. The comparisons are between bodies with the same tooth sections, so neither
    // reduction enters them.
    let blank = FaceGearBlank::default();
    let mesh = MeshSettings {
        face_radial_elements: 6,
        fine_teeth: 1,
        face_coarse_teeth: CoarseTeeth::PerSide(2),
        ..MeshSettings::default()
    };
    let t0 = std::time::Instant::now();
    let whole = face_gear_whole(&d, &mesh, &blank, 0).expect("whole face gear meshes");
    println!(
        "whole face gear: {} nodes, {} elements (meshed in {:.1} s)",
        whole.body.mesh.n_nodes(),
        whole.body.mesh.n_elements(),
        t0.elapsed().as_secs_f64()
    );
    let (_, q) = whole.body.mesh.min_scaled_jacobian();
    assert!(q > 0.05, "min scaled Jacobian {q}");
    let sector_mesh = MeshSettings {
        face_gear_model: BodyModel::Sector,
        face_sector_teeth: 9,
        face_rim_depth_modules: blank.rim_thickness_m / m,
        ..mesh
    };
    let sector = face_gear_sector(&d, &sector_mesh, 0).expect("sector meshes");
    let ((w, w_rigid), s) = rayon::join(
        || {
            rayon::join(
                || factorize(&whole.body.mesh, "bore"),
                || factorize(&whole.body.mesh, "ring_back"),
            )
        },
        || factorize(&sector.mesh, "base"),
    );
    let cw =
        face_flank_compliance(&d, &w, &whole.body, FACE_GEAR_LOADED_SIDE, &[0]).expect("C whole");
    let cr = face_flank_compliance(&d, &w_rigid, &whole.body, FACE_GEAR_LOADED_SIDE, &[0])
        .expect("C rigid");
    let cs = face_flank_compliance(&d, &s, &sector, FACE_GEAR_LOADED_SIDE, &[0]).expect("C sector");
    println!(
        "dofs: whole {}, sector {}; {:.1} s",
        w.stats.n_free_dofs,
        s.stats.n_free_dofs,
        t0.elapsed().as_secs_f64()
    );
    let rows = cw.row_z_m[0].len();
    let (dw, lw) = diag_and_local(&cw.compliance_m_per_n, rows);
    let (dr, lr) = diag_and_local(&cr.compliance_m_per_n, rows);
    let (ds, ls) = diag_and_local(&cs.compliance_m_per_n, rows);
    println!(
        "mean diagonal compliance: whole {dw:.4e}, rigid web {dr:.4e}, sector {ds:.4e} m/N \
         (whole/sector {:+.2} %, rigid/sector {:+.2} %)",
        100.0 * (dw / ds - 1.0),
        100.0 * (dr / ds - 1.0)
    );
    let worst = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x / y - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (lw_s, lr_s) = (worst(&lw, &ls), worst(&lr, &ls));
    println!(
        "local compliance (diagonal minus profile neighbours), worst relative difference to the \
         sector: whole {:.3} %, rigid web {:.3} %",
        100.0 * lw_s,
        100.0 * lr_s
    );
    // 1. The ring and the web give way: the whole body is softer than the held-base sector.
    assert!(dw > ds, "whole {dw:e} vs sector {ds:e}");
    // 2. What they add is smooth over the tooth: the local part of the flank compliance is the
    //    sector's. The tooth sections are the same; what differs is the mesh of the ring below
    //    the tooth-root block (flat layers against the sector's graded rim), which reaches the
    //    local part through the fillet: 1 % bounds it (measured 0.26 %; 1.5 % for a 6 mm web on a
    //    ring 4 modules deep, a body 6.5 times softer than the sector).
    assert!(lw_s < 0.01, "local part differs by {:.3} %", 100.0 * lw_s);
    // 3. The web made rigid (the ring's back face held, as the sector's base) recovers the
    //    sector's compliance: the same tooth on the same depth of rim, the two meshes of the
    //    rim differing; 2 % of the mean diagonal bounds that (measured −0.79 %; the whole
    //    matrix 2.3 % in the Frobenius norm, bounded by 3 %).
    assert!(
        (dr / ds - 1.0).abs() < 0.02,
        "rigid web {dr:e} vs sector {ds:e}"
    );
    let rel =
        (&cr.compliance_m_per_n - &cs.compliance_m_per_n).norm() / cs.compliance_m_per_n.norm();
    println!("rigid web vs sector, whole matrix: relative Frobenius difference {rel:.4}");
    assert!(rel < 0.03, "rigid web vs sector matrix {rel}");
}
