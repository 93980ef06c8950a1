//! Every name of the common layout, in one place (kinds name their own
//! attributes, sets and measures in their modules of `fibernet-core`).

/// Root attribute: the layout marker.
pub const FORMAT_ATTR: &str = "format";
/// Root attribute: the layout version.
pub const FORMAT_VERSION_ATTR: &str = "format_version";
/// Root attribute: the program version.
pub const FIBERNET_VERSION: &str = "fibernet_version";
/// Root attribute: creation time (UTC, ISO 8601).
pub const CREATED: &str = "created";
/// Root attribute: the command line.
pub const COMMAND: &str = "command";
/// Group holding the input configuration.
pub const CONFIG: &str = "config";
/// Attribute of `/config`: the whole input, JSON.
pub const JSON: &str = "json";
/// Group of the scenes.
pub const SCENES: &str = "scenes";
/// Group of a sweep's identity.
pub const SWEEP: &str = "sweep";
/// Attribute of `/sweep`: sweep name.
pub const SWEEP_NAME: &str = "name";
/// Attribute of `/sweep`: hash of the canonical configuration.
pub const CONFIG_HASH: &str = "config_hash";
/// Attribute of `/sweep`: scenes of the whole sweep.
pub const TOTAL_SCENES: &str = "total_scenes";
/// Group of the assembled phase diagrams.
pub const PHASE_DIAGRAMS: &str = "phase_diagrams";

/// Scene attribute: the kind tag.
pub const KIND: &str = "kind";
/// Scene attribute: `complete` or `failed`.
pub const STATUS: &str = "status";
/// Scene attribute: the error text (empty when complete).
pub const ERROR: &str = "error";
/// Scene attribute: the typed parameters, JSON.
pub const PARAMS: &str = "params";
/// Scene attribute: warnings about the stored steps, one per line.
pub const WARNINGS: &str = "warnings";
/// Scene attribute: output steps requested.
pub const STEPS_REQUESTED: &str = "steps_requested";
/// Scene attribute: output steps stored.
pub const STEPS_COMPLETED: &str = "steps_completed";
/// Scene attribute: free DOFs.
pub const N_FREE_DOFS: &str = "n_free_dofs";
/// Scene attribute: wall time of building and solving, s.
pub const WALL_TIME: &str = "wall_time_s";
/// Scene attribute: iterations over all stored steps.
pub const ITERATIONS_TOTAL: &str = "iterations_total";
/// Scene attribute: load-increment halvings over all stored steps.
pub const CUTS_TOTAL: &str = "cuts_total";
/// Scene attribute: factorisations over all stored steps.
pub const FACTORIZATIONS_TOTAL: &str = "factorizations_total";
/// Scene attribute: stored steps whose accepted state is not a minimum.
pub const SADDLE_STEPS: &str = "saddle_steps";
/// Scene attribute (with `network.refine`): the threshold asked for, rad.
pub const REFINE_ABOVE_RAD: &str = "refine_above_rad";
/// Scene attribute: the element count of a refined segment.
pub const REFINE_N_EL: &str = "refine_n_el";
/// Scene attribute: the load steps of the first pass.
pub const REFINE_FIRST_PASS_STEPS: &str = "refine_first_pass_steps";
/// Scene attribute: the segments the first pass flagged and the second refined
/// (a flagged stub stays one element and is not counted).
pub const REFINED_SEGMENTS: &str = "refined_segments";
/// Scene attribute: the elements of the first pass.
pub const FIRST_PASS_ELEMENTS: &str = "first_pass_elements";
/// Scene attribute: the Newton iterations of the first pass.
pub const FIRST_PASS_ITERATIONS: &str = "first_pass_iterations";
/// Scene attribute: the wall time of the first pass, s.
pub const FIRST_PASS_WALL_TIME: &str = "first_pass_wall_time_s";
/// Scene attribute: element type (`beam2`, `tri3`, `tri6`).
pub const ELEMENT_TYPE: &str = "element_type";
/// Scene attribute: DOF names of a node, comma separated.
pub const DOF_NAMES: &str = "dof_names";
/// Scene attribute: energy part names, comma separated.
pub const ENERGY_PARTS: &str = "energy_parts";
/// Scene attribute: name of the load quantity under `steps/`.
pub const LOAD_NAME: &str = "load_name";

