//! `fibernet study`: a study of model choices (a study file, `kind =
//! "study"`) solved through the sweep machinery (resumable; `fibernet sweep
//! STUDY.toml --shard` or `--slurm` for clusters, then `--from` the merged
//! file), analysed, and written as the atlas: `/study` in the file,
//! `study.md` and the figures.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Args;
use fibernet_analysis::analysis::Options;
use fibernet_store::write::FileMeta;
use fibernet_sweep::plan::SweepSpec;
use fibernet_sweep::schedule::{run_sweep, RunOptions};

/// Arguments of `fibernet study`.
#[derive(Args)]
pub struct StudyArgs {
    /// The study file (TOML, `kind = "study"`, as in `data/studies/`).
    #[arg(value_name = "STUDY.toml")]
    study: PathBuf,
    /// Output folder (`results.h5`, `study.md`, `figures/`).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    /// Scenes solved at once (default: the number of cores).
    #[arg(short, long)]
    jobs: Option<usize>,
    /// Analyse this file (made by `fibernet sweep STUDY.toml` and `merge`, of this study's configuration) instead of solving; like `analyze`, it writes the analysis and the atlas (`/study`) into the file, its scenes untouched.
    #[arg(long, value_name = "RESULTS.h5")]
    from: Option<PathBuf>,
    /// Refuse the study when a scene's estimated memory exceeds this, GB.
    #[arg(long, default_value_t = super::MAX_MEMORY_GB, value_name = "GB")]
    max_memory_gb: f64,
    /// Solve the smallest scenes first (the most scenes from a run that may
    /// not finish; resume later as usual). Default: largest first, the best
    /// balance over the cores.
    #[arg(long)]
    smallest_first: bool,
    /// Solve only the scenes whose id contains this text (e.g. `base--single-ar16`);
    /// the others are left for a later run.
    #[arg(long, value_name = "TEXT")]
    only: Option<String>,
    /// No progress output.
    #[arg(short, long)]
    quiet: bool,
}

/// Run the command.
pub fn run(args: StudyArgs) -> Result<ExitCode> {
    let start = std::time::Instant::now();
    let text = std::fs::read_to_string(&args.study)
        .with_context(|| format!("cannot read {}", args.study.display()))?;
    let spec =
        SweepSpec::from_toml(&text).with_context(|| format!("in {}", args.study.display()))?;
    let SweepSpec::Study(study) = &spec else {
        bail!(
            "{}: a study file has kind = \"study\" (for other sweeps use `fibernet sweep` or `reproduce --sweep`)",
            args.study.display()
        );
    };
    let variants = study
        .variants()
        .with_context(|| format!("in {}", args.study.display()))?;
    // Every scene planned (and refused, where it must be) before any work.
    let plan = spec
        .plan()
        .with_context(|| format!("in {}", args.study.display()))?;
    if let Some(f) = &args.from {
        fibernet_sweep::schedule::check_holds(f, &spec)
            .with_context(|| format!("--from {}", f.display()))?;
    }
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("cannot create {}", args.output.display()))?;
    let mut failed = 0;
    let results = match &args.from {
        Some(f) => f.clone(),
        None => {
            let results = args.output.join("results.h5");
            eprintln!(
                "study {}: {} variants, {} scenes into {}",
                study.name,
                variants.len(),
                plan.len(),
                results.display()
            );
            let summary = run_sweep(
                &spec,
                &results,
                RunOptions {
                    jobs: super::jobs(args.jobs)?,
                    shard: None,
                    quiet: args.quiet,
                    max_memory_gb: super::check_memory(args.max_memory_gb)?,
                    smallest_first: args.smallest_first,
                    only: args.only.clone(),
                    stop: None,
                    on_scene: None,
                },
                &FileMeta {
                    command: std::env::args().collect::<Vec<_>>().join(" "),
                    config_json: spec.canonical_json(),
                },
            )?;
            failed = summary.failed.len();
            results
        }
    };
    let fa = fibernet_sweep::analyze::analyze_file(&results, &Options::default(), &mut |_| {})?;
    let (_, n_figures) = fibernet_sweep::chapter::write_chapter(
        &spec,
        &variants,
        &study.name,
        &results,
        &args.output,
        &fa,
    )?;
    for line in fa.exceptions() {
        eprintln!("study: {line}");
    }
    eprintln!(
        "study {}: wrote {}/study.md, {} figures and /study in {} in {:.0} s",
        study.name,
        args.output.display(),
        n_figures,
        results.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(super::EXIT_SOLVER)
    })
}
