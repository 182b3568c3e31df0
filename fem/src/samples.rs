//! Reference problems with their exact answers: the patch test and the end-loaded cantilever.
//!
//! Each returns the problem, the answer and the tolerance that the answer is held to, so a test
//! and a convergence study share one definition.

use crate::boundary::Constraints;
use crate::element::Formulation;
use crate::error::FemError;
use crate::material::Material;
use crate::mesh::block::block;
use crate::mesh::HexMesh;
use crate::solve::{solve_prescribed, FactorStats, FactorizedBody, LoadPoint};
use faer::Par;
use nalgebra::{Matrix3, Vector3};

/// The patch test: a 3×3×3 mesh of the cube [0, 1 mm]³ with every interior node moved
/// (elements become general hexahedra), the boundary displaced by the linear field
/// u(x) = u₀ + G x, no body force. An element that passes reproduces u at every interior node,
/// to round-off. Returns (mesh, u₀ (m), G (-)).
pub fn patch_test() -> (HexMesh, Vector3<f64>, Matrix3<f64>) {
    let h = 1.0e-3;
    let mut mesh = block([h, h, h], [3, 3, 3]);
    let step = h / 3.0;
    for x in mesh.nodes_m.iter_mut() {
        let interior = (0..3).all(|k| x[k] > 1e-9 && x[k] < h - 1e-9);
        if interior {
            // Deterministic, different moves for each node, up to ±0.3 of a cell.
            let s = (x[0] * 7.1e3 + x[1] * 3.7e3 + x[2] * 5.3e3).sin();
            let t = (x[0] * 2.9e3 - x[1] * 6.1e3 + x[2] * 1.3e3).cos();
            *x += Vector3::new(0.3 * s, -0.25 * t, 0.2 * s * t) * step;
        }
    }
    let u0 = Vector3::new(1.0e-6, -2.0e-6, 0.5e-6);
    let g = Matrix3::new(
        1.0e-3, 2.0e-4, -3.0e-4, -1.0e-4, 5.0e-4, 2.5e-4, 3.0e-4, -2.0e-4, -4.0e-4,
    );
    (mesh, u0, g)
}

/// Solves the patch test and returns the largest error at the interior nodes relative to the
/// largest displacement, max |u_h − u| / max |u|.
///
/// # Errors
/// As [`solve_prescribed`].
pub fn patch_test_error(formulation: Formulation) -> Result<f64, FemError> {
    let (mesh, u0, g) = patch_test();
    let exact: Vec<Vector3<f64>> = mesh.nodes_m.iter().map(|x| u0 + g * x).collect();
    let boundary: std::collections::BTreeSet<usize> = mesh
        .boundary_facets()
        .iter()
        .flat_map(|&f| mesh.facet_nodes(f))
        .collect();
    let prescribed: Vec<(usize, f64)> = boundary
        .iter()
        .flat_map(|&n| (0..3).map(move |c| (3 * n + c, c, n)))
        .map(|(dof, c, n)| (dof, exact[n][c]))
        .collect();
    let u = solve_prescribed(&mesh, &Material::steel(), formulation, &prescribed, &[])?;
    let umax = exact.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let err = u
        .iter()
        .zip(&exact)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    Ok(err / umax)
}

/// An end-loaded cantilever of rectangular section: axis x ∈ [0, L], height h along y (the
/// bending direction), width b along z; the face x = 0 clamped (all dofs held), a shear force P
/// along +y spread as a uniform traction over the face x = L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cantilever {
    /// L (m)
    pub length_m: f64,
    /// h (m) (along y)
    pub height_m: f64,
    /// b (m) (along z)
    pub width_m: f64,
    /// P (N)
    pub force_n: f64,
    /// the material
    pub material: Material,
    /// elements along (x, y, z)
    pub divisions: [usize; 3],
}

