//! `fibernet reproduce`: sweep, analyze, plot and report in one command.
//!
//! Presets (compiled in, the files of `data/sweeps/`): `quick` (default, a
//! few minutes on 2 cores), `smoke` (CI size), `paper` (the full grids),
//! `calibrated` (the full grids in the network calibrated on the paper's
//! shear data; `--beside` puts another run's answers, e.g. the paper
//! preset's, beside its own).
//! Rerunning resumes the sweep; analysis, figures and report are redone.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use fibernet_sweep::presets::{self, NAMES as PRESET_NAMES};
use fibernet_sweep::reproduce::{reproduce, Reproduce};

/// Arguments of `fibernet reproduce`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// Which grids to run: smoke (CI size, domains too small for results),
    /// quick (every figure and claim in minutes), paper (the paper's full
    /// grids, four seeds: over 30 minutes on 2 cores), calibrated (the full
    /// grids in the network calibrated on the paper's shear data).
    #[arg(long, default_value = "quick", value_parser = clap::builder::PossibleValuesParser::new(PRESET_NAMES))]
    preset: String,
    /// Output folder (default: reproduce-<preset>).
    #[arg(short, long, value_name = "DIR")]
    output: Option<PathBuf>,
    /// Scenes solved at once (default: the number of cores).
    #[arg(short, long)]
    jobs: Option<usize>,
    /// Refuse the sweep when a scene's estimated memory exceeds this, GB.
    #[arg(long, default_value_t = super::MAX_MEMORY_GB, value_name = "GB")]
    max_memory_gb: f64,
    /// Run this sweep file instead of a preset (for example data/sweeps/paper-single-cell.toml).
    #[arg(long, value_name = "SWEEP.toml", conflicts_with = "preset")]
    sweep: Option<PathBuf>,
    /// Pool scenes whose accepted state is a saddle at some step (left out by default).
    #[arg(long)]
    include_saddles: bool,
    /// Show another run's answers beside this run's (its `claims.json`,
    /// e.g. `reproduce-paper/claims.json` beside `--preset calibrated`).
    #[arg(long, value_name = "CLAIMS.json")]
    beside: Option<PathBuf>,
}

/// Run the command.
pub fn run(args: ReproduceArgs) -> Result<ExitCode> {
    let (text, label) = match &args.sweep {
        Some(p) => (
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?,
            p.display().to_string(),
        ),
        None => (
            presets::text(&args.preset)
                .expect("clap admits only preset names")
                .to_string(),
            args.preset.clone(),
        ),
    };
    let done = reproduce(
        &Reproduce {
            sweep_toml: &text,
            out: args.output.as_deref(),
            jobs: super::jobs(args.jobs)?,
            max_memory_gb: super::check_memory(args.max_memory_gb)?,
            include_saddles: args.include_saddles,
            beside: args.beside.as_deref(),
            quiet: false,
            command: std::env::args().collect::<Vec<_>>().join(" "),
            stop: None,
            on_scene: None,
        },
        &mut |line| eprintln!("{line}"),
    )
    .with_context(|| format!("in {label}"))?;
    for line in &done.exceptions {
        eprintln!("reproduce: {line}");
    }
    eprintln!(
        "reproduce: wrote {}/report.md, report.html, claims.json and {} figures in {:.0} s",
        done.out.display(),
        done.figures.len(),
        done.seconds
    );
    for c in &done.claims {
        eprintln!(
            "  {:<15} {} | paper {} | {}",
            c.verdict, c.claim, c.paper, c.this_run
        );
    }
    Ok(if done.summary.failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(super::EXIT_SOLVER)
    })
}