/// Group of the mesh.
pub const MESH: &str = "mesh";
/// Dataset: reference node positions.
pub const NODES: &str = "nodes";
/// Dataset: element connectivity.
pub const ELEMENTS: &str = "elements";
/// Dataset: prescribed DOFs `(node, component)`.
pub const PRESCRIBED: &str = "prescribed";

/// Group of per-step series.
pub const STEPS: &str = "steps";
/// Series: load factor.
pub const LOAD_FACTOR: &str = "load_factor";
/// Series: total energy.
pub const TOTAL_ENERGY: &str = "total_energy";
/// Series: final relative residual.
pub const RESIDUAL: &str = "residual";
/// Series: final energy change measure.
pub const ENERGY_CHANGE: &str = "energy_change";
/// Series: iterations.
pub const ITERATIONS: &str = "iterations";
/// Series: load levels solved.
pub const LEVELS: &str = "levels";
/// Series: load increments rejected and retried smaller.
pub const CUTS: &str = "cuts";
/// Series: limit points crossed in the step.
pub const LIMIT_POINTS_CROSSED: &str = "limit_points";
/// Series: energy released by the snaps of the step, pN um.
pub const SNAP_ENERGY: &str = "snap_energy";
/// Series: largest path error of an accepted increment of the step.
pub const PATH_ERROR: &str = "path_error";
/// Series: steps of the gradient flows of the step.
pub const FLOW_STEPS: &str = "flow_steps";
/// Group of a scene: the limit points crossed, one row each.
pub const LIMIT_POINTS: &str = "limit_points";
/// Scene attribute: limit points crossed over all stored steps.
pub const LIMIT_POINTS_TOTAL: &str = "limit_points_total";
/// Series: factorisations.
pub const FACTORIZATIONS: &str = "factorizations";
/// Series: local solves of a concentrated residual.
pub const LOCAL_SOLVES: &str = "local_solves";
/// Series: most negative pivots met.
pub const NEGATIVE_PIVOTS: &str = "negative_pivots";
/// Series: negative pivots at the accepted state.
pub const FINAL_NEGATIVE_PIVOTS: &str = "final_negative_pivots";
/// Series: saddle escapes.
pub const ESCAPES: &str = "escapes";
/// Series: minimiser of the step.
pub const METHOD: &str = "method";

/// Group of per-step fields (one subgroup per stored step).
pub const FIELDS: &str = "fields";
/// Field: in-plane displacement `(ux, uy)`.
pub const DISPLACEMENT: &str = "displacement";
/// Field: reactions at prescribed DOFs (internal forces at loaded DOFs).
pub const REACTION: &str = "reaction";
/// Field: element energies by part.
pub const ENERGY: &str = "energy";

/// Group of a solver failure.
pub const FAILURE: &str = "failure";
/// Failure attribute: where it happened (`build` or `solve`).
pub const STAGE: &str = "stage";
/// Failure attribute: the output step that failed.
pub const STEP: &str = "step";
/// Failure attribute: output steps requested.
pub const STEPS_ATTR: &str = "steps";
/// Failure attribute: load factor aimed at.
pub const FAILED_LOAD_FACTOR: &str = "load_factor";
/// Failure attribute: last converged load factor.
pub const CONVERGED_LOAD_FACTOR: &str = "converged_load_factor";
/// Failure attribute: smallest load increment tried.
pub const SMALLEST_INCREMENT: &str = "smallest_increment";
/// Failure dataset: residual history of the last attempt.
pub const RESIDUAL_HISTORY: &str = "residual_history";
/// Failure dataset prefix of the per-attempt columns.
pub const CAUSE: &str = "cause_";

/// Dataset attribute: unit.
pub const UNITS: &str = "units";
/// Dataset attribute: column names.
pub const COLUMNS: &str = "columns";
/// Dataset attribute: meaning.
pub const DEFINITION: &str = "definition";

/// Group of a scene's analysis.
pub const ANALYSIS: &str = "analysis";

/// The name of the field group of stored step `k` (0-based): `fields/0003`.
pub fn field_group(k: usize) -> String {
    format!("{k:04}")
}
/// Attribute of `/phase_diagrams`: the analysis options as JSON (ring
/// width, strip, reach, thresholds, whether saddled scenes were pooled).
pub const ANALYSIS_OPTIONS: &str = "analysis_options";
