//! Running one scene of any kind: build it, follow its load path with the
//! solvers its options ask for, and record every converged step with its
//! fields and the kind's measures (a [`SceneRecord`]).

use std::time::Instant;

use fibernet_core::mesh::{ElementType, Mesh};
use fibernet_core::model::{Fields, LOCAL_ROTATION};
use fibernet_core::network::Refinement;
use fibernet_core::record::{Failure, SceneRecord, Series, StepStats};
use fibernet_core::scene::{Meta, Scene, SceneSpec};
use fibernet_core::solve::{solve_path, solve_path_at, Minimizer, StepRecord};
use fibernet_core::CoreError;
use fibernet_store::keys;

/// Build and solve `spec` under the id `id`; `on_step` sees each converged
/// step (for progress). A scene that cannot be built is an error; a solver
/// failure is a record with the converged steps and the failure.
pub fn run_scene(
    id: &str,
    spec: &SceneSpec,
    on_step: &mut dyn FnMut(&StepRecord),
) -> Result<SceneRecord, CoreError> {
    let start = Instant::now();
    let mut scene = spec.build()?;
    let mut rec = solve(id, spec, scene.as_mut(), on_step);
    rec.wall_time_s = start.elapsed().as_secs_f64();
    Ok(rec)
}

/// The record of a scene that could not be built: its parameters and why.
pub fn build_failed(id: &str, spec: &SceneSpec, error: &CoreError) -> SceneRecord {
    SceneRecord {
        id: id.to_string(),
        spec: spec.clone(),
        mesh: Mesh {
            nodes: Vec::new(),
            element_type: ElementType::Beam2,
            connectivity: Vec::new(),
        },
        dof_names: Vec::new(),
        energy_parts: Vec::new(),
        prescribed: Vec::new(),
        sets: Vec::new(),
        attrs: Vec::new(),
        steps_requested: spec.n_steps(),
        steps: Vec::new(),
        load: Series {
            name: String::new(),
            unit: String::new(),
            doc: String::new(),
            values: Vec::new(),
        },
        measures: Vec::new(),
        fields: Vec::new(),
        failure: Some(Failure::Build(error.to_string())),
        warnings: Vec::new(),
        n_free: 0,
        wall_time_s: 0.0,
    }
}

/// Solve a built scene along its load path into a record (wall time not set).
///
/// Where the scene asks for refinement (`network.refine`), a first pass in
/// `first_pass_steps` equal load steps finds the segments with an element
/// whose `local_rotation` exceeded `above_rad` at one of its steps; they are
/// given `n_el` elements, the scene is built again with them, and its load
/// path is the record (with the first pass's size and cost in its
/// attributes; `on_step` sees the steps of both passes). Without flagged
/// segments the load path is solved on the scene as built.
pub fn solve(
    id: &str,
    spec: &SceneSpec,
    scene: &mut dyn Scene,
    on_step: &mut dyn FnMut(&StepRecord),
) -> SceneRecord {
    let (Some(refine), true) = (spec.refine(), scene.element_segments().is_some()) else {
        return solve_once(id, spec, scene, None, on_step);
    };
    let start = Instant::now();
    let m = refine.first_pass_steps;
    let first_targets: Vec<f64> = (1..=m).map(|k| k as f64 / m as f64).collect();
    let first = solve_once(id, spec, scene, Some(first_targets), on_step);
    let segments = scene.element_segments().unwrap_or_default();
    let flagged = flagged_segments(&first.fields, segments, refine.above_rad);
    let first_stopped = first.failure.as_ref().map(|f| {
        let at = match f {
            Failure::Solve(s) => format!(
                "no convergence at load factor {:.4}, converged to {:.4}",
                s.load_factor, s.converged_load_factor
            ),
            Failure::Build(e) => e.clone(),
        };
        format!(
            "the refinement's first pass stopped after {} of its {m} steps ({at}); the segments \
             were flagged from the steps it reached",
            first.steps.len()
        )
    });
    let mut attrs = vec![
        (
            keys::REFINE_ABOVE_RAD.to_string(),
            Meta::F64(refine.above_rad),
        ),
        (keys::REFINE_N_EL.to_string(), Meta::I64(refine.n_el as i64)),
        (
            keys::REFINE_FIRST_PASS_STEPS.to_string(),
            Meta::I64(m as i64),
        ),
        (
            keys::REFINED_SEGMENTS.to_string(),
            Meta::I64(flagged.len() as i64),
        ),
        (
            keys::FIRST_PASS_ELEMENTS.to_string(),
            Meta::I64(first.mesh.n_elements() as i64),
        ),
        (
            keys::FIRST_PASS_ITERATIONS.to_string(),
            Meta::I64(first.steps.iter().map(|s| s.iterations).sum::<usize>() as i64),
        ),
        (
            keys::FIRST_PASS_WALL_TIME.to_string(),
            Meta::F64(start.elapsed().as_secs_f64()),
        ),
    ];
    if flagged.is_empty() {
        let mut rec = solve_once(id, spec, scene, None, on_step);
        rec.attrs.append(&mut attrs);
        rec.warnings.extend(first_stopped);
        return rec;
    }
    let refinement = Refinement {
        segments: flagged,
        n_el: refine.n_el,
    };
    match spec.build_refined(&refinement) {
        Ok(mut fine) => {
            let mut rec = solve_once(id, spec, fine.as_mut(), None, on_step);
            rec.attrs.append(&mut attrs);
            rec.warnings.extend(first_stopped);
            rec
        }
        Err(e) => {
            let mut rec = solve_once(id, spec, scene, None, on_step);
            rec.attrs.append(&mut attrs);
            rec.warnings.push(format!(
                "the refined scene could not be built ({e}); the scene is solved unrefined"
            ));
            rec.warnings.extend(first_stopped);
            rec
        }
    }
}

