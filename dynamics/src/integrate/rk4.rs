//! The gear model's fixed-step RK4: h = T_m / S with S = steps_per_period, so every mesh
//! period ends on a step. The excitation k_m, e, e' is needed only at the 2S stage phases
//! j/(2S), j = 0..2S−1 (step starts, midpoints), so it is tabulated once per run and the inner
//! loop does no interpolation and no allocation: fixed-size arrays only.

use crate::model::{ContactMode, Excitation, Model, State, NDOF, NSTATE};

/// The RK4 stepper of one model at one step size.
#[derive(Debug, Clone)]
pub struct GearRk4<'a> {
    model: &'a Model,
    steps_per_period: usize,
    h_s: f64,
    /// Excitation at phase j/(2S).
    stage_excitation: Vec<Excitation>,
}

/// What the first stage of a step saw at the step's start: λ, λ', F and the mode.
#[derive(Debug, Clone, Copy)]
pub struct StepStart {
    /// λ at the step's start, m.
    pub lambda_m: f64,
    /// λ' at the step's start, m/s.
    pub lambda_rate_m_per_s: f64,
    /// Mesh force at the step's start, N.
    pub mesh_force_n: f64,
}

impl<'a> GearRk4<'a> {
    /// Tabulates the excitation for `steps_per_period` (≥ 1) steps per mesh period, over the
    /// model's whole period T = C·T_m (C·`steps_per_period` steps; [`crate::model`]).
    pub fn new(model: &'a Model, steps_per_period: usize) -> Self {
        let s = steps_per_period.max(1);
        let total = s * model.cycles.max(1);
        let stage_excitation = (0..2 * total)
            .map(|j| model.excitation_at_phase(j as f64 / (2 * s) as f64))
            .collect();
        Self {
            model,
            steps_per_period: total,
            h_s: model.mesh_period_s() / s as f64,
            stage_excitation,
        }
    }

    /// The excitation at the stage phases j/(2S), j = 0..2·C·S.
    pub(crate) fn stage_excitation(&self) -> &[Excitation] {
        &self.stage_excitation
    }

    /// The step h, s.
    pub fn step_s(&self) -> f64 {
        self.h_s
    }

    /// Steps per period T = C·T_m (S per mesh period times the table's cycles C).
    pub fn steps_per_period(&self) -> usize {
        self.steps_per_period
    }

    /// The stage index of the next step's start, j0 + 2 wrapped to 0 at the period's end (a
    /// compare, not an integer division per step).
    #[inline(always)]
    fn next_step_start(&self, j0: usize) -> usize {
        let j = j0 + 2;
        if j == self.stage_excitation.len() {
            0
        } else {
            j
        }
    }

    /// Advances `x` by one step; `i` is the step's index within its period (0..C·S).
    #[inline]
    pub fn step(&self, x: &mut State, i: usize) -> StepStart {
        let m = self.model;
        let h = self.h_s;
        let j0 = 2 * i;
        let e0 = &self.stage_excitation[j0];
        let e1 = &self.stage_excitation[j0 + 1];
        let e2 = &self.stage_excitation[self.next_step_start(j0)];
        let mut k1 = [0.0; NSTATE];
        let mut k2 = [0.0; NSTATE];
        let mut k3 = [0.0; NSTATE];
        let mut k4 = [0.0; NSTATE];
        let mut y = [0.0; NSTATE];
        let (lam, dlam) = m.mesh_deflection(x, e0);
        let f0 = m.rhs_with(x, e0, &mut k1);
        for n in 0..NSTATE {
            y[n] = x[n] + 0.5 * h * k1[n];
        }
        m.rhs_with(&y, e1, &mut k2);
        for n in 0..NSTATE {
            y[n] = x[n] + 0.5 * h * k2[n];
        }
        m.rhs_with(&y, e1, &mut k3);
        for n in 0..NSTATE {
            y[n] = x[n] + h * k3[n];
        }
        m.rhs_with(&y, e2, &mut k4);
        let h6 = h / 6.0;
        for n in 0..NSTATE {
            x[n] += h6 * (k1[n] + 2.0 * (k2[n] + k3[n]) + k4[n]);
        }
        StepStart {
            lambda_m: lam,
            lambda_rate_m_per_s: dlam,
            mesh_force_n: f0,
        }
    }

    /// Advances `x` and the tangent vector `d` by one step (the derivative of the RK4 map:
    /// the tangent stages use the contact mode of the state stages), then applies the
    /// saltation of any switching surface the step crossed (see
    /// [`Model::apply_saltation`]).
    #[inline]
    pub fn step_with_tangent(&self, x: &mut State, d: &mut State, i: usize) -> StepStart {
        let m = self.model;
        let h = self.h_s;
        let j0 = 2 * i;
        let ex = [
            &self.stage_excitation[j0],
            &self.stage_excitation[j0 + 1],
            &self.stage_excitation[j0 + 1],
            &self.stage_excitation[self.next_step_start(j0)],
        ];
        let mut k = [[0.0; NSTATE]; 4];
        let mut l = [[0.0; NSTATE]; 4];
        let mut y = *x;
        let mut e = *d;
        let mut start = StepStart {
            lambda_m: 0.0,
            lambda_rate_m_per_s: 0.0,
            mesh_force_n: 0.0,
        };
        let mut mode0 = ContactMode::Free;
        for s in 0..4 {
            if s > 0 {
                let a = if s == 3 { h } else { 0.5 * h };
                for n in 0..NSTATE {
                    y[n] = x[n] + a * k[s - 1][n];
                    e[n] = d[n] + a * l[s - 1][n];
                }
            }
            let (lam, dlam) = m.mesh_deflection(&y, ex[s]);
            let mode = m.mode_of(lam);
            let f = m.mesh_force_in_mode(mode, lam, dlam, ex[s].k_mesh_n_per_m);
            if s == 0 {
                start = StepStart {
                    lambda_m: lam,
                    lambda_rate_m_per_s: dlam,
                    mesh_force_n: f,
                };
                mode0 = mode;
            }
            let ks = &mut k[s];
            for j in 0..NDOF {
                ks[j] = y[NDOF + j];
                ks[NDOF + j] = m.inv_mass_per_kg[j]
                    * (m.applied_force_n[j]
                        - m.support_damping_n_s_per_m[j] * y[NDOF + j]
                        - m.support_stiffness_n_per_m[j] * y[j]
                        - f * m.mesh_direction[j]);
            }
            m.tangent_rhs(&e, ex[s].k_mesh_n_per_m, mode, &mut l[s]);
        }
        let h6 = h / 6.0;
        for n in 0..NSTATE {
            x[n] += h6 * (k[0][n] + 2.0 * (k[1][n] + k[2][n]) + k[3][n]);
            d[n] += h6 * (l[0][n] + 2.0 * (l[1][n] + l[2][n]) + l[3][n]);
        }
        // Saltation for each surface crossed between the step's start and end.
        let ex_end = ex[3];
        let (lam1, _) = m.mesh_deflection(x, ex_end);
        let mode1 = m.mode_of(lam1);
        if mode1 != mode0 {
            match (mode0, mode1) {
                (ContactMode::Free, _) => m.apply_saltation(true, d),
                (_, ContactMode::Free) => m.apply_saltation(false, d),
                _ => {
                    // Drive ↔ back in one step: left one contact and entered the other.
                    m.apply_saltation(false, d);
                    m.apply_saltation(true, d);
                }
            }
        }
        start
    }
}
