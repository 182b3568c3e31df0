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
pub(crate) struct ActiveFactor {
    /// The active points, in the factor's order.
    pub(crate) active: Vec<usize>,
    /// Row i of L: its entries in columns 0..=i.
    rows: Vec<Vec<f64>>,
}

impl ActiveFactor {
    /// Adds point `j` of `c` last. Returns `false` (and leaves the factor as it was) when the
    /// enlarged block is not positive definite (d² ≤ 0 or not finite).
    pub(crate) fn join(&mut self, c: &DMatrix<f64>, j: usize) -> bool {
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
    pub(crate) fn join_many(&mut self, c: &DMatrix<f64>, js: &[usize]) -> bool {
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
    pub(crate) fn leave(&mut self, k: usize) {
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
    pub(crate) fn solve(&self, b: &[f64]) -> Vec<f64> {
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

#[cfg(test)]
#[allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// Joins and leaves in an arbitrary order give the factor of the remaining block: its
    /// solves equal nalgebra's Cholesky of that block to 1e-12 relative.
    #[test]
    fn joins_and_leaves_keep_the_factor_of_the_active_block() {
        let n = 12;
        let c = DMatrix::from_fn(n, n, |i, j| {
            let d = i as f64 - j as f64;
            1.0 / (1.0 + d * d) + if i == j { 0.5 } else { 0.0 }
        });
        let mut f = ActiveFactor::default();
        for j in [3, 0, 7, 11, 5, 9, 1] {
            assert!(f.join(&c, j));
        }
        f.leave(0);
        // A block join gives the factor of joining one by one.
        let mut g = f.clone();
        assert!(f.join_many(&c, &[10, 4, 6]));
        for j in [10, 4, 6] {
            assert!(g.join(&c, j));
        }
        assert_eq!(f.active, g.active);
        for (a, b) in f.rows.iter().zip(&g.rows) {
            for (x, y) in a.iter().zip(b) {
                assert!((x - y).abs() <= 1e-13 * y.abs().max(1.0));
            }
        }
        f.leave(3);
        f.leave(5);
        assert!(f.join(&c, 2));
        f.leave(f.active.len() - 1);
        assert!(f.join(&c, 8));
        f.leave(1);
        let a = f.active.clone();
        let m = a.len();
        let block = DMatrix::from_fn(m, m, |i, j| c[(a[i], a[j])]);
        let b: Vec<f64> = (0..m).map(|i| 1.0 + i as f64).collect();
        let want = block
            .cholesky()
            .unwrap()
            .solve(&DVector::from_vec(b.clone()));
        let got = f.solve(&b);
        for i in 0..m {
            assert!((got[i] - want[i]).abs() <= 1e-12 * want.amax(), "{i}");
        }
        // A block that is not positive definite is refused and the factor left as it was.
        let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let mut g = ActiveFactor::default();
        assert!(g.join(&indefinite, 0));
        assert!(!g.join(&indefinite, 1));
        assert_eq!(g.active, vec![0]);
        assert_eq!(g.solve(&[3.0]), vec![3.0]);
    }
}
