//! The compliance matrix of a mesh position's contact candidates, assembled from the two bodies'
//! coarse flank compliances with the near-field correction (the split of
//! [`super::FlankCompliance`], Vijayakar 1991):
//!
//! ```text
//! C_ij = W_i·C_p·W_jᵀ + W_i·C_g·W_jᵀ                                  (every pair i, j)
//!      + L(x_i − x_j; Δ_j)·(f_p + f_g) − W_i·Λ_p·W_jᵀ − W_i·Λ_g·W_jᵀ   (i, j in one group)
//! C ← ½ (C + Cᵀ)
//! ```
//!
//! W_i the interpolation weights of candidate i on a body's coarse grid, C_p, C_g the coarse
//! compliances [m/N], Λ the coarse half-space of one tooth (indices taken modulo the points per
//! tooth), L the Love rectangle ([`super::half_space::love_rectangle_displacement`]) over the
//! candidate's patch Δ_j, f = (1−ν²)/E. A group is one tooth pair: the near field acts within a
//! flank and not across teeth. The symmetrization removes the solver's round-off in C and the
//! asymmetry of Λ between patches of different size.
//!
//! Each product W·C·Wᵀ runs on the grid points the candidates touch (at most four per
//! candidate): C is gathered onto them once, then T = C·Wᵀ and W·T, so a product costs
//! O(n·|U| + n²) for n candidates on |U| grid points rather than 16 n² scattered reads of C.

use nalgebra::DMatrix;

use super::half_space::love_rectangle_displacement;

/// Where one contact candidate sits on the two bodies' coarse grids.
#[derive(Debug, Clone, PartialEq)]
pub struct CandidateOnGrids {
    /// Bilinear weights (grid index, weight) on the pinion's coarse grid.
    pub pinion_weights: Vec<(usize, f64)>,
    /// Bilinear weights on the gear's (or face gear's) coarse grid.
    pub gear_weights: Vec<(usize, f64)>,
    /// Tooth pair of the candidate: the near field acts within one group.
    pub group: usize,
    /// Flattened flank coordinates (arc length s, axial z) \[m\].
    pub local_m: [f64; 2],
    /// Sides of the candidate's patch (Δs, Δz) \[m\].
    pub patch_m: [f64; 2],
    /// The candidate's place on a regular profile row, when it is on one: (row id, index k),
    /// with s = s₀(row) + k·Δs. Candidates of one row share z, s₀ and the patch, so the Love
    /// term between two rows depends only on k_i − k_j and is evaluated once per difference.
    pub profile_row: Option<(usize, i64)>,
}

/// One body's share of the candidate compliance.
#[derive(Debug, Clone, Copy)]
pub struct BodyGridCompliance<'a> {
    /// The coarse compliance C [m/N] of every grid point.
    pub compliance_m_per_n: &'a DMatrix<f64>,
    /// The coarse half-space Λ [m/N] of one tooth's grid (`points_per_tooth` square).
    pub coarse_half_space_m_per_n: &'a DMatrix<f64>,
    /// Grid points per tooth: a grid index modulo this is the index in Λ.
    pub points_per_tooth: usize,
    /// (1−ν²)/E of the body [1/Pa].
    pub half_space_factor_per_pa: f64,
}

/// Up to four (grid index, weight) pairs, padded with zero weights: bilinear interpolation
/// touches at most four grid points, and a fixed length lets the inner loops unroll.
type Weights4 = [(usize, f64); 4];

