//! The gear model's RK4 ([`super::rk4::GearRk4::step`]) for [`LANES`] runs at once, one run per
//! SIMD lane: the state, the model's constants and the tabulated excitation are stored lane by
//! lane (struct of arrays), and every operation of the scalar step is applied to all lanes in
//! the same order. The lanes are independent models (different speeds, supports, loads, tables)
//! that share only the number of steps per period, so that their step i is at the same stage
//! phases j/(2S) of each one's table.
//!
//! The result is the scalar step's to the bit: the same IEEE operations in the same order, no
//! fused multiply-add (Rust contracts none) and the contact branch chosen per lane by
//! comparisons and selects instead of a jump (the force below). What the lanes buy is
//! throughput: the scalar step is bound by the latency of its dot products, and independent
//! lanes fill the vector units. `facegear bench` measures both on the machine it runs on; on the
//! 2-core Xeon of the README's *Benchmarks*, eight lanes of AVX-512 advance about four times as
//! many steps per second as the scalar step. The kernel is compiled for AVX-512 (x86-64-v4),
//! AVX2 + FMA (v3) and the baseline, and the best one the processor has is chosen at run time
//! (`pulp`'s dispatch: safe code, no `unsafe` here); every variant gives the same bits.

use pulp::{Arch, Simd, WithSimd};

use crate::integrate::rk4::GearRk4;
use crate::model::{Model, State, NDOF, NSTATE};

/// Runs integrated at once.
pub const LANES: usize = 8;

/// One value per lane.
pub type Lanes = [f64; LANES];

/// The stage excitation of every lane at one stage phase: k_m (N/m), e (m), e' (m/s).
#[derive(Debug, Clone, Copy, Default)]
struct StageLanes {
    k: Lanes,
    e: Lanes,
    de: Lanes,
}

/// What the first stage of each lane's step saw, summed over the steps in every lane
/// (`simulation::Accumulator::add`, lane by lane, in the same order); a run resets its lane
/// when its record begins.
#[derive(Debug, Clone, Copy)]
pub struct LaneStatistics {
    /// Σ λ, m.
    pub sum: Lanes,
    /// Σ λ², m².
    pub sum2: Lanes,
    /// Steps with |λ| ≤ b (a count, exact in f64 below 2⁵³).
    pub loss: Lanes,
    /// Steps with λ < −b (a count).
    pub back: Lanes,
    /// max F, N.
    pub max_f: Lanes,
    /// min λ, m.
    pub lam_min: Lanes,
    /// max λ, m.
    pub lam_max: Lanes,
    /// min λ', m/s.
    pub rate_min: Lanes,
    /// max λ', m/s.
    pub rate_max: Lanes,
}

impl LaneStatistics {
    /// Nothing summed (the accumulator's start).
    pub fn new() -> Self {
        Self {
            sum: [0.0; LANES],
            sum2: [0.0; LANES],
            loss: [0.0; LANES],
            back: [0.0; LANES],
            max_f: [f64::NEG_INFINITY; LANES],
            lam_min: [f64::INFINITY; LANES],
            lam_max: [f64::NEG_INFINITY; LANES],
            rate_min: [f64::INFINITY; LANES],
            rate_max: [f64::NEG_INFINITY; LANES],
        }
    }

