//! `fibernet plot`: the paper's figures from the analysis stored in a result
//! file, PNG and SVG.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use fibernet_analysis::figures::{paper, render};
use fibernet_analysis::FileAnalysis;
use fibernet_store::ResultFile;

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

/// Draw every figure the analysis `fa` of `file` allows into `dir`; returns the figure names.
pub fn plot_all(file: &Path, fa: &FileAnalysis, dir: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let source = ResultFile::open(file)?;
    let figures = paper::figures(fa, &source)?;
    for f in &figures {
        render(dir, f)?;
    }
    Ok(figures.into_iter().map(|f| f.name).collect())
}

/// Run the command.
pub fn run(args: PlotArgs) -> Result<()> {
    let fa = fibernet_store::analysis::read(&args.file)?;
    let names = plot_all(&args.file, &fa, &args.output)?;
    eprintln!(
        "wrote {} figures (PNG and SVG) to {}: {}",
        names.len(),
        args.output.display(),
        names.join(", ")
    );
    Ok(())
}
