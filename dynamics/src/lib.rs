//! # facegear-dynamics: the 6-DOF nonlinear dynamics of a face-gear pair
//!
//! The translational–torsional–axial model of a spur pinion meshing with a face gear, with
//! backlash, time-varying mesh stiffness k_m(t) from a table and static transmission error
//! e(t), integrated over many mesh periods; its Poincaré section, spectrum, largest Lyapunov
//! exponent, motion class, and sweeps over speed or pinion support stiffness. The model is the
//! contract `docs/dynamics-model.md`.
//!
//! | type / function | what it is |
//! |---|---|
//! | [`StiffnessTable`] | the k_m / e table over one mesh period, re-exported from the `table` crate with its typed [`TableMeta`] |
//! | [`DynamicsParams`] | validated inputs from the TOML config |
//! | [`Model`] | M, K, C, g, p, the excitation interpolants; the right-hand side (pure data) |
//! | [`IntegratorSettings`], [`simulate`] | one run: rk4 (fixed step) or dopri5 (adaptive, events) |
//! | [`RunOutput`], [`PoincareSection`], [`RunStatistics`] | what a run produces |
//! | [`amplitude_spectrum`] | Hann-windowed FFT amplitude spectrum, Hz and mesh orders |
//! | [`classify()`], [`Motion`] | `P<n>`, quasi-periodic, chaotic from the points, λ₁ and K |
//! | [`run_regime`], [`Regime`] | a labelled run: windows that agree, accuracy check, the numbers |
//! | [`zero_one_test()`] | the Gottwald–Melbourne 0–1 test for chaos |
//! | [`step_choice`] | the RK4 steps per period that stability needs |
//! | [`tangent_renormalization`] | how often the Lyapunov tangent is renormalised within a long (low-speed) period |
//! | [`run_sweep`], [`SweepSpec`], [`Shard`] | parallel / continuation sweeps, shards, resume |
//! | [`sweep_store`], [`map_store`] | the rows of a sweep folder and of a regime-map folder as written and read back, checked |
//! | [`run_sweep_cancellable`], [`Cancel`] | a sweep that another thread can stop between values |
//! | [`attractors`], [`StartKind`] | K starts per value (zero, up, down, random), distinct attractors, basin shares |
//! | [`check_periodic_label`], [`FloquetCheck`] | a P-n label backed by its shot orbit and Floquet multipliers |
//! | [`find_periodic_orbit`], [`shoot`], [`PeriodicOrbit`] | n-periodic orbits by Newton shooting, Floquet multipliers |
//! | [`continue_branches`], [`Branch`], [`BifurcationPoint`] | pseudo-arclength continuation of a periodic orbit, folds, period doublings, Neimark–Sacker points, grazings located; branch switching onto the 2n-orbit at a period doubling |
//! | [`PoincareMap`], [`RelativeCoordinates`] | the stroboscopic map and its monodromy (variational equation + saltation) |
//! | [`samples`] | reference problems with exact answers (Lorenz, linear oscillators, Hénon) |
//! | [`RunReport`], [`class_counts`], [`ContinuationSummary`] | what `facegear run` reports of its dynamics stages, from their results in memory |
//!
//! ## The model
//!
//! ```text
//! q = (y_p, z_p, w_p, y_g, z_g, w_g),  w_i = R_i θ_i            (m)
//! λ  = (w_p − w_g + y_g − y_p) cos γ + (z_g − z_p) sin γ − e(t)   (m, + = drive flanks pressed)
//! f(λ) = λ − b (λ > b), 0 (|λ| ≤ b), λ + b (λ < −b);   f' = λ' if |λ| > b else 0
//! F  = k_m(t) f(λ) + c_m f'                                       (N, normal mesh force)
//! m_p y_p'' + c_py y_p' + k_py y_p = + F cos γ
//! m_p z_p'' + c_pz z_p' + k_pz z_p = + F sin γ
//! (I_p/R_p²) w_p''                 = T_p/R_p − F cos γ
//! m_g y_g'' + c_gy y_g' + k_gy y_g = − F cos γ
//! m_g z_g'' + c_gz z_g' + k_gz z_g = − F sin γ
//! (I_g/R_g²) w_g''                 = − T_g/R_g + F cos γ,   T_g = T_p R_g/R_p
//! c_ij = 2 ζ_s √(k_ij m_i),  c_m = 2 ζ_m √(k_mean m_e),  m_e = 1/(R_p²/I_p + R_g²/I_g)
//! f_m = N_p n_p / 60,  φ(t) = frac(f_m t),  k_m, e = periodic piecewise-linear in φ
//! ```
//!
//! ## Conventions
//!
//! - SI everywhere: m, m/s, N, N/m, kg, kg·m², s, Hz; rpm and degrees only at the input edge.
//! - Frames: y is the tangential direction of both gears at the pitch point, z the pinion's
//!   radial and the face gear's axial direction, γ the angle of the contact normal from y.
//!   R_p is the pinion's pitch radius (R_p cos γ its base radius), R_g the face gear's radius at
//!   the mean contact point.
//! - Signs: λ > b is drive-side contact, λ < −b back-side contact. Each generalized mesh force is
//!   −F ∂λ/∂q_j, so the undamped model with constant k_m conserves
//!   E = ½vᵀMv + ½qᵀKq + ½k_m f(λ)² − pᵀq (a test).
//! - Initial state q = v = 0 at t = 0; the Poincaré section is the state at t = k T_m.
//! - The rigid rotation of both gears together is neutral; it is projected out of the tangent
//!   vector of the Lyapunov estimate.
//! - rk4 is the reproducible default (h = T_m/S; every period ends on a step); dopri5 is the
//!   accurate option (switching surfaces |λ| = b and the table's kinks are step boundaries).
//!
//! ## References
//!
//! - A. Kahraman, R. Singh, "Non-linear dynamics of a spur gear pair", J. Sound Vib. 142(1)
//!   (1990) 49–75 (backlash function, the time-varying mesh and its regimes).
//! - J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae", J. Comput. Appl.
//!   Math. 6 (1980) 19–26.
//! - G. A. Gottwald, I. Melbourne, "On the implementation of the 0–1 test for chaos", SIAM J.
//!   Appl. Dyn. Syst. 8 (2009) 129–145.
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//!   Springer 1993 (RK4, step-size control, dense output of `dopri5`, II.4–II.6).
//! - G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, "Lyapunov characteristic exponents
//!   for smooth dynamical systems…", Meccanica 15 (1980) 9–30.
//! - A. F. Filippov, *Differential Equations with Discontinuous Righthand Sides*, Kluwer 1988;
//!   P. C. Müller, "Calculation of Lyapunov exponents for dynamic systems with discontinuities",
//!   Chaos Solitons Fractals 5 (1995) 1671–1681 (the saltation matrix at |λ| = b).
//! - W. Li, N. Zhao, "Nonlinear dynamic characteristics of face gear pair for helicopter",
//!   Vibroengineering Procedia (2020), DOI 10.21595/vp.2020.21340 (the 6-DOF face-gear model).
#![warn(missing_docs)]
// Index loops over several fixed-size arrays at once read as the equations they implement.
#![allow(clippy::needless_range_loop)]

