//! `fibernet info`: what a result file holds, scene by scene, and what is missing.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use fibernet_core::record::Status;
use fibernet_store::attrs::Attrs;
use fibernet_store::keys::*;
use fibernet_store::ResultFile;
use fibernet_sweep::plan::SweepSpec;

use fibernet_analysis::rotation::RotationSummary;

/// Arguments of `fibernet info`.
#[derive(Args)]
pub struct InfoArgs {
    /// A result file of `run`, `sweep` or `merge`.
    #[arg(value_name = "RESULTS.h5")]
    file: PathBuf,
}

/// Run the command.
pub fn run(args: InfoArgs) -> Result<()> {
    let f = ResultFile::open(&args.file)?;
    let shown = args.file.display().to_string();
    let root = f.attrs("/")?;
    let root = Attrs::new(&root, &shown, "");
    println!(
        "{shown}: fibernet {} file, created {}",
        root.str(FIBERNET_VERSION)?,
        root.str(CREATED)?
    );
    println!("command: {}", root.str(COMMAND)?);
    let sweep = if f.exists(SWEEP) {
        Some(fibernet_store::sweepfile::read_identity(&args.file)?)
    } else {
        None
    };
    if let Some((s, _)) = &sweep {
        println!(
            "sweep {} (config hash {}), {} scenes in all",
            s.name, s.config_hash, s.total_scenes
        );
    }
    let ids = f.scene_ids()?;
    println!(
        "{:<34} {:<8} {:<9} {:>9} {:>7} {:>8} {:>10} {:>7} {:>9} {:>8}  warnings",
        "scene",
        "kind",
        "status",
        "DOF",
        "steps",
        "iters",
        "wall (s)",
        "saddles",
        "rot (rad)",
        ">0.1 rad"
    );
    let (mut complete, mut failed, mut saddled) = (0, 0, 0);
    for id in &ids {
        let a = f
            .attrs(&format!("{SCENES}/{id}"))
            .with_context(|| format!("scene {id}"))?;
        let status = fibernet_store::file::status_in(&a);
        if status == Some(Status::Complete) {
            complete += 1;
        } else {
            failed += 1;
        }
        let at = Attrs::new(&a, &shown, id);
        let int = |k: &str| at.count(k);
        let wall = at.f64(WALL_TIME)?;
        let warnings = at.str(WARNINGS)?;
        let saddles = int(SADDLE_STEPS)?;
        saddled += usize::from(saddles > 0);
        let last = int(STEPS_COMPLETED)?.checked_sub(1);
        let rotation =
            last.and_then(|k| f.field_of_step(id, k, fibernet_core::model::LOCAL_ROTATION));
        let (rot_max, rot_share) = match rotation.as_deref().and_then(RotationSummary::of) {
            Some(r) => (
                format!("{:.3}", r.max_rad),
                format!("{:.2} %", 100.0 * r.share_above_01),
            ),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{:<34} {:<8} {:<9} {:>9} {:>3}/{:<3} {:>8} {:>10.2} {:>7} {:>9} {:>8}  {}",
            id,
            at.str(KIND)?,
            status.map_or("-", Status::as_str),
            int(N_FREE_DOFS)?,
            int(STEPS_COMPLETED)?,
            int(STEPS_REQUESTED)?,
            int(ITERATIONS_TOTAL)?,
            wall,
            saddles,
            rot_max,
            rot_share,
            if warnings.is_empty() { "-" } else { "WARNING" }
        );
        if a.contains_key(REFINED_SEGMENTS) {
            // Files of the first refinement lack some of these: `-`.
            let show = |k: &str| at.show(k);
            println!(
                "    refined by the indicator: {} segments above {} rad got {} elements (first pass: \
                 {} elements, {} steps, {} iterations, {} s)",
                show(REFINED_SEGMENTS),
                show(REFINE_ABOVE_RAD),
                show(REFINE_N_EL),
                show(FIRST_PASS_ELEMENTS),
                show(REFINE_FIRST_PASS_STEPS),
                show(FIRST_PASS_ITERATIONS),
                at.f64(FIRST_PASS_WALL_TIME)
                    .map_or("-".to_string(), |t| format!("{t:.2}"))
            );
        }
        for w in warnings.lines() {
            println!("    warning: {w}");
        }
        if status != Some(Status::Complete) {
            println!("    error: {}", at.str(ERROR)?);
        }
    }
    println!(
        "{complete} complete, {failed} failed, {saddled} with an accepted state that is a saddle \
         (left out of pooled measures unless `analyze --include-saddles`)"
    );
    let running = f.running_ids()?;
    if !running.is_empty() {
        println!(
            "{} interrupted while solving (status running; rerun the sweep to redo them): {}",
            running.len(),
            running.join(" ")
        );
    }
    if let Some(missing) = sweep.and_then(|(_, config)| SweepSpec::missing(&config, &ids)) {
        let sep = if missing.is_empty() { "" } else { ": " };
        println!("{} missing{sep}{}", missing.len(), missing.join(" "));
    }
    Ok(())
}
