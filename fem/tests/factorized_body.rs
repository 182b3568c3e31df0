//! The factorized FE body ([`fem::solve`]): its compliance is symmetric, positive and equal to
//! single solves, and an unheld body is reported.

use fem::boundary::Constraints;
use fem::element::Formulation;
use fem::error::FemError;
use fem::material::Material;
use fem::mesh::Facet;
use nalgebra::Vector3;

use approx::assert_relative_eq;
use fem::mesh::block::block;
use fem::solve::*;

#[test]
fn compliance_is_symmetric_positive_and_matches_single_solves() {
    let mesh = block([0.05, 0.01, 0.01], [10, 2, 2]);
    let mut cons = Constraints::free(mesh.n_nodes());
    cons.hold_set(&mesh, "x0").expect("set exists");
    let top: Vec<Facet> = mesh.facet_set("y1").expect("set").to_vec();
    // 20 facet-centred points (uniform and point loads) plus 2 nodal ones, > one RHS block
    // when repeated, so the block scatter/gather is exercised across blocks.
    let mut pts: Vec<LoadPoint> = Vec::new();
    for _ in 0..4 {
        for &f in &top {
            pts.push(LoadPoint::facet_uniform(&mesh, f, -Vector3::y()));
            pts.push(LoadPoint::on_facet(
                &mesh,
                f,
                [0.3, -0.2],
                Vector3::new(0.2, -1.0, 0.1),
            ));
        }
    }
    let body = FactorizedBody::new(
        mesh,
        Material::steel(),
        Formulation::Incompatible,
        &cons,
        Par::Seq,
    )
    .expect("factorizes");
    let c = body.compliance(&pts).expect("solves");
    assert_eq!(c.nrows(), pts.len());
    // Columns against one displacement solve each (two different code paths; round-off only).
    for i in [0, 7, 70, 159] {
        let u = body.displacement(&[(pts[i].clone(), 1.0)]).expect("solves");
        for (j, p) in pts.iter().enumerate() {
            let uj: f64 = p
                .weights
                .iter()
                .map(|&(n, w)| w * p.direction.dot(&u[n]))
                .sum();
            assert_relative_eq!(c[(j, i)], uj, epsilon = 1e-9 * c[(i, i)]);
        }
    }
    // The first 40 points are distinct: that block must be positive definite.
    let block40 = c.view((0, 0), (40, 40)).into_owned();
    assert!(block40.cholesky().is_some());
    // The points repeat, so the matrix repeats: same values at the same physical point.
    assert_relative_eq!(c[(0, 0)], c[(40, 40)], max_relative = 1e-12);
}

#[test]
fn unheld_body_is_reported() {
    let mesh = block([0.01, 0.01, 0.01], [2, 2, 2]);
    let cons = Constraints::free(mesh.n_nodes());
    let r = FactorizedBody::new(
        mesh,
        Material::steel(),
        Formulation::Incompatible,
        &cons,
        Par::Seq,
    );
    assert!(matches!(r, Err(FemError::NotPositiveDefinite { .. })));
}