/// The solved cantilever.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CantileverSolution {
    /// mean tip deflection over the loaded face (the displacement work-conjugate to P) (m)
    pub tip_deflection_m: f64,
    /// sizes and timings
    pub stats: FactorStats,
}

impl Cantilever {
    /// The reference beam: L = 100 mm, h = b = 10 mm (L/h = 10), steel, P = 1 kN, on `divisions`.
    pub fn reference(divisions: [usize; 3]) -> Self {
        Self {
            length_m: 0.1,
            height_m: 0.01,
            width_m: 0.01,
            force_n: 1000.0,
            material: Material::steel(),
            divisions,
        }
    }

    /// Timoshenko's tip deflection with Cowper's shear coefficient for a rectangle:
    ///
    /// ```text
    /// δ = P L³ / (3 E I) + P L / (κ G A),   I = b h³/12,  A = b h,  κ = 10(1 + ν)/(12 + 11ν)
    /// ```
    /// (S. P. Timoshenko, J. N. Goodier, Theory of Elasticity, 3rd ed., §21; G. R. Cowper, J.
    /// Appl. Mech. 33 (1966) 335–340.)
    pub fn timoshenko_tip_deflection_m(&self) -> f64 {
        let e = self.material.youngs_modulus_pa;
        let nu = self.material.poisson_ratio;
        let g = self.material.shear_modulus_pa();
        let i = self.width_m * self.height_m.powi(3) / 12.0;
        let a = self.width_m * self.height_m;
        let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
        let l = self.length_m;
        self.force_n * l.powi(3) / (3.0 * e * i) + self.force_n * l / (kappa * g * a)
    }

    /// The mesh: a block of `divisions` elements.
    pub fn mesh(&self) -> HexMesh {
        block([self.length_m, self.height_m, self.width_m], self.divisions)
    }

    /// The tip load split over the facets of the face x = L: (uniform unit load on the facet,
    /// its area share), shares summing to 1.
    ///
    /// # Errors
    /// [`FemError::MissingSet`] if the mesh has no `x1` facet set.
    pub fn unit_tip_loads(&self, mesh: &HexMesh) -> Result<Vec<(LoadPoint, f64)>, FemError> {
        let tip: Vec<_> = mesh.facet_set("x1")?.to_vec();
        let area_total: f64 = tip.iter().map(|&f| mesh.facet_normal_area(f).1).sum();
        Ok(tip
            .iter()
            .map(|&f| {
                let share = mesh.facet_normal_area(f).1 / area_total;
                (LoadPoint::facet_uniform(mesh, f, Vector3::y()), share)
            })
            .collect())
    }

    /// The tip deflection read from nodal displacements u (m): the area-weighted mean u_y over
    /// the loaded face (work-conjugate to P).
    ///
    /// # Errors
    /// As [`Cantilever::unit_tip_loads`].
    pub fn tip_deflection_from(&self, mesh: &HexMesh, u: &[Vector3<f64>]) -> Result<f64, FemError> {
        Ok(self
            .unit_tip_loads(mesh)?
            .iter()
            .map(|(p, s)| s * p.weights.iter().map(|&(n, w)| w * u[n][1]).sum::<f64>())
            .sum())
    }

    /// Solves the cantilever with the given element.
    ///
    /// # Errors
    /// As [`FactorizedBody::new`].
    pub fn solve(&self, formulation: Formulation) -> Result<CantileverSolution, FemError> {
        let mesh = self.mesh();
        let mut cons = Constraints::free(mesh.n_nodes());
        cons.hold_set(&mesh, "x0")?;
        let points = self.unit_tip_loads(&mesh)?;
        let body = FactorizedBody::new(mesh, self.material, formulation, &cons, Par::Seq)?;
        let loads: Vec<(LoadPoint, f64)> = points
            .iter()
            .map(|(p, s)| (p.clone(), s * self.force_n))
            .collect();
        let u = body.displacement(&loads)?;
        let tip_deflection_m = points
            .iter()
            .map(|(p, s)| s * p.weights.iter().map(|&(n, w)| w * u[n][1]).sum::<f64>())
            .sum();
        Ok(CantileverSolution {
            tip_deflection_m,
            stats: body.stats,
        })
    }
}