    /// Adds one step's start in every lane: `simulation::Accumulator::add`'s
    /// operations, lane by lane (without its count, which is the steps recorded).
    #[inline(always)]
    pub fn add<S: Simd>(&mut self, simd: S, lam: &Lanes, dlam: &Lanes, f: &Lanes, b: &Lanes) {
        let one = simd.splat_f64s(1.0);
        let zero = simd.splat_f64s(0.0);
        let (lv, _) = S::as_simd_f64s(lam);
        let (dv, _) = S::as_simd_f64s(dlam);
        let (fv, _) = S::as_simd_f64s(f);
        let (bv, _) = S::as_simd_f64s(b);
        {
            let (lo, _) = S::as_mut_simd_f64s(&mut self.lam_min);
            let (hi, _) = S::as_mut_simd_f64s(&mut self.lam_max);
            let (rlo, _) = S::as_mut_simd_f64s(&mut self.rate_min);
            let (rhi, _) = S::as_mut_simd_f64s(&mut self.rate_max);
            let (sum, _) = S::as_mut_simd_f64s(&mut self.sum);
            let (sum2, _) = S::as_mut_simd_f64s(&mut self.sum2);
            let (loss, _) = S::as_mut_simd_f64s(&mut self.loss);
            let (back, _) = S::as_mut_simd_f64s(&mut self.back);
            let (max_f, _) = S::as_mut_simd_f64s(&mut self.max_f);
            for i in 0..lv.len() {
                let (v, r) = (lv[i], dv[i]);
                // Selects: a NaN λ never reaches the sums (it ends the run).
                lo[i] = simd.select_f64s(simd.less_than_f64s(v, lo[i]), v, lo[i]);
                hi[i] = simd.select_f64s(simd.greater_than_f64s(v, hi[i]), v, hi[i]);
                rlo[i] = simd.select_f64s(simd.less_than_f64s(r, rlo[i]), r, rlo[i]);
                rhi[i] = simd.select_f64s(simd.greater_than_f64s(r, rhi[i]), r, rhi[i]);
                sum[i] = simd.add_f64s(sum[i], v);
                sum2[i] = simd.add_f64s(sum2[i], simd.mul_f64s(v, v));
                let free = simd.less_than_or_equal_f64s(simd.abs_f64s(v), bv[i]);
                loss[i] = simd.add_f64s(loss[i], simd.select_f64s(free, one, zero));
                let behind = simd.less_than_f64s(v, simd.neg_f64s(bv[i]));
                back[i] = simd.add_f64s(back[i], simd.select_f64s(behind, one, zero));
                let above = simd.greater_than_f64s(fv[i], max_f[i]);
                max_f[i] = simd.select_f64s(above, fv[i], max_f[i]);
            }
        }
        // The lanes past the last whole vector, one by one (none for the widths pulp has: 8, 4
        // and 1 lanes).
        for l in LANES - S::as_simd_f64s(lam).1.len()..LANES {
            let (v, r) = (lam[l], dlam[l]);
            self.lam_min[l] = if v < self.lam_min[l] {
                v
            } else {
                self.lam_min[l]
            };
            self.lam_max[l] = if v > self.lam_max[l] {
                v
            } else {
                self.lam_max[l]
            };
            self.rate_min[l] = if r < self.rate_min[l] {
                r
            } else {
                self.rate_min[l]
            };
            self.rate_max[l] = if r > self.rate_max[l] {
                r
            } else {
                self.rate_max[l]
            };
            self.sum[l] += v;
            self.sum2[l] += v * v;
            self.loss[l] += if v.abs() <= b[l] { 1.0 } else { 0.0 };
            self.back[l] += if v < -b[l] { 1.0 } else { 0.0 };
            if f[l] > self.max_f[l] {
                self.max_f[l] = f[l];
            }
        }
    }

    /// Starts lane `l` again.
    pub fn reset_lane(&mut self, l: usize) {
        let fresh = Self::new();
        self.sum[l] = fresh.sum[l];
        self.sum2[l] = fresh.sum2[l];
        self.loss[l] = 0.0;
        self.back[l] = 0.0;
        self.max_f[l] = fresh.max_f[l];
        self.lam_min[l] = fresh.lam_min[l];
        self.lam_max[l] = fresh.lam_max[l];
        self.rate_min[l] = fresh.rate_min[l];
        self.rate_max[l] = fresh.rate_max[l];
    }
}

impl Default for LaneStatistics {
    fn default() -> Self {
        Self::new()
    }
}

/// The stage states and sums of a step (their values do not carry over from step to step).
struct Scratch {
    y: [Lanes; NSTATE],
    acc: [Lanes; NSTATE],
    k2s: [Lanes; NSTATE],
}

