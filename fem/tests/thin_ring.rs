//! A thin ring under two opposite point loads against curved-beam theory: the check of the FE
//! body (C3D8I hexahedra on a curved, faceted body) that the whole face gear's ring and web
//! stand on.
//!
//! Ring of mean radius R, radial thickness h, axial width b, loads W at θ = 0 and θ = π
//! pressing inward along x. Castigliano on the thin curved beam (the strain energy per length
//! M²/2EI + N²/2EA − MN/EAR + F V²/2GA, bending, hoop, their curved-beam coupling and shear, as
//! Roark's Formulas for Stress and Strain derives its ring cases, ch. 9) gives the increase of
//! the diameter across the loads (along y), with the redundant moment at the load point from
//! ∂U/∂M₀ = 0:
//!
//! ```text
//! M(θ) = M₀ − (W R/2) sin θ,   N(θ) = (W/2) sin θ,   V(θ) = −(W/2) cos θ   (θ from the load)
//! ΔD_y = (W R³ / (E I)) · [2/π − 1/2 + β/2 − α (3/2 − 4/π)]
//! α = I / (A R²),  β = F E I / (G A R²)  (F = 6/5, rectangle),  I = b h³/12,  A = b h
//! ```
//!
//! (bending alone: (2/π − 1/2) = 0.1366 W R³/(E I); here the other terms add 0.20 %). The quarter ring θ ∈ [0, π/2] is meshed, symmetric about
//! both planes (u_y = 0 on y = 0, u_x = 0 on x = 0, u_z = 0 at one node); the half load W/2 acts
//! on the θ = 0 section as a uniform traction along −x (the shear force beside the load point),
//! and ΔD_y/2 is the mean u_y of the θ = π/2 section, a quarter turn from the load, where the
//! section is beam-like (Saint-Venant: the load's local field decays over a few h, and the
//! section is πR/2 = 31 h away).

use fem::boundary::Constraints;
use fem::element::Formulation;
use fem::material::Material;
use fem::mesh::builder::MeshBuilder;
use fem::mesh::HexMesh;
use fem::solve::{FactorizedBody, LoadPoint};
use nalgebra::Vector3;
use std::f64::consts::PI;

const R_M: f64 = 0.1;
const H_M: f64 = 0.005;
const B_M: f64 = 0.010;
const E_PA: f64 = 206e9;
const NU: f64 = 0.3;

/// The quarter ring with `nt` elements along the quarter, `nr` through h and `nz` across b.
fn quarter_ring(nt: usize, nr: usize, nz: usize) -> HexMesh {
    let mut mb = MeshBuilder::new(1e-9);
    let at = |i: usize, j: usize, k: usize| {
        let a = 0.5 * PI * i as f64 / nt as f64;
        let r = R_M - 0.5 * H_M + H_M * j as f64 / nr as f64;
        let z = B_M * k as f64 / nz as f64;
        Vector3::new(r * a.cos(), r * a.sin(), z)
    };
    for i in 0..nt {
        for j in 0..nr {
            for k in 0..nz {
                let c = [
                    at(i, j, k),
                    at(i, j + 1, k),
                    at(i + 1, j + 1, k),
                    at(i + 1, j, k),
                    at(i, j, k + 1),
                    at(i, j + 1, k + 1),
                    at(i + 1, j + 1, k + 1),
                    at(i + 1, j, k + 1),
                ];
                let ids = c.map(|x| mb.node(x));
                mb.element(ids);
            }
        }
    }
    mb.finish()
}

