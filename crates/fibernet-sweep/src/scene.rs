//! One scene: a model solved along its load path, with everything a result
//! file records about it.

use std::time::Instant;

use fibernet_core::model::{EnergyModel, FrameModel, StateFields};
use fibernet_core::params::SolverSpec;
use fibernet_core::solve::{solve_path, Minimizer, SolveFailure, StepRecord};

/// A converged output step with its fields.
#[derive(Debug, Clone)]
pub struct StepResult {
    /// Solver record of the step.
    pub record: StepRecord,
    /// Displacements, energies, reactions and strains.
    pub fields: StateFields,
}

/// A value of a scene attribute.
#[derive(Debug, Clone, PartialEq)]
pub enum Attr {
    /// Text (JSON included).
    Str(String),
    /// Floating point.
    F64(f64),
    /// Integer.
    I64(i64),
}

/// A dataset beyond the common layout: name under its group, values, shape, unit.
#[derive(Debug, Clone, PartialEq)]
pub enum Extra {
    /// Unsigned integers.
    U32 {
        /// Name under the group.
        name: String,
        /// Values, row-major.
        values: Vec<u32>,
        /// Shape.
        shape: Vec<u64>,
    },
    /// Floating point, with a unit (empty when dimensionless).
    F64 {
        /// Name under the group.
        name: String,
        /// Values, row-major.
        values: Vec<f64>,
        /// Shape.
        shape: Vec<u64>,
        /// Unit.
        unit: String,
    },
}

/// Scene-specific additions to the common layout.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Extras {
    /// More attributes of the scene group.
    pub attrs: Vec<(String, Attr)>,
    /// More datasets under `network/`.
    pub network: Vec<Extra>,
    /// More datasets under `steps/`, one row per stored step.
    pub steps: Vec<Extra>,
}

/// Everything recorded of a solved scene.
#[derive(Debug, Clone)]
pub struct SceneResult {
    /// Scene id (group name in the file).
    pub id: String,
    /// Kind of scene (`"network"` for `run --network`).
    pub kind: String,
    /// Scene parameters as JSON text.
    pub params_json: String,
    /// Reference node positions, um.
    pub nodes: Vec<[f64; 2]>,
    /// Elements.
    pub elements: Vec<[u32; 2]>,
    /// Prescribed DOFs `(node, component)`.
    pub prescribed: Vec<(u32, u8)>,
    /// Output steps requested.
    pub steps_requested: usize,
    /// Converged steps.
    pub steps: Vec<StepResult>,
    /// Why the path stopped early, if it did.
    pub failure: Option<SolveFailure>,
    /// Number of free DOFs.
    pub n_free: usize,
    /// Wall time of the solve, s.
    pub wall_time_s: f64,
    /// Scene-specific attributes and datasets.
    pub extras: Extras,
}

impl SceneResult {
    /// `"complete"` or `"failed"`.
    pub fn status(&self) -> &'static str {
        if self.failure.is_none() {
            "complete"
        } else {
            "failed"
        }
    }
}

/// Solve `model` in `steps` output steps with the solvers of `solver`.
/// `on_step` sees each converged step (for progress).
pub fn run_model(
    id: &str,
    kind: &str,
    params_json: String,
    model: &mut FrameModel,
    steps: usize,
    solver: &SolverSpec,
    on_step: &mut dyn FnMut(&StepRecord),
) -> SceneResult {
    let start = Instant::now();
    let mut solvers = solver.build();
    let u0 = vec![0.0; model.n_free()];
    let path = solve_path(
        model,
        steps,
        &u0,
        solvers.primary.as_mut(),
        solvers
            .fallback
            .as_mut()
            .map(|b| b.as_mut() as &mut dyn Minimizer),
        &solvers.stepping,
        on_step,
    );
    let wall_time_s = start.elapsed().as_secs_f64();
    let steps_out = path
        .steps
        .into_iter()
        .map(|record| {
            let fields = model.fields(&record.u, record.load_factor);
            StepResult { record, fields }
        })
        .collect();
    SceneResult {
        id: id.to_string(),
        kind: kind.to_string(),
        params_json,
        nodes: model.frame.nodes.clone(),
        elements: model.frame.elements.clone(),
        prescribed: model
            .dofs
            .prescribed
            .iter()
            .map(|&(d, _)| (d / 3, (d % 3) as u8))
            .collect(),
        steps_requested: steps,
        steps: steps_out,
        failure: path.failure,
        n_free: model.n_free(),
        wall_time_s,
        extras: Extras::default(),
    }
}
