//! Detection and location of the bifurcation points of a continued branch: a sign change of
//! a test function between two consecutive branch points, then the Illinois (modified
//! regula falsi) iteration on the distance σ along the chord d = (z_b − z_a)/|z_b − z_a|
//! between them, each iterate corrected onto the branch on the hyperplane dᵀ(z − z_a) = σ.
//! The chord, not the first point's tangent t_a: where the branch turns between the two
//! points (a fold beside a grazing), the hyperplanes normal to t_a beyond the turn meet the
//! arc twice or not at all, and the corrector fails there; those normal to the chord cut a
//! short arc once each, on either side of the turn. An iterate's guess is interpolated between
//! the corrected points that bound the bracket, and it is corrected by Newton alone (no chord
//! iterations: the test functions need the orbit solved well past the step tolerance), allowed
//! four times a step's iterations: near an orbit that grazes |λ| = b the computed map is not
//! smooth, and Newton, its steps halved where they do not lower the residual
//! (`Tracer::correct`), converges there only after many iterations.
//!
//! ```text
//! fold              ψ = t_s                     (the tangent's parameter component)
//! period doubling   ψ = Re ∏ᵢ (μᵢ + 1)          (= det(Φ + I): a real μ through −1)
//! Neimark–Sacker    ψ = Re ∏_{i<j} (μᵢμⱼ − 1)   (= det(Φ⊙Φ − I), the bialternate product:
//!                                              a pair μ, μ̄ through |μ| = 1)
//! grazing           ψ = λ_min − b, λ_max − b, λ_min + b, λ_max + b
//! ```
//!
//! Both multiplier products are symmetric functions of the eigenvalues, hence continuous in
//! the parameter even where two real multipliers meet and turn complex. ∏_{i<j}(μᵢμⱼ − 1)
//! also vanishes at a neutral saddle (two real multipliers with μᵢμⱼ = 1); such a zero is
//! not a Neimark–Sacker point and is not reported (the located pair must be complex). The
//! iteration stops when the σ-bracket is below `location_tolerance` (|Δp|/P ≤ |Δσ|, so the
//! parameter is located to that relative accuracy) or ψ = 0 exactly; if a corrector fails
//! inside the bracket the point is reported with the bracket reached. The `bracket` field is
//! the parameter distance |p₁ − p₀| between the branch points that bound the root.
//!
//! References: Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer
//! 2004, §10.2–10.3 (test functions, the bialternate product); M. Dowell, P. Jarratt, "A
//! modified regula falsi method for computing the root of an equation", BIT 11 (1971)
//! 168–174 (Illinois); R. I. Leine, H. Nijmeijer 2004, ch. 7 (bifurcations of non-smooth
//! systems, grazing).

use nalgebra::Complex;
use serde::Serialize;

use crate::continuation::{BranchPoint, Tracer, NEXT};
use crate::error::Result;
use crate::floquet::Multiplier;

/// The type of a bifurcation point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BifurcationKind {
    /// A fold (saddle-node, turning point): the branch turns back in the parameter.
    Fold,
    /// A real multiplier through −1: the onset of the period-2n orbit.
    PeriodDoubling,
    /// A complex pair through the unit circle: the onset of quasi-periodic motion.
    NeimarkSacker,
    /// λ_min or λ_max of the orbit through ±b: the onset of contact loss or back-side impact.
    Grazing,
}

impl BifurcationKind {
    /// The name written to files.
    pub fn name(self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::PeriodDoubling => "period-doubling",
            BifurcationKind::NeimarkSacker => "neimark-sacker",
            BifurcationKind::Grazing => "grazing",
        }
    }
}

/// A located bifurcation point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BifurcationPoint {
    /// Its type.
    pub kind: BifurcationKind,
    /// Which test function vanished ("t_s = 0", "λ_min = +b", …).
    pub detail: &'static str,
    /// The parameter's value.
    pub param_value: f64,
    /// The test function at the returned point.
    pub test_value: f64,
    /// The final bracket in the parameter, |Δp| (same unit as the parameter).
    pub bracket: f64,
    /// The branch point there.
    pub point: BranchPoint,
}

/// The test functions of the module doc, in order.
const TESTS: [(BifurcationKind, &str); 7] = [
    (BifurcationKind::Fold, "t_s = 0"),
    (BifurcationKind::PeriodDoubling, "mu = -1"),
    (BifurcationKind::NeimarkSacker, "|mu| = 1 (complex pair)"),
    (BifurcationKind::Grazing, "lambda_min = +b"),
    (BifurcationKind::Grazing, "lambda_max = +b"),
    (BifurcationKind::Grazing, "lambda_min = -b"),
    (BifurcationKind::Grazing, "lambda_max = -b"),
];

/// Re ∏ᵢ (μᵢ + 1).
pub fn period_doubling_test(mu: &[Multiplier]) -> f64 {
    mu.iter()
        .fold(Complex::new(1.0, 0.0), |acc, m| {
            acc * Complex::new(m.re + 1.0, m.im)
        })
        .re
}

