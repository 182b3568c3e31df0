//! The stroboscopic (Poincaré) map x(0) ↦ x(n T_m) of the model and its Jacobian, the
//! monodromy matrix, from the variational equation integrated with the state by dopri5, with
//! the saltation matrix applied at every located crossing of a backlash surface |λ| = b.
//!
//! ```text
//! X' = J(t, x) X,   X(0) = E              (J = ∂f/∂x on the current contact branch)
//! X⁺ = S X⁻  at a crossing of h(t, x) = λ ∓ b = 0,
//! S  = I + (f⁺ − f⁻) ∇ₓhᵀ / (∇ₓh·f⁻ + ∂h/∂t)
//!    = I − s c_m (0; M⁻¹g)(gᵀ, 0),   s = +1 entering contact, −1 leaving it
//! Φ  = R X(n T_m)                          (10×10, relative coordinates)
//! ```
//!
//! The mesh force's spring part k_m f(λ) is continuous at |λ| = b; its damping part c_m λ'
//! jumps, so f⁺ − f⁻ = ∓(0; M⁻¹g) c_m λ' and the denominator dh/dt = λ' cancels: S does not
//! depend on the crossing speed ([`Model::apply_saltation`]). The table's kinks (k_m and e'
//! not smooth in t) are time events: ∇ₓh = 0 there, S = I, and the integration stops at them so
//! that each step sees a smooth field. E (12×10) embeds the relative coordinates and R (10×12)
//! reduces back ([`RelativeCoordinates`]); the 12-state columns of X carry the saltation.
//!
//! Each Runge–Kutta step advances the tangent columns with the same stages as the state, so Φ
//! is the derivative of the computed map (up to the step-size choice). The step size is
//! controlled on the state and the columns together.
//!
//! References: P. C. Müller, "Calculation of Lyapunov exponents for dynamic systems with
//! discontinuities", Chaos Solitons Fractals 5 (1995) 1671–1681; R. I. Leine, H. Nijmeijer,
//! *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*, Springer 2004, ch. 2–3 (the
//! saltation matrix of a discontinuous vector field, the monodromy of non-smooth orbits).

use crate::error::Result;
use crate::integrate::dopri5::{Dopri5, Dopri5Settings, SwitchedSystem};
use crate::model::{ContactMode, Model, State, NDOF, NSTATE};
use crate::relative_coordinates::{RelMatrix, RelState, RelativeCoordinates, NREL};
use crate::simulation_dopri5::GearSwitched;

/// The number of values the variational integration carries: the state and 10 columns.
const NVAR: usize = NSTATE * (1 + NREL);
/// The columns of the first half of [`PoincareMap::map_with_jacobian_on_two_cores`]: 8 with
/// the state (108 values) on one core, 2 with it (36) and two plain maps (12 each) on the
/// other. An integration costs about a + b·N for N values, with the fixed part a (the
/// excitation, the guards, the step control) about 24 b (measured with `perf` on the seed FE
/// table), so 8/2 balances the two: 24 + 108 against 3·24 + 36 + 24.
const FIRST_HALF: usize = 8;

/// How the map is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapSettings {
    /// dopri5 relative tolerance.
    pub rtol: f64,
    /// dopri5 absolute tolerance of the positions, m (velocities: this times ω_m).
    pub atol_m: f64,
    /// Whether the saltation matrix is applied at backlash crossings. Always `true` for
    /// results; `false` exists to show (in a test) that without it the monodromy is wrong.
    pub saltation: bool,
}

impl Default for MapSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-11,
            atol_m: 1e-17,
            saltation: true,
        }
    }
}

/// One uniform sample of an orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitSample {
    /// Time from the start of the orbit, s.
    pub t_s: f64,
    /// The 12 states.
    pub state: State,
    /// λ, m.
    pub lambda_m: f64,
    /// λ', m/s.
    pub lambda_rate_m_per_s: f64,
    /// Mesh force F, N.
    pub mesh_force_n: f64,
}

/// The stroboscopic map of one model.
#[derive(Debug, Clone)]
pub struct PoincareMap<'a> {
    model: &'a Model,
    coords: RelativeCoordinates,
    settings: MapSettings,
    kinks: Vec<f64>,
}

/// The model with N/12 − 1 tangent columns (10: the whole monodromy; fewer: a share of its
/// columns), as a switched system.
struct GearVariational<'a> {
    model: &'a Model,
    saltation: bool,
}

fn head<const N: usize>(z: &[f64; N]) -> State {
    let mut x = [0.0; NSTATE];
    x.copy_from_slice(&z[..NSTATE]);
    x
}

