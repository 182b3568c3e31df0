//! The compliance of a position's candidates from both bodies' grids
//! ([`fem::contact::candidate_compliance`]): the gathered products against the entrywise sum,
//! and the profile rows' near field against direct evaluation.

use fem::contact::half_space::love_rectangle_displacement;
use nalgebra::DMatrix;

use approx::assert_relative_eq;
use fem::contact::{candidate_compliance, BodyGridCompliance, CandidateOnGrids};

/// The assembly written out entry by entry, as the equation of the module reads.
fn reference(
    cands: &[CandidateOnGrids],
    p: BodyGridCompliance<'_>,
    g: BodyGridCompliance<'_>,
) -> DMatrix<f64> {
    let bil = |c: &DMatrix<f64>, wi: &[(usize, f64)], wj: &[(usize, f64)], m: usize| {
        let mut s = 0.0;
        for &(a, x) in wi {
            for &(b, y) in wj {
                s += x * y * c[(a % m, b % m)];
            }
        }
        s
    };
    let f = p.half_space_factor_per_pa + g.half_space_factor_per_pa;
    let n = cands.len();
    let big = usize::MAX;
    let c = DMatrix::from_fn(n, n, |i, j| {
        let (ci, cj) = (&cands[i], &cands[j]);
        let mut v = bil(
            p.compliance_m_per_n,
            &ci.pinion_weights,
            &cj.pinion_weights,
            big,
        ) + bil(
            g.compliance_m_per_n,
            &ci.gear_weights,
            &cj.gear_weights,
            big,
        );
        if ci.group == cj.group {
            v += love_rectangle_displacement(
                ci.local_m[0] - cj.local_m[0],
                ci.local_m[1] - cj.local_m[1],
                0.5 * cj.patch_m[0],
                0.5 * cj.patch_m[1],
                f,
            ) - bil(
                p.coarse_half_space_m_per_n,
                &ci.pinion_weights,
                &cj.pinion_weights,
                p.points_per_tooth,
            ) - bil(
                g.coarse_half_space_m_per_n,
                &ci.gear_weights,
                &cj.gear_weights,
                g.points_per_tooth,
            );
        }
        v
    });
    (&c + c.transpose()) * 0.5
}

fn body<'a>(c: &'a DMatrix<f64>, l: &'a DMatrix<f64>) -> BodyGridCompliance<'a> {
    BodyGridCompliance {
        compliance_m_per_n: c,
        coarse_half_space_m_per_n: l,
        points_per_tooth: 6,
        half_space_factor_per_pa: 4.4e-12,
    }
}

