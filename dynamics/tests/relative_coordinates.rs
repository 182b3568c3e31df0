//! The relative coordinates of the continuation (dynamics::relative_coordinates): reduce undoes
//! embed, and a rigid rotation changes neither the reduced state nor the mesh deflection.

use dynamics::relative_coordinates::RelState;
use dynamics::{Model, RelativeCoordinates};

#[test]
fn reduce_undoes_embed_and_keeps_the_mesh_deflection() {
    let p = dynamics::samples::seed_params().expect("bundled config");
    let t = dynamics::samples::SyntheticMeshStiffness::bundled_example()
        .table()
        .expect("table");
    let m = Model::new(&p, &t, "synthetic").expect("model");
    let rc = RelativeCoordinates::new(&m);
    let u = RelState::from_fn(|i, _| 1e-6 * (1.0 + i as f64) * if i < 5 { 1.0 } else { 3e3 });
    let x = rc.embed(&u);
    assert!((rc.reduce(&x) - u).amax() <= 1e-22);
    // The M-weighted rigid rotation of the embedded state is zero (to rounding).
    let rho = m.mass_kg[2] * x[2] + m.mass_kg[5] * x[5];
    assert!(rho.abs() <= 1e-18 * m.mass_kg[2] * x[2].abs());
    // A rigid rotation added to x changes neither u nor λ.
    let mut xr = x;
    xr[2] += 1e-3;
    xr[5] += 1e-3;
    assert!((rc.reduce(&xr) - u).amax() <= 1e-18);
    let ex = m.excitation_at_phase(0.3);
    let (l0, _) = m.mesh_deflection(&x, &ex);
    let (l1, _) = m.mesh_deflection(&xr, &ex);
    assert!((l0 - l1).abs() <= 1e-17);
}
