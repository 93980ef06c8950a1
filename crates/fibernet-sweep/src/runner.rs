//! Running one scene of any kind: build it, follow its load path with the
//! solvers its options ask for, and record every converged step with the
//! kind's measures (a [`SceneRecord`]). The fields of each step are computed
//! as it converges and handed to a [`StepSink`] (a file being written: no
//! step's fields are held past its own step, so memory does not grow with
//! the number of output steps) or, without a sink, kept in the record.

use std::time::Instant;

use fibernet_core::mesh::{ElementType, Mesh};
use fibernet_core::model::{Fields, LOCAL_ROTATION};
use fibernet_core::network::Refinement;
use fibernet_core::record::{Failure, SceneRecord, Series, StepStats};
use fibernet_core::scene::{Meta, Scene, SceneSpec};
use fibernet_core::solve::{
    equal_targets, Cause, LevelFailure, Minimizer, PathFollower, SolveFailure, StepRecord,
};
use fibernet_core::CoreError;
use fibernet_store::keys;
use fibernet_store::record::FieldLayout;

/// Where the fields of each converged step of a scene go.
pub trait StepSink {
    /// The fields of stored step `k` (0-based) of a scene laid out as `layout`.
    fn step(&mut self, layout: &FieldLayout, k: usize, fields: Fields);
}

/// Build and solve `spec` under the id `id`; `on_step` sees each converged
/// step (for progress). The fields of every step go to `sink`, or, without
/// one, into the record. A scene that cannot be built is an error; a solver
/// failure is a record with the converged steps and the failure.
pub fn run_scene(
    id: &str,
    spec: &SceneSpec,
    on_step: &mut dyn FnMut(&StepRecord),
    sink: Option<&mut dyn StepSink>,
) -> Result<SceneRecord, CoreError> {
    run_scene_until(id, spec, on_step, sink, &mut || false)
}

/// [`run_scene`], asking `stop` after every converged step whether to end
/// the path there: a record stopped so ends with the cause
/// [`LevelFailure::Interrupted`], its converged steps kept (the Python
/// package stops on Ctrl-C so).
pub fn run_scene_until(
    id: &str,
    spec: &SceneSpec,
    on_step: &mut dyn FnMut(&StepRecord),
    sink: Option<&mut dyn StepSink>,
    stop: &mut dyn FnMut() -> bool,
) -> Result<SceneRecord, CoreError> {
    let start = Instant::now();
    let mut scene = spec.build()?;
    let mut rec = solve(id, spec, scene.as_mut(), on_step, sink, stop);
    rec.wall_time_s = start.elapsed().as_secs_f64();
    Ok(rec)
}

/// Whether the record's path was stopped by its caller.
pub fn interrupted(rec: &SceneRecord) -> bool {
    matches!(&rec.failure, Some(Failure::Solve(f))
        if f.causes.iter().any(|c| c.failure == LevelFailure::Interrupted))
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
        limit_points: Vec::new(),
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
/// segments the load path is solved on the scene as built. `stop` is asked
/// after every converged step whether to end there ([`run_scene_until`];
/// a first pass stopped so is the record).
pub fn solve(
    id: &str,
    spec: &SceneSpec,
    scene: &mut dyn Scene,
    on_step: &mut dyn FnMut(&StepRecord),
    sink: Option<&mut dyn StepSink>,
    stop: &mut dyn FnMut() -> bool,
) -> SceneRecord {
    let (Some(refine), true) = (spec.refine(), scene.element_segments().is_some()) else {
        return solve_once(id, spec, scene, None, on_step, &mut keep_or(sink), stop);
    };
    let start = Instant::now();
    let m = refine.first_pass_steps;
    let segments = scene.element_segments().unwrap_or_default().to_vec();
    let mut flagged: Vec<u32> = Vec::new();
    let first = solve_once(
        id,
        spec,
        scene,
        Some(equal_targets(m)),
        on_step,
        &mut |_, f: Fields| {
            flagged.extend(flagged_segments(
                std::slice::from_ref(&f),
                &segments,
                refine.above_rad,
            ))
        },
        stop,
    );
    if interrupted(&first) {
        // The first pass's steps are on the unrefined scene at its own
        // equal steps, and their fields went to the flagging only: the
        // record keeps none of them (no step of the scene was solved).
        let target = scene
            .load_factors()
            .and_then(|t| t.first().copied())
            .unwrap_or(1.0 / spec.n_steps().max(1) as f64);
        return interrupted_before_start(first, spec.n_steps(), target);
    }
    flagged.sort_unstable();
    flagged.dedup();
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
    let mut per_step = keep_or(sink);
    if flagged.is_empty() {
        let mut rec = solve_once(id, spec, scene, None, on_step, &mut per_step, stop);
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
            // Flagged stubs stay one element: count the segments refined.
            let refined = changed_segments(&segments, fine.element_segments().unwrap_or_default());
            for (k, v) in attrs.iter_mut() {
                if k == keys::REFINED_SEGMENTS {
                    *v = Meta::I64(refined as i64);
                }
            }
            let mut rec = solve_once(id, spec, fine.as_mut(), None, on_step, &mut per_step, stop);
            rec.attrs.append(&mut attrs);
            rec.warnings.extend(first_stopped);
            rec
        }
        Err(e) => {
            let mut rec = solve_once(id, spec, scene, None, on_step, &mut per_step, stop);
            rec.attrs.append(&mut attrs);
            rec.warnings.push(format!(
                "the refined scene could not be built ({e}); the scene is solved unrefined"
            ));
            rec.warnings.extend(first_stopped);
            rec
        }
    }
}

