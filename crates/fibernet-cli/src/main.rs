//! `fibernet`: the command-line program.

mod commands;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Discrete fiber network simulations of contracting cells.
#[derive(Parser)]
#[command(name = "fibernet", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve one scene (a cell scene in TOML, or a network in JSON) into an HDF5 file.
    #[command(after_help = "Examples:
  fibernet run data/scenes/single-cell-ar4.toml -o ar4.h5
  fibernet run --network data/examples/elastica.json -o elastica.h5
  fibernet run --network data/examples/snap-through-arch.json -o arch.h5 --quiet")]
    Run(commands::run::RunArgs),
    /// Write the network of a cell scene, with its boundary conditions at one
    /// contraction, in the JSON network format (for any other FE code).
    #[command(
        name = "export-network",
        after_help = "Example:
  fibernet export-network data/scenes/single-cell-ar4.toml --contraction 0.25 -o net.json
  fibernet run --network net.json -o net.h5"
    )]
    ExportNetwork(commands::export::ExportArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(args),
        Command::ExportNetwork(args) => commands::export::run(args).map(|()| ExitCode::SUCCESS),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
