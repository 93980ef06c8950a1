//! Running a cell scene: build the network, solve the contraction path, and
//! record the scene-specific data (fibers, constrained nodes, contraction,
//! the boundary check per step, the prune report).

use fibernet_core::params::SceneSpec;
use fibernet_core::scene::CellScene;
use fibernet_core::solve::StepRecord;

use crate::error::SweepError;
use crate::scene::{run_model, Attr, Extra, SceneResult};

/// Build and solve the scene of `spec` under the id `id`.
pub fn run_cell_scene(
    id: &str,
    spec: &SceneSpec,
    on_step: &mut dyn FnMut(&StepRecord),
) -> Result<SceneResult, SweepError> {
    let mut scene = CellScene::build(spec)?;
    let params = serde_json::to_string(spec).expect("a scene spec serialises");
    let steps = scene.n_steps();
    let mut res = run_model(
        id,
        "cell",
        params,
        &mut scene.model,
        steps,
        &spec.solver,
        on_step,
    );
    let checks: Vec<_> = res
        .steps
        .iter()
        .map(|s| scene.boundary_check(&s.fields))
        .collect();
    let worst = checks.iter().map(|c| c.energy_share).fold(0.0, f64::max);
    let warning = if checks.iter().any(|c| c.warns()) {
        format!(
            "boundary check failed: up to {:.1} % of the strain energy lies within one fiber length of the domain edge (limit 2 %); enlarge the domain",
            100.0 * worst
        )
    } else {
        String::new()
    };
    let ns = res.steps.len() as u64;
    let iterations: usize = res.steps.iter().map(|s| s.record.iterations).sum();
    let cuts: usize = res.steps.iter().map(|s| s.record.cuts).sum();
    let m = scene.fiber.len() as u64;
    let x = &mut res.extras;
    x.attrs
        .push(("aspect_ratio".into(), Attr::F64(spec.cells.aspect_ratio)));
    x.attrs
        .push(("seed".into(), Attr::I64(spec.network.seed as i64)));
    x.attrs
        .push(("cell_count".into(), Attr::I64(spec.cells.count as i64)));
    if let Some(d) = spec.cells.separation_um {
        x.attrs.push(("separation_um".into(), Attr::F64(d)));
    }
    x.attrs.push(("r0_um".into(), Attr::F64(spec.cells.r0())));
    x.attrs
        .push(("boundary_warning".into(), Attr::Str(warning)));
    x.attrs
        .push(("iterations_total".into(), Attr::I64(iterations as i64)));
    x.attrs.push(("cuts_total".into(), Attr::I64(cuts as i64)));
    x.attrs.push((
        "prune_report".into(),
        Attr::Str(serde_json::to_string(&scene.prune).expect("serialises")),
    ));
    x.attrs.push((
        "network_stats".into(),
        Attr::Str(serde_json::to_string(&scene.stats).expect("serialises")),
    ));
    let cells: Vec<_> = scene
        .cells
        .iter()
        .map(|c| serde_json::json!({"centre_um": c.centre, "a_um": c.a, "b_um": c.b, "angle_rad": c.angle}))
        .collect();
    x.attrs.push((
        "cells".into(),
        Attr::Str(serde_json::Value::Array(cells).to_string()),
    ));
    x.network.push(Extra::U32 {
        name: "fiber".into(),
        values: scene.fiber.clone(),
        shape: vec![m],
    });
    x.network.push(Extra::U32 {
        name: "fixed".into(),
        values: scene.fixed_nodes.clone(),
        shape: vec![scene.fixed_nodes.len() as u64],
    });
    x.network.push(Extra::U32 {
        name: "cell_nodes".into(),
        values: scene.cell_nodes.clone(),
        shape: vec![scene.cell_nodes.len() as u64],
    });
    x.network.push(Extra::U32 {
        name: "cell_of".into(),
        values: scene.cell_of.iter().map(|&c| c as u32).collect(),
        shape: vec![scene.cell_of.len() as u64],
    });
    let contraction: Vec<f64> = res
        .steps
        .iter()
        .map(|s| scene.contraction(s.record.load_factor))
        .collect();
    let x = &mut res.extras;
    x.steps.push(Extra::F64 {
        name: "contraction".into(),
        values: contraction,
        shape: vec![ns],
        unit: String::new(),
    });
    x.steps.push(Extra::F64 {
        name: "boundary_energy_share".into(),
        values: checks.iter().map(|c| c.energy_share).collect(),
        shape: vec![ns],
        unit: String::new(),
    });
    x.steps.push(Extra::F64 {
        name: "boundary_max_strain".into(),
        values: checks.iter().map(|c| c.max_strain).collect(),
        shape: vec![ns],
        unit: String::new(),
    });
    Ok(res)
}
