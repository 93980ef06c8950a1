//! `fibernet info`: what a result file holds, scene by scene, and what is missing.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use fibernet_sweep::grid::SweepSpec;
use fibernet_sweep::store::read::{attr_str, ResultFile};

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
    let root = f.attrs("/")?;
    let get = |k: &str| attr_str(&root, k).unwrap_or_default();
    println!(
        "{}: fibernet {} file, created {}",
        args.file.display(),
        get("fibernet_version"),
        get("created")
    );
    println!("command: {}", get("command"));
    let config = attr_str(&f.attrs("config")?, "json").unwrap_or_default();
    let sweep = f.attrs("sweep").ok();
    if let Some(s) = &sweep {
        println!(
            "sweep {} (config hash {}), {} scenes in all",
            attr_str(s, "name").unwrap_or_default(),
            attr_str(s, "config_hash").unwrap_or_default(),
            s.get("total_scenes").and_then(|v| v.as_i64()).unwrap_or(0)
        );
    }
    let ids = f.scene_ids()?;
    println!(
        "{:<34} {:<9} {:>9} {:>7} {:>8} {:>10}  boundary",
        "scene", "status", "DOF", "steps", "iters", "wall (s)"
    );
    let (mut complete, mut failed) = (0, 0);
    for id in &ids {
        let a = f
            .attrs(&format!("scenes/{id}"))
            .with_context(|| format!("scene {id}"))?;
        let status = attr_str(&a, "status").unwrap_or_default();
        if status == "complete" {
            complete += 1;
        } else {
            failed += 1;
        }
        let int = |k: &str| a.get(k).and_then(|v| v.as_i64()).unwrap_or(0);
        let wall = a
            .get("wall_time_s")
            .and_then(|v| v.as_f64())
            .unwrap_or(f64::NAN);
        let boundary = match attr_str(&a, "boundary_warning") {
            Some(w) if !w.is_empty() => "WARNING",
            Some(_) => "ok",
            None => "-",
        };
        println!(
            "{:<34} {:<9} {:>9} {:>3}/{:<3} {:>8} {:>10.2}  {boundary}",
            id,
            status,
            int("n_free_dofs"),
            int("steps_completed"),
            int("steps_requested"),
            int("iterations_total"),
            wall
        );
        if status != "complete" {
            println!("    error: {}", attr_str(&a, "error").unwrap_or_default());
        }
    }
    println!("{complete} complete, {failed} failed");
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
