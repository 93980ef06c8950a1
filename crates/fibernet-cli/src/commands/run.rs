//! `fibernet run`: solve one network problem and write one scene.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use fibernet_core::params::NetworkSpec;
use fibernet_sweep::scene::run_model;
use fibernet_sweep::store::write::{write_file, FileMeta};

/// Arguments of `fibernet run`.
#[derive(Args)]
pub struct RunArgs {
    /// A network in the JSON format of the README (nodes, elements, material, loads, steps).
    #[arg(long, value_name = "FILE.json")]
    network: PathBuf,
    /// The HDF5 file to write (replaced if it exists).
    #[arg(short, long, value_name = "OUT.h5")]
    output: PathBuf,
    /// Print only the summary, not a line per step.
    #[arg(short, long)]
    quiet: bool,
}

/// Run the command; `Ok(2)` when the solver failed (the converged steps are written).
pub fn run(args: RunArgs) -> Result<ExitCode> {
    let text = std::fs::read_to_string(&args.network)
        .with_context(|| format!("cannot read {}", args.network.display()))?;
    let spec =
        NetworkSpec::from_json(&text).with_context(|| format!("in {}", args.network.display()))?;
    let model = spec
        .to_model()
        .with_context(|| format!("in {}", args.network.display()))?;
    let id = args
        .network
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "network".into());
    let n_free = fibernet_core::model::EnergyModel::n_free(&model);
    let n_el = model.frame.n_elements();
    eprintln!(
        "{id}: {} nodes, {n_el} elements, {n_free} free DOFs, {} steps, {:?}",
        model.frame.n_nodes(),
        spec.steps,
        spec.solver.method
    );
    let verbose = !args.quiet;
    let tty = std::io::stderr().is_terminal();
    let steps = spec.steps;
    let mut on_step = |r: &fibernet_core::solve::StepRecord| {
        if verbose && (tty || steps <= 100 || r.step.is_multiple_of((steps / 20).max(1))) {
            eprintln!(
                "  step {:>4}/{steps}  load {:.4}  {} {:>3} it  residual {:.1e}  energy {:.6e} pN um{}",
                r.step,
                r.load_factor,
                r.method,
                r.iterations,
                r.residual,
                r.energy,
                if r.negative_pivots > 0 { "  (passed an instability)" } else { "" }
            );
        }
    };
    let params = serde_json::json!({
        "material": spec.material,
        "steps": spec.steps,
        "solver": spec.solver,
        "source": args.network.display().to_string(),
    });
    let scene = run_model(
        &id,
        "network",
        params.to_string(),
        model,
        steps,
        &spec.solver,
        &mut on_step,
    );
    let meta = FileMeta {
        command: std::env::args().collect::<Vec<_>>().join(" "),
        config_json: serde_json::to_string(&spec)?,
    };
    write_file(&args.output, &meta, std::slice::from_ref(&scene))?;
    let iters: usize = scene.steps.iter().map(|s| s.record.iterations).sum();
    eprintln!(
        "{id}: {} of {} steps converged, {iters} iterations, {:.3} s; wrote {}",
        scene.steps.len(),
        scene.steps_requested,
        scene.wall_time_s,
        args.output.display()
    );
    if let Some(f) = &scene.failure {
        eprintln!("error: {id}: {f}");
        return Ok(ExitCode::from(2));
    }
    Ok(ExitCode::SUCCESS)
}
