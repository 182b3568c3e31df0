//! The integration tests of `cli`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test cli_tests <file>::`.

mod analytic_run;
mod axis_tick_text;
mod bifurcation_diagram_text;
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
mod error_chain_text;
mod fe_teeth_cli;
mod folder_outputs_force;
mod html_report_page;
mod issue13_binary_cases;
mod jobs_cli;
mod list_flag_parse;
mod low_speed_cli;
mod orbit_cli;
mod out_dir_lock;
mod out_folder_io;
mod param_arg_names;
mod plot_figures;
mod plot_file_titles;
mod plot_text_cli;
mod progress_rates;
mod refusals_cli;
mod regime_map_cli;
mod regime_map_stress_edges;
mod relief_map_axes;
mod report_browser;
mod report_captions_text;
mod resources_data;
mod run_stiffness_unmodified;
mod starts_cli;
mod stiffness_float_tags;
mod stiffness_torque_names;
mod stiffness_vtk_cli;
mod sweep_folder_cli;
mod sweep_reader_fuzz;
mod table_meta_cli;
mod temp_files_cli;
mod validate_single_pair;
