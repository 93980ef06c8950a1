//! `fibernet bench`: solve one scene and say where the time went.
//!
//! For a scene file (any kind) or a JSON network: DOFs, wall time split into
//! generation (network, pruning, model), the solver's phases (assembly,
//! numeric factorisation, linear and Krylov solves, line search; the rest of
//! the load stepping is "stepping"), fields and measures, and writing the
//! HDF5 file; Newton iterations, factorisations and Krylov iterations per
//! load step and per iteration; the process's peak resident memory. The
//! summary goes to stderr, the same numbers as JSON to stdout or `--json`.
//! `--set key=value` changes any scene parameter first (as a sweep axis
//! would), so one scene can be timed under several settings.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;

use fibernet_store::write::FileMeta;

/// Arguments of `fibernet bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// A scene file (TOML, any kind).
    #[arg(value_name = "SCENE.toml", conflicts_with = "network")]
    scene: Option<PathBuf>,
    /// A network in the JSON format of docs/guide.md.
    #[arg(long, value_name = "FILE.json")]
    network: Option<PathBuf>,
    /// Set a scene parameter by its dotted path before the run (repeatable),
    /// e.g. `--set network.n_el=2 --set solver.newton.reuse_factor=false`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Also write the JSON summary to this file (it always goes to stdout).
    #[arg(long, value_name = "FILE.json")]
    json: Option<PathBuf>,
    /// Keep the HDF5 file written for the I/O timing here (default: a
    /// temporary file, removed afterwards).
    #[arg(short, long, value_name = "OUT.h5")]
    output: Option<PathBuf>,
}

/// Run the command.
pub fn run(args: BenchArgs) -> Result<ExitCode> {
    let super::input::Input {
        spec,
        id,
        config_json,
        ..
    } = super::input::read(args.scene.as_deref(), args.network.as_deref(), &args.set)?;
    spec.validate().context("the scene")?;
    spec.check_size(super::MAX_MEMORY_GB).context("the scene")?;
    if let Some(o) = &args.output {
        super::check_output(o)?;
    }
    if let Some(j) = &args.json {
        super::check_output_of("--json", j)?;
    }
    let meta = FileMeta {
        command: std::env::args().collect::<Vec<_>>().join(" "),
        config_json,
    };
    let b = fibernet_sweep::bench::bench(&id, &spec, args.output.as_deref(), &meta, &args.set)
        .with_context(|| format!("scene {id}"))?;
    for line in &b.lines {
        eprintln!("{id}: {line}");
    }
    let rec = b.record;
    let text = serde_json::to_string_pretty(&b.summary)?;
    println!("{text}");
    if let Some(p) = &args.json {
        std::fs::write(p, format!("{text}\n"))
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    if let Some(f) = &rec.failure {
        eprintln!("error: {id}: {f}");
        return Ok(ExitCode::from(super::EXIT_SOLVER));
    }
    Ok(ExitCode::SUCCESS)
}