/// ΔD_y (m) of the FE quarter ring under W = `load_n`.
fn fe_diameter_change(nt: usize, nr: usize, nz: usize, load_n: f64) -> f64 {
    let mesh = quarter_ring(nt, nr, nz);
    assert!(mesh.check_jacobians().is_ok());
    let tol = 1e-9;
    let mut cons = Constraints::free(mesh.n_nodes());
    for (n, x) in mesh.nodes_m.iter().enumerate() {
        if x.y.abs() < tol {
            cons.hold_dof(n, 1).expect("node");
        }
        if x.x.abs() < tol {
            cons.hold_dof(n, 0).expect("node");
        }
    }
    cons.hold_dof(0, 2).expect("node");
    let section0: Vec<_> = mesh
        .boundary_facets()
        .into_iter()
        .filter(|&f| mesh.facet_coords(f).iter().all(|p| p.y.abs() < tol))
        .collect();
    assert_eq!(section0.len(), nr * nz);
    let load = LoadPoint::facets_uniform(&mesh, &section0, Vector3::new(-1.0, 0.0, 0.0));
    let top: Vec<usize> = (0..mesh.n_nodes())
        .filter(|&n| mesh.nodes_m[n].x.abs() < tol)
        .collect();
    let body = FactorizedBody::new(
        mesh,
        Material::new(E_PA, NU).expect("steel"),
        Formulation::Incompatible,
        &cons,
        faer::Par::Seq,
    )
    .expect("symmetry planes hold the rigid modes");
    let u = body.displacement(&[(load, 0.5 * load_n)]).expect("solves");
    // The section's mean u_y: nodes equally spaced across h and b, so the node mean is the
    // trapezoidal mean over the section, exact for the linear bending field.
    let w = |n: usize| {
        let x = body.mesh.nodes_m[n];
        let j_edge = ((x.xy().norm() - (R_M - 0.5 * H_M)).abs() < tol)
            || ((x.xy().norm() - (R_M + 0.5 * H_M)).abs() < tol);
        let k_edge = x.z.abs() < tol || (x.z - B_M).abs() < tol;
        (if j_edge { 0.5 } else { 1.0 }) * (if k_edge { 0.5 } else { 1.0 })
    };
    let (sum, wsum) = top
        .iter()
        .fold((0.0, 0.0), |(s, t), &n| (s + w(n) * u[n].y, t + w(n)));
    2.0 * sum / wsum
}

fn closed_form(load_n: f64) -> f64 {
    let i = B_M * H_M.powi(3) / 12.0;
    let a = B_M * H_M;
    let g = E_PA / (2.0 * (1.0 + NU));
    let alpha = i / (a * R_M * R_M);
    let beta = 1.2 * E_PA * i / (g * a * R_M * R_M);
    load_n * R_M.powi(3) / (E_PA * i) * (2.0 / PI - 0.5 + 0.5 * beta - alpha * (1.5 - 4.0 / PI))
}

/// The FE diameter change converges to the closed form as the elements shrink. Three meshes,
/// each halving every element size; the tolerance of the finest is what the element size
/// justifies: its discretization error, estimated from the last two meshes by Richardson with
/// the order observed from all three (|δ_h/2 − δ_h| / (2^p − 1)), times 2 for safety, plus the
/// terms the thin curved-beam energy leaves out (the section's warping and the exact curved-beam
/// neutral axis, O((h/R)²) = 0.25 % of the answer). Measured: −0.42, −0.23, −0.15 % on the
/// three meshes, observed order 1.2, tolerance 0.38 %.
#[test]
fn thin_ring_under_opposite_point_loads_matches_curved_beam_theory() {
    let w = 1000.0;
    let exact = closed_form(w);
    let meshes = [(24, 1, 1), (48, 2, 2), (96, 4, 4)];
    let d: Vec<f64> = meshes
        .iter()
        .map(|&(nt, nr, nz)| fe_diameter_change(nt, nr, nz, w))
        .collect();
    for ((nt, nr, nz), v) in meshes.iter().zip(&d) {
        println!(
            "quarter ring {nt}x{nr}x{nz}: ΔD_y {v:.6e} m, closed form {exact:.6e} m ({:+.3} %)",
            100.0 * (v / exact - 1.0)
        );
    }
    assert!(d.iter().all(|v| v.is_finite() && *v > 0.0), "{d:?}");
    let p = ((d[1] - d[0]) / (d[2] - d[1])).abs().log2();
    let disc = (d[2] - d[1]).abs() / (2f64.powf(p.max(1.0)) - 1.0);
    let tol = 2.0 * disc + 0.0025 * exact;
    println!(
        "observed order {p:.2}, discretization estimate {:.3} %, tolerance {:.3} %",
        100.0 * disc / exact,
        100.0 * tol / exact
    );
    assert!(
        (d[2] - exact).abs() <= tol,
        "finest ΔD_y {:.6e} vs {exact:.6e} m (tolerance {tol:.3e})",
        d[2]
    );
    // The error falls with the element size (the mesh converges, not just sits near the answer).
    assert!((d[2] - exact).abs() < (d[0] - exact).abs());
}
