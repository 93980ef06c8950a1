//! The record of a solved scene: what the runner produces, what the file
//! codec writes and reads back, and what the analysis consumes.
//!
//! It is kind-agnostic: the typed parameters ([`SceneSpec`]), the mesh with
//! its element type, the meaning of the DOFs and of the energy parts, the
//! kind's id sets and attributes, and per stored step the solver
//! statistics, the load quantity, the kind's measures and the fields.

use crate::mesh::Mesh;
use crate::model::Fields;
use crate::scene::{IdSet, Meta, SceneSpec};
use crate::solve::{LimitPoint, SolveFailure, StepRecord};

/// Solver statistics of one stored (converged) output step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepStats {
    /// Load factor reached.
    pub load_factor: f64,
    /// Total energy, pN um.
    pub energy: f64,
    /// Final relative residual.
    pub residual: f64,
    /// Final energy change measure (Newton decrement or FIRE's last change), pN um.
    pub energy_change: f64,
    /// Iterations (Newton or FIRE), failed attempts included.
    pub iterations: usize,
    /// Load levels solved to reach the step (1 without cuts).
    pub levels: usize,
    /// Load increments rejected and retried smaller.
    pub cuts: usize,
    /// Limit points crossed in the step.
    pub limit_points: usize,
    /// Energy released by the snaps at them, pN um.
    pub snap_energy: f64,
    /// Largest path error of an accepted increment (0: none measured).
    pub path_error: f64,
    /// Steps of the gradient flows of the step.
    pub flow_steps: usize,
    /// Factorisations, failed attempts included.
    pub factorizations: usize,
    /// Local solves of a concentrated residual (nonlinear elimination).
    pub local_solves: usize,
    /// Most negative pivots met (> 0: an instability was passed).
    pub negative_pivots: usize,
    /// Negative pivots of the tangent at the accepted state (> 0: a saddle, not a minimum).
    pub final_negative_pivots: usize,
    /// Escapes from saddles along negative curvature.
    pub escapes: usize,
    /// Minimiser of the last level (`newton`, `fire`).
    pub method: String,
}

impl From<&StepRecord> for StepStats {
    fn from(r: &StepRecord) -> Self {
        StepStats {
            load_factor: r.load_factor,
            energy: r.energy,
            residual: r.residual,
            energy_change: r.energy_change,
            iterations: r.counts.iterations,
            levels: r.counts.levels,
            cuts: r.counts.cuts,
            limit_points: r.counts.limit_points,
            snap_energy: r.snap_energy,
            path_error: r.path_error,
            flow_steps: r.counts.flow_steps,
            factorizations: r.counts.factorizations,
            local_solves: r.counts.local_solves,
            negative_pivots: r.negative_pivots,
            final_negative_pivots: r.final_negative_pivots,
            escapes: r.counts.escapes,
            method: r.method.to_string(),
        }
    }
}

/// A named per-step series with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Dataset name under `steps/`.
    pub name: String,
    /// Unit (empty when dimensionless).
    pub unit: String,
    /// What it is.
    pub doc: String,
    /// One value per stored step.
    pub values: Vec<f64>,
}

/// Why a scene has no complete record.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The scene could not be built (bad input, a network below rigidity).
    Build(String),
    /// The solver stopped early; the converged steps are kept.
    Solve(SolveFailure),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Build(s) => write!(f, "{s}"),
            Failure::Solve(s) => write!(f, "{s}"),
        }
    }
}

/// Where a scene of a result file stands (its `status` attribute).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// Begun: its converged steps are being written (a run stopped while
    /// it was `running` left it half written; a resumed sweep redoes it).
    Running,
    /// Every requested step converged.
    Complete,
    /// It could not be built, or its solver stopped early (the converged
    /// steps are kept).
    Failed,
}

impl Status {
    /// Every status, in the order above.
    pub const ALL: [Status; 3] = [Status::Running, Status::Complete, Status::Failed];

    /// The attribute's text: `running`, `complete` or `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Running => "running",
            Status::Complete => "complete",
            Status::Failed => "failed",
        }
    }

    /// The status an attribute's text names, if any.
    pub fn parse(text: &str) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.as_str() == text)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// Everything recorded of one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneRecord {
    /// Scene id (group name in the file).
    pub id: String,
    /// The scene's parameters, typed.
    pub spec: SceneSpec,
    /// The mesh (empty when the scene could not be built).
    pub mesh: Mesh,
    /// Names of the DOFs of a node.
    pub dof_names: Vec<String>,
    /// Names of the parts of the element energy.
    pub energy_parts: Vec<String>,
    /// Prescribed DOFs as `(node, component)`.
    pub prescribed: Vec<(u32, u8)>,
    /// The kind's id sets (under `mesh/`).
    pub sets: Vec<IdSet>,
    /// The kind's attributes.
    pub attrs: Vec<(String, Meta)>,
    /// Output steps requested.
    pub steps_requested: usize,
    /// Solver statistics per stored step.
    pub steps: Vec<StepStats>,
    /// The load quantity per stored step (a contraction, a strain).
    pub load: Series,
    /// The kind's measures per stored step.
    pub measures: Vec<Series>,
    /// Fields per stored step (empty when not loaded, or streamed to a
    /// file step by step as they were solved).
    pub fields: Vec<Fields>,
    /// The limit points crossed on the load path, in order.
    pub limit_points: Vec<LimitPoint>,
    /// Why the record is not complete, if it is not.
    pub failure: Option<Failure>,
    /// Warnings of the kind about the stored steps.
    pub warnings: Vec<String>,
    /// Free DOFs.
    pub n_free: usize,
    /// Wall time of building and solving, s.
    pub wall_time_s: f64,
}

impl SceneRecord {
    /// [`Status::Complete`] or [`Status::Failed`].
    pub fn status(&self) -> Status {
        if self.failure.is_none() {
            Status::Complete
        } else {
            Status::Failed
        }
    }

    /// The measure `name`, if the kind has it.
    pub fn measure(&self, name: &str) -> Option<&[f64]> {
        self.measures
            .iter()
            .find(|s| s.name == name)
            .map(|s| s.values.as_slice())
    }

    /// The id set `name`, if the kind has it.
    pub fn set(&self, name: &str) -> Option<&[u32]> {
        self.sets
            .iter()
            .find(|s| s.name == name)
            .map(|s| s.values.as_slice())
    }

    /// The attribute `name`, if present.
    pub fn attr(&self, name: &str) -> Option<&Meta> {
        self.attrs.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// Index of the energy part `name` (`stretch`, `bend`, ...).
    pub fn energy_part(&self, name: &str) -> Option<usize> {
        self.energy_parts.iter().position(|p| p == name)
    }

    /// Iterations summed over the stored steps.
    pub fn iterations(&self) -> usize {
        self.steps.iter().map(|s| s.iterations).sum()
    }

    /// Steps whose accepted state is not a minimum (negative pivots left).
    pub fn saddle_steps(&self) -> usize {
        self.steps
            .iter()
            .filter(|s| s.final_negative_pivots > 0)
            .count()
    }
}
