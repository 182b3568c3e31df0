//! Two parallel cylinders pressed together, solved with the FE compliance of each body: the
//! validation of the contact analysis against Hertz (plane strain).
//!
//! Each body is a slice of its cylinder (|x| ≤ 0.4 R, from the contact line up to the height
//! 0.5 R, one element thick), meshed with the hexahedra of [`crate::element`], held on its top
//! face, with the axial displacement of every node held (plane strain). The mesh is uniform with
//! element size h₀ over |x|, depth ≤ 1.5 b and grows geometrically (ratio 1.2) beyond. The
//! candidate points are the contact-surface facets with |x| ≤ 1.4 b, each loaded by a uniform
//! traction (consistent nodal loads, [`LoadPoint::facet_uniform`]); the summed compliance
//! C = C₁ + C₂ and the gaps h(x) = (R₁ − √(R₁² − x²)) + (R₂ − √(R₂² − x²)) go to
//! [`solve_contact`] with the force P·t.
//!
//! The contact compliance is the FE compliance itself (no analytic near-field): the mesh at the
//! contact is made fine enough for it to converge, which [`fe_hertz_cylinders`] lets one show by
//! refining h₀/b.

use faer::Par;
use nalgebra::{DVector, Vector3};

use super::{solve_contact, ContactProblem, ContactSettings, HertzLineContact};
use crate::boundary::Constraints;
use crate::element::Formulation;
use crate::error::FemError;
use crate::material::Material;
use crate::mesh::builder::MeshBuilder;
use crate::mesh::{Facet, HexMesh};
use crate::solve::{FactorizedBody, LoadPoint};

/// Inputs of the FE Hertz problem.
#[derive(Debug, Clone, Copy)]
pub struct CylinderCase {
    /// Radius of cylinder 1 \[m\].
    pub radius_1_m: f64,
    /// Radius of cylinder 2 \[m\].
    pub radius_2_m: f64,
    /// Young's modulus \[Pa\] (both).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio (both), dimensionless.
    pub poisson_ratio: f64,
    /// Load per unit length P [N/m].
    pub load_per_length_n_per_m: f64,
    /// Contact element size over the Hertz half-width, h₀ / b, dimensionless.
    pub element_over_half_width: f64,
    /// Element kinematics.
    pub formulation: Formulation,
}

/// Result of [`fe_hertz_cylinders`] beside Hertz.
#[derive(Debug, Clone)]
pub struct CylinderResult {
    /// The Hertz reference.
    pub hertz: HertzLineContact,
    /// FE contact half-width \[m\]: the outer edge of the outermost loaded facet (the facet
    /// centre x_c is loaded when b ≳ x_c, so b ∈ [x_c, x_c + h₀]: the edge is the middle estimate).
    pub half_width_m: f64,
    /// FE half-width from the second moment of the load, b_m = 2 √(Σ x² F / Σ F) \[m\] (for the
    /// Hertz ellipse ∫x²p dx / ∫p dx = b²/4): a measure that does not jump with the facet grid.
    pub half_width_moment_m: f64,
    /// FE peak pressure \[Pa\]: largest facet force over facet area.
    pub peak_pressure_pa: f64,
    /// Facet centres x \[m\] and their pressures \[Pa\].
    pub pressure_profile: Vec<(f64, f64)>,
    /// Largest relative residual of the contact conditions.
    pub residual: f64,
    /// Free dofs of the two bodies.
    pub free_dofs: [usize; 2],
}

/// Node coordinates along one direction: uniform step `h0` up to `fine`, then growing by 1.2
/// per element up to `total` (the last step trimmed to land on it).
fn graded(h0: f64, fine: f64, total: f64) -> Vec<f64> {
    let mut s = vec![0.0];
    let mut x = 0.0;
    while x + 0.5 * h0 < fine.min(total) {
        x += h0;
        s.push(x);
    }
    let mut h = h0;
    while x < total {
        h *= 1.2;
        if x + 1.5 * h >= total {
            x = total;
        } else {
            x += h;
        }
        s.push(x);
    }
    s
}

/// Mesh of one cylinder slice, contact line along z at (0, 0), the body above it (y > 0).
/// Returns the mesh and the contact facets ordered by x.
fn slice_mesh(radius_m: f64, h0: f64, fine: f64, thickness_m: f64) -> (HexMesh, Vec<(f64, Facet)>) {
    let half = graded(h0, fine, 0.4 * radius_m);
    let mut xs: Vec<f64> = half.iter().rev().map(|v| -v).collect();
    xs.extend_from_slice(&half[1..]);
    let height = 0.5 * radius_m;
    let depth = graded(h0, fine, height);
    let mut b = MeshBuilder::new(1e-4 * h0);
    let (ni, nj) = (xs.len(), depth.len());
    let mut id = vec![[0usize; 2]; ni * nj];
    for (i, &x) in xs.iter().enumerate() {
        let ys = radius_m - (radius_m * radius_m - x * x).sqrt();
        for (j, &d) in depth.iter().enumerate() {
            let y = ys + (height - ys) * d / height;
            for (k, z) in [0.0, thickness_m].into_iter().enumerate() {
                id[i * nj + j][k] = b.node(Vector3::new(x, y, z));
            }
        }
    }
    let mut contact = Vec::new();
    for i in 0..ni - 1 {
        for j in 0..nj - 1 {
            let n = |ii: usize, jj: usize, k: usize| id[ii * nj + jj][k];
            let e = b.element([
                n(i, j, 0),
                n(i + 1, j, 0),
                n(i + 1, j + 1, 0),
                n(i, j + 1, 0),
                n(i, j, 1),
                n(i + 1, j, 1),
                n(i + 1, j + 1, 1),
                n(i, j + 1, 1),
            ]);
            if j == 0 {
                // Face 2 = corners (0, 1, 5, 4): the η = −1 face, the contact surface.
                contact.push((
                    0.5 * (xs[i] + xs[i + 1]),
                    Facet {
                        element: e,
                        face: 2,
                    },
                ));
            }
        }
    }
    let top: Vec<usize> = (0..ni).flat_map(|i| id[i * nj + nj - 1]).collect();
    b.add_nodes_to_set("top", top);
    (b.finish(), contact)
}

