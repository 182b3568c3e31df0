//! The periodic piecewise-linear interpolant of a table column over the mesh phase.
//!
//! ```text
//! φ the mesh phase, period P (1: one mesh cycle; N₁ for a table over a pinion revolution)
//! nodes φ_0 < φ_1 < … < φ_{n−1} in [0, P), φ_n = φ_0 + P, y_n = y_0
//! y(φ)  = y_i + (y_{i+1} − y_i)·(u − φ_i)/(φ_{i+1} − φ_i),   u = φ_0 + (φ − φ_0) mod P ∈ [φ_i, φ_{i+1})
//! y'(φ) = (y_{i+1} − y_i)/(φ_{i+1} − φ_i)                   (per unit phase; piecewise constant)
//! ȳ     = (1/P)·∫₀ᴾ y dφ = (1/P)·Σ_i ½(y_i + y_{i+1})(φ_{i+1} − φ_i)    (exact for the interpolant)
//! ```
//!
//! The segment of a phase is found in O(1): a uniform grid of buckets over one period, built
//! once, gives each bucket's first segment, and a short forward scan finishes the search (one
//! step on a uniform table, a few on any other). The lookup runs in the integrators' right-hand
//! sides, several times per step, so it multiplies by 1/P and B/P (kept beside the nodes)
//! instead of dividing, and takes ⌊·⌋ by an integer conversion (exact below 2⁵²) instead of
//! libm's floor. Columns of one table share their nodes: the segment that
//! [`PeriodicLinear::segment`] finds for one serves the others
//! ([`PeriodicLinear::value_and_slope_near`], which checks that it does).

use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}

/// A periodic piecewise-linear function of the mesh phase (period P, 1 by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "Stored", into = "Stored")]
pub struct PeriodicLinear {
    /// The period P in mesh phase (1: one mesh cycle).
    #[serde(default = "one")]
    period: f64,
    /// Nodes φ_0..φ_n with φ_n = φ_0 + 1 (n + 1 entries).
    nodes: Vec<f64>,
    /// Values y_0..y_n with y_n = y_0.
    values: Vec<f64>,
    /// Slopes per unit phase of segments 0..n−1.
    slopes: Vec<f64>,
    /// Bucket b covers u − φ_0 ∈ [b/B, (b+1)/B); holds the segment containing its start.
    buckets: Vec<u32>,
    /// 1/P.
    inv_period: f64,
    /// B/P.
    bucket_scale: f64,
}

/// Where a phase falls on an interpolant's nodes ([`PeriodicLinear::segment`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// The segment i: φ_i ≤ u < φ_{i+1}.
    pub index: usize,
    /// The phase wrapped into [φ_0, φ_0 + P), u.
    pub wrapped_phase: f64,
    /// The period P it was wrapped with.
    pub period: f64,
}

impl PeriodicLinear {
    /// The value y(φ) in the segment `seg` this interpolant found.
    ///
    /// # Panics
    /// If `seg` is not one of this interpolant's segments.
    #[inline]
    pub fn value_in(&self, seg: &Segment) -> f64 {
        let i = seg.index;
        self.values[i] + self.slopes[i] * (seg.wrapped_phase - self.nodes[i])
    }
}

/// What is written of a [`PeriodicLinear`]: everything but the two reciprocals, which are
/// derived again when it is read.
#[derive(Clone, Serialize, Deserialize)]
struct Stored {
    #[serde(default = "one")]
    period: f64,
    nodes: Vec<f64>,
    values: Vec<f64>,
    slopes: Vec<f64>,
    buckets: Vec<u32>,
}

impl From<Stored> for PeriodicLinear {
    fn from(s: Stored) -> Self {
        Self {
            inv_period: 1.0 / s.period,
            bucket_scale: s.buckets.len() as f64 / s.period,
            period: s.period,
            nodes: s.nodes,
            values: s.values,
            slopes: s.slopes,
            buckets: s.buckets,
        }
    }
}

impl From<PeriodicLinear> for Stored {
    fn from(p: PeriodicLinear) -> Self {
        Self {
            period: p.period,
            nodes: p.nodes,
            values: p.values,
            slopes: p.slopes,
            buckets: p.buckets,
        }
    }
}

/// ⌊q⌋ by conversion to an integer (exact for |q| < 2⁵², where every f64 of that size is
/// already an integer or its truncation is exact); libm's floor beyond.
#[inline(always)]
fn fast_floor(q: f64) -> f64 {
    if q.abs() < 4.503_599_627_370_496e15 {
        let t = q as i64 as f64;
        if t > q {
            t - 1.0
        } else {
            t
        }
    } else {
        q.floor()
    }
}

impl PeriodicLinear {
    /// Builds the interpolant of `values` at strictly increasing `phases` in [0, 1).
    ///
    /// # Panics
    /// If `phases` and `values` differ in length, hold fewer than 2 entries, or the phases are
    /// not strictly increasing within [0, 1): callers validate first (the stiffness table does),
    /// so a panic marks a broken invariant.
    pub fn new(phases: &[f64], values: &[f64]) -> Self {
        Self::with_period(phases, values, 1.0)
    }

