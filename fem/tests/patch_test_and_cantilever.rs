//! The element checks of [`fem::samples`]: pure bending, the patch test on a distorted mesh,
//! and the cantilever against Timoshenko (accuracy and monotone convergence).

use fem::element::Formulation;

use fem::samples::*;

#[test]
fn pure_bending_is_exact_with_one_element_pair_through_the_depth() {
    let c = Cantilever::reference([4, 2, 2]);
    let (tip, exact) = pure_bending(&c, Formulation::Incompatible, 10.0).expect("solves");
    println!("pure bending 4x2x2 C3D8I: tip {tip:.12e} m, exact {exact:.12e} m");
    // The exact field is in the element's span: round-off of the solve only (cond ~1e6).
    approx::assert_relative_eq!(tip, exact, max_relative = 1e-9);
    // The trilinear brick locks: at 4×2×2 it bends far less than the exact beam.
    let (tip_std, _) = pure_bending(&c, Formulation::Standard, 10.0).expect("solves");
    assert!(tip_std < 0.5 * exact, "trilinear {tip_std:e} of {exact:e}");
}

#[test]
fn patch_test_passes_on_a_distorted_mesh() {
    let err = patch_test_error(Formulation::Incompatible).expect("solves");
    // A linear field is in the element's span and the Taylor-corrected modes carry no energy
    // under constant strain: only round-off of a 192-dof solve remains (cond(K) ~ 1e4).
    assert!(err < 1e-10, "patch test error {err:e}");
    // The trilinear brick passes too (it is conforming); a sanity check of the solver path.
    let err_std = patch_test_error(Formulation::Standard).expect("solves");
    assert!(err_std < 1e-10, "trilinear patch error {err_std:e}");
}

#[test]
fn cantilever_within_2_percent_of_timoshenko_at_4x4x20() {
    // Measured (fem/examples/cantilever_convergence.rs), relative to Timoshenko:
    // 10×2×2 −2.35 %, 20×4×4 −1.39 %, 40×8×8 −0.94 %, 80×16×16 −0.76 %. The 3D solution
    // itself converges to about −0.6 %: the fully clamped root also stops the Poisson
    // contraction of the section, which beam theory lets free. So the coarsest mesh that meets
    // the 2 % is 20×4×4 (four elements through the depth), stated here.
    let c = Cantilever::reference([20, 4, 4]);
    let exact = c.timoshenko_tip_deflection_m();
    let s = c.solve(Formulation::Incompatible).expect("solves");
    let rel = (s.tip_deflection_m - exact) / exact;
    println!(
        "cantilever 20x4x4 C3D8I: tip {:.6e} m, Timoshenko {:.6e} m, rel {:+.4}",
        s.tip_deflection_m, exact, rel
    );
    // The criterion.
    assert!(rel.abs() < 0.02, "relative error {rel}");
    // And the coarse 10×2×2 mesh stays within 2.5 % (measured −2.35 %): two incompatible
    // bricks through the depth already bend correctly.
    let coarse = Cantilever::reference([10, 2, 2]);
    let sc = coarse.solve(Formulation::Incompatible).expect("solves");
    assert!(((sc.tip_deflection_m - exact) / exact).abs() < 0.025);
    // Plain trilinear bricks lock at 10×2×2 (measured −31 %): why C3D8I is used.
    let std = coarse.solve(Formulation::Standard).expect("solves");
    assert!(
        std.tip_deflection_m < 0.8 * exact,
        "trilinear {:e}",
        std.tip_deflection_m
    );
}

#[test]
fn cantilever_converges_monotonically_from_below() {
    // Displacement-based elements are stiff: the tip deflection grows with refinement, and
    // the increments shrink (measured 1.9e-5, 8.8e-6 m: ratio 2.2 for h → h/2; the root
    // corner singularity keeps the order near 1).
    let d: Vec<f64> = [[10, 2, 2], [20, 4, 4], [40, 8, 8]]
        .iter()
        .map(|&div| {
            Cantilever::reference(div)
                .solve(Formulation::Incompatible)
                .expect("solves")
                .tip_deflection_m
        })
        .collect();
    assert!(d[0] < d[1] && d[1] < d[2]);
    let ratio = (d[1] - d[0]) / (d[2] - d[1]);
    // Observed order log2(ratio) between 0.5 and 2.5: first-order (singular corner) up to
    // the element's second order in smooth regions.
    assert!(
        ratio > 2f64.powf(0.5) && ratio < 2f64.powf(2.5),
        "ratio {ratio}"
    );
}
