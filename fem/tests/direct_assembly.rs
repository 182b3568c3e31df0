//! The direct assembly of K_ff into the upper triangle ([`fem::assembly`]) against a
//! triplet assembly.

use faer::sparse::SparseColMat;
use fem::element::Formulation;
use fem::material::Material;

use faer::sparse::Triplet;
use fem::assembly::*;
use fem::boundary::Constraints;
use fem::mesh::block::block;

#[test]
fn direct_assembly_equals_triplet_assembly() {
    let mesh = block([0.03, 0.01, 0.02], [3, 2, 2]);
    let mut cons = Constraints::free(mesh.n_nodes());
    cons.hold_set(&mesh, "x0").expect("set");
    let dofs = cons.dof_map();
    let m = Material::steel();
    let k = assemble_upper(&mesh, &m, Formulation::Incompatible, &dofs).expect("assembles");
    // Reference: the same sum through faer's triplet constructor (duplicates summed).
    let ke = element_stiffnesses(&mesh, &m, Formulation::Incompatible).expect("valid");
    let mut t = Vec::new();
    for (e, km) in ke.iter().enumerate() {
        let conn = mesh.elements[e];
        for a in 0..24 {
            for b in 0..24 {
                let (ra, rb) = (
                    dofs.free[3 * conn[a / 3] + a % 3],
                    dofs.free[3 * conn[b / 3] + b % 3],
                );
                if let (Some(ra), Some(rb)) = (ra, rb) {
                    if ra <= rb {
                        t.push(Triplet::new(ra, rb, km[(a, b)]));
                    }
                }
            }
        }
    }
    let k2 = SparseColMat::<usize, f64>::try_new_from_triplets(dofs.n_free, dofs.n_free, &t)
        .expect("builds");
    let (d1, d2) = (k.to_dense(), k2.to_dense());
    let scale = d2.norm_max();
    // Same sums in a different order: round-off only.
    assert!((d1 - d2).norm_max() <= 1e-12 * scale);
}