/// [`LANES`] models and their states, stepped together.
#[derive(Debug, Clone)]
pub struct Rk4Lanes {
    steps_per_period: usize,
    h: Lanes,
    inv_mass: [Lanes; NDOF],
    applied: [Lanes; NDOF],
    damping: [Lanes; NDOF],
    stiffness: [Lanes; NDOF],
    g: [Lanes; NDOF],
    b: Lanes,
    c_m: Lanes,
    /// Excitation at phase j/(2S), j = 0..2·steps_per_period.
    stages: Vec<StageLanes>,
    /// The states, component by component.
    x: [Lanes; NSTATE],
}

impl Rk4Lanes {
    /// Every lane runs `model` from `x` at `steps_per_period` steps per mesh period.
    pub fn new(model: &Model, steps_per_period: usize, x: &State) -> Self {
        let rk = GearRk4::new(model, steps_per_period);
        let n = rk.steps_per_period();
        let mut lanes = Self {
            steps_per_period: n,
            h: [0.0; LANES],
            inv_mass: [[0.0; LANES]; NDOF],
            applied: [[0.0; LANES]; NDOF],
            damping: [[0.0; LANES]; NDOF],
            stiffness: [[0.0; LANES]; NDOF],
            g: [[0.0; LANES]; NDOF],
            b: [0.0; LANES],
            c_m: [0.0; LANES],
            stages: vec![StageLanes::default(); 2 * n],
            x: [[0.0; LANES]; NSTATE],
        };
        for l in 0..LANES {
            lanes.set_lane_from(l, model, &rk, x);
        }
        lanes
    }

    /// Steps per period T = C·T_m of every lane.
    pub fn steps_per_period(&self) -> usize {
        self.steps_per_period
    }

    /// Whether `model` at `steps_per_period` steps per mesh period can run in these lanes.
    pub fn accepts(&self, model: &Model, steps_per_period: usize) -> bool {
        steps_per_period.max(1) * model.cycles.max(1) == self.steps_per_period
    }

    /// Puts `model` in lane `l`, at state `x`, if the lanes [`Rk4Lanes::accepts`] it; returns
    /// whether it did (a lane is left as it was otherwise).
    #[must_use]
    pub fn set_lane(
        &mut self,
        l: usize,
        model: &Model,
        steps_per_period: usize,
        x: &State,
    ) -> bool {
        if !self.accepts(model, steps_per_period) {
            return false;
        }
        let rk = GearRk4::new(model, steps_per_period);
        self.set_lane_from(l, model, &rk, x);
        true
    }

    fn set_lane_from(&mut self, l: usize, model: &Model, rk: &GearRk4<'_>, x: &State) {
        self.h[l] = rk.step_s();
        for j in 0..NDOF {
            self.inv_mass[j][l] = model.inv_mass_per_kg[j];
            self.applied[j][l] = model.applied_force_n[j];
            self.damping[j][l] = model.support_damping_n_s_per_m[j];
            self.stiffness[j][l] = model.support_stiffness_n_per_m[j];
            self.g[j][l] = model.mesh_direction[j];
        }
        self.b[l] = model.half_backlash_m;
        self.c_m[l] = model.mesh_damping_n_s_per_m;
        for (s, e) in self.stages.iter_mut().zip(rk.stage_excitation()) {
            s.k[l] = e.k_mesh_n_per_m;
            s.e[l] = e.te_m;
            s.de[l] = e.te_rate_m_per_s;
        }
        self.set_state(l, x);
    }

    /// Sets the state of lane `l`.
    pub fn set_state(&mut self, l: usize, x: &State) {
        for (c, v) in self.x.iter_mut().zip(x) {
            c[l] = *v;
        }
    }

    /// The state of lane `l`.
    pub fn state(&self, l: usize) -> State {
        let mut x = [0.0; NSTATE];
        for (v, c) in x.iter_mut().zip(&self.x) {
            *v = c[l];
        }
        x
    }

