//! `fibernet sweep`: a grid of scenes in parallel into one resumable file,
//! or the Slurm scripts that run it as a job array.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Args;
use fibernet_store::write::FileMeta;
use fibernet_sweep::plan::{Shard, SweepSpec};
use fibernet_sweep::schedule::{run_sweep, RunOptions};
use fibernet_sweep::slurm::{write_scripts, SlurmOptions};

/// Arguments of `fibernet sweep`.
#[derive(Args)]
pub struct SweepArgs {
    /// The sweep file (TOML, as in `data/sweeps/`).
    #[arg(value_name = "SWEEP.toml")]
    sweep: PathBuf,
    /// The result file; rerunning with the same file resumes it.
    #[arg(short, long, value_name = "OUT.h5")]
    output: PathBuf,
    /// Scenes solved at once (default: the number of cores).
    #[arg(short, long)]
    jobs: Option<usize>,
    /// Refuse the sweep when a scene's estimated memory exceeds this, GB.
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
    /// Run only shard K of N (1-based), e.g. one task of a job array.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Write Slurm scripts (job array over shards plus a merge job) instead of running.
    #[arg(long)]
    slurm: bool,
    /// Shards of the Slurm job array (at most one per scene: more are cut to the scene count).
    #[arg(long, default_value_t = 8, requires = "slurm")]
    shards: usize,
    /// CPUs per Slurm task.
    #[arg(long, default_value_t = 2, requires = "slurm")]
    cpus_per_task: usize,
    /// Wall-time limit per Slurm task.
    #[arg(long, default_value = "04:00:00", requires = "slurm")]
    time: String,
    /// No progress output (the summary is still printed).
    #[arg(short, long)]
    quiet: bool,
}

/// Run the command: exit code 3 when some scene failed.
pub fn run(args: SweepArgs) -> Result<ExitCode> {
    let text = std::fs::read_to_string(&args.sweep)
        .with_context(|| format!("cannot read {}", args.sweep.display()))?;
    let spec =
        SweepSpec::from_toml(&text).with_context(|| format!("in {}", args.sweep.display()))?;
    let plan = spec
        .plan()
        .with_context(|| format!("in {}", args.sweep.display()))?;
    let shard: Option<Shard> = match &args.shard {
        Some(s) => Some(
            s.parse()
                .map_err(|e: String| anyhow::anyhow!("--shard: {e}"))?,
        ),
        None => None,
    };
    if args.slurm {
        if args.shards == 0 || args.cpus_per_task == 0 {
            bail!("--shards and --cpus-per-task must be >= 1");
        }
        let dir = args.output.with_extension("slurm");
        let exe = std::env::current_exe().context("cannot find the fibernet executable")?;
        let o = SlurmOptions {
            shards: args.shards.min(plan.len()),
            cpus_per_task: args.cpus_per_task,
            time: args.time.clone(),
        };
        let submit = write_scripts(&exe, &args.sweep, &args.output, &dir, spec.name(), &o)?;
        eprintln!(
            "wrote Slurm scripts for {} scenes in {} shards to {}; submit with: bash {}",
            plan.len(),
            o.shards,
            dir.display(),
            submit.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let jobs = super::jobs(args.jobs)?;
    super::check_output(&args.output)?;
    let meta = FileMeta {
        command: std::env::args().collect::<Vec<_>>().join(" "),
        config_json: spec.canonical_json(),
    };
    let selected = shard.map(|s| s.select(&plan).len()).unwrap_or(plan.len());
    // No more jobs than scenes: an idle job only holds a thread.
    let capped = jobs.min(selected.max(1));
    if capped < jobs && args.jobs.is_some() {
        eprintln!(
            "sweep {}: -j {jobs} capped at {capped}, the number of scenes",
            spec.name()
        );
    }
    let jobs = capped;
    eprintln!(
        "sweep {}: {} scenes{}, {jobs} at a time, into {}",
        spec.name(),
        selected,
        shard
            .map(|s| format!(" (shard {s} of {} in all)", plan.len()))
            .unwrap_or_default(),
        args.output.display()
    );
    let opts = RunOptions {
        jobs,
        shard,
        quiet: args.quiet,
        max_memory_gb: super::check_memory(args.max_memory_gb)?,
        smallest_first: args.smallest_first,
        only: args.only.clone(),
        stop: None,
        on_scene: None,
    };
    let s = run_sweep(&spec, &args.output, opts, &meta)
        .with_context(|| format!("sweep {}", spec.name()))?;
    eprintln!(
        "sweep {}: {} complete now, {} skipped (already complete), {} redone, {} failed; {:.1} s; {}",
        spec.name(),
        s.completed,
        s.skipped,
        s.redone,
        s.failed.len(),
        s.wall_time_s,
        args.output.display()
    );
    for (id, e) in &s.failed {
        eprintln!("failed: {id}: {e}");
    }
    Ok(if s.failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(super::EXIT_SOLVER)
    })
}