/// out += W·C·Wᵀ for the candidates' `weights`, with the grid index mapped by `map` before it
/// reads C (`out` is n × n for n candidates; summed into, so both bodies share one matrix).
fn add_sandwich(
    out: &mut DMatrix<f64>,
    c: &DMatrix<f64>,
    weights: &[&[(usize, f64)]],
    map: impl Fn(usize) -> usize,
) {
    let n = weights.len();
    let mut used: Vec<usize> = weights
        .iter()
        .flat_map(|w| w.iter().map(|&(a, _)| map(a)))
        .collect();
    used.sort_unstable();
    used.dedup();
    let at = |a: usize| used.partition_point(|&u| u < a);
    let compressed: Vec<Vec<(usize, f64)>> = weights
        .iter()
        .map(|w| w.iter().map(|&(a, x)| (at(map(a)), x)).collect())
        .collect();
    // Bilinear weights: at most four per candidate, padded for the unrolled loop below.
    let four: Option<Vec<Weights4>> = compressed
        .iter()
        .map(|w| {
            (w.len() <= 4).then(|| {
                let mut out = [(0, 0.0); 4];
                out[..w.len()].copy_from_slice(w);
                out
            })
        })
        .collect();
    let m = used.len();
    let c_used = DMatrix::from_fn(m, m, |a, b| c[(used[a], used[b])]);
    let cu = c_used.as_slice();
    // T = C_UU·Wᵀ (column j = Σ_b w_jb C_UU[:, b]), stored column by column.
    let mut t = vec![0.0; m * n];
    for (col, w) in t.chunks_exact_mut(m).zip(&compressed) {
        for &(b, y) in w {
            if y != 0.0 {
                for (tv, cv) in col.iter_mut().zip(&cu[b * m..(b + 1) * m]) {
                    *tv += y * cv;
                }
            }
        }
    }
    // (W·T)[i, j] = Σ_a w_ia T[a, j].
    for (j, col) in out.as_mut_slice().chunks_exact_mut(n).enumerate() {
        let tj = &t[j * m..(j + 1) * m];
        match &four {
            Some(four) => {
                for (v, w) in col.iter_mut().zip(four) {
                    *v += w[0].1 * tj[w[0].0]
                        + w[1].1 * tj[w[1].0]
                        + w[2].1 * tj[w[2].0]
                        + w[3].1 * tj[w[3].0];
                }
            }
            None => {
                for (v, w) in col.iter_mut().zip(&compressed) {
                    *v += w.iter().map(|&(a, x)| x * tj[a]).sum::<f64>();
                }
            }
        }
    }
}

/// The profile rows of one group's members: for two members on rows (a, b) with indices
/// (k_i, k_j) and the same patch, (Δs, Δz) = (s₀_a − s₀_b + (k_i − k_j)·Δs_patch, z_a − z_b), so
/// the Love term has one value per (a, b, k_i − k_j).
struct RowLattice {
    /// Per member: (local row index, k), or `None` off the lattice.
    place: Vec<Option<(usize, i64)>>,
    /// Per local row: s₀, z and the patch's Δs.
    rows: Vec<(f64, f64, f64)>,
    /// Indices k of the members span [k_min, k_min + span).
    span: i64,
}

impl RowLattice {
    fn new(candidates: &[CandidateOnGrids], members: &[usize]) -> Self {
        let mut ids: Vec<usize> = Vec::new();
        let mut rows: Vec<(f64, f64, f64)> = Vec::new();
        let mut place = Vec::with_capacity(members.len());
        let (mut k_min, mut k_max) = (i64::MAX, i64::MIN);
        for &i in members {
            let c = &candidates[i];
            place.push(c.profile_row.map(|(id, k)| {
                let r = ids.iter().position(|&x| x == id).unwrap_or_else(|| {
                    ids.push(id);
                    let s0 = c.local_m[0] - k as f64 * c.patch_m[0];
                    rows.push((s0, c.local_m[1], c.patch_m[0]));
                    rows.len() - 1
                });
                k_min = k_min.min(k);
                k_max = k_max.max(k);
                (r, k)
            }));
        }
        let span = if k_max >= k_min { k_max - k_min + 1 } else { 0 };
        Self { place, rows, span }
    }

    /// Slots: every ordered pair of rows × the 2·span − 1 index differences.
    fn memo_len(&self) -> usize {
        let r = self.rows.len();
        r * r * (2 * self.span.max(1) - 1) as usize
    }

    /// The memo slot and (Δs, Δz) of members (ii, jj), when both are on the lattice with the
    /// same patch Δs.
    fn slot(&self, ii: usize, jj: usize) -> Option<(usize, f64, f64)> {
        let ((a, ka), (b, kb)) = (self.place[ii]?, self.place[jj]?);
        let ((s0a, za, dsa), (s0b, zb, dsb)) = (self.rows[a], self.rows[b]);
        if dsa != dsb {
            return None;
        }
        let dk = ka - kb;
        let width = (2 * self.span - 1) as usize;
        let d = (dk + self.span - 1) as usize;
        let slot = (a * self.rows.len() + b) * width + d;
        Some((slot, s0a - s0b + dk as f64 * dsa, za - zb))
    }
}