/// The segments (sorted) with an element whose local rotation exceeded
/// `above_rad` in any of `fields`.
pub fn flagged_segments(fields: &[Fields], segment_of: &[u32], above_rad: f64) -> Vec<u32> {
    let mut flagged: Vec<u32> = Vec::new();
    for f in fields {
        if let Some(rot) = f.element_field(LOCAL_ROTATION) {
            for (e, &v) in rot.iter().enumerate() {
                if v > above_rad {
                    if let Some(&s) = segment_of.get(e) {
                        flagged.push(s);
                    }
                }
            }
        }
    }
    flagged.sort_unstable();
    flagged.dedup();
    flagged
}

/// One pass of [`solve`]: the load path of `scene` (through `targets` when
/// given, else the scene's own output steps) into a record.
fn solve_once(
    id: &str,
    spec: &SceneSpec,
    scene: &mut dyn Scene,
    targets: Option<Vec<f64>>,
    on_step: &mut dyn FnMut(&StepRecord),
) -> SceneRecord {
    let steps = scene.n_steps();
    let mut solvers = scene.solver().build();
    let load = scene.load();
    let targets = targets.or_else(|| scene.load_factors());
    let model = scene.model();
    let u0 = vec![0.0; model.n_free()];
    let fallback = solvers
        .fallback
        .as_mut()
        .map(|b| b.as_mut() as &mut dyn Minimizer);
    let path = match &targets {
        None => solve_path(
            model,
            steps,
            &u0,
            solvers.primary.as_mut(),
            fallback,
            &solvers.stepping,
            on_step,
        ),
        Some(t) => solve_path_at(
            model,
            t,
            &u0,
            solvers.primary.as_mut(),
            fallback,
            &solvers.stepping,
            on_step,
        ),
    };
    let fields: Vec<_> = path
        .steps
        .iter()
        .map(|r| model.state(&r.u, r.load_factor))
        .collect();
    let mesh = model.mesh().to_owned();
    let dof_names = model.dof_names().iter().map(|s| s.to_string()).collect();
    let energy_parts = model.energy_parts().iter().map(|s| s.to_string()).collect();
    let prescribed = model.dofs().prescribed_components();
    let n_free = model.n_free();
    let measured: Vec<Vec<f64>> = fields.iter().map(|f| scene.measure(f)).collect();
    let measures = scene
        .measures()
        .iter()
        .enumerate()
        .map(|(k, m)| Series {
            name: m.name.to_string(),
            unit: m.unit.to_string(),
            doc: m.doc.to_string(),
            values: measured.iter().map(|row| row[k]).collect(),
        })
        .collect();
    let description = scene.describe();
    SceneRecord {
        id: id.to_string(),
        spec: spec.clone(),
        mesh,
        dof_names,
        energy_parts,
        prescribed,
        sets: description.sets,
        attrs: description.attrs,
        steps_requested: steps,
        steps: path.steps.iter().map(StepStats::from).collect(),
        load: Series {
            name: load.name.to_string(),
            unit: load.unit.to_string(),
            doc: String::new(),
            values: path.steps.iter().map(|r| load.at(r.load_factor)).collect(),
        },
        measures,
        fields,
        warnings: scene.warnings(&measured),
        failure: path.failure.map(Failure::Solve),
        n_free,
        wall_time_s: 0.0,
    }
}
