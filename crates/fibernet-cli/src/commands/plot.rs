//! `fibernet plot`: the paper's figures from the analysis stored in a result
//! file, PNG and SVG.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

/// Arguments of `fibernet plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// A result file of `run`, `sweep` or `merge`, analysed by `fibernet analyze`.
    #[arg(value_name = "RESULTS.h5")]
    file: PathBuf,
    /// The folder for the figures.
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
}

/// Run the command.
pub fn run(args: PlotArgs) -> Result<()> {
    let fa = fibernet_store::analysis::read(&args.file)?;
    let names = fibernet_sweep::analyze::plot_file(&args.file, &fa, &args.output)?;
    eprintln!(
        "wrote {} figures (PNG and SVG) to {}: {}",
        names.len(),
        args.output.display(),
        names.join(", ")
    );
    Ok(())
}
