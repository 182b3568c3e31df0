//! The integration tests of `dynamics`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test dynamics_tests <file>::`.

mod attractors;
mod backlash_hb;
mod backlash_oscillator;
mod bifurcation_curves;
mod branch_switching;
mod cancel;
mod classification;
mod common;
mod continuation;
mod continuation_params;
mod curve_conditions;
mod curve_continuation;
mod cycle_stresses;
mod dynamic_stress;
mod dynamics_params;
mod energy_and_modes;
mod gear_radius;
mod integrators_and_lyapunov;
mod label_evidence;
mod labels;
mod lane_pool;
mod least_period;
mod low_speed;
mod map_merge;
mod map_rows;
mod multi_cycle;
mod periodic_orbits;
mod regime_intervals;
mod relative_coordinates;
mod rk4_lanes;
mod run_report;
mod spectrum;
mod sweep_store;
mod sweeps;
mod synthetic_table;
mod table_reader_fuzz;
