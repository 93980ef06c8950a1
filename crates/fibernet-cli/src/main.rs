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
    /// Solve one problem and write it to an HDF5 file.
    #[command(
        after_help = "Examples:\n  fibernet run --network data/examples/elastica.json -o elastica.h5\n  fibernet run --network data/examples/snap-through-arch.json -o arch.h5 --quiet"
    )]
    Run(commands::run::RunArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
