//! The compliance of one body at a coarse grid of points on the loaded flanks of its teeth,
//! computed once (from the FE factorization, or analytically) and interpolated at the contact
//! points of every mesh position, with the half-space near-field correction.
//!
//! Grid: for each tooth of `teeth`, involute roll nodes t_k (k = 0..P) × axial nodes z_l
//! (l = 0..Z); node index (tooth·P + k)·Z + l. Node (k, l) stands for a uniform pressure on the
//! patch [s_{k−½}, s_{k+½}] × [z_{l−½}, z_{l+½}] of the flattened flank, s(t) = r_b t²/2 the
//! involute's arc length from the base circle and the half-indices the midpoints (clipped at the
//! grid ends). C[(a, b)] is the normal displacement of patch a per unit force on patch b [m/N].
//!
//! Near field (the split of Vijayakar 1991, with the coarse grid as the FE's resolution):
//!
//! ```text
//! C_ij = Σ_ab w_ia w_jb C_ab                                     (interpolated coarse compliance)
//!      + f · [ L(x_i − x_j; Δu_j, Δz_j) − Σ_ab w_ia w_jb L(x_a − x_b; Δs_b, Δz_b) ]   (same tooth)
//! ```
//!
//! with w the bilinear interpolation weights in (t, z), L the Love displacement of a uniform unit
//! force on a rectangle ([`super::half_space::love_rectangle_displacement`]) and
//! f = (1−ν²)/E. The bracket replaces the half-space response as the coarse grid resolves it by
//! the one at the resolution of the contact points: it is local (it decays over a coarse patch)
//! and exact where the coarse compliance is the half-space's. A coarse patch must span several FE
//! facets for the FE to resolve its load (the Hertz convergence of
//! [`super::cylinders::fe_hertz_cylinders`]: h ≤ patch/3).

use nalgebra::DMatrix;

use super::candidate_compliance::BodyGridCompliance;
use super::half_space::love_rectangle_displacement;

/// A body's compliance on the coarse flank grid of some of its teeth.
#[derive(Debug, Clone)]
pub struct FlankCompliance {
    /// Base radius r_b of the involute \[m\].
    pub base_radius_m: f64,
    /// The tooth indices covered (tooth k turned by k·2π/N from the reference tooth; an index
    /// is taken modulo `tooth_count`).
    pub teeth: Vec<i32>,
    /// Teeth N of the gear (for indices modulo N).
    pub tooth_count: u32,
    /// Roll nodes t_k \[rad\], ascending: the patch centres in arc length.
    pub roll_nodes_rad: Vec<f64>,
    /// Axial nodes z_l \[m\], ascending: the patch centres.
    pub z_nodes_m: Vec<f64>,
    /// Patch edges in roll \[rad\], P + 1 ascending values.
    pub roll_edges_rad: Vec<f64>,
    /// Patch edges in z \[m\], Z + 1 ascending values.
    pub z_edges_m: Vec<f64>,
    /// C [m/N], square of size teeth·P·Z.
    pub compliance_m_per_n: DMatrix<f64>,
    /// (1−ν²)/E of the body [1/Pa], for the near-field correction.
    pub half_space_factor_per_pa: f64,
}

/// Linear interpolation weights of x on ascending nodes, clamped to the ends.
pub(crate) fn linear_weights(nodes: &[f64], x: f64) -> [(usize, f64); 2] {
    let n = nodes.len();
    if n == 1 || x <= nodes[0] {
        return [(0, 1.0), (0, 0.0)];
    }
    if x >= nodes[n - 1] {
        return [(n - 1, 1.0), (n - 1, 0.0)];
    }
    let k = nodes
        .partition_point(|&v| v <= x)
        .saturating_sub(1)
        .min(n - 2);
    let f = (x - nodes[k]) / (nodes[k + 1] - nodes[k]);
    [(k, 1.0 - f), (k + 1, f)]
}

impl FlankCompliance {
    /// Number of roll nodes P.
    pub fn n_roll(&self) -> usize {
        self.roll_nodes_rad.len()
    }

    /// Number of axial nodes Z.
    pub fn n_z(&self) -> usize {
        self.z_nodes_m.len()
    }

    /// Arc length s(t) = r_b t²/2 \[m\].
    pub fn arc_m(&self, roll_rad: f64) -> f64 {
        0.5 * self.base_radius_m * roll_rad * roll_rad
    }

    /// Coarse patch of node (k, l): centre (s, z) and size (Δs, Δz) \[m\].
    pub fn patch(&self, k: usize, l: usize) -> ([f64; 2], [f64; 2]) {
        let s0 = self.arc_m(self.roll_edges_rad[k]);
        let s1 = self.arc_m(self.roll_edges_rad[k + 1]);
        let (z0, z1) = (self.z_edges_m[l], self.z_edges_m[l + 1]);
        ([0.5 * (s0 + s1), 0.5 * (z0 + z1)], [s1 - s0, z1 - z0])
    }

