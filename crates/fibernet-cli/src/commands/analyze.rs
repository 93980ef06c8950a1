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
}

/// Run the command.
pub fn run(args: AnalyzeArgs) -> Result<()> {
    let fa = fibernet_store::analysis::analyze_file(&args.file, &Options::default(), &mut |id| {
        eprintln!("analyzed {id}")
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
    Ok(())
}
