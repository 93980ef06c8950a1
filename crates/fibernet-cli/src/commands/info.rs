//! `fibernet info`: what a result file holds, scene by scene, and what is missing.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use fibernet_core::record::COMPLETE;
use fibernet_store::keys::*;
use fibernet_store::{attr_str, ResultFile};
use fibernet_sweep::plan::SweepSpec;

use fibernet_analysis::rotation::RotationSummary;

/// Arguments of `fibernet info`.
#[derive(Args)]
pub struct InfoArgs {
    /// A result file of `run`, `sweep` or `merge`.
    #[arg(value_name = "RESULTS.h5")]
    file: PathBuf,
}

/// The discretisation indicator at the last stored step of scene `id`
/// (`None` without the field: other kinds, older files).
fn local_rotation(f: &ResultFile, id: &str, steps: i64) -> Option<RotationSummary> {
    let last = usize::try_from(steps).ok()?.checked_sub(1)?;
    let path = format!(
        "{SCENES}/{id}/fields/{}/{}",
        field_group(last),
        fibernet_core::model::LOCAL_ROTATION
    );
    if !f.exists(&path) {
        return None;
    }
    RotationSummary::of(&f.f64s(&path).ok()?.0)
}

/// Run the command.
pub fn run(args: InfoArgs) -> Result<()> {
    let f = ResultFile::open(&args.file)?;
    let root = f.attrs("/")?;
    let get = |k: &str| attr_str(&root, k).unwrap_or_default();
    println!(
        "{}: fibernet {} file, created {}",
        args.file.display(),
        get(FIBERNET_VERSION),
        get(CREATED)
    );
    println!("command: {}", get(COMMAND));
    let config = attr_str(&f.attrs(CONFIG)?, JSON).unwrap_or_default();
    let sweep = f.attrs(SWEEP).ok();
    if let Some(s) = &sweep {
        println!(
            "sweep {} (config hash {}), {} scenes in all",
            attr_str(s, SWEEP_NAME).unwrap_or_default(),
            attr_str(s, CONFIG_HASH).unwrap_or_default(),
            s.get(TOTAL_SCENES).and_then(|v| v.as_i64()).unwrap_or(0)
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
        let status = attr_str(&a, STATUS).unwrap_or_default();
        if status == COMPLETE {
            complete += 1;
        } else {
            failed += 1;
        }
        let int = |k: &str| a.get(k).and_then(|v| v.as_i64()).unwrap_or(0);
        let wall = a
            .get(WALL_TIME)
            .and_then(|v| v.as_f64())
            .unwrap_or(f64::NAN);
        let warnings = attr_str(&a, WARNINGS).unwrap_or_default();
        let saddles = int(SADDLE_STEPS);
        saddled += usize::from(saddles > 0);
        let (rot_max, rot_share) = match local_rotation(&f, id, int(STEPS_COMPLETED)) {
            Some(r) => (
                format!("{:.3}", r.max_rad),
                format!("{:.2} %", 100.0 * r.share_above_01),
            ),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{:<34} {:<8} {:<9} {:>9} {:>3}/{:<3} {:>8} {:>10.2} {:>7} {:>9} {:>8}  {}",
            id,
            attr_str(&a, KIND).unwrap_or_default(),
            status,
            int(N_FREE_DOFS),
            int(STEPS_COMPLETED),
            int(STEPS_REQUESTED),
            int(ITERATIONS_TOTAL),
            wall,
            saddles,
            rot_max,
            rot_share,
            if warnings.is_empty() { "-" } else { "WARNING" }
        );
        if a.contains_key(REFINED_SEGMENTS) {
            let float = |k: &str| a.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
            println!(
                "    refined by the indicator: {} segments above {} rad got {} elements (first pass: \
                 {} elements, {} steps, {} iterations, {:.2} s)",
                int(REFINED_SEGMENTS),
                float(REFINE_ABOVE_RAD),
                int(REFINE_N_EL),
                int(FIRST_PASS_ELEMENTS),
                int(REFINE_FIRST_PASS_STEPS),
                int(FIRST_PASS_ITERATIONS),
                float(FIRST_PASS_WALL_TIME)
            );
        }
        for w in warnings.lines() {
            println!("    warning: {w}");
        }
        if status != COMPLETE {
            println!("    error: {}", attr_str(&a, ERROR).unwrap_or_default());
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
    if sweep.is_some() {
        if let Ok(spec) = serde_json::from_str::<SweepSpec>(&config) {
            if let Ok(plan) = spec.plan() {
                let missing: Vec<&str> = plan
                    .iter()
                    .map(|p| p.id.as_str())
                    .filter(|id| !ids.iter().any(|x| x == id))
                    .collect();
                println!(
                    "{} missing{}{}",
                    missing.len(),
                    if missing.is_empty() { "" } else { ": " },
                    missing.join(" ")
                );
            }
        }
    }
    Ok(())
}