    /// Patch edges → node lists: roll nodes at the arc-length centres, z nodes at the centres.
    pub fn nodes_from_edges(
        base_radius_m: f64,
        roll_edges_rad: &[f64],
        z_edges_m: &[f64],
    ) -> (Vec<f64>, Vec<f64>) {
        let rolls = roll_edges_rad
            .windows(2)
            .map(|w| {
                let s = 0.25 * base_radius_m * (w[0] * w[0] + w[1] * w[1]);
                (2.0 * s / base_radius_m).sqrt()
            })
            .collect();
        let zs = z_edges_m.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        (rolls, zs)
    }

    /// Flat index of node (tooth position `ti` in `teeth`, k, l).
    pub fn index(&self, ti: usize, k: usize, l: usize) -> usize {
        (ti * self.n_roll() + k) * self.n_z() + l
    }

    /// Interpolation weights (flat node index, weight) of the flank point (tooth, t, z); `None`
    /// if the tooth is not in the grid.
    pub fn weights(&self, tooth: i32, roll_rad: f64, z_m: f64) -> Option<Vec<(usize, f64)>> {
        let n = self.tooth_count as i32;
        let ti = self
            .teeth
            .iter()
            .position(|&t| t.rem_euclid(n) == tooth.rem_euclid(n))?;
        let wt = linear_weights(&self.roll_nodes_rad, roll_rad);
        let wz = linear_weights(&self.z_nodes_m, z_m);
        let mut out = Vec::with_capacity(4);
        for (k, a) in wt {
            for (l, b) in wz {
                if a * b != 0.0 {
                    out.push((self.index(ti, k, l), a * b));
                }
            }
        }
        Some(out)
    }

    /// This body's share of [`super::candidate_compliance`], with `coarse_half_space` from
    /// [`FlankCompliance::coarse_half_space`].
    pub fn on_grid<'a>(&'a self, coarse_half_space: &'a DMatrix<f64>) -> BodyGridCompliance<'a> {
        BodyGridCompliance {
            compliance_m_per_n: &self.compliance_m_per_n,
            coarse_half_space_m_per_n: coarse_half_space,
            points_per_tooth: self.n_roll() * self.n_z(),
            half_space_factor_per_pa: self.half_space_factor_per_pa,
        }
    }

    /// The coarse half-space matrix of one tooth's grid: L(x_a − x_b; Δs_b, Δz_b) · f.
    pub fn coarse_half_space(&self) -> DMatrix<f64> {
        let (p, z) = (self.n_roll(), self.n_z());
        let m = p * z;
        let patches: Vec<([f64; 2], [f64; 2])> = (0..m).map(|i| self.patch(i / z, i % z)).collect();
        DMatrix::from_fn(m, m, |a, b| {
            let (ca, _) = patches[a];
            let (cb, sb) = patches[b];
            love_rectangle_displacement(
                ca[0] - cb[0],
                ca[1] - cb[1],
                0.5 * sb[0],
                0.5 * sb[1],
                self.half_space_factor_per_pa,
            )
        })
    }

    /// A body that is an elastic half-space under every tooth (no bending, no foundation): C is
    /// the coarse half-space matrix on each tooth and 0 between teeth. With the near-field
    /// correction the contact compliance is then exactly the fine half-space's: the reference
    /// that isolates the contact problem from the FE.
    pub fn half_space(
        base_radius_m: f64,
        teeth: Vec<i32>,
        tooth_count: u32,
        roll_edges_rad: Vec<f64>,
        z_edges_m: Vec<f64>,
        youngs_pa: f64,
        poisson: f64,
    ) -> Self {
        let (roll_nodes_rad, z_nodes_m) =
            Self::nodes_from_edges(base_radius_m, &roll_edges_rad, &z_edges_m);
        let mut me = Self {
            base_radius_m,
            teeth,
            tooth_count,
            roll_nodes_rad,
            z_nodes_m,
            roll_edges_rad,
            z_edges_m,
            compliance_m_per_n: DMatrix::zeros(0, 0),
            half_space_factor_per_pa: (1.0 - poisson * poisson) / youngs_pa,
        };
        let one = me.coarse_half_space();
        let m = one.nrows();
        let nt = me.teeth.len();
        let mut c = DMatrix::zeros(nt * m, nt * m);
        for t in 0..nt {
            c.view_mut((t * m, t * m), (m, m)).copy_from(&one);
        }
        me.compliance_m_per_n = c;
        me
    }
}
