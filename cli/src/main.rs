//! `facegear`: face-gear geometry, FE mesh stiffness and nonlinear dynamics from one command.

mod axis_ticks;
mod bifurcation_diagram;
mod commands;
mod design_check;
mod float_study;
mod folder_outputs;
mod html_report;
mod io;
mod list_flag;
mod out_dir;
mod param_arg;
mod plot;
mod plot_file;
mod plot_regime_map;
mod plot_relief_map;
mod progress;
#[cfg(test)]
mod reader_fuzz;
mod regime_map_curves;
mod regime_map_store;
mod report_captions;
mod resources;
mod run_regimes;
mod run_stiffness;
mod sweep_check;
mod sweep_folder;

use clap::{Parser, Subcommand};
// The config file's reader, `crate::config` to the commands.
use ::config;

/// facegear: design, mesh stiffness and nonlinear dynamics of face-gear drives.
#[derive(Parser, Debug)]
#[command(name = "facegear", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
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

fn main() {
    let cli = Cli::parse();
    let result: anyhow::Result<()> = match cli.command {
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
    };
    if let Err(err) = result {
        eprintln!("error: {}", error_chain(&err));
        std::process::exit(1);
    }
}

/// The error and its causes joined by ": ", each cause left out when the message before it
/// already quotes it (the libraries' errors show their source in their own message), and a
/// cause's leading `PATH: ` left out when the message already names that path (a context
/// "reading the stiffness table k.csv" over the library's "k.csv: line 3 …" names k.csv once).
fn error_chain(err: &anyhow::Error) -> String {
    config::error::chain_message(err.as_ref())
}

#[cfg(test)]
mod tests {
    use super::error_chain;
    use anyhow::Context;

    /// An error that quotes its source in its message, as the libraries' errors do.
    #[derive(Debug)]
    struct Quoting(std::io::Error);

    impl std::fmt::Display for Quoting {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "outer: {}", self.0)
        }
    }

    impl std::error::Error for Quoting {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn a_cause_the_message_already_quotes_is_said_once() {
        let io = std::io::Error::other("disk full");
        let err: anyhow::Result<()> = Err(Quoting(io)).context("writing k.csv");
        let err = err.expect_err("an error");
        assert_eq!(error_chain(&err), "writing k.csv: outer: disk full");
        // A cause that is not quoted is kept.
        let plain: anyhow::Result<()> = Err(anyhow::anyhow!("root cause")).context("ctx");
        assert_eq!(
            error_chain(&plain.expect_err("an error")),
            "ctx: root cause"
        );
    }

    #[test]
    fn a_path_the_context_names_is_not_repeated_by_its_cause() {
        let inner: anyhow::Result<()> =
            Err(anyhow::anyhow!("k.csv: line 2: `abc` is not a number"));
        let err = inner
            .context("reading the stiffness table k.csv")
            .expect_err("an error");
        assert_eq!(
            error_chain(&err),
            "reading the stiffness table k.csv: line 2: `abc` is not a number"
        );
        // The case: the design's path said once.
        let toml: anyhow::Result<()> = Err(anyhow::anyhow!("d.toml: TOML parse error at line 2"));
        let err = toml
            .context("loading the design d.toml")
            .expect_err("an error");
        assert_eq!(
            error_chain(&err),
            "loading the design d.toml: TOML parse error at line 2"
        );
        // Another file of a similar name is not taken for the one named.
        let other: anyhow::Result<()> = Err(anyhow::anyhow!("k.csv: missing column"));
        let err = other
            .context("reading old-k.csv.bak")
            .expect_err("an error");
        assert_eq!(
            error_chain(&err),
            "reading old-k.csv.bak: k.csv: missing column"
        );
    }
}