/// Pure bending of the [`Cantilever`] beam by an end moment M about z, with only the supports
/// the exact 3D solution allows (u_x = 0 on the root face, u_y = u_z = 0 at the root centroid,
/// u_z = 0 at the root node on the bottom edge below it, where the exact u_z vanishes too), the
/// moment applied as the consistent nodal loads of the linear traction σ_xx = −M (y − h/2)/I on
/// the end face. Returns (deflection of the tip centroid along y, the exact value κL²/2, κ = M/(EI)); the St Venant solution
///
/// ```text
/// u_x = −κ x ŷ,   u_y = κ/2 (x² + ν(ŷ² − ẑ²)),   u_z = κ ν ŷ ẑ      (ŷ, ẑ from the centroid)
/// ```
/// (Timoshenko & Goodier §102) is quadratic, which the incompatible brick represents exactly
/// on rectangular elements.
///
/// # Errors
/// As [`FactorizedBody::new`].
pub fn pure_bending(
    c: &Cantilever,
    formulation: Formulation,
    moment_n_m: f64,
) -> Result<(f64, f64), FemError> {
    let mesh = c.mesh();
    let (h, b) = (c.height_m, c.width_m);
    let near = |x: f64, y: f64| (x - y).abs() < 1e-9 * c.length_m;
    let mut cons = Constraints::free(mesh.n_nodes());
    let mut centre_root = None;
    let mut centre_tip = None;
    let mut side_root = None;
    for (n, x) in mesh.nodes_m.iter().enumerate() {
        if near(x[0], 0.0) {
            cons.hold_dof(n, 0)?;
            if near(x[1], h / 2.0) && near(x[2], b / 2.0) {
                centre_root = Some(n);
            }
            if near(x[1], 0.0) && near(x[2], b / 2.0) {
                side_root = Some(n);
            }
        }
        if near(x[0], c.length_m) && near(x[1], h / 2.0) && near(x[2], b / 2.0) {
            centre_tip = Some(n);
        }
    }
    let (Some(cr), Some(sr), Some(ct)) = (centre_root, side_root, centre_tip) else {
        return Err(FemError::InvalidSetting {
            key: "pure_bending.divisions",
            value: c.divisions[1] as f64,
            valid: "even divisions in y and z (a node at the section centroid)",
        });
    };
    cons.hold_dof(cr, 1)?;
    cons.hold_dof(cr, 2)?;
    cons.hold_dof(sr, 2)?;
    let i = b * h.powi(3) / 12.0;
    let mut loads = Vec::new();
    for &f in mesh.facet_set("x1")? {
        let x = mesh.facet_coords(f);
        let nodes = mesh.facet_nodes(f);
        let mut w = [0.0; 4];
        for (st, wg) in crate::quadrature::gauss_square(2) {
            let nsh = crate::element::hex8::face_shape(st);
            let p: Vector3<f64> = (0..4).map(|k| x[k] * nsh[k]).sum();
            let da = crate::element::hex8::face_area_vector(&x, st).norm() * wg;
            let sigma = -moment_n_m * (p[1] - h / 2.0) / i;
            for k in 0..4 {
                w[k] += nsh[k] * sigma * da;
            }
        }
        for k in 0..4 {
            loads.push((LoadPoint::at_node(nodes[k], Vector3::x()), w[k]));
        }
    }
    let body = FactorizedBody::new(mesh, c.material, formulation, &cons, Par::Seq)?;
    let u = body.displacement(&loads)?;
    let kappa = moment_n_m / (c.material.youngs_modulus_pa * i);
    Ok((u[ct][1], kappa * c.length_m.powi(2) / 2.0))
}