    /// Builds the interpolant of `values` at strictly increasing `phases` in [0, `period`)
    /// (a table over several mesh cycles: `period` = its `cycles`).
    ///
    /// # Panics
    /// As [`PeriodicLinear::new`], with [0, `period`) for the phases, or a period that is not
    /// finite and > 0.
    pub fn with_period(phases: &[f64], values: &[f64], period: f64) -> Self {
        assert!(
            period.is_finite() && period > 0.0,
            "PeriodicLinear needs a finite positive period"
        );
        let n = phases.len();
        assert!(
            n >= 2 && values.len() == n,
            "PeriodicLinear needs ≥ 2 matching nodes"
        );
        let mut nodes = phases.to_vec();
        nodes.push(phases[0] + period);
        let mut vals = values.to_vec();
        vals.push(values[0]);
        let slopes: Vec<f64> = (0..n)
            .map(|i| (vals[i + 1] - vals[i]) / (nodes[i + 1] - nodes[i]))
            .collect();
        let min_gap = (0..n)
            .map(|i| nodes[i + 1] - nodes[i])
            .fold(f64::INFINITY, f64::min);
        assert!(
            min_gap > 0.0,
            "PeriodicLinear phases must increase strictly"
        );
        // Enough buckets that a bucket holds at most ~2 segment starts, capped for memory.
        let n_buckets = ((2.0 * period / min_gap).ceil() as usize).clamp(n, 1 << 20);
        let mut buckets = Vec::with_capacity(n_buckets);
        let mut seg = 0usize;
        for b in 0..n_buckets {
            let u = nodes[0] + b as f64 * period / n_buckets as f64;
            while seg + 1 < n && u >= nodes[seg + 1] {
                seg += 1;
            }
            buckets.push(seg as u32);
        }
        Self {
            inv_period: 1.0 / period,
            bucket_scale: buckets.len() as f64 / period,
            period,
            nodes,
            values: vals,
            slopes,
            buckets,
        }
    }

    /// The table's nodes φ_0..φ_{n−1}.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes[..self.slopes.len()]
    }

    /// Number of table nodes n.
    pub fn len(&self) -> usize {
        self.slopes.len()
    }

    /// Always false (an interpolant has at least 2 nodes).
    pub fn is_empty(&self) -> bool {
        self.slopes.is_empty()
    }

    /// The segment of phase `phase` (any real number; it is wrapped into one period).
    #[inline]
    pub fn segment(&self, phase: f64) -> Segment {
        let n = self.slopes.len();
        let p = self.period;
        let mut r = phase - self.nodes[0];
        r -= p * fast_floor(r * self.inv_period);
        // r ∈ [0, P) up to rounding: r == P, or a hair below 0, can result from it. A NaN
        // phase stays NaN (and so does the value read there), as a broken time must.
        if !(0.0..p).contains(&r) && !r.is_nan() {
            r = if r < 0.0 && r > -p { r + p } else { 0.0 };
            if r >= p {
                r = 0.0;
            }
        }
        let nb = self.buckets.len();
        let b = ((r * self.bucket_scale) as usize).min(nb - 1);
        let mut i = self.buckets[b] as usize;
        let u = self.nodes[0] + r;
        while i + 1 < n && u >= self.nodes[i + 1] {
            i += 1;
        }
        while i > 0 && u < self.nodes[i] {
            i -= 1;
        }
        Segment {
            index: i,
            wrapped_phase: u,
            period: p,
        }
    }

    /// The segment index i and the local coordinate u − φ_i of phase `phase`.
    #[inline]
    fn locate(&self, phase: f64) -> (usize, f64) {
        let s = self.segment(phase);
        (s.index, s.wrapped_phase - self.nodes[s.index])
    }

    /// The interpolant's value y(φ).
    #[inline]
    pub fn value(&self, phase: f64) -> f64 {
        let (i, du) = self.locate(phase);
        self.values[i] + self.slopes[i] * du
    }

    /// The value y(φ) and the slope dy/dφ (per unit phase; right-continuous at nodes).
    #[inline]
    pub fn value_and_slope(&self, phase: f64) -> (f64, f64) {
        let (i, du) = self.locate(phase);
        (self.values[i] + self.slopes[i] * du, self.slopes[i])
    }

    /// The value y(φ) and slope of `phase`, whose segment `seg` another interpolant found
    /// (another column of the same table): used as is when it is this one's segment too (same
    /// period, the wrapped phase between this one's nodes i and i + 1: two comparisons),
    /// otherwise searched for as [`PeriodicLinear::value_and_slope`] does, so the result is
    /// this interpolant's whatever `seg` is.
    #[inline]
    pub fn value_and_slope_near(&self, seg: &Segment, phase: f64) -> (f64, f64) {
        let i = seg.index;
        let u = seg.wrapped_phase;
        if seg.period == self.period
            && i < self.slopes.len()
            && self.nodes[i] <= u
            && u < self.nodes[i + 1]
        {
            (
                self.values[i] + self.slopes[i] * (u - self.nodes[i]),
                self.slopes[i],
            )
        } else {
            self.value_and_slope(phase)
        }
    }

    /// The mean over one period, (1/P)·∫₀ᴾ y dφ (exact trapezoidal sum of the interpolant).
    pub fn mean(&self) -> f64 {
        (0..self.slopes.len())
            .map(|i| {
                0.5 * (self.values[i] + self.values[i + 1]) * (self.nodes[i + 1] - self.nodes[i])
            })
            .sum::<f64>()
            / self.period
    }

    /// The period P in mesh phase.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The smallest and largest node value.
    pub fn min_max(&self) -> (f64, f64) {
        self.values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            })
    }
}