/// A refinement's first pass stopped by its caller as the record of a
/// scene stopped before its first step: no steps, the cause kept.
fn interrupted_before_start(mut first: SceneRecord, steps: usize, target: f64) -> SceneRecord {
    first.steps.clear();
    first.load.values.clear();
    for m in &mut first.measures {
        m.values.clear();
    }
    first.fields.clear();
    first.limit_points.clear();
    first.steps_requested = steps;
    if let Some(Failure::Solve(f)) = &mut first.failure {
        f.step = 1;
        f.steps = steps;
        f.load_factor = target;
        f.converged_load_factor = 0.0;
        for c in &mut f.causes {
            c.load_factor = target;
        }
    }
    first.warnings.push(
        "interrupted during the refinement's first pass: no step of the refined scene was solved"
            .into(),
    );
    first
}

/// The segments whose element count differs between two element-to-segment
/// maps of one network (segment ids shared).
fn changed_segments(before: &[u32], after: &[u32]) -> usize {
    let count = |map: &[u32]| {
        let mut n = vec![0usize; map.iter().map(|&s| s as usize + 1).max().unwrap_or(0)];
        for &s in map {
            n[s as usize] += 1;
        }
        n
    };
    let (a, b) = (count(before), count(after));
    (0..a.len().max(b.len()))
        .filter(|&s| a.get(s) != b.get(s))
        .count()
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

/// What a pass does with the fields of each step: hands them to the sink,
/// or keeps them (returned by [`PerStep::kept`]).
enum PerStepTo<'a> {
    Sink(&'a mut dyn StepSink),
    Keep(Vec<Fields>),
}

/// The fields of each step of a pass go to `sink`, or are kept.
struct PerStep<'a> {
    to: PerStepTo<'a>,
}

fn keep_or(sink: Option<&mut dyn StepSink>) -> PerStep<'_> {
    PerStep {
        to: match sink {
            Some(s) => PerStepTo::Sink(s),
            None => PerStepTo::Keep(Vec::new()),
        },
    }
}

/// A pass's use of the fields of each converged step (0-based index).
trait PassFields {
    fn take(&mut self, layout: &FieldLayout, k: usize, fields: Fields);
    fn kept(&mut self) -> Vec<Fields> {
        Vec::new()
    }
}

impl PassFields for PerStep<'_> {
    fn take(&mut self, layout: &FieldLayout, k: usize, fields: Fields) {
        match &mut self.to {
            PerStepTo::Sink(s) => s.step(layout, k, fields),
            PerStepTo::Keep(v) => v.push(fields),
        }
    }
    fn kept(&mut self) -> Vec<Fields> {
        match &mut self.to {
            PerStepTo::Keep(v) => std::mem::take(v),
            PerStepTo::Sink(_) => Vec::new(),
        }
    }
}

impl<F: FnMut(usize, Fields)> PassFields for F {
    fn take(&mut self, _layout: &FieldLayout, k: usize, fields: Fields) {
        self(k, fields)
    }
}

