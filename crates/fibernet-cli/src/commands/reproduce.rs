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
use clap::{Args, ValueEnum};
use fibernet_analysis::analysis::Options;
use fibernet_analysis::report;
use fibernet_store::write::FileMeta;
use fibernet_sweep::plan::SweepSpec;
use fibernet_sweep::schedule::{run_sweep, RunOptions};

/// A reproduce preset.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Preset {
    /// CI size: every path in seconds (domains too small for results).
    Smoke,
    /// Laptop size: every figure and claim in a few minutes.
    Quick,
    /// The paper's full grids, four seeds: over 30 minutes on 2 cores.
    Paper,
    /// The paper's full grids in the network calibrated on its shear data.
    Calibrated,
}

impl Preset {
    fn text(self) -> &'static str {
        match self {
            Preset::Smoke => include_str!("../../../../data/sweeps/smoke.toml"),
            Preset::Quick => include_str!("../../../../data/sweeps/quick.toml"),
            Preset::Paper => include_str!("../../../../data/sweeps/paper.toml"),
            Preset::Calibrated => include_str!("../../../../data/sweeps/calibrated.toml"),
        }
    }
    fn name(self) -> &'static str {
        match self {
            Preset::Smoke => "smoke",
            Preset::Quick => "quick",
            Preset::Paper => "paper",
            Preset::Calibrated => "calibrated",
        }
    }
}

/// Arguments of `fibernet reproduce`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// Which grids to run.
    #[arg(long, value_enum, default_value = "quick")]
    preset: Preset,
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
    let start = std::time::Instant::now();
    let (text, label) = match &args.sweep {
        Some(p) => (
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?,
            p.display().to_string(),
        ),
        None => (
            args.preset.text().to_string(),
            args.preset.name().to_string(),
        ),
    };
    let spec = SweepSpec::from_toml(&text).with_context(|| format!("in {label}"))?;
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("reproduce-{}", spec.name())));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    std::fs::write(out.join("sweep.toml"), &text).context("writing sweep.toml")?;
    let results = out.join("results.h5");
    let jobs = super::jobs(args.jobs)?;
    let meta = FileMeta {
        command: std::env::args().collect::<Vec<_>>().join(" "),
        config_json: spec.canonical_json(),
    };
    eprintln!(
        "reproduce ({}): sweep of {} scenes into {}",
        spec.name(),
        spec.plan()?.len(),
        results.display()
    );
    let summary = run_sweep(
        &spec,
        &results,
        RunOptions {
            jobs,
            shard: None,
            quiet: false,
            max_memory_gb: super::check_memory(args.max_memory_gb)?,
            smallest_first: false,
            only: None,
        },
        &meta,
    )?;
    eprintln!(
        "reproduce: {} scenes complete now, {} already, {} failed; analysing",
        summary.completed,
        summary.skipped,
        summary.failed.len()
    );
    let options = Options {
        include_saddles: args.include_saddles,
        ..Options::default()
    };
    let fa = fibernet_sweep::analyze::analyze_file(&results, &options, &mut |_| {})?;
    let figures = fibernet_sweep::analyze::plot_file(&results, &fa, &out.join("figures"))?;
    let mut claims = report::claims(&fa);
    if let Some(p) = &args.beside {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
        let other: Vec<report::Claim> = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a claims.json of fibernet reproduce", p.display()))?;
        report::set_beside(&mut claims, &other);
    }
    let facts = report::RunFacts {
        preset: spec.name().to_string(),
        seeds: spec.seeds().to_vec(),
        model: match &spec {
            SweepSpec::Cell(c) => match &c.provenance {
                Some(p) => format!(
                    "{} Provenance: {p}",
                    c.describe_model(options.rings.width_um)
                ),
                None => c.describe_model(options.rings.width_um),
            },
            SweepSpec::Scenes(s) => format!("scenes of kind {}.", s.kind),
            SweepSpec::Study(s) => format!(
                "study {}: model choices varied one at a time around a base cell sweep (phase diagrams from the base point).",
                s.name
            ),
        },
        scenes: summary.total,
        failed_now: summary.failed.len(),
        wall_time_s: start.elapsed().as_secs_f64(),
        file_bytes: std::fs::metadata(&results).map(|m| m.len()).unwrap_or(0),
    };
    let mut preamble = report::preamble(&facts, &fa);
    if let Some(p) = &args.beside {
        preamble.push(format!(
            "Beside each claim: the answers of another run, read from `{}`{}.",
            p.display(),
            describe_run(p)
        ));
    }
    // A study's chapter (what each model choice does to each claim) goes
    // into the report and into study.md beside it.
    let mut chapter = String::new();
    if let SweepSpec::Study(study) = &spec {
        let variants = study.variants().with_context(|| format!("in {label}"))?;
        let (md, _) =
            super::study::write_chapter(&spec, &variants, &study.name, &results, &out, &fa)?;
        preamble.push(
            "Model choices: the study's chapter closes this report (also in `study.md`, with its figures in `figures/`)."
                .to_string(),
        );
        chapter = format!("\n\n{}\n", demote_headings(&md));
    }
    let title = format!("fibernet reproduce: Nair et al., preset {}", spec.name());
    for (name, text) in [
        (
            "report.md",
            report::markdown(&title, &preamble, &claims, &fa, &figures) + &chapter,
        ),
        (
            "report.html",
            report::html(&title, &preamble, &claims, &fa, &figures),
        ),
        ("claims.json", serde_json::to_string_pretty(&claims)?),
    ] {
        std::fs::write(out.join(name), text).with_context(|| format!("cannot write {name}"))?;
    }
    for line in fa.exceptions() {
        eprintln!("reproduce: {line}");
    }
    eprintln!(
        "reproduce: wrote {}/report.md, report.html, claims.json and {} figures in {:.0} s",
        out.display(),
        figures.len(),
        start.elapsed().as_secs_f64()
    );
    for c in &claims {
        eprintln!(
            "  {:<15} {} | paper {} | {}",
            c.verdict, c.claim, c.paper, c.this_run
        );
    }
    Ok(if summary.failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(super::EXIT_SOLVER)
    })
}

/// Markdown with every heading one level deeper (`# T` becomes `## T`), to
/// nest a chapter under a section of the report.
fn demote_headings(md: &str) -> String {
    md.lines()
        .map(|l| {
            if l.starts_with('#') {
                format!("#{l}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// What the run whose `claims.json` is `claims` was (from the `sweep.toml`
/// that `reproduce` leaves beside it): `" (preset quick, seeds [1, 2])"`,
/// or nothing when that file is missing or unreadable.
fn describe_run(claims: &std::path::Path) -> String {
    let Some(dir) = claims.parent() else {
        return String::new();
    };
    std::fs::read_to_string(dir.join("sweep.toml"))
        .ok()
        .and_then(|t| SweepSpec::from_toml(&t).ok())
        .map(|s| format!(" (preset {}, seeds {:?})", s.name(), s.seeds()))
        .unwrap_or_default()
}