    /// Advances every lane by one period (S·C steps), adding each step's start to `stats` in
    /// every lane ([`LaneStatistics::add`]: a lane that records resets its sums when its record
    /// begins).
    pub fn period(&mut self, stats: &mut LaneStatistics) {
        struct Period<'a> {
            lanes: &'a mut Rk4Lanes,
            stats: &'a mut LaneStatistics,
        }
        impl WithSimd for Period<'_> {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                self.lanes.period_inline(simd, self.stats);
            }
        }
        Arch::new().dispatch(Period { lanes: self, stats });
    }

    #[inline(always)]
    fn period_inline<S: Simd>(&mut self, simd: S, stats: &mut LaneStatistics) {
        let n = self.steps_per_period;
        let mut scratch = Scratch {
            y: self.x,
            acc: self.x,
            k2s: self.x,
        };
        let mut start = self.deflection(&self.x, &self.stages[0]);
        for i in 0..n {
            let j0 = 2 * i;
            let j2 = if j0 + 2 == 2 * n { 0 } else { j0 + 2 };
            let (e0, e1, e2) = (self.stages[j0], self.stages[j0 + 1], self.stages[j2]);
            start = self.step(simd, start, &e0, &e1, &e2, stats, &mut scratch);
        }
    }

    /// λ, λ' of every lane at state `y` under excitation `ex` ([`Model::mesh_deflection`]).
    #[inline(always)]
    fn deflection(&self, y: &[Lanes; NSTATE], ex: &StageLanes) -> (Lanes, Lanes) {
        let mut lam = ex.e.map(|e| -e);
        let mut dlam = ex.de.map(|e| -e);
        for j in 0..NDOF {
            for l in 0..LANES {
                lam[l] += self.g[j][l] * y[j][l];
                dlam[l] += self.g[j][l] * y[NDOF + j][l];
            }
        }
        (lam, dlam)
    }

    /// The mesh force of every lane, N: [`Model::mesh_force_in_mode`] on [`Model::mode_of`]'s
    /// branch, written without branches so that it runs in the lanes. With c = clamp(λ, −b, b),
    /// λ − c is λ − b in drive contact, λ − (−b) = λ + b in back contact and exactly 0 when the
    /// teeth are apart, and it is 0 only then (λ > b gives λ − b > 0 in floating point), so
    ///
    /// ```text
    /// F = k (λ − c) + (c_m λ' if λ − c ≠ 0, else 0)
    /// ```
    ///
    /// is the scalar force to the bit for every finite λ (a non-finite state ends the run).
    #[inline(always)]
    fn force<S: Simd>(&self, simd: S, lam: &Lanes, dlam: &Lanes, ex: &StageLanes) -> Lanes {
        let mut f = [0.0; LANES];
        let zero = simd.splat_f64s(0.0);
        let (fv, f_rest) = S::as_mut_simd_f64s(&mut f);
        let (lv, l_rest) = S::as_simd_f64s(lam);
        let (dv, d_rest) = S::as_simd_f64s(dlam);
        let (bv, b_rest) = S::as_simd_f64s(&self.b);
        let (cv, c_rest) = S::as_simd_f64s(&self.c_m);
        let (kv, k_rest) = S::as_simd_f64s(&ex.k);
        for i in 0..fv.len() {
            let (l, b) = (lv[i], bv[i]);
            let clamped = simd.min_f64s(simd.max_f64s(l, simd.neg_f64s(b)), b);
            let shifted = simd.sub_f64s(l, clamped);
            let apart = simd.equal_f64s(shifted, zero);
            let damping = simd.select_f64s(apart, zero, simd.mul_f64s(cv[i], dv[i]));
            fv[i] = simd.add_f64s(simd.mul_f64s(kv[i], shifted), damping);
        }
        for i in 0..f_rest.len() {
            let (l, b) = (l_rest[i], b_rest[i]);
            let shifted = l - l.max(-b).min(b);
            let damping = if shifted != 0.0 {
                c_rest[i] * d_rest[i]
            } else {
                0.0
            };
            f_rest[i] = k_rest[i] * shifted + damping;
        }
        f
    }

    /// One fused stage S (1–4) of every lane: the derivative k_S at the stage state `y` under
    /// mesh force `f` (`Model::accelerations`), folded into the step's sums, and the state the
    /// next stage needs, with its λ, λ' under excitation `next` summed as each component is
    /// written (in [`Rk4Lanes::deflection`]'s order):
    ///
    /// ```text
    /// S = 1:  acc = k1,                 y ← x + (h/2) k1
    /// S = 2:  k2s = k2,                 y ← x + (h/2) k2
    /// S = 3:  acc = acc + 2 (k2s + k3), y ← x + h k3
    /// S = 4:  x ← x + (h/6) (acc + k4)  (the next step's start; `y` is not used after)
    /// ```
    ///
    /// Each value is the scalar step's expression, so the result is its to the bit. Returns the
    /// (λ, λ') of the state written.
    #[inline(always)]
    fn stage<const S: usize>(
        &mut self,
        y: &mut [Lanes; NSTATE],
        f: &Lanes,
        acc: &mut [Lanes; NSTATE],
        k2s: &mut [Lanes; NSTATE],
        next: &StageLanes,
    ) -> (Lanes, Lanes) {
        let mut lam = next.e.map(|e| -e);
        let mut dlam = next.de.map(|e| -e);
        for j in 0..NDOF {
            let v = NDOF + j;
            for l in 0..LANES {
                let h = self.h[l];
                // The stage's state: x itself at the first stage.
                let (yq, yv) = if S == 1 {
                    (self.x[j][l], self.x[v][l])
                } else {
                    (y[j][l], y[v][l])
                };
                let kq = yv;
                let kv = self.inv_mass[j][l]
                    * (self.applied[j][l]
                        - self.damping[j][l] * yv
                        - self.stiffness[j][l] * yq
                        - f[l] * self.g[j][l]);
                let (wq, wv) = match S {
                    1 => {
                        acc[j][l] = kq;
                        acc[v][l] = kv;
                        let a = 0.5 * h;
                        (self.x[j][l] + a * kq, self.x[v][l] + a * kv)
                    }
                    2 => {
                        k2s[j][l] = kq;
                        k2s[v][l] = kv;
                        let a = 0.5 * h;
                        (self.x[j][l] + a * kq, self.x[v][l] + a * kv)
                    }
                    3 => {
                        acc[j][l] += 2.0 * (k2s[j][l] + kq);
                        acc[v][l] += 2.0 * (k2s[v][l] + kv);
                        (self.x[j][l] + h * kq, self.x[v][l] + h * kv)
                    }
                    _ => {
                        let h6 = h / 6.0;
                        self.x[j][l] += h6 * (acc[j][l] + kq);
                        self.x[v][l] += h6 * (acc[v][l] + kv);
                        (self.x[j][l], self.x[v][l])
                    }
                };
                y[j][l] = wq;
                y[v][l] = wv;
                lam[l] += self.g[j][l] * wq;
                dlam[l] += self.g[j][l] * wv;
            }
        }
        (lam, dlam)
    }

    /// One step of every lane ([`GearRk4::step`]'s operations, lane by lane), from the start's
    /// (λ, λ') under `e0`; returns the end's under `e2` (the next step's start).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn step<S: Simd>(
        &mut self,
        simd: S,
        start: (Lanes, Lanes),
        e0: &StageLanes,
        e1: &StageLanes,
        e2: &StageLanes,
        stats: &mut LaneStatistics,
        scratch: &mut Scratch,
    ) -> (Lanes, Lanes) {
        let (lam, dlam) = start;
        let f0 = self.force(simd, &lam, &dlam, e0);
        stats.add(simd, &lam, &dlam, &f0, &self.b);
        let Scratch { y, acc, k2s } = scratch;
        let (lam, dlam) = self.stage::<1>(y, &f0, acc, k2s, e1);
        let f = self.force(simd, &lam, &dlam, e1);
        let (lam, dlam) = self.stage::<2>(y, &f, acc, k2s, e1);
        let f = self.force(simd, &lam, &dlam, e1);
        let (lam, dlam) = self.stage::<3>(y, &f, acc, k2s, e2);
        let f = self.force(simd, &lam, &dlam, e2);
        self.stage::<4>(y, &f, acc, k2s, e2)
    }
}
