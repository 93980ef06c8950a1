//! `fibernet run`: solve one scene (a scene file in TOML of any kind, or a
//! network in JSON) and write it to an HDF5 file.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use fibernet_core::scene::{LoadPath, SceneSpec};
use fibernet_core::solve::StepRecord;
use fibernet_store::record::FieldPrecision;
use fibernet_store::write::FileMeta;
use fibernet_sweep::single::run_to_file;

/// Arguments of `fibernet run`.
#[derive(Args)]
pub struct RunArgs {
    /// A scene file (TOML, as in `data/scenes/`; `kind` selects the scene kind).
    #[arg(value_name = "SCENE.toml", conflicts_with = "network")]
    scene: Option<PathBuf>,
    /// A network in the JSON format of docs/guide.md (nodes, elements, material, loads, steps).
    #[arg(long, value_name = "FILE.json")]
    network: Option<PathBuf>,
    /// The HDF5 file to write (replaced if it exists).
    #[arg(short, long, value_name = "OUT.h5")]
    output: PathBuf,
    /// Print only the summary, not a line per step.
    #[arg(short, long)]
    quiet: bool,
    /// Refuse scenes whose estimated memory exceeds this, GB.
    #[arg(long, default_value_t = super::MAX_MEMORY_GB, value_name = "GB")]
    max_memory_gb: f64,
    /// A neo-Hookean sheet (or a cell scene's `[far_field]`) takes its `mu`
    /// from the small-strain shear modulus G0 of a shear ensemble in this
    /// analysed result file (`/phase_diagrams/rheology`), replacing
    /// `material.mu_pa` (`far_field.mu_pa`).
    #[arg(long, value_name = "RESULTS.h5")]
    mu_from: Option<PathBuf>,
    /// The concentration whose ensemble `--mu-from` reads, mg/ml.
    #[arg(
        long,
        default_value_t = 3.0,
        value_name = "MG_ML",
        requires = "mu_from"
    )]
    concentration: f64,
}

/// A progress printer for converged steps of a load path.
fn progress(quiet: bool, steps: usize, load: LoadPath) -> impl FnMut(&StepRecord) {
    let tty = std::io::stderr().is_terminal();
    move |r: &StepRecord| {
        if !quiet && (tty || steps <= 100 || r.step.is_multiple_of((steps / 20).max(1))) {
            eprintln!(
                "  step {:>4}/{steps}  {} {:.4}  {} {:>3} it  residual {:.1e}  energy {:.6e} pN um{}",
                r.step,
                load.name,
                load.at(r.load_factor),
                r.method,
                r.counts.iterations,
                r.residual,
                r.energy,
                if r.negative_pivots > 0 { "  (passed an instability)" } else { "" }
            );
        }
    }
}

/// Run the command; `Ok(2)` when the solver failed (the converged steps are written).
pub fn run(args: RunArgs) -> Result<ExitCode> {
    let super::input::Input {
        path: input,
        mut spec,
        id,
        mut config_json,
    } = super::input::read(args.scene.as_deref(), args.network.as_deref(), &[])?;
    if let Some(from) = &args.mu_from {
        fibernet_sweep::mu_from::set_mu_from(&mut spec, from, args.concentration)
            .context("--mu-from")?;
        config_json = serde_json::to_string(&spec)?;
        match &spec {
            SceneSpec::NeoHookean(s) => {
                eprintln!("{id}: mu = {:.1} Pa: {}", s.mu_pa(), s.material.mu_source)
            }
            SceneSpec::Cell(c) => {
                if let Some(f) = &c.far_field {
                    eprintln!(
                        "{id}: far field mu = {:.1} Pa: {}",
                        f.mu_pa.unwrap_or(f64::NAN),
                        f.mu_source
                    );
                }
            }
            _ => {}
        }
    }
    spec.validate()
        .with_context(|| format!("in {}", input.display()))?;
    spec.check_size(super::check_memory(args.max_memory_gb)?)
        .with_context(|| format!("in {}", input.display()))?;
    super::check_output(&args.output)?;
    let inputs: Vec<&Path> = [&args.scene, &args.network, &args.mu_from]
        .into_iter()
        .flatten()
        .map(|p| p.as_path())
        .collect();
    super::check_not_input(&args.output, &inputs)?;
    eprintln!("{id}: building the {} scene", spec.kind());
    let t = std::time::Instant::now();
    let mut on_step = progress(args.quiet, spec.n_steps(), spec.load_path());
    let meta = FileMeta {
        command: std::env::args().collect::<Vec<_>>().join(" "),
        config_json,
    };
    let rec = run_to_file(
        &id,
        &spec,
        &args.output,
        &meta,
        FieldPrecision::F64,
        &mut on_step,
    )
    .with_context(|| format!("in {}", input.display()))?;
    eprintln!(
        "{id}: {} elements, {} free DOFs; built, solved and written in {:.2} s",
        rec.mesh.n_elements(),
        rec.n_free,
        t.elapsed().as_secs_f64()
    );
    eprintln!(
        "{id}: {} of {} steps converged, {} iterations, {:.3} s; wrote {} and {} (from {})",
        rec.steps.len(),
        rec.steps_requested,
        rec.iterations(),
        rec.wall_time_s,
        args.output.display(),
        fibernet_store::xdmf::path_for(&args.output).display(),
        input.display()
    );
    for w in &rec.warnings {
        eprintln!("warning: {id}: {w}");
    }
    if let Some(f) = &rec.failure {
        eprintln!("error: {id}: {f}");
        return Ok(ExitCode::from(super::EXIT_SOLVER));
    }
    Ok(ExitCode::SUCCESS)
}
