//! `fibernet analyze`: compute the measures of every scene of a result file
//! and store them in it (`/scenes/<id>/analysis`, `/phase_diagrams`).
//! Stored groups are replaced, so running it twice gives the same contents.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use fibernet_analysis::analysis::Options;

/// Arguments of `fibernet analyze`.
#[derive(Args)]
pub struct AnalyzeArgs {
    /// A result file of `run`, `sweep` or `merge`.
    #[arg(value_name = "RESULTS.h5")]
    file: PathBuf,
    /// Pool scenes whose accepted state is a saddle at some step (left out by default).
    #[arg(long)]
    include_saddles: bool,
}

/// Run the command.
pub fn run(args: AnalyzeArgs) -> Result<()> {
    let options = Options {
        include_saddles: args.include_saddles,
        ..Options::default()
    };
    let fa = fibernet_sweep::analyze::analyze_file(&args.file, &options, &mut |line| {
        eprintln!("{line}")
    })?;
    let written = |b: bool| if b { "written" } else { "none" };
    eprintln!(
        "analyzed {} cell scenes and {} network boxes of {}: single-cell diagram {}, two-cell diagram {}",
        fa.scenes.len(),
        fa.boxes.len(),
        args.file.display(),
        written(fa.single.is_some()),
        written(fa.two.is_some())
    );
    let left = fa.exceptions();
    if !left.is_empty() {
        eprintln!("{} scenes left out or truncated:", left.len());
        for line in left {
            eprintln!("  {line}");
        }
    }
    Ok(())
}
