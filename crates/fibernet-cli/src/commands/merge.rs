//! `fibernet merge`: join the shard files of one sweep.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

/// Arguments of `fibernet merge`.
#[derive(Args)]
pub struct MergeArgs {
    /// Shard files of one sweep.
    #[arg(required = true, value_name = "IN.h5")]
    inputs: Vec<PathBuf>,
    /// The merged file (must not exist).
    #[arg(short, long, value_name = "OUT.h5")]
    output: PathBuf,
}

/// Run the command.
pub fn run(args: MergeArgs) -> Result<()> {
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let s = fibernet_sweep::merge::merge(&args.inputs, &args.output, &command).context("merge")?;
    eprintln!(
        "merged {} files: {} scenes ({} complete), {} of the sweep missing; wrote {}",
        args.inputs.len(),
        s.scenes,
        s.complete,
        s.missing,
        args.output.display()
    );
    Ok(())
}
