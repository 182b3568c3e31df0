//! The serde records the CLI writes: a run's `summary.json` and a sweep's `regimes.csv` rows.

use serde::{Deserialize, Serialize};

use crate::classify::Motion;
use crate::regime::AccuracyCheck;

/// The summary of one run (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The motion class (`P1`, `P2`, …, `quasi-periodic`, `chaotic`, `unresolved`,
    /// `unconverged`), see [`crate::regime`].
    pub motion: String,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov_per_s: Option<f64>,
    /// Largest Lyapunov exponent per mesh period.
    pub lyapunov_per_mesh_period: Option<f64>,
    /// Mean of λ, m.
    pub lambda_mean_m: f64,
    /// RMS of λ, m.
    pub lambda_rms_m: f64,
    /// Share of time with |λ| ≤ b.
    pub contact_loss_fraction: f64,
    /// Share of time with λ < −b.
    pub back_contact_fraction: f64,
    /// Largest mesh force, N.
    pub max_mesh_force_n: f64,
    /// Largest mesh force over the static mesh force T_p/(R_p cos γ).
    pub dynamic_factor: Option<f64>,
    /// Static mesh force, N.
    pub static_mesh_force_n: f64,
    /// Mesh frequency f_m, Hz.
    pub mesh_frequency_hz: f64,
    /// Mesh period T_m, s.
    pub mesh_period_s: f64,
    /// The mesh periods in one period of the run (the table's `cycles`): 1, or N₁ for a table
    /// over a pinion revolution, whose transient and recorded periods, Poincaré points and
    /// P-n labels then count pinion revolutions ([`crate::Model::period_s`]).
    #[serde(default = "one_cycle")]
    pub period_mesh_cycles: usize,
    /// Pinion speed, rpm.
    pub pinion_speed_rpm: f64,
    /// Mean mesh stiffness, N/m.
    pub k_mean_n_per_m: f64,
    /// Mesh damping c_m, N·s/m.
    pub mesh_damping_n_s_per_m: f64,
    /// Half backlash b, m.
    pub half_backlash_m: f64,
    /// Integrator name.
    pub integrator: String,
    /// Steps (rk4) or output samples (dopri5) per mesh period.
    pub steps_per_period: usize,
    /// Transient periods asked for.
    pub transient_periods: usize,
    /// Mesh periods integrated before the final record window (the transient as extended
    /// until two successive windows agreed, or to the limit).
    pub transient_periods_used: usize,
    /// The limit of the transient's extension.
    pub max_transient_periods: usize,
    /// Recorded periods.
    pub record_periods: usize,
    /// max_k ‖x_{k+n} − x_k‖ of the Poincaré points in the (λ, λ'/ω_m) plane, m.
    pub poincare_recurrence_distance_m: f64,
    /// The tolerance of the periodicity test τ = max(ρ·A, ε), m.
    pub poincare_tolerance_m: f64,
    /// A: the orbit's amplitude in the (λ, λ'/ω_m) plane, m.
    pub orbit_amplitude_m: f64,
    /// ε: the integrator's one-period error (against the refined integrator), m.
    pub accuracy_floor_m: f64,
    /// The spread of the Poincaré set (largest distance from its centroid), m.
    pub poincare_radius_m: f64,
    /// The 0–1 test value K (Gottwald–Melbourne; ≈ 0 regular, ≈ 1 chaotic), if defined.
    pub zero_one_k: Option<f64>,
    /// The final window's class before the accuracy check.
    pub window_motion: String,
    /// Whether the last two record windows agreed.
    pub windows_agree: bool,
    /// The refined re-run of the final window.
    pub accuracy_check: AccuracyCheck,
    /// The Floquet check of a P-n label: its shot orbit, least period and multipliers (`motion`
    /// is `unconverged` when it failed, `status` says why); absent for other labels.
    #[serde(default)]
    pub floquet_check: Option<crate::floquet_check::FloquetCheck>,
    /// Frequency resolution of the spectrum, Hz.
    pub spectrum_resolution_hz: f64,
    /// The spectrum's window.
    pub spectrum_window: String,
    /// Integration steps taken.
    pub steps: u64,
    /// Wall time of the integration, s.
    pub wall_time_s: f64,
}