impl<const N: usize> SwitchedSystem<N> for GearVariational<'_> {
    type Mode = ContactMode;
    fn mode_at(&self, t: f64, z: &[f64; N]) -> ContactMode {
        GearSwitched(self.model).mode_at(t, &head(z))
    }
    fn rhs(&self, t: f64, z: &[f64; N], mode: ContactMode, dz: &mut [f64; N]) {
        let ex = self.model.excitation_at(t);
        let x = head(z);
        let mut dx = [0.0; NSTATE];
        self.model.rhs_in_mode(&x, &ex, mode, &mut dx);
        dz[..NSTATE].copy_from_slice(&dx);
        let mut d = [0.0; NSTATE];
        for c in 1..N / NSTATE {
            let col = c * NSTATE..(c + 1) * NSTATE;
            d.copy_from_slice(&z[col.clone()]);
            self.model.tangent_rhs(&d, ex.k_mesh_n_per_m, mode, &mut dx);
            dz[col].copy_from_slice(&dx);
        }
    }
    fn guard(&self, t: f64, z: &[f64; N], mode: ContactMode) -> f64 {
        GearSwitched(self.model).guard(t, &head(z), mode)
    }
    fn switch(&self, t: f64, z: &mut [f64; N], old: ContactMode) -> ContactMode {
        let new = GearSwitched(self.model).switch(t, &mut head(z), old);
        if new != old && self.saltation {
            let mut d = [0.0; NSTATE];
            for c in 1..N / NSTATE {
                let col = c * NSTATE..(c + 1) * NSTATE;
                d.copy_from_slice(&z[col.clone()]);
                self.model.apply_saltation(new != ContactMode::Free, &mut d);
                z[col].copy_from_slice(&d);
            }
        }
        new
    }
}

impl<'a> PoincareMap<'a> {
    /// The map of `model` integrated with `settings`.
    pub fn new(model: &'a Model, settings: MapSettings) -> Self {
        Self {
            model,
            coords: RelativeCoordinates::new(model),
            settings,
            kinks: model.kink_phases(),
        }
    }

    /// The relative coordinates of the model.
    pub fn coords(&self) -> &RelativeCoordinates {
        &self.coords
    }

    /// The model.
    pub fn model(&self) -> &Model {
        self.model
    }

    /// The tolerances: the state's from the settings; a tangent column's entry (row j, column
    /// c) gets atol = rtol·w_c/w_j with w the norm weights (1 for positions, 1/ω_m for
    /// velocities), i.e. rtol on the O(1) entries of the weighted Φ. Without the columns in the
    /// error control the step would follow the state alone, whose error scale rtol·|x| is set
    /// by the static deflection and not by the vibration: the multipliers came out to ~1e-8.
    /// `first_column` is the monodromy column that the system's first tangent column is (0
    /// unless the columns are shared between cores).
    fn dopri_settings<const N: usize>(&self, first_column: usize) -> Dopri5Settings<N> {
        let tm = self.model.mesh_period_s();
        let omega = std::f64::consts::TAU * self.model.mesh_frequency_hz;
        let mut atol = [f64::INFINITY; N];
        for j in 0..NDOF {
            atol[j] = self.settings.atol_m;
            atol[NDOF + j] = self.settings.atol_m * omega;
        }
        let row_weight = |j: usize| if j < NDOF { 1.0 } else { 1.0 / omega };
        for c in 0..(N / NSTATE).saturating_sub(1) {
            for j in 0..NSTATE {
                atol[(c + 1) * NSTATE + j] =
                    self.settings.rtol * self.coords.weight(first_column + c) / row_weight(j);
            }
        }
        Dopri5Settings {
            rtol: self.settings.rtol,
            atol,
            h_max: tm / 16.0,
            h_min: tm * 1e-14,
            guard_samples: 3,
        }
    }

    /// Integrates `sys` over `periods` periods T = C·T_m from t = 0 (the model is T-periodic,
    /// [`Model::period_s`]),
    /// stopping at the table's kinks, calling `on_sample` at the increasing times `samples`.
    #[allow(clippy::too_many_arguments)]
    fn integrate<S, const N: usize, F>(
        &self,
        sys: &S,
        z0: [f64; N],
        first_column: usize,
        periods: usize,
        samples: &[f64],
        mut on_sample: F,
    ) -> Result<[f64; N]>
    where
        S: SwitchedSystem<N, Mode = ContactMode>,
        F: FnMut(f64, &[f64; N], ContactMode),
    {
        let settings = self.dopri_settings::<N>(first_column);
        let tm = self.model.period_s();
        let label = ("speed-rpm", self.model.params.pinion_speed_rpm);
        let mut z = z0;
        let mut h = tm / 256.0;
        let mut t = 0.0;
        let mut used = 0;
        for period in 0..periods {
            let t0 = period as f64 * tm;
            let stops = self
                .kinks
                .iter()
                .map(|p| t0 + p * tm)
                .chain(std::iter::once((period + 1) as f64 * tm));
            for te in stops {
                let mut integ = Dopri5::new(sys, t, z, h);
                used += integ.integrate_to(
                    sys,
                    &settings,
                    te,
                    &samples[used..],
                    label,
                    &mut on_sample,
                )?;
                z = integ.x;
                h = integ.h;
                t = te;
            }
        }
        Ok(z)
    }

    /// x(n T_m) from x(0) = `x0` (12 states, no tangent).
    ///
    /// # Errors
    /// dopri5's step-size or non-finite-state failure.
    pub fn advance(&self, x0: &State, periods: usize) -> Result<State> {
        self.integrate(
            &GearSwitched(self.model),
            *x0,
            0,
            periods,
            &[],
            |_, _, _| {},
        )
    }

