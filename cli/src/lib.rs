//! The `facegear` command as a library: its argument parser ([`Cli`]), one module per
//! subcommand ([`commands`]) and the outputs they share (plots, folders, the HTML report). The
//! binary (`src/main.rs`) only parses the arguments and calls [`run`]; the tests in `cli/tests/`
//! call these modules directly, so the library is compiled once for the binary and the tests.

pub mod axis_ticks;
pub mod bifurcation_diagram;
pub mod commands;
pub mod design_check;
pub mod float_study;
pub mod folder_outputs;
pub mod html_report;
pub mod io;
pub mod list_flag;
pub mod out_dir;
pub mod param_arg;
pub mod plot;
pub mod plot_file;
pub mod plot_regime_map;
pub mod plot_relief_map;
pub mod progress;
pub mod regime_map_curves;
pub mod regime_map_store;
pub mod report_captions;
pub mod resources;
pub mod run_regimes;
pub mod run_stiffness;
pub mod sweep_check;
pub mod sweep_folder;

use clap::{Parser, Subcommand};
// The config file's reader, `crate::config` to the commands.
use ::config;

/// facegear: design, mesh stiffness and nonlinear dynamics of face-gear drives.
#[derive(Parser, Debug)]
#[command(name = "facegear", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand and its arguments.
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// The whole chain on a face-gear design: geometry, stiffness (standard and floated), dynamics, both bifurcations, index.html.
    Run(commands::run::RunArgs),
    /// The float of the pinion in a concentric torque split at which both meshes carry equal load.
    FloatEquilibrium(commands::float_equilibrium::FloatEquilibriumArgs),
    /// Tooth surfaces, design limits and unloaded TCA of a design: report.json, STL/VTK/CSV, plots.
    Geometry(commands::geometry::GeometryArgs),
    /// One run of the 6-DOF dynamics model: time series, Poincaré section, spectrum, summary, plots.
    Dynamics(commands::dynamics::DynamicsArgs),
    /// A parameter sweep (speed or pinion support stiffness): bifurcation diagram and regimes.
    Bifurcation(commands::bifurcation::BifurcationArgs),
    /// The n-periodic orbit by shooting with its Floquet multipliers: orbit.csv, orbit.json, floquet.csv, phase plane.
    Orbit(commands::orbit::OrbitArgs),
    /// Pseudo-arclength continuation of a periodic orbit with folds, period doublings, Neimark–Sacker points and grazings located.
    Continue(commands::continue_branch::ContinueArgs),
    /// The FE model of one gear body: Abaqus/CalculiX .inp or VTK.
    Mesh(commands::mesh::MeshArgs),
    /// A two-parameter regime map: a grid of labelled runs (speed × support stiffness, torque, damping, static TE, backlash, or the floats of several tables) and its heat map.
    RegimeMap(commands::regime_map::RegimeMapArgs),
    /// Join the shards of a sweep (`bifurcation --shard I/N`) or of a regime map (`regime-map --shard I/N`) into one folder.
    Merge(commands::merge::MergeArgs),
    /// RK4 steps per second per core and the wall time of a speed sweep.
    Bench(commands::bench::BenchArgs),
    /// Peak-to-peak loaded TE on a grid of pinion tip reliefs (amount × start diameter, × crowning) per torque: relief_map.csv, contour plots, the minimum, --write-config.
    ReliefMap(commands::relief_map::ReliefMapArgs),
    /// Mesh stiffness k_m(t) by contact analysis over one mesh cycle: the stiffness table and plots.
    Stiffness(commands::stiffness::StiffnessArgs),
    /// k_m of a spur pair from facegear and from CalculiX (ccx) on the same bodies, position by position.
    Crosscheck(commands::crosscheck::CrosscheckArgs),
    /// Computed mesh stiffness against a published curve and (spur pairs) ISO 6336-1 Method B.
    Validate(commands::validate::ValidateArgs),
    /// The config's defaults (--defaults) or a check of a config file (--check FILE).
    Config(commands::config::ConfigArgs),
}

/// Runs one parsed command line: the subcommand's job, with its outputs.
///
/// # Errors
/// The subcommand's error, with the context of what it was doing (print it with
/// [`error_chain`]).
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => commands::run::run(args),
        Command::FloatEquilibrium(args) => commands::float_equilibrium::run(args),
        Command::Geometry(args) => commands::geometry::run(args),
        Command::Dynamics(args) => commands::dynamics::run(args),
        Command::Bifurcation(args) => commands::bifurcation::run(args).map(|_| ()),
        Command::Merge(args) => commands::merge::run(args),
        Command::RegimeMap(args) => commands::regime_map::run(args),
        Command::Mesh(args) => commands::mesh::run(args),
        Command::Orbit(args) => commands::orbit::run(args),
        Command::Continue(args) => commands::continue_branch::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::ReliefMap(args) => commands::relief_map::run(args),
        Command::Stiffness(args) => commands::stiffness::run(args).map(|_| ()),
        Command::Validate(args) => commands::validate::run(args),
        Command::Crosscheck(args) => commands::crosscheck::run(args),
        Command::Config(args) => commands::config::run(args),
    }
}

/// The error and its causes joined by ": ", each cause left out when the message before it
/// already quotes it (the libraries' errors show their source in their own message), and a
/// cause's leading `PATH: ` left out when the message already names that path (a context
/// "reading the stiffness table k.csv" over the library's "k.csv: line 3 …" names k.csv once).
pub fn error_chain(err: &anyhow::Error) -> String {
    config::error::chain_message(err.as_ref())
}