fn factorized_slice(
    case: &CylinderCase,
    radius_m: f64,
    h0: f64,
    fine: f64,
    thickness_m: f64,
) -> Result<(FactorizedBody, Vec<(f64, Facet)>), FemError> {
    let (mesh, contact) = slice_mesh(radius_m, h0, fine, thickness_m);
    let mut cons = Constraints::free(mesh.n_nodes());
    cons.hold_set(&mesh, "top")?;
    for node in 0..mesh.n_nodes() {
        cons.hold_dof(node, 2)?;
    }
    let material = Material::new(case.youngs_modulus_pa, case.poisson_ratio)?;
    let body = FactorizedBody::new(mesh, material, case.formulation, &cons, Par::Seq)?;
    Ok((body, contact))
}

/// Solves the two-cylinder contact with FE compliances and compares with Hertz.
///
/// # Errors
/// Mesh, factorization and contact errors ([`FemError`]).
pub fn fe_hertz_cylinders(case: &CylinderCase) -> Result<CylinderResult, FemError> {
    let hertz = HertzLineContact::same_material(
        case.radius_1_m,
        case.radius_2_m,
        case.youngs_modulus_pa,
        case.poisson_ratio,
        case.load_per_length_n_per_m,
    );
    let b = hertz.half_width_m();
    let h0 = case.element_over_half_width * b;
    let fine = 1.5 * b;
    let thickness_m = h0;
    let (body1, facets1) = factorized_slice(case, case.radius_1_m, h0, fine, thickness_m)?;
    let (body2, facets2) = factorized_slice(case, case.radius_2_m, h0, fine, thickness_m)?;
    let pick = |f: &[(f64, Facet)]| -> Vec<(f64, Facet)> {
        f.iter()
            .copied()
            .filter(|(x, _)| x.abs() <= 1.4 * b)
            .collect()
    };
    let (c1, c2) = (pick(&facets1), pick(&facets2));
    if c1.len() != c2.len()
        || c1
            .iter()
            .zip(&c2)
            .any(|(a, b2)| (a.0 - b2.0).abs() > 1e-3 * h0)
    {
        return Err(FemError::InvalidContactProblem {
            position: 0,
            reason: format!(
                "contact facets of the two slices differ ({} vs {})",
                c1.len(),
                c2.len()
            ),
        });
    }
    let up = Vector3::y();
    let p1: Vec<LoadPoint> = c1
        .iter()
        .map(|(_, f)| LoadPoint::facet_uniform(&body1.mesh, *f, up))
        .collect();
    let p2: Vec<LoadPoint> = c2
        .iter()
        .map(|(_, f)| LoadPoint::facet_uniform(&body2.mesh, *f, up))
        .collect();
    let compliance = body1.compliance(&p1)? + body2.compliance(&p2)?;
    let sag = |r: f64, x: f64| r - (r * r - x * x).sqrt();
    let xs: Vec<f64> = c1.iter().map(|(x, _)| *x).collect();
    let n = xs.len();
    let problem = ContactProblem {
        compliance_m_per_n: compliance,
        initial_gap_m: DVector::from_fn(n, |i, _| {
            sag(case.radius_1_m, xs[i]) + sag(case.radius_2_m, xs[i])
        }),
        approach_per_unit: DVector::from_element(n, 1.0),
        load: case.load_per_length_n_per_m * thickness_m,
    };
    let sol = solve_contact(&problem, &ContactSettings::default(), 0)?;
    let area = |i: usize| {
        let (_, a) = body1.mesh.facet_normal_area(c1[i].1);
        a
    };
    let pressure_profile: Vec<(f64, f64)> =
        (0..n).map(|i| (xs[i], sol.force_n[i] / area(i))).collect();
    let peak_pressure_pa = pressure_profile.iter().map(|p| p.1).fold(0.0, f64::max);
    let (first, last) = (sol.active[0], sol.active[sol.active.len() - 1]);
    let half_width_m = 0.5 * (xs[last] - xs[first]) + 0.5 * h0;
    let total: f64 = sol.force_n.iter().sum();
    let second: f64 = (0..n).map(|i| xs[i] * xs[i] * sol.force_n[i]).sum();
    let half_width_moment_m = 2.0 * (second / total).sqrt();
    Ok(CylinderResult {
        hertz,
        half_width_m,
        half_width_moment_m,
        peak_pressure_pa,
        pressure_profile,
        residual: sol.residuals.max(),
        free_dofs: [body1.stats.n_free_dofs, body2.stats.n_free_dofs],
    })
}