/// Re ∏_{i<j} (μᵢμⱼ − 1).
pub fn neimark_sacker_test(mu: &[Multiplier]) -> f64 {
    let c: Vec<Complex<f64>> = mu.iter().map(|m| Complex::new(m.re, m.im)).collect();
    let mut acc = Complex::new(1.0, 0.0);
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            acc *= c[i] * c[j] - 1.0;
        }
    }
    acc.re
}

fn tests(pt: &BranchPoint, b: f64) -> [f64; 7] {
    let s = &pt.statistics;
    [
        pt.tangent_param,
        period_doubling_test(&pt.multipliers),
        neimark_sacker_test(&pt.multipliers),
        s.lambda_min_m - b,
        s.lambda_max_m - b,
        s.lambda_min_m + b,
        s.lambda_max_m + b,
    ]
}

/// Whether the multiplier nearest the unit circle is one of a complex pair.
fn crossing_pair_is_complex(mu: &[Multiplier]) -> bool {
    mu.iter()
        .min_by(|a, b| (a.abs() - 1.0).abs().total_cmp(&(b.abs() - 1.0).abs()))
        .is_some_and(|m| m.im.abs() > 1e-6 * m.abs())
}

/// The bifurcation points between consecutive branch points `a` and `b`, in arclength order.
pub(crate) fn locate_events(
    tr: &Tracer<'_>,
    a: &BranchPoint,
    b: &BranchPoint,
) -> Result<Vec<BifurcationPoint>> {
    let half_b = tr.half_backlash_m(a.param_value)?;
    let (fa, fb) = (tests(a, half_b), tests(b, half_b));
    let mut out = Vec::new();
    for k in 0..TESTS.len() {
        if fa[k] * fb[k] >= 0.0 || fa[k].is_nan() || fb[k].is_nan() {
            continue;
        }
        let found = locate(tr, a, b, k, fa[k], fb[k], half_b)?;
        if found.kind == BifurcationKind::NeimarkSacker
            && !crossing_pair_is_complex(&found.point.multipliers)
        {
            continue;
        }
        out.push((found.point.z[NEXT - 1], found));
    }
    let dir = (b.z[NEXT - 1] - a.z[NEXT - 1]).signum();
    out.sort_by(|x, y| (dir * x.0).total_cmp(&(dir * y.0)));
    Ok(out.into_iter().map(|(_, f)| f).collect())
}

/// The Illinois iteration on σ along the chord from `a` to `b` for test function `k`
/// (stopped early, with its wider bracket, if a corrector fails inside the bracket).
fn locate(
    tr: &Tracer<'_>,
    a: &BranchPoint,
    b: &BranchPoint,
    k: usize,
    fa: f64,
    fb: f64,
    half_b: f64,
) -> Result<BifurcationPoint> {
    let chord = b.z - a.z;
    let length = chord.norm();
    let d = chord / length;
    let origin = d.dot(&a.z);
    // The bracket [s0, s1] in σ, its test values and the parameter values at its ends.
    let (mut s0, mut f0, mut p0, mut z0) = (0.0, fa, a.param_value, a.z);
    let (mut s1, mut f1, mut p1, mut z1) = (length, fb, b.param_value, b.z);
    let mut side = 0i8;
    let mut best = (b.clone(), fb);
    let tol = tr.settings.location_tolerance;
    // Near an orbit that grazes, the computed map is not smooth and Newton needs many (halved)
    // steps: the location allows it more iterations than a continuation step.
    let mut patient = *tr;
    patient.settings.max_corrector_iterations = 4 * tr.settings.max_corrector_iterations;
    for _ in 0..80 {
        if (s1 - s0).abs() <= tol {
            break;
        }
        let mut s = (s0 * f1 - s1 * f0) / (f1 - f0);
        let (l, h) = (s0.min(s1), s0.max(s1));
        if !(s > l && s < h) {
            s = 0.5 * (s0 + s1);
        }
        // The guess between the corrected points that bound the bracket (closer to the
        // branch than the chord as the bracket shrinks); Newton alone, no chord iterations:
        // the test functions need the orbit solved past the tolerance the chord iterations
        // stop at, or the iteration stalls on the noise of ψ.
        let guess = z0 + (z1 - z0) * ((s - s0) / (s1 - s0));
        let Some((pt, _)) = patient.correct(&guess, &d, origin + s, &a.tangent)? else {
            // The corrector failed inside the bracket: the point is reported with the
            // bracket reached so far (the `bracket` field says how well it is located).
            break;
        };
        let f = tests(&pt, half_b)[k];
        let p = pt.param_value;
        best = (pt, f);
        if f == 0.0 {
            (p0, p1) = (p, p);
            break;
        }
        let z = best.0.z;
        if f * f1 > 0.0 {
            (s1, f1, p1, z1) = (s, f, p, z);
            if side == -1 {
                f0 *= 0.5;
            }
            side = -1;
        } else {
            (s0, f0, p0, z0) = (s, f, p, z);
            if side == 1 {
                f1 *= 0.5;
            }
            side = 1;
        }
    }
    let (kind, detail) = TESTS[k];
    let (point, test_value) = best;
    Ok(BifurcationPoint {
        kind,
        detail,
        param_value: point.param_value,
        test_value,
        bracket: (p1 - p0).abs(),
        point,
    })
}
