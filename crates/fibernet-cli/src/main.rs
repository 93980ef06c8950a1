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
    /// Solve one scene (a scene file of any kind in TOML, or a network in JSON) into an HDF5 file.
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
    /// Run a grid of scenes in parallel into one resumable HDF5 file (or write Slurm scripts).
    #[command(after_help = "Examples:
  fibernet sweep data/sweeps/smoke.toml -o smoke.h5           # run; rerun to resume
  fibernet sweep data/sweeps/paper.toml -o paper.h5 -j 2
  fibernet sweep data/sweeps/paper.toml -o part1.h5 --shard 1/4
  fibernet sweep data/sweeps/paper.toml -o paper.h5 --slurm --shards 16")]
    Sweep(commands::sweep::SweepArgs),
    /// Join the shard files of one sweep into one file.
    #[command(after_help = "Example:
  fibernet merge part1.h5 part2.h5 part3.h5 part4.h5 -o paper.h5")]
    Merge(commands::merge::MergeArgs),
    /// List the scenes of a result file: status, DOFs, steps, wall time, what is missing.
    #[command(after_help = "Example:
  fibernet info smoke.h5")]
    Info(commands::info::InfoArgs),
    /// Compute E_R rings, zones, critical contractions, alignment, SED and
    /// displacement zones, and store them in the file with the phase diagrams.
    #[command(after_help = "Example:
  fibernet analyze smoke.h5")]
    Analyze(commands::analyze::AnalyzeArgs),
    /// Draw the paper's figures (PNG and SVG) from a result file.
    #[command(after_help = "Example:
  fibernet plot smoke.h5 -o figures/")]
    Plot(commands::plot::PlotArgs),
    /// Sweep, analyze, plot and report the paper's results in one command.
    #[command(after_help = "Examples:
  fibernet reproduce                      # preset quick: a few minutes, every figure
  fibernet reproduce --preset smoke -o ci
  fibernet reproduce --preset paper -j 2  # the full grids: over 30 min on 2 cores
  fibernet reproduce --preset calibrated --beside reproduce-paper/claims.json")]
    Reproduce(commands::reproduce::ReproduceArgs),
    /// A study of model choices: every headline number of the paper against
    /// each choice, with seed spread (tables, figures, study.md).
    #[command(after_help = "Examples:
  fibernet study data/studies/smoke.toml -o study-smoke
  fibernet study data/studies/atlas.toml -o atlas -j 2
  fibernet sweep data/studies/atlas.toml -o atlas.h5 --slurm --shards 16   # on a cluster,
  fibernet study data/studies/atlas.toml --from atlas.h5 -o atlas         # then the atlas")]
    Study(commands::study::StudyArgs),
    /// Solve one scene and report where the time goes: DOFs, wall time by
    /// phase, iterations and factorisations per step, peak memory (JSON on stdout).
    #[command(after_help = "Examples:
  fibernet bench data/scenes/single-cell-ar1-100um.toml
  fibernet bench data/scenes/single-cell-ar1-100um.toml --set network.n_el=2 --json nel2.json
  fibernet bench --network net.json --json net.json")]
    Bench(commands::bench::BenchArgs),
}

/// The exit code of a process whose output pipe was closed (128 + SIGPIPE,
/// as shells report it).
const EXIT_CLOSED_PIPE: i32 = 141;

/// True for the panic message of a print to a closed pipe.
fn is_closed_pipe(message: &str) -> bool {
    message.starts_with("failed printing to std") && message.contains("Broken pipe")
}

/// A reader who pipes the output into `head` closes the pipe early; `println!`
/// then panics. Stop quietly with [`EXIT_CLOSED_PIPE`] instead of printing a
/// backtrace; every other panic keeps the default report.
fn quiet_on_closed_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if is_closed_pipe(message) {
            std::process::exit(EXIT_CLOSED_PIPE);
        }
        default(info)
    }));
}

fn main() -> ExitCode {
    quiet_on_closed_pipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(args),
        Command::ExportNetwork(args) => commands::export::run(args).map(|()| ExitCode::SUCCESS),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Merge(args) => commands::merge::run(args).map(|()| ExitCode::SUCCESS),
        Command::Info(args) => commands::info::run(args).map(|()| ExitCode::SUCCESS),
        Command::Analyze(args) => commands::analyze::run(args).map(|()| ExitCode::SUCCESS),
        Command::Plot(args) => commands::plot::run(args).map(|()| ExitCode::SUCCESS),
        Command::Reproduce(args) => commands::reproduce::run(args),
        Command::Study(args) => commands::study::run(args),
        Command::Bench(args) => commands::bench::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(commands::EXIT_INPUT)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::is_closed_pipe;

    /// The message `println!` panics with on a closed stdout is recognised,
    /// other panics are not.
    #[test]
    fn closed_pipes_are_told_from_other_panics() {
        assert!(is_closed_pipe(
            "failed printing to stdout: Broken pipe (os error 32)"
        ));
        assert!(!is_closed_pipe("index out of bounds"));
        assert!(!is_closed_pipe(
            "failed printing to stdout: No space left on device"
        ));
    }
}