mod arclength_steps;
pub mod attractors;
pub mod bifurcation;
pub mod bifurcation_curves;
pub mod branch_switching;
pub mod cancel;
pub mod classify;
pub mod continuation;
pub mod continuation_events;
pub mod curve_conditions;
pub mod curve_continuation;
mod curve_system;
pub mod curve_tracing;
pub mod cycle_stresses;
pub mod dynamic_stress;
pub mod error;
pub mod floquet;
pub mod floquet_check;
pub mod gear_radius;
pub mod integrate;
pub mod lane_pool;
pub mod lyapunov;
pub mod map_store;
pub mod model;
pub mod model_param;
pub mod orbit_statistics;
pub mod output;
pub mod params;
pub mod poincare;
pub mod regime;
pub mod regime_intervals;
pub mod regime_map;
mod regime_window;
pub mod relative_coordinates;
pub mod run_report;
pub mod samples;
pub mod shooting;
pub mod simulation;
pub mod simulation_dopri5;
pub mod spectrum;
pub mod step_choice;
pub mod sweep_store;
pub mod tangent_renormalization;
pub mod variational;
pub mod zero_one_test;

pub use attractors::StartKind;
pub use bifurcation::{run_sweep, run_sweep_cancellable, Shard, SweepPoint, SweepSpec};
pub use bifurcation_curves::{
    bifurcation_curves, BifurcationCurves, CurvePoint, CurveRow, CurveRowInput,
};
pub use cancel::Cancel;
pub use classify::{classify, Classification, ClassifySettings, Evidence, Motion};
pub use continuation::{
    continue_branches, Branch, BranchPoint, ContinuationSettings, ContinuationSpec,
};
pub use continuation_events::{BifurcationKind, BifurcationPoint};
pub use curve_conditions::{CurveCondition, GrazingExtreme};
pub use curve_continuation::{
    continue_curve, curve_points_at_y, ContinuedCurve, ContinuedPoint, CurveEnd, CurvePlane,
    CurveSeed, CurveSettings,
};
pub use curve_tracing::{curves_csv, trace_row_curves, SeedFailure, TracedCurves};
pub use cycle_stresses::{CycleStresses, DynamicStressMax, DynamicStressRecord};
pub use error::{DynamicsError, Result};
pub use floquet::Multiplier;
pub use floquet_check::{
    check_periodic_label, checked_regime, run_checked_regime, FloquetCheck, FloquetStatus,
};
pub use gear_radius::{gear_radius, gear_radius_from_table, GearRadiusSource};
pub use integrate::Integrator;
pub use model::{ContactMode, Model, State, NSTATE, STATE_NAMES};
pub use model_param::ModelParam;
pub use orbit_statistics::{orbit_statistics, OrbitStatistics};
pub use params::{
    DynamicsParams, DynamicsSection, DynamicsSections, MeshGeometry, OperatingSection,
};
pub use poincare::PoincareSection;
pub use regime::{
    run_regime, run_regime_with, AccuracyCheck, LabelEvidence, Regime, RegimeRun, RegimeSettings,
};
pub use regime_intervals::{intervals_csv, regime_intervals, value_regimes, RegimeInterval};
pub use regime_map::{run_map, run_map_cancellable, MapAxis, MapCell, MapSpec, MapTable, MapY};
pub use relative_coordinates::{RelativeCoordinates, NREL};
pub use run_report::{
    class_counts, ClassCount, ContinuationOutcome, ContinuationSummary, LocatedPoint, MapClasses,
    RunReport, SweepRegimes, TableContinuation,
};
pub use shooting::{find_periodic_orbit, shoot, PeriodicOrbit, ShootingSettings};
pub use simulation::{simulate, IntegratorSettings, RunLabel, RunOutput, RunStatistics};
pub use spectrum::{amplitude_spectrum, Spectrum};
// The table is the `table` crate's (below fem and dynamics); re-exported for code written
// against `dynamics::StiffnessTable`.
pub use table::{PeriodicLinear, RowLocation, StiffnessTable, TableError, TableMeta, TableMethod};
pub use variational::{MapSettings, OrbitSample, PoincareMap};
pub use zero_one_test::zero_one_test;
