//! The integration tests of `cli`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test cli_tests <file>::`.

mod analytic_run;
mod coarse_seed;
mod config_cli;
mod continue_cli;
mod crosscheck_cli;
mod documented_commands;
mod documented_groups;
mod documented_reduce;
mod dynamic_stress_cli;
mod dynamic_stress_json;
mod dynamics_cli;
mod fe_teeth_cli;
mod issue13_binary_cases;
mod jobs_cli;
mod low_speed_cli;
mod orbit_cli;
mod plot_text_cli;
mod refusals_cli;
mod regime_map_cli;
mod report_browser;
mod starts_cli;
mod stiffness_vtk_cli;
mod sweep_folder_cli;
mod table_meta_cli;
mod temp_files_cli;
