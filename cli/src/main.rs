//! `facegear`: face-gear geometry, FE mesh stiffness and nonlinear dynamics from one command.
//! The commands live in the `cli` library (`src/lib.rs`); this binary parses the arguments,
//! runs them and prints an error with its causes.

use clap::Parser;

fn main() {
    if let Err(err) = cli::run(cli::Cli::parse()) {
        eprintln!("error: {}", cli::error_chain(&err));
        std::process::exit(1);
    }
}