/// The symmetric compliance C [m/N] of the candidates (the equation of the module), with the
/// near field within each group when `near_field` is set.
pub fn candidate_compliance(
    candidates: &[CandidateOnGrids],
    pinion: BodyGridCompliance<'_>,
    gear: BodyGridCompliance<'_>,
    near_field: bool,
) -> DMatrix<f64> {
    let n = candidates.len();
    let wp: Vec<&[(usize, f64)]> = candidates
        .iter()
        .map(|c| c.pinion_weights.as_slice())
        .collect();
    let wg: Vec<&[(usize, f64)]> = candidates
        .iter()
        .map(|c| c.gear_weights.as_slice())
        .collect();
    let mut c = DMatrix::zeros(n, n);
    add_sandwich(&mut c, pinion.compliance_m_per_n, &wp, |a| a);
    add_sandwich(&mut c, gear.compliance_m_per_n, &wg, |a| a);
    if near_field {
        let f = pinion.half_space_factor_per_pa + gear.half_space_factor_per_pa;
        let mut groups: Vec<usize> = candidates.iter().map(|c| c.group).collect();
        groups.sort_unstable();
        groups.dedup();
        for g in groups {
            let members: Vec<usize> = (0..n).filter(|&i| candidates[i].group == g).collect();
            let mp: Vec<&[(usize, f64)]> = members.iter().map(|&i| wp[i]).collect();
            let mg: Vec<&[(usize, f64)]> = members.iter().map(|&i| wg[i]).collect();
            let (pp, pg) = (pinion.points_per_tooth, gear.points_per_tooth);
            let mut coarse = DMatrix::zeros(members.len(), members.len());
            add_sandwich(&mut coarse, pinion.coarse_half_space_m_per_n, &mp, |a| {
                a % pp
            });
            add_sandwich(&mut coarse, gear.coarse_half_space_m_per_n, &mg, |a| a % pg);
            let lattice = RowLattice::new(candidates, &members);
            let mut memo = vec![f64::NAN; lattice.memo_len()];
            for (ii, &i) in members.iter().enumerate() {
                for (jj, &j) in members.iter().enumerate().skip(ii) {
                    let (ci, cj) = (&candidates[i], &candidates[j]);
                    let love = |patch: [f64; 2]| {
                        love_rectangle_displacement(
                            ci.local_m[0] - cj.local_m[0],
                            ci.local_m[1] - cj.local_m[1],
                            0.5 * patch[0],
                            0.5 * patch[1],
                            f,
                        )
                    };
                    // L is even in (x, y): L(x_j − x_i; Δ_i) = L(x_i − x_j; Δ_i).
                    let (fine_ij, fine_ji) = if ci.patch_m == cj.patch_m {
                        let v = match lattice.slot(ii, jj) {
                            Some((slot, ds, dz)) => {
                                if memo[slot].is_nan() {
                                    memo[slot] = love_rectangle_displacement(
                                        ds,
                                        dz,
                                        0.5 * cj.patch_m[0],
                                        0.5 * cj.patch_m[1],
                                        f,
                                    );
                                }
                                memo[slot]
                            }
                            None => love(cj.patch_m),
                        };
                        (v, v)
                    } else {
                        (love(cj.patch_m), love(ci.patch_m))
                    };
                    // The group's correction, fine − coarse, in place of its coarse part
                    // (added to C column by column below: one of each pair's two entries
                    // lies across the columns, and this buffer is a group's, not all of C).
                    coarse[(ii, jj)] = fine_ij - coarse[(ii, jj)];
                    if i != j {
                        coarse[(jj, ii)] = fine_ji - coarse[(jj, ii)];
                    }
                }
            }
            for (jj, &j) in members.iter().enumerate() {
                for (ii, &i) in members.iter().enumerate() {
                    c[(i, j)] += coarse[(ii, jj)];
                }
            }
        }
    }
    // C ← ½ (C + Cᵀ) in place, by tiles of 64 × 64 (an entry and its transpose both in cache).
    const TILE: usize = 64;
    for j0 in (0..n).step_by(TILE) {
        for i0 in (0..=j0).step_by(TILE) {
            for j in j0..(j0 + TILE).min(n) {
                for i in i0..(i0 + TILE).min(j) {
                    let v = (c[(i, j)] + c[(j, i)]) * 0.5;
                    c[(i, j)] = v;
                    c[(j, i)] = v;
                }
            }
        }
    }
    c
}
