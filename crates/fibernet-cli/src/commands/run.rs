//! `fibernet run`: solve one scene (a cell scene in TOML, or a network in
//! JSON) and write it to an HDF5 file.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Args;
use fibernet_core::params::{NetworkSpec, SceneSpec};
use fibernet_core::solve::StepRecord;
use fibernet_sweep::cell::run_cell_scene;
use fibernet_sweep::scene::{run_model, SceneResult};
use fibernet_sweep::store::write::{write_file, FileMeta};

/// Arguments of `fibernet run`.
#[derive(Args)]
pub struct RunArgs {
    /// A cell scene (TOML, as in `data/scenes/`).
    #[arg(value_name = "SCENE.toml", conflicts_with = "network")]
    scene: Option<PathBuf>,
    /// A network in the JSON format of the README (nodes, elements, material, loads, steps).
    #[arg(long, value_name = "FILE.json")]
    network: Option<PathBuf>,
    /// The HDF5 file to write (replaced if it exists).
    #[arg(short, long, value_name = "OUT.h5")]
    output: PathBuf,
    /// Print only the summary, not a line per step.
    #[arg(short, long)]
    quiet: bool,
}

fn stem(p: &Path, fallback: &str) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| fallback.into())
}

/// A progress printer for converged steps; `scale` maps load factor to the shown quantity.
fn progress(quiet: bool, steps: usize, label: &'static str, scale: f64) -> impl FnMut(&StepRecord) {
    let tty = std::io::stderr().is_terminal();
    move |r: &StepRecord| {
        if !quiet && (tty || steps <= 100 || r.step.is_multiple_of((steps / 20).max(1))) {
            eprintln!(
                "  step {:>4}/{steps}  {label} {:.4}  {} {:>3} it  residual {:.1e}  energy {:.6e} pN um{}",
                r.step,
                r.load_factor * scale,
                r.method,
                r.iterations,
                r.residual,
                r.energy,
                if r.negative_pivots > 0 { "  (passed an instability)" } else { "" }
            );
        }
    }
}

/// Run the command; `Ok(2)` when the solver failed (the converged steps are written).
pub fn run(args: RunArgs) -> Result<ExitCode> {
    let (input, config_json, scene) = match (&args.scene, &args.network) {
        (Some(path), None) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            let spec =
                SceneSpec::from_toml(&text).with_context(|| format!("in {}", path.display()))?;
            spec.validate()
                .with_context(|| format!("in {}", path.display()))?;
            let id = spec.name_or(&stem(path, "scene"));
            eprintln!("{id}: building the network");
            let t = std::time::Instant::now();
            let steps = spec.n_steps();
            let mut on_step = progress(args.quiet, steps, "contraction", spec.contraction.max);
            let res = run_cell_scene(&id, &spec, &mut on_step)
                .with_context(|| format!("in {}", path.display()))?;
            eprintln!(
                "{id}: {} elements, {} free DOFs; built and solved in {:.2} s",
                res.elements.len(),
                res.n_free,
                t.elapsed().as_secs_f64()
            );
            for (k, v) in &res.extras.attrs {
                if let (true, fibernet_sweep::scene::Attr::Str(text)) = (k == "prune_report", v) {
                    eprintln!("{id}: pruned (exact) {text}");
                }
            }
            (path.clone(), serde_json::to_string(&spec)?, res)
        }
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            let spec =
                NetworkSpec::from_json(&text).with_context(|| format!("in {}", path.display()))?;
            let mut model = spec
                .to_model()
                .with_context(|| format!("in {}", path.display()))?;
            let id = stem(path, "network");
            let n_free = fibernet_core::model::EnergyModel::n_free(&model);
            eprintln!(
                "{id}: {} nodes, {} elements, {n_free} free DOFs, {} steps, {:?}",
                model.frame.n_nodes(),
                model.frame.n_elements(),
                spec.steps,
                spec.solver.method
            );
            let params = serde_json::json!({
                "material": spec.material,
                "steps": spec.steps,
                "solver": spec.solver,
                "source": path.display().to_string(),
            });
            let mut on_step = progress(args.quiet, spec.steps, "load", 1.0);
            let res = run_model(
                &id,
                "network",
                params.to_string(),
                &mut model,
                spec.steps,
                &spec.solver,
                &mut on_step,
            );
            (path.clone(), serde_json::to_string(&spec)?, res)
        }
        _ => bail!("give a scene file (SCENE.toml) or --network FILE.json"),
    };
    finish(&args.output, &input, config_json, scene)
}

fn finish(
    output: &Path,
    input: &Path,
    config_json: String,
    scene: SceneResult,
) -> Result<ExitCode> {
    let meta = FileMeta {
        command: std::env::args().collect::<Vec<_>>().join(" "),
        config_json,
    };
    write_file(output, &meta, std::slice::from_ref(&scene))?;
    let iters: usize = scene.steps.iter().map(|s| s.record.iterations).sum();
    let id = &scene.id;
    eprintln!(
        "{id}: {} of {} steps converged, {iters} iterations, {:.3} s solving; wrote {} (from {})",
        scene.steps.len(),
        scene.steps_requested,
        scene.wall_time_s,
        output.display(),
        input.display()
    );
    if let Some(w) = scene
        .extras
        .attrs
        .iter()
        .find_map(|(k, v)| match (k.as_str(), v) {
            ("boundary_warning", fibernet_sweep::scene::Attr::Str(s)) if !s.is_empty() => {
                Some(s.clone())
            }
            _ => None,
        })
    {
        eprintln!("warning: {id}: {w}");
    }
    if let Some(f) = &scene.failure {
        eprintln!("error: {id}: {f}");
        return Ok(ExitCode::from(2));
    }
    Ok(ExitCode::SUCCESS)
}
