//! The Cholesky factor C_AA = L·Lᵀ of the active block of the contact compliance, kept up to
//! date as points join and leave the active set instead of being refactorized at every step of
//! [`super::solve_contact`].
//!
//! ```text
//! join j:   [C_AA  c_Aj; c_jAᵀ  C_jj] = [L 0; ℓᵀ d]·[L 0; ℓᵀ d]ᵀ,   L·ℓ = c_Aj,  d = √(C_jj − ℓᵀℓ)
//! leave k:  row k of L deleted; the rows below then reach one column past the diagonal, and the
//!           Givens rotations G(c, c+1), c = k, k+1, …, applied on the right (L·Q·Qᵀ·Lᵀ = L·Lᵀ)
//!           make it lower-triangular again
//! ```
//!
//! A join costs O(m²) for m active points (one forward substitution), a leave O((m − k)²), a
//! solve with C_AA two triangular substitutions: O(m²) per step of the active-set method rather
//! than the O(m³/3) of a new factorization. A row is computed exactly as the row-by-row
//! (Cholesky–Banachiewicz) factorization of the same order computes it, so without leaves the
//! factor is the one a new factorization gives; the rotations change it by round-off only
//! (Golub & Van Loan, *Matrix Computations*, 4th ed., §6.5.4 and §5.1.8).

use nalgebra::DMatrix;

/// Σ x_k·y_k over the shorter of the two, in eight interleaved partial sums (which the compiler
/// vectorizes; one running sum is a chain of dependent additions).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let mut acc = [0.0; 8];
    let (xc, yc) = (x.chunks_exact(8), y.chunks_exact(8));
    let tail: f64 = xc
        .remainder()
        .iter()
        .zip(yc.remainder())
        .map(|(a, b)| a * b)
        .sum();
    for (a, b) in xc.zip(yc) {
        for k in 0..8 {
            acc[k] += a[k] * b[k];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// L with C_AA = L·Lᵀ for the active points `active` (in that order) of a compliance C.
#[derive(Debug, Clone, Default)]
pub struct ActiveFactor {
    /// The active points, in the factor's order.
    pub(crate) active: Vec<usize>,
    /// Row i of L: its entries in columns 0..=i.
    rows: Vec<Vec<f64>>,
}

impl ActiveFactor {
    /// The active points, in the factor's order (row i of L belongs to point `active()[i]`).
    pub fn active(&self) -> &[usize] {
        &self.active
    }

    /// The rows of L: row i holds its entries in columns 0..=i (C_AA = L·Lᵀ).
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// Adds point `j` of `c` last. Returns `false` (and leaves the factor as it was) when the
    /// enlarged block is not positive definite (d² ≤ 0 or not finite).
    pub fn join(&mut self, c: &DMatrix<f64>, j: usize) -> bool {
        let m = self.active.len();
        let mut row = Vec::with_capacity(m + 1);
        for (i, li) in self.rows.iter().enumerate() {
            let d = dot(&li[..i], &row);
            row.push((c[(self.active[i], j)] - d) / li[i]);
        }
        let d2 = c[(j, j)] - dot(&row, &row);
        if !(d2.is_finite() && d2 > 0.0) {
            return false;
        }
        row.push(d2.sqrt());
        self.rows.push(row);
        self.active.push(j);
        true
    }

    /// Adds the points `js` of `c` last, in that order: the same factor as [`Self::join`] of each
    /// in turn, computed as a block (X = L⁻¹·C_AB by rows, all of B at once; then the Cholesky
    /// factor of S = C_BB − XᵀX), whose inner loops run over B and the active points rather
    /// than one dependent substitution per point. Returns `false` (and leaves the factor as it
    /// was) when the enlarged block is not positive definite.
    pub fn join_many(&mut self, c: &DMatrix<f64>, js: &[usize]) -> bool {
        let (m, nb) = (self.active.len(), js.len());
        // X row by row (row i over the B new points): X_i = (C_{A_i,B} − Σ_{k<i} L_ik X_k) / L_ii.
        let mut x = vec![0.0; m * nb];
        for (i, li) in self.rows.iter().enumerate() {
            let (done, rest) = x.split_at_mut(i * nb);
            let xi = &mut rest[..nb];
            for (v, &j) in xi.iter_mut().zip(js) {
                *v = c[(self.active[i], j)];
            }
            for (k, &lik) in li[..i].iter().enumerate() {
                for (v, xk) in xi.iter_mut().zip(&done[k * nb..(k + 1) * nb]) {
                    *v -= lik * xk;
                }
            }
            for v in xi.iter_mut() {
                *v /= li[i];
            }
        }
        // Column b of X contiguous, for the rows of the new points and S = C_BB − XᵀX.
        let xt: Vec<Vec<f64>> = (0..nb)
            .map(|b| (0..m).map(|i| x[i * nb + b]).collect())
            .collect();
        let mut tail: Vec<Vec<f64>> = Vec::with_capacity(nb);
        for b in 0..nb {
            let mut row = Vec::with_capacity(b + 1);
            for (bp, lb) in tail.iter().enumerate() {
                let s = c[(js[bp], js[b])] - dot(&xt[b], &xt[bp]);
                row.push((s - dot(&lb[..bp], &row)) / lb[bp]);
            }
            let d2 = c[(js[b], js[b])] - dot(&xt[b], &xt[b]) - dot(&row, &row);
            if !(d2.is_finite() && d2 > 0.0) {
                return false;
            }
            row.push(d2.sqrt());
            tail.push(row);
        }
        for ((b, lb), xb) in tail.into_iter().enumerate().zip(xt) {
            let mut row = xb;
            row.extend(lb);
            self.rows.push(row);
            self.active.push(js[b]);
        }
        true
    }

    /// Removes the active point at position `k` of the factor's order.
    pub fn leave(&mut self, k: usize) {
        self.active.remove(k);
        self.rows.remove(k);
        // Rows k.. now hold columns 0..=i+1; rotate columns (c, c+1) to zero row c's entry c+1.
        for c in k..self.rows.len() {
            let (a, b) = (self.rows[c][c], self.rows[c][c + 1]);
            let h = a.hypot(b);
            let (cs, sn) = (a / h, b / h);
            for row in &mut self.rows[c..] {
                let (x, y) = (row[c], row[c + 1]);
                row[c] = cs * x + sn * y;
                row[c + 1] = cs * y - sn * x;
            }
            self.rows[c][c] = h;
            self.rows[c].truncate(c + 1);
        }
    }

    /// x = C_AA⁻¹·b for `b` in the factor's order (L·y = b, then Lᵀ·x = y).
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut y = Vec::with_capacity(b.len());
        for (i, li) in self.rows.iter().enumerate() {
            let d = dot(&li[..i], &y);
            y.push((b[i] - d) / li[i]);
        }
        // Lᵀ·x = y from the last row up: x_i = y_i / L_ii, then y_k −= L_ik·x_i for k < i.
        for (i, li) in self.rows.iter().enumerate().rev() {
            y[i] /= li[i];
            let xi = y[i];
            for (yk, lik) in y[..i].iter_mut().zip(&li[..i]) {
                *yk -= lik * xi;
            }
        }
        y
    }
}