    /// P(u): the map in relative coordinates over `periods` mesh periods.
    ///
    /// # Errors
    /// As [`PoincareMap::advance`].
    pub fn map(&self, u0: &RelState, periods: usize) -> Result<RelState> {
        let x = self.advance(&self.coords.embed(u0), periods)?;
        Ok(self.coords.reduce(&x))
    }

    /// P(u) and its Jacobian Φ = ∂P/∂u (the monodromy matrix over `periods` mesh periods).
    ///
    /// # Errors
    /// As [`PoincareMap::advance`].
    pub fn map_with_jacobian(
        &self,
        u0: &RelState,
        periods: usize,
    ) -> Result<(RelState, RelMatrix)> {
        let (u, cols) = self.columns::<NVAR>(u0, periods, 0)?;
        Ok((u, RelMatrix::from_columns(&cols)))
    }

    /// [`PoincareMap::map_with_jacobian`] on two cores, beside the work `also` does (a
    /// continuation's two maps of ∂P/∂p): the state with monodromy columns 0–7 on one, the
    /// state with columns 8–9 and `also` on the other (the split balances the two). Each
    /// half chooses its own steps, so each column is as accurate as in one integration;
    /// P(u) is the first half's. For a caller that has no other parallel work: inside a
    /// parallel loop, [`PoincareMap::map_with_jacobian`] integrates the state once, not twice.
    ///
    /// # Errors
    /// As [`PoincareMap::advance`], and `also`'s.
    pub fn map_with_jacobian_on_two_cores<T: Send>(
        &self,
        u0: &RelState,
        periods: usize,
        also: impl FnOnce() -> Result<T> + Send,
    ) -> Result<((RelState, RelMatrix), T)> {
        const FIRST: usize = NSTATE * (1 + FIRST_HALF);
        const SECOND: usize = NSTATE * (1 + NREL - FIRST_HALF);
        let (first, (second, other)) = rayon::join(
            || self.columns::<FIRST>(u0, periods, 0),
            || rayon::join(|| self.columns::<SECOND>(u0, periods, FIRST_HALF), also),
        );
        let ((u, mut cols), (_, rest)) = (first?, second?);
        cols.extend(rest);
        Ok(((u, RelMatrix::from_columns(&cols)), other?))
    }

    /// P(u) and the monodromy columns `first`, …, `first` + N/12 − 2, integrated with the
    /// state as one system of N values.
    fn columns<const N: usize>(
        &self,
        u0: &RelState,
        periods: usize,
        first: usize,
    ) -> Result<(RelState, Vec<RelState>)> {
        let count = N / NSTATE - 1;
        let mut z = [0.0; N];
        z[..NSTATE].copy_from_slice(&self.coords.embed(u0));
        for c in 0..count {
            let mut e = RelState::zeros();
            e[first + c] = 1.0;
            let col = self.coords.embed(&e);
            z[(c + 1) * NSTATE..(c + 2) * NSTATE].copy_from_slice(&col);
        }
        let sys = GearVariational {
            model: self.model,
            saltation: self.settings.saltation,
        };
        let z = self.integrate(&sys, z, first, periods, &[], |_, _, _| {})?;
        let u = self.coords.reduce(&head(&z));
        let mut d = [0.0; NSTATE];
        let cols = (0..count)
            .map(|c| {
                d.copy_from_slice(&z[(c + 1) * NSTATE..(c + 2) * NSTATE]);
                self.coords.reduce(&d)
            })
            .collect();
        Ok((u, cols))
    }

    /// `samples_per_period` uniform samples per mesh period over `periods` periods from
    /// x(0) = `x0`, t = 0 included and t = n T_m excluded (dense output of dopri5).
    ///
    /// # Errors
    /// As [`PoincareMap::advance`].
    pub fn sample(
        &self,
        x0: &State,
        periods: usize,
        samples_per_period: usize,
    ) -> Result<Vec<OrbitSample>> {
        let m = self.model;
        // Per period T = C·T_m: `samples_per_period` per mesh period, times C.
        let tm = m.period_s();
        let s = samples_per_period.max(1) * m.cycles;
        let times: Vec<f64> = (1..periods * s).map(|i| i as f64 * tm / s as f64).collect();
        let mut out = Vec::with_capacity(periods * s);
        let mut push = |t: f64, x: &State, mode: ContactMode| {
            let ex = m.excitation_at(t);
            let (lam, dlam) = m.mesh_deflection(x, &ex);
            out.push(OrbitSample {
                t_s: t,
                state: *x,
                lambda_m: lam,
                lambda_rate_m_per_s: dlam,
                mesh_force_n: m.mesh_force_in_mode(mode, lam, dlam, ex.k_mesh_n_per_m),
            });
        };
        let mode0 = GearSwitched(m).mode_at(0.0, x0);
        push(0.0, x0, mode0);
        self.integrate(&GearSwitched(m), *x0, 0, periods, &times, push)?;
        Ok(out)
    }
}
