//! Stress recovery ([`fem::stress::recovery`]): the patch test, principal and von Mises stresses
//! of known tensors, and the extrapolation of a linear field.

use fem::element::hex8::CORNERS;
use fem::element::Formulation;
use fem::material::Material;
use fem::quadrature::gauss_cube;
use nalgebra::Vector3;

use fem::samples::patch_test;
use fem::solve::solve_prescribed;
use fem::stress::recovery::*;

/// The stress patch test: the distorted 3×3×3 patch of [`patch_test`] with its boundary
/// displaced by a linear field, solved; the recovered stress (at every Gauss point and after
/// extrapolation and averaging at every node) equals D ε of that field.
#[test]
fn recovered_stress_passes_the_patch_test() {
    let (mesh, u0, g) = patch_test();
    let mat = Material::steel();
    let exact_u: Vec<Vector3<f64>> = mesh.nodes_m.iter().map(|x| u0 + g * x).collect();
    let boundary: std::collections::BTreeSet<usize> = mesh
        .boundary_facets()
        .iter()
        .flat_map(|&f| mesh.facet_nodes(f))
        .collect();
    let prescribed: Vec<(usize, f64)> = boundary
        .iter()
        .flat_map(|&n| (0..3).map(move |c| (n, c)))
        .map(|(n, c)| (3 * n + c, exact_u[n][c]))
        .collect();
    let eps = Voigt::from_column_slice(&[
        g[(0, 0)],
        g[(1, 1)],
        g[(2, 2)],
        g[(0, 1)] + g[(1, 0)],
        g[(1, 2)] + g[(2, 1)],
        g[(2, 0)] + g[(0, 2)],
    ]);
    let sigma = mat.elasticity() * eps;
    let scale = sigma.amax();
    for f in [Formulation::Incompatible, Formulation::Standard] {
        let u = solve_prescribed(&mesh, &mat, f, &prescribed, &[]).expect("solves");
        let mut worst: f64 = 0.0;
        for e in 0..mesh.n_elements() {
            for s in gauss_stresses(&mesh, e, &mat, f, &u).expect("valid") {
                worst = worst.max((s - sigma).amax());
            }
        }
        for s in nodal_stress(&mesh, &mat, f, &u).expect("valid") {
            worst = worst.max((s - sigma).amax());
        }
        let half: Vec<Vector3<f64>> = u.iter().map(|v| v * 0.5).collect();
        let many = nodal_stress_many(&mesh, &mat, f, &[&u, &half]).expect("valid");
        for (a, b) in many[0].iter().zip(&many[1]) {
            worst = worst.max((a - sigma).amax()).max((b * 2.0 - sigma).amax());
        }
        // The patch-test tolerance: a constant stress exact to 1e-10 (relative).
        assert!(worst <= 1e-10 * scale, "{f:?}: {:e}", worst / scale);
    }
}

#[test]
fn principal_stresses_and_von_mises_of_known_tensors() {
    // Pure shear τ: principal ±τ, 0; von Mises √3 τ.
    let s = Voigt::from_column_slice(&[0.0, 0.0, 0.0, 5.0e7, 0.0, 0.0]);
    let p = principal(&s);
    assert!((p[0] - 5.0e7).abs() < 1e-6 && p[1].abs() < 1e-6 && (p[2] + 5.0e7).abs() < 1e-6);
    assert!((von_mises(&s) - 3f64.sqrt() * 5.0e7).abs() < 1e-6);
    // Uniaxial σ: von Mises σ.
    let s = Voigt::from_column_slice(&[0.0, -2.0e8, 0.0, 0.0, 0.0, 0.0]);
    assert!((von_mises(&s) - 2.0e8).abs() < 1e-6);
    assert_eq!(principal(&s)[2], -2.0e8);
}

#[test]
fn extrapolation_reproduces_a_linear_field() {
    // A field linear in ξ sampled at the Gauss points is reproduced at the corners.
    let e = extrapolation_matrix();
    let gp = gauss_cube(2);
    let f = |x: [f64; 3]| 1.0 + 2.0 * x[0] - 0.5 * x[1] + 0.25 * x[2] + 0.1 * x[0] * x[1];
    for (a, c) in CORNERS.iter().enumerate() {
        let v: f64 = (0..8).map(|g| e[(a, g)] * f(gp[g].0)).sum();
        assert!((v - f(*c)).abs() < 1e-12);
    }
}