/// A path ended before output step `step` of `steps` (after load factor
/// `converged`) by one `cause` that is not a solver's failure (a rejected
/// state, the caller's stop): the attempted load factor is the cause's.
fn ended_by(step: usize, steps: usize, converged: f64, cause: Cause) -> SolveFailure {
    SolveFailure {
        step,
        steps,
        load_factor: cause.load_factor,
        converged_load_factor: converged,
        smallest_increment: f64::NAN,
        causes: vec![cause],
        residual_history: Vec::new(),
    }
}

/// One pass of [`solve`]: the load path of `scene` (through `targets` when
/// given, else the scene's own output steps) into a record, the fields of
/// each converged step handed to `per_step` as it converges.
fn solve_once(
    id: &str,
    spec: &SceneSpec,
    scene: &mut dyn Scene,
    targets: Option<Vec<f64>>,
    on_step: &mut dyn FnMut(&StepRecord),
    per_step: &mut dyn PassFields,
    stop: &mut dyn FnMut() -> bool,
) -> SceneRecord {
    let steps = scene.n_steps();
    let mut solvers = scene.solver().build();
    let load = scene.load();
    let targets = targets
        .or_else(|| scene.load_factors())
        .unwrap_or_else(|| equal_targets(steps));
    let (mesh, dof_names, energy_parts, prescribed, n_free, u0) = {
        let model = scene.model();
        (
            model.mesh().to_owned(),
            model
                .dof_names()
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>(),
            model
                .energy_parts()
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>(),
            model.dofs().prescribed_components(),
            model.n_free(),
            vec![0.0; model.n_free()],
        )
    };
    let layout = FieldLayout {
        n_nodes: mesh.n_nodes(),
        n_elements: mesh.n_elements(),
        dof_names: dof_names.clone(),
        energy_parts: energy_parts.clone(),
    };
    let mut path = PathFollower::new(scene.model(), &u0, &targets, solvers.stepping);
    drop(u0);
    let mut stats = Vec::with_capacity(targets.len());
    let mut measured: Vec<Vec<f64>> = Vec::with_capacity(targets.len());
    let mut loads = Vec::with_capacity(targets.len());
    let mut failure = None;
    while !path.done() {
        let fallback = solvers
            .fallback
            .as_mut()
            .map(|b| b.as_mut() as &mut dyn Minimizer);
        let model = scene.model();
        match path.advance(model, solvers.primary.as_mut(), fallback) {
            Ok(r) => {
                let fields = model.state(path.state(), r.load_factor);
                if let Some(why) = scene.check_state(&fields) {
                    // Not stored: the path ends before this state.
                    let before = stats.last().map_or(0.0, |s: &StepStats| s.load_factor);
                    failure = Some(ended_by(
                        r.step,
                        targets.len(),
                        before,
                        Cause {
                            method: r.method.to_string(),
                            failure: LevelFailure::Unphysical(why),
                            load_factor: r.load_factor,
                            extrapolated: false,
                            iterations: r.counts.iterations,
                            residual: r.residual,
                            energy_change: r.energy_change,
                            negative_pivots: r.negative_pivots,
                        },
                    ));
                    // The rejected step's limit points go with it.
                    path.limit_points.retain(|p| p.step != r.step);
                    break;
                }
                on_step(&r);
                measured.push(scene.measure(&fields));
                per_step.take(&layout, stats.len(), fields);
                loads.push(load.at(r.load_factor));
                stats.push(StepStats::from(&r));
                if !path.done() && stop() {
                    failure = Some(ended_by(
                        r.step + 1,
                        targets.len(),
                        r.load_factor,
                        Cause {
                            method: "caller".to_string(),
                            failure: LevelFailure::Interrupted,
                            load_factor: targets.get(r.step).copied().unwrap_or(1.0),
                            extrapolated: false,
                            iterations: 0,
                            residual: f64::NAN,
                            energy_change: f64::NAN,
                            negative_pivots: 0,
                        },
                    ));
                    break;
                }
            }
            Err(f) => {
                failure = Some(f);
                break;
            }
        }
    }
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
        steps: stats,
        load: Series {
            name: load.name.to_string(),
            unit: load.unit.to_string(),
            doc: String::new(),
            values: loads,
        },
        measures,
        fields: per_step.kept(),
        limit_points: std::mem::take(&mut path.limit_points),
        warnings: scene.warnings(&measured),
        failure: failure.map(Failure::Solve),
        n_free,
        wall_time_s: 0.0,
    }
}