#[test]
fn gathered_products_equal_the_entrywise_sum() {
    // Two teeth of 6 grid points each on both bodies, asymmetric C and Λ, candidates in two
    // groups with patches of two sizes: the gathered assembly must equal the entry-by-entry
    // sum to round-off (1e-13 relative: a few additions in another order).
    let m = 12;
    let cp = DMatrix::from_fn(m, m, |a, b| {
        1e-9 / (1.0 + (a as f64 - b as f64).abs()) + 1e-12 * a as f64
    });
    let cg = DMatrix::from_fn(m, m, |a, b| {
        2e-9 / (1.0 + (a as f64 - 0.5 * b as f64).abs())
    });
    let lp = DMatrix::from_fn(6, 6, |a, b| {
        3e-10 / (1.0 + (a as f64 - b as f64).powi(2)) + 1e-13 * b as f64
    });
    let lg = DMatrix::from_fn(6, 6, |a, b| 4e-10 / (1.0 + (a as f64 - b as f64).powi(2)));
    let cand = |tooth: usize, k: usize, x: f64, group: usize, patch: [f64; 2]| CandidateOnGrids {
        pinion_weights: vec![(tooth * 6 + k, 1.0 - x), (tooth * 6 + k + 1, x)],
        gear_weights: vec![
            (tooth * 6 + 5 - k, 0.3),
            (tooth * 6 + 4 - k, 0.7 * x),
            (tooth * 6 + 2, 0.7 * (1.0 - x)),
        ],
        group,
        local_m: [1e-3 * (k as f64 + x), 2e-3 * tooth as f64 + 1e-4 * k as f64],
        patch_m: patch,
        profile_row: None,
    };
    let cands = vec![
        cand(0, 0, 0.2, 0, [2e-4, 1e-3]),
        cand(0, 1, 0.7, 0, [2e-4, 1e-3]),
        cand(0, 3, 0.1, 0, [3e-4, 1e-3]),
        cand(1, 0, 0.5, 1, [2e-4, 1e-3]),
        cand(1, 2, 0.9, 1, [2e-4, 1e-3]),
    ];
    // One candidate with five weights takes the general (not bilinear) path.
    let mut wide = cand(1, 1, 0.4, 1, [2e-4, 1e-3]);
    wide.pinion_weights
        .extend([(9, 0.1), (10, 0.05), (11, 0.05)]);
    let mut cands = cands;
    cands.push(wide);
    let (bp, bg) = (body(&cp, &lp), body(&cg, &lg));
    let got = candidate_compliance(&cands, bp, bg, true);
    let want = reference(&cands, bp, bg);
    for i in 0..cands.len() {
        for j in 0..cands.len() {
            assert_relative_eq!(got[(i, j)], want[(i, j)], max_relative = 1e-13);
        }
    }
    assert_eq!(got, got.transpose());
    // Without the near field only the interpolated coarse compliances remain.
    let coarse = candidate_compliance(&cands, bp, bg, false);
    let bil_only = |i: usize, j: usize| {
        let s = |c: &DMatrix<f64>, wi: &[(usize, f64)], wj: &[(usize, f64)]| {
            wi.iter()
                .flat_map(|&(a, x)| {
                    wj.iter()
                        .map(move |&(b, y)| x * y * (c[(a, b)] + c[(b, a)]) * 0.5)
                })
                .sum::<f64>()
        };
        s(&cp, &cands[i].pinion_weights, &cands[j].pinion_weights)
            + s(&cg, &cands[i].gear_weights, &cands[j].gear_weights)
    };
    assert_relative_eq!(coarse[(0, 4)], bil_only(0, 4), max_relative = 1e-13);
    assert_relative_eq!(coarse[(2, 1)], bil_only(2, 1), max_relative = 1e-13);
}

#[test]
fn profile_rows_give_the_same_near_field_as_direct_evaluation() {
    // Three rows of a profile lattice (s = s₀ + k·Δs, rows at different z and s₀, one row
    // with a gap in k), in one group with one off-lattice point: the memoized Love terms
    // equal the ones evaluated pair by pair to 1e-13 relative (Δs formed two ways).
    let m = 12;
    let cp = DMatrix::from_fn(m, m, |a, b| 1e-9 / (1.0 + (a as f64 - b as f64).abs()));
    let lp = DMatrix::from_fn(6, 6, |a, b| 3e-10 / (1.0 + (a as f64 - b as f64).powi(2)));
    let (du, dz) = (1.3e-4, 1e-3);
    let mut rows = Vec::new();
    for (row, (s0, z, ks)) in [
        (2.1e-3, -1e-3, vec![0, 1, 2, 3, 4]),
        (2.17e-3, 0.0, vec![1, 2, 4, 5]),
        (1.93e-3, 1e-3, vec![0, 1, 2]),
    ]
    .into_iter()
    .enumerate()
    {
        for k in ks {
            rows.push(CandidateOnGrids {
                pinion_weights: vec![(k as usize % 6, 0.6), (k as usize % 6 + 1, 0.4)],
                gear_weights: vec![(6 + row, 1.0)],
                group: 0,
                local_m: [s0 + k as f64 * du, z],
                patch_m: [du, dz],
                profile_row: Some((row, k)),
            });
        }
    }
    rows.push(CandidateOnGrids {
        pinion_weights: vec![(5, 1.0)],
        gear_weights: vec![(7, 1.0)],
        group: 0,
        local_m: [2.9e-3, 0.0],
        patch_m: [du, dz],
        profile_row: None,
    });
    let direct: Vec<CandidateOnGrids> = rows
        .iter()
        .cloned()
        .map(|mut c| {
            c.profile_row = None;
            c
        })
        .collect();
    let (bp, bg) = (body(&cp, &lp), body(&cp, &lp));
    let memo = candidate_compliance(&rows, bp, bg, true);
    let each = candidate_compliance(&direct, bp, bg, true);
    for i in 0..rows.len() {
        for j in 0..rows.len() {
            assert_relative_eq!(memo[(i, j)], each[(i, j)], max_relative = 1e-13);
        }
    }
}
