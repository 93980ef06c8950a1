//! `fibernet export-network`: the generated, pruned network of a scene with
//! its boundary conditions at one contraction, in the JSON network format.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use fibernet_core::scene::{CellScene, SceneSpec};

/// Arguments of `fibernet export-network`.
#[derive(Args)]
pub struct ExportArgs {
    /// The cell scene (TOML).
    #[arg(value_name = "SCENE.toml")]
    scene: PathBuf,
    /// Contraction strain at which to export the cell boundary conditions, in (0, 1).
    #[arg(long)]
    contraction: f64,
    /// The JSON file to write.
    #[arg(short, long, value_name = "OUT.json")]
    output: PathBuf,
}

/// Run the command.
pub fn run(args: ExportArgs) -> Result<()> {
    if !(args.contraction.is_finite() && args.contraction > 0.0 && args.contraction < 1.0) {
        bail!("--contraction must lie in (0, 1), got {}", args.contraction);
    }
    let path = &args.scene;
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let spec =
        match SceneSpec::from_toml(&text).with_context(|| format!("in {}", path.display()))? {
            SceneSpec::Cell(s) => s,
            other => bail!(
                "{}: export-network writes cell scenes, got a {} scene",
                path.display(),
                other.kind()
            ),
        };
    spec.check_exportable()
        .with_context(|| format!("in {}", path.display()))?;
    super::check_output(&args.output)?;
    super::check_not_input(&args.output, &[path.as_path()])?;
    let scene = CellScene::build(&spec).with_context(|| format!("in {}", path.display()))?;
    let net = scene.to_network_spec(args.contraction);
    let json = serde_json::to_string(&net)?;
    let tmp = args.output.with_extension("json.tmp");
    std::fs::write(&tmp, json).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, &args.output)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    eprintln!(
        "wrote {}: {} nodes, {} elements, {} clamped and {} cell nodes, contraction {} in {} steps",
        args.output.display(),
        net.nodes.len(),
        net.elements.len(),
        net.fixed.len(),
        net.prescribed.len(),
        args.contraction,
        net.steps
    );
    Ok(())
}