impl RunSummary {
    /// The summary of a labelled run: the run's output and (checked) regime on `model`,
    /// integrated with `settings` (transient extended up to `max_transient_periods`), the Floquet
    /// check of a P-n label, the spectrum of its λ and its wall time. The one place
    /// `summary.json` is formed (the CLI and the Python binding).
    pub fn of_run(
        model: &crate::model::Model,
        settings: &crate::simulation::IntegratorSettings,
        max_transient_periods: usize,
        run: &crate::regime::RegimeRun,
        floquet: Option<&crate::floquet_check::FloquetCheck>,
        spectrum: &crate::spectrum::Spectrum,
        wall_time_s: f64,
    ) -> Self {
        let (out, regime) = (&run.output, &run.regime);
        let st = &out.statistics;
        Self {
            motion: regime.motion.to_string(),
            lyapunov_per_s: out.lyapunov.map(|l| l.per_s),
            lyapunov_per_mesh_period: out.lyapunov.map(|l| l.per_period),
            lambda_mean_m: st.lambda_mean_m,
            lambda_rms_m: st.lambda_rms_m,
            contact_loss_fraction: st.contact_loss_fraction,
            back_contact_fraction: st.back_contact_fraction,
            max_mesh_force_n: st.max_mesh_force_n,
            dynamic_factor: st.dynamic_factor,
            static_mesh_force_n: model.static_mesh_force_n(),
            mesh_frequency_hz: model.mesh_frequency_hz,
            mesh_period_s: model.mesh_period_s(),
            period_mesh_cycles: model.cycles,
            pinion_speed_rpm: model.params.pinion_speed_rpm,
            k_mean_n_per_m: model.k_mean_n_per_m,
            mesh_damping_n_s_per_m: model.mesh_damping_n_s_per_m,
            half_backlash_m: model.half_backlash_m,
            integrator: settings.integrator.name().into(),
            steps_per_period: regime.steps_per_period,
            transient_periods: settings.transient_periods,
            transient_periods_used: regime.transient_periods_used,
            max_transient_periods,
            record_periods: settings.record_periods,
            poincare_recurrence_distance_m: regime.recurrence_distance_m,
            poincare_tolerance_m: regime.tolerance_m,
            orbit_amplitude_m: regime.orbit_amplitude_m,
            accuracy_floor_m: regime.accuracy_floor_m,
            poincare_radius_m: regime.poincare_radius_m,
            zero_one_k: regime.zero_one_k,
            window_motion: regime.window_motion.to_string(),
            windows_agree: regime.windows_agree,
            accuracy_check: regime.accuracy.clone(),
            floquet_check: floquet.cloned(),
            spectrum_resolution_hz: spectrum.resolution_hz,
            spectrum_window: spectrum.window.clone(),
            steps: out.steps,
            wall_time_s,
        }
    }
}

/// One row of `regimes.csv`: one attractor of one swept parameter value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegimeRow {
    /// The parameter value (rpm or N/m).
    pub param: f64,
    /// The attractor's number at this value (0-based, in the order of the starts).
    pub attractor: usize,
    /// The number of distinct attractors found at this value (rows of this value).
    pub attractors: usize,
    /// The share of the starts that reached this attractor.
    pub basin_share: f64,
    /// The starts that reached it, `;`-separated (`zero`, `up`, `down`, `random3`, …,
    /// `continuation`).
    pub found_from: String,
    /// The motion class, or `failed`.
    pub motion: String,
    /// Largest Lyapunov exponent, 1/s (empty if failed).
    pub lyapunov_per_s: Option<f64>,
    /// Largest Lyapunov exponent per mesh period.
    pub lyapunov_per_mesh_period: Option<f64>,
    /// RMS of λ, m.
    pub lambda_rms_m: Option<f64>,
    /// Largest mesh force, N.
    pub max_mesh_force_n: Option<f64>,
    /// Share of time with |λ| ≤ b.
    pub contact_loss_fraction: Option<f64>,
    /// The error of a failed value (empty otherwise).
    pub error: String,
    /// Mesh periods before the final record window.
    #[serde(default)]
    pub transient_periods_used: Option<usize>,
    /// RK4 steps per period used (dopri5: samples per period).
    #[serde(default)]
    pub steps_per_period: Option<usize>,
    /// max_k ‖x_{k+n} − x_k‖ of the final window, m.
    #[serde(default)]
    pub recurrence_distance_m: Option<f64>,
    /// τ = max(ρ·A, ε), m.
    #[serde(default)]
    pub tolerance_m: Option<f64>,
    /// ε, the integrator's one-period error, m.
    #[serde(default)]
    pub accuracy_floor_m: Option<f64>,
    /// The 0–1 test value K.
    #[serde(default)]
    pub zero_one_k: Option<f64>,
    /// The class the refined integrator gives (the accuracy check).
    #[serde(default)]
    pub refined_motion: Option<String>,
    /// For P-n: the largest shift of the points under refinement, m.
    #[serde(default)]
    pub accuracy_point_shift_m: Option<f64>,
    /// Whether the accuracy check passed.
    #[serde(default)]
    pub accuracy_passed: Option<bool>,
    /// The Floquet check of a P-n window label (`stable`, `unstable`, `not-converged`,
    /// `other-orbit`, `shorter-period`); empty for other labels.
    #[serde(default)]
    pub floquet_check: Option<String>,
    /// max |μ| of the shot orbit.
    #[serde(default)]
    pub max_abs_multiplier: Option<f64>,
    /// max |μ| < 1.
    #[serde(default)]
    pub floquet_stable: Option<bool>,
    /// ‖Pⁿ(u) − u‖/‖u‖ of the shot orbit.
    #[serde(default)]
    pub newton_residual: Option<f64>,
    /// The largest distance of the shot orbit's points from the run's, m.
    #[serde(default)]
    pub orbit_shift_m: Option<f64>,
    /// The multipliers, largest modulus first, `re+imi` separated by `;`.
    #[serde(default)]
    pub floquet_multipliers: Option<String>,
    /// Largest mesh force over the static mesh force T_p/(R_p cos γ) (dimensionless).
    #[serde(default)]
    pub dynamic_factor: Option<f64>,
    /// Largest dynamic root stress of the pinion over the record, Pa (empty on a table without
    /// the root-stress columns; [`crate::cycle_stresses`]).
    #[serde(default)]
    pub dynamic_root_stress_pinion_pa: Option<f64>,
    /// Largest dynamic root stress of the gear over the record, Pa.
    #[serde(default)]
    pub dynamic_root_stress_gear_pa: Option<f64>,
    /// Largest dynamic contact pressure over the record, Pa (empty on a table without
    /// `max_contact_pressure_pa`).
    #[serde(default)]
    pub dynamic_contact_pressure_pa: Option<f64>,
}

impl RegimeRow {
    /// The motion parsed back.
    pub fn motion(&self) -> Option<Motion> {
        self.motion.parse().ok()
    }
}

fn one_cycle() -> usize {
    1
}
