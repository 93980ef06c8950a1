//! The codec of a scene record: [`SceneRecord`] to a [`Tree`] (written by
//! every backend) and back from an open file.
//!
//! Everything kind-specific travels as data the record carries: the typed
//! parameters as JSON (`params`), the kind's attributes, its id sets under
//! `mesh/`, its load quantity and measures under `steps/` (with units), and
//! the element fields of each step under `fields/<step>/`, so a new kind
//! needs nothing here.

use hdf5_pure::{AttrValue, File};

use fibernet_core::mesh::{ElementType, Mesh};
use fibernet_core::model::{ElementField, Fields};
use fibernet_core::record::{Failure, SceneRecord, Series, StepStats};
use fibernet_core::scene::{IdSet, Meta, SceneSpec};
use fibernet_core::solve::{Cause, LevelFailure, LimitPoint, SingularCause, SolveFailure};

use crate::attrs::Attrs;
use crate::error::StoreError;
use crate::keys::*;
use crate::tree::{vstr, Data, Tree};

/// Precision of the per-step fields in a file; everything else is always
/// stored at full precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FieldPrecision {
    /// 64-bit floats (the default).
    #[default]
    F64,
    /// 32-bit floats: half the file for large sweeps; relative rounding 6e-8.
    F32,
}

fn field(v: Vec<f64>, p: FieldPrecision) -> Data {
    match p {
        FieldPrecision::F64 => Data::F64(v),
        FieldPrecision::F32 => Data::F32(v.into_iter().map(|x| x as f32).collect()),
    }
}

/// The unit of a DOF by name (`theta`: rad, else um).
fn dof_unit(name: &str) -> &'static str {
    if name == "theta" {
        "rad"
    } else {
        "um"
    }
}

/// The unit of the reaction at a DOF by name (`theta`: pN um, else pN).
fn reaction_unit(name: &str) -> &'static str {
    if name == "theta" {
        "pN um"
    } else {
        "pN"
    }
}

fn meta_value(m: &Meta) -> AttrValue {
    match m {
        Meta::Str(t) => vstr(t.clone()),
        Meta::F64(x) => AttrValue::F64(*x),
        Meta::I64(i) => AttrValue::I64(*i),
    }
}

/// The group of one scene in the layout of docs/file-layout.md, fields at precision `p`.
pub fn scene_tree(sc: &SceneRecord, p: FieldPrecision) -> Tree {
    let mut g = Tree::default();
    let params = serde_json::to_string(&sc.spec).expect("a scene spec serialises");
    let sum = |f: &dyn Fn(&StepStats) -> usize| sc.steps.iter().map(f).sum::<usize>() as i64;
    g.attr(KIND, vstr(sc.spec.kind().name()))
        .attr(STATUS, vstr(sc.status().as_str()))
        .attr(
            ERROR,
            vstr(
                sc.failure
                    .as_ref()
                    .map(|f| f.to_string())
                    .unwrap_or_default(),
            ),
        )
        .attr(PARAMS, vstr(params))
        .attr(WARNINGS, vstr(sc.warnings.join("\n")))
        .attr(STEPS_REQUESTED, AttrValue::I64(sc.steps_requested as i64))
        .attr(STEPS_COMPLETED, AttrValue::I64(sc.steps.len() as i64))
        .attr(N_FREE_DOFS, AttrValue::I64(sc.n_free as i64))
        .attr(WALL_TIME, AttrValue::F64(sc.wall_time_s))
        .attr(ITERATIONS_TOTAL, AttrValue::I64(sum(&|s| s.iterations)))
        .attr(CUTS_TOTAL, AttrValue::I64(sum(&|s| s.cuts)))
        .attr(
            FACTORIZATIONS_TOTAL,
            AttrValue::I64(sum(&|s| s.factorizations)),
        )
        .attr(SADDLE_STEPS, AttrValue::I64(sc.saddle_steps() as i64))
        .attr(
            LIMIT_POINTS_TOTAL,
            AttrValue::I64(sc.limit_points.len() as i64),
        )
        .attr(ELEMENT_TYPE, vstr(sc.mesh.element_type.name()))
        .attr(DOF_NAMES, vstr(sc.dof_names.join(", ")))
        .attr(ENERGY_PARTS, vstr(sc.energy_parts.join(", ")))
        .attr(LOAD_NAME, vstr(sc.load.name.clone()));
    for (name, v) in &sc.attrs {
        g.attr(name, meta_value(v));
    }
    if let Some(f) = &sc.failure {
        g.groups.push((FAILURE.to_string(), failure_tree(f)));
    }
    if matches!(sc.failure, Some(Failure::Build(_))) {
        return g;
    }
    mesh_tree(&mut g, sc);
    steps_tree(&mut g, sc);
    limit_points_tree(&mut g, &sc.limit_points);
    let layout = FieldLayout::of(sc);
    let fg = g.group(FIELDS);
    for (k, f) in sc.fields.iter().enumerate() {
        fg.groups
            .push((field_group(k), step_fields_tree(&layout, f, p)));
    }
    g
}

/// The table of limit points under `limit_points/` (one row each).
fn limit_points_tree(g: &mut Tree, points: &[LimitPoint]) {
    let n = points.len() as u64;
    let t = g.group(LIMIT_POINTS);
    t.attr(
        DEFINITION,
        vstr(
            "limit points of the quasi-static path: the last stable state before each (load_factor_before) \
             and the state the gradient flow reached after it at load_factor",
        ),
    );
    let col = |f: &dyn Fn(&LimitPoint) -> f64| Data::F64(points.iter().map(f).collect());
    t.dataset(
        STEP,
        Data::U32(points.iter().map(|p| p.step as u32).collect()),
        vec![n],
    )
    .attr(
        DEFINITION,
        vstr("the output step (1-based) that crossed it"),
    );
    t.dataset(
        "load_factor_before",
        col(&|p| p.load_factor_before),
        vec![n],
    );
    t.dataset(LOAD_FACTOR, col(&|p| p.load_factor), vec![n]);
    t.dataset("energy_released", col(&|p| p.energy_released), vec![n])
        .attr(UNITS, vstr("pN um"))
        .attr(
            DEFINITION,
            vstr("the branch before the limit point extrapolated to load_factor (first order) less the energy after it"),
        );
    t.dataset("largest_move", col(&|p| p.largest_move_um), vec![n])
        .attr(UNITS, vstr("um"))
        .attr(
            DEFINITION,
            vstr("largest nodal translation from the state before to the state after"),
        );
    t.dataset(
        FLOW_STEPS,
        Data::U32(points.iter().map(|p| p.flow_steps as u32).collect()),
        vec![n],
    );
    t.dataset(
        METHOD,
        Data::Str(points.iter().map(|p| p.method.clone()).collect()),
        vec![n],
    );
}

fn mesh_tree(g: &mut Tree, sc: &SceneRecord) {
    let (n, m) = (sc.mesh.n_nodes() as u64, sc.mesh.n_elements() as u64);
    let k = sc.mesh.element_type.arity() as u64;
    let mesh = g.group(MESH);
    mesh.dataset(
        NODES,
        Data::F64(sc.mesh.nodes.iter().flatten().copied().collect()),
        vec![n, 2],
    )
    .attr(UNITS, vstr("um"));
    mesh.dataset(
        ELEMENTS,
        Data::U32(sc.mesh.connectivity.clone()),
        vec![m, k],
    )
    .attr(ELEMENT_TYPE, vstr(sc.mesh.element_type.name()));
    let pres: Vec<u32> = sc
        .prescribed
        .iter()
        .flat_map(|&(nd, c)| [nd, c as u32])
        .collect();
    let comps: Vec<String> = sc
        .dof_names
        .iter()
        .enumerate()
        .map(|(i, d)| format!("{i} {d}"))
        .collect();
    mesh.dataset(
        PRESCRIBED,
        Data::U32(pres),
        vec![sc.prescribed.len() as u64, 2],
    )
    .attr(
        COLUMNS,
        vstr(format!("node, component ({})", comps.join(", "))),
    );
    for s in &sc.sets {
        let shape = if s.width > 1 {
            vec![(s.values.len() / s.width) as u64, s.width as u64]
        } else {
            vec![s.values.len() as u64]
        };
        mesh.dataset(&s.name, Data::U32(s.values.clone()), shape)
            .attr(DEFINITION, vstr(s.doc.clone()));
    }
}

fn steps_tree(g: &mut Tree, sc: &SceneRecord) {
    let ns = sc.steps.len() as u64;
    let steps = &sc.steps;
    let col = |f: &dyn Fn(&StepStats) -> f64| Data::F64(steps.iter().map(f).collect());
    let ucol =
        |f: &dyn Fn(&StepStats) -> usize| Data::U32(steps.iter().map(|x| f(x) as u32).collect());
    let st = g.group(STEPS);
    st.dataset(LOAD_FACTOR, col(&|x| x.load_factor), vec![ns]);
    let series = |st: &mut Tree, s: &Series| {
        let d = st.dataset(&s.name, Data::F64(s.values.clone()), vec![ns]);
        if !s.unit.is_empty() {
            d.attr(UNITS, vstr(s.unit.clone()));
        }
        if !s.doc.is_empty() {
            d.attr(DEFINITION, vstr(s.doc.clone()));
        }
    };
    series(st, &sc.load);
    st.dataset(TOTAL_ENERGY, col(&|x| x.energy), vec![ns])
        .attr(UNITS, vstr("pN um"));
    st.dataset(RESIDUAL, col(&|x| x.residual), vec![ns]).attr(
        DEFINITION,
        vstr("final relative residual |R| / force scale"),
    );
    st.dataset(ENERGY_CHANGE, col(&|x| x.energy_change), vec![ns])
        .attr(UNITS, vstr("pN um"))
        .attr(
            DEFINITION,
            vstr("final Newton decrement |R . du| (FIRE: the last energy change)"),
        );
    st.dataset(ITERATIONS, ucol(&|x| x.iterations), vec![ns])
        .attr(
            DEFINITION,
            vstr("Newton (or FIRE) iterations of the step, failed attempts included"),
        );
    st.dataset(LEVELS, ucol(&|x| x.levels), vec![ns]).attr(
        DEFINITION,
        vstr("load sub-increments accepted to reach the step (1: the step in one increment)"),
    );
    st.dataset(CUTS, ucol(&|x| x.cuts), vec![ns]).attr(
        DEFINITION,
        vstr("load increments rejected within the step (path error, instability or no convergence) and retried smaller"),
    );
    st.dataset(LIMIT_POINTS_CROSSED, ucol(&|x| x.limit_points), vec![ns])
        .attr(
            DEFINITION,
            vstr("limit points crossed in the step (each followed by a gradient flow; table in limit_points/)"),
        );
    st.dataset(SNAP_ENERGY, col(&|x| x.snap_energy), vec![ns])
        .attr(UNITS, vstr("pN um"))
        .attr(
            DEFINITION,
            vstr("energy released by the snaps at the limit points of the step"),
        );
    st.dataset(PATH_ERROR, col(&|x| x.path_error), vec![ns]).attr(
        DEFINITION,
        vstr("largest path error max_i |u_i - p_i| / (|u_i - c_i| + floor) of an accepted increment of the step (p: predicted, c: last converged state)"),
    );
    st.dataset(FLOW_STEPS, ucol(&|x| x.flow_steps), vec![ns])
        .attr(
            DEFINITION,
            vstr("steps of the gradient flows of the step (local flows included)"),
        );
    st.dataset(FACTORIZATIONS, ucol(&|x| x.factorizations), vec![ns]);
    st.dataset(LOCAL_SOLVES, ucol(&|x| x.local_solves), vec![ns])
        .attr(
            DEFINITION,
            vstr(
                "local Newton solves of a concentrated residual in the step (solver.newton.relax)",
            ),
        );
    st.dataset(NEGATIVE_PIVOTS, ucol(&|x| x.negative_pivots), vec![ns])
        .attr(
            DEFINITION,
            vstr("most negative pivots of the tangent met in the step (> 0: an instability was passed)"),
        );
    st.dataset(
        FINAL_NEGATIVE_PIVOTS,
        ucol(&|x| x.final_negative_pivots),
        vec![ns],
    )
    .attr(
        DEFINITION,
        vstr("negative pivots of the tangent at the accepted state (> 0: a saddle, not a minimum)"),
    );
    st.dataset(ESCAPES, ucol(&|x| x.escapes), vec![ns]);
    st.dataset(
        METHOD,
        Data::Str(steps.iter().map(|x| x.method.clone()).collect()),
        vec![ns],
    );
    for m in &sc.measures {
        series(st, m);
    }
}

/// What the fields of a scene's steps are laid out by.
#[derive(Debug, Clone)]
pub struct FieldLayout {
    /// Nodes.
    pub n_nodes: usize,
    /// Elements.
    pub n_elements: usize,
    /// Names of the DOFs of a node.
    pub dof_names: Vec<String>,
    /// Names of the parts of the element energy.
    pub energy_parts: Vec<String>,
}

impl FieldLayout {
    /// The layout of a record's fields.
    pub fn of(sc: &SceneRecord) -> Self {
        FieldLayout {
            n_nodes: sc.mesh.n_nodes(),
            n_elements: sc.mesh.n_elements(),
            dof_names: sc.dof_names.clone(),
            energy_parts: sc.energy_parts.clone(),
        }
    }
}

/// The group `fields/<kkkk>/` of one stored step, at precision `p`.
pub fn step_fields_tree(layout: &FieldLayout, f: &Fields, p: FieldPrecision) -> Tree {
    let (n, m) = (layout.n_nodes, layout.n_elements);
    let d = layout.dof_names.len();
    let parts = layout.energy_parts.len();
    let mut s = Tree::default();
    let disp: Vec<f64> = (0..n)
        .flat_map(|i| [f.displacement[d * i], f.displacement[d * i + 1]])
        .collect();
    s.dataset(DISPLACEMENT, field(disp, p), vec![n as u64, 2])
        .compressed()
        .attr(UNITS, vstr("um"))
        .attr(COLUMNS, vstr("ux, uy"));
    for (c, name) in layout.dof_names.iter().enumerate().skip(2) {
        let v: Vec<f64> = (0..n).map(|i| f.displacement[d * i + c]).collect();
        s.dataset(name, field(v, p), vec![n as u64])
            .compressed()
            .attr(UNITS, vstr(dof_unit(name)));
    }
    let units: Vec<&str> = layout.dof_names.iter().map(|x| reaction_unit(x)).collect();
    s.dataset(
        REACTION,
        field(f.reaction.clone(), p),
        vec![n as u64, d as u64],
    )
    .compressed()
    .attr(UNITS, vstr(units.join(", ")))
    .attr(COLUMNS, vstr(layout.dof_names.join(", ")))
    .attr(
        DEFINITION,
        vstr("reactions at prescribed DOFs and internal forces at loaded DOFs, zero elsewhere"),
    );
    s.dataset(
        ENERGY,
        field(f.energy.clone(), p),
        vec![m as u64, parts as u64],
    )
    .compressed()
    .attr(UNITS, vstr("pN um"))
    .attr(COLUMNS, vstr(layout.energy_parts.join(", ")));
    for e in &f.element {
        let ds = s.dataset(&e.name, field(e.values.clone(), p), vec![m as u64]);
        ds.compressed();
        if !e.unit.is_empty() {
            ds.attr(UNITS, vstr(e.unit.clone()));
        }
    }
    s
}

fn failure_tree(f: &Failure) -> Tree {
    let mut t = Tree::default();
    match f {
        Failure::Build(reason) => {
            t.attr(STAGE, vstr("build"))
                .attr(ERROR, vstr(reason.clone()));
        }
        Failure::Solve(s) => {
            t.attr(STAGE, vstr("solve"))
                .attr(ERROR, vstr(s.to_string()))
                .attr(STEP, AttrValue::I64(s.step as i64))
                .attr(STEPS_ATTR, AttrValue::I64(s.steps as i64))
                .attr(FAILED_LOAD_FACTOR, AttrValue::F64(s.load_factor))
                .attr(
                    CONVERGED_LOAD_FACTOR,
                    AttrValue::F64(s.converged_load_factor),
                )
                .attr(SMALLEST_INCREMENT, AttrValue::F64(s.smallest_increment));
            let nh = s.residual_history.len() as u64;
            t.dataset(
                RESIDUAL_HISTORY,
                Data::F64(s.residual_history.clone()),
                vec![nh],
            )
            .attr(
                DEFINITION,
                vstr("relative residual of every iterate of the last attempt"),
            );
            let nc = s.causes.len() as u64;
            let c = &s.causes;
            let name = |x: &str| format!("{CAUSE}{x}");
            t.dataset(
                &name("method"),
                Data::Str(c.iter().map(|x| x.method.clone()).collect()),
                vec![nc],
            );
            t.dataset(
                &name("failure"),
                Data::Str(c.iter().map(|x| x.failure.code().to_string()).collect()),
                vec![nc],
            )
            .attr(
                DEFINITION,
                vstr("non_positive_pivot, line_search_stalled, max_iterations, time_limit, diverged, left_branch, unphysical (a converged state the scene rejects; the reason is in the error attribute), symbolic, zero_pivot, indefinite, linear_residual"),
            );
            t.dataset(
                &name("detail"),
                Data::F64(c.iter().map(|x| failure_detail(&x.failure)).collect()),
                vec![nc],
            )
            .attr(
                DEFINITION,
                vstr("zero_pivot: the pivot column; indefinite: the largest shift; linear_residual: the residual; time_limit: the budget in s; left_branch: the leash in um; else NaN"),
            );
            t.dataset(
                &name("reason"),
                Data::Str(
                    c.iter()
                        .map(|x| match &x.failure {
                            LevelFailure::Unphysical(why) => why.clone(),
                            _ => String::new(),
                        })
                        .collect(),
                ),
                vec![nc],
            )
            .attr(
                DEFINITION,
                vstr("unphysical: why the scene rejected the converged state; else empty"),
            );
            t.dataset(
                &name("load_factor"),
                Data::F64(c.iter().map(|x| x.load_factor).collect()),
                vec![nc],
            );
            t.dataset(
                &name("extrapolated"),
                Data::U32(c.iter().map(|x| u32::from(x.extrapolated)).collect()),
                vec![nc],
            );
            t.dataset(
                &name("iterations"),
                Data::U32(c.iter().map(|x| x.iterations as u32).collect()),
                vec![nc],
            );
            t.dataset(
                &name("residual"),
                Data::F64(c.iter().map(|x| x.residual).collect()),
                vec![nc],
            );
            t.dataset(
                &name("energy_change"),
                Data::F64(c.iter().map(|x| x.energy_change).collect()),
                vec![nc],
            )
            .attr(UNITS, vstr("pN um"));
            t.dataset(
                &name("negative_pivots"),
                Data::U32(c.iter().map(|x| x.negative_pivots as u32).collect()),
                vec![nc],
            );
        }
    }
    t
}

fn failure_detail(f: &LevelFailure) -> f64 {
    match f {
        LevelFailure::Singular(s) => s.detail(),
        LevelFailure::TimeLimit { seconds } => *seconds,
        LevelFailure::LeftBranch { radius_um } => *radius_um,
        _ => f64::NAN,
    }
}

fn failure_from(code: &str, detail: f64, text: &str) -> LevelFailure {
    match code {
        "non_positive_pivot" => LevelFailure::NonPositivePivot,
        "line_search_stalled" => LevelFailure::LineSearchStalled,
        "max_iterations" => LevelFailure::MaxIterations,
        "time_limit" => LevelFailure::TimeLimit { seconds: detail },
        "diverged" => LevelFailure::Diverged,
        "left_branch" => LevelFailure::LeftBranch { radius_um: detail },
        "zero_pivot" => LevelFailure::Singular(SingularCause::ZeroPivot {
            index: detail as usize,
        }),
        "indefinite" => LevelFailure::Singular(SingularCause::Indefinite { mu_max: detail }),
        "linear_residual" => {
            LevelFailure::Singular(SingularCause::LinearResidual { relative: detail })
        }
        "unphysical" => LevelFailure::Unphysical(text.to_string()),
        "interrupted" => LevelFailure::Interrupted,
        _ => LevelFailure::Singular(SingularCause::Symbolic(text.to_string())),
    }
}

/// Reading the datasets and attributes of one open file, with errors that
/// name the file and the path.
pub(crate) struct Reader<'a> {
    pub(crate) file: &'a File,
    pub(crate) shown: &'a str,
}

impl Reader<'_> {
    pub(crate) fn err(&self, path: &str, e: impl std::fmt::Display) -> StoreError {
        StoreError::Hdf5 {
            path: self.shown.to_string(),
            message: format!("{path}: {e}"),
        }
    }

    pub(crate) fn attrs(
        &self,
        path: &str,
    ) -> Result<std::collections::HashMap<String, AttrValue>, StoreError> {
        match self.file.group(path) {
            Ok(g) => g.attrs().map_err(|e| self.err(path, e)),
            Err(_) => self
                .file
                .dataset(path)
                .and_then(|d| d.attrs())
                .map_err(|e| self.err(path, e)),
        }
    }

    pub(crate) fn exists(&self, path: &str) -> bool {
        self.file.group(path).is_ok() || self.file.dataset(path).is_ok()
    }

    pub(crate) fn f64s(&self, path: &str) -> Result<(Vec<f64>, Vec<u64>), StoreError> {
        let d = self.file.dataset(path).map_err(|e| self.err(path, e))?;
        let shape = d.shape().map_err(|e| self.err(path, e))?;
        let v = d.read_f64().map_err(|e| self.err(path, e))?;
        Ok((v, shape))
    }

    pub(crate) fn u32s(&self, path: &str) -> Result<(Vec<u32>, Vec<u64>), StoreError> {
        let d = self.file.dataset(path).map_err(|e| self.err(path, e))?;
        let shape = d.shape().map_err(|e| self.err(path, e))?;
        let v = d.read_u32().map_err(|e| self.err(path, e))?;
        Ok((v, shape))
    }

    pub(crate) fn strings(&self, path: &str) -> Result<Vec<String>, StoreError> {
        let d = self.file.dataset(path).map_err(|e| self.err(path, e))?;
        d.read_string().map_err(|e| self.err(path, e))
    }

    pub(crate) fn datasets(&self, path: &str) -> Result<Vec<String>, StoreError> {
        let mut v = self
            .file
            .group(path)
            .and_then(|g| g.datasets())
            .map_err(|e| self.err(path, e))?;
        v.sort();
        Ok(v)
    }

    pub(crate) fn groups(&self, path: &str) -> Result<Vec<String>, StoreError> {
        let mut v = self
            .file
            .group(path)
            .and_then(|g| g.groups())
            .map_err(|e| self.err(path, e))?;
        v.sort();
        Ok(v)
    }
}

/// The string value of an attribute, if it is a string.
pub fn attr_str(
    attrs: &std::collections::HashMap<String, AttrValue>,
    name: &str,
) -> Option<String> {
    attrs.get(name).and_then(|a| a.as_str().map(str::to_string))
}

fn list(s: &str) -> Vec<String> {
    s.split(',')
        .map(|x| x.trim().to_string())
        .filter(|x| !x.is_empty())
        .collect()
}

/// Attributes of a scene group that belong to the common layout (the rest
/// are the kind's own).
const COMMON_ATTRS: [&str; 18] = [
    KIND,
    STATUS,
    ERROR,
    PARAMS,
    WARNINGS,
    STEPS_REQUESTED,
    STEPS_COMPLETED,
    N_FREE_DOFS,
    WALL_TIME,
    ITERATIONS_TOTAL,
    CUTS_TOTAL,
    FACTORIZATIONS_TOTAL,
    SADDLE_STEPS,
    LIMIT_POINTS_TOTAL,
    ELEMENT_TYPE,
    DOF_NAMES,
    ENERGY_PARTS,
    LOAD_NAME,
];

/// Series under `steps/` that belong to the common layout.
const COMMON_SERIES: [&str; 17] = [
    LOAD_FACTOR,
    TOTAL_ENERGY,
    RESIDUAL,
    ENERGY_CHANGE,
    ITERATIONS,
    LEVELS,
    CUTS,
    LIMIT_POINTS_CROSSED,
    SNAP_ENERGY,
    PATH_ERROR,
    FLOW_STEPS,
    FACTORIZATIONS,
    LOCAL_SOLVES,
    NEGATIVE_PIVOTS,
    FINAL_NEGATIVE_PIVOTS,
    ESCAPES,
    METHOD,
];

fn meta_of(v: &AttrValue) -> Option<Meta> {
    if let Some(s) = v.as_str() {
        return Some(Meta::Str(s.to_string()));
    }
    if let Some(i) = v.as_i64() {
        return Some(Meta::I64(i));
    }
    v.as_f64().map(Meta::F64)
}

/// Read scene `id` of an open file into a record; `fields`: also every
/// step's fields (else `fields` is empty).
pub(crate) fn read_record(
    r: &Reader<'_>,
    id: &str,
    fields: bool,
) -> Result<SceneRecord, StoreError> {
    let g = format!("{SCENES}/{id}");
    let layout = |reason: String| StoreError::Layout {
        path: r.shown.to_string(),
        scene: id.to_string(),
        reason,
    };
    let a = r.attrs(&g)?;
    let at = Attrs::new(&a, r.shown, id);
    let text = at.str(PARAMS)?;
    let spec: SceneSpec = serde_json::from_str(&text)
        .map_err(|e| layout(format!("its parameters do not parse as a scene ({e})")))?;
    let dof_names = list(&at.str(DOF_NAMES)?);
    let energy_parts = list(&at.str(ENERGY_PARTS)?);
    let load_name = at.str(LOAD_NAME)?;
    let element_type = ElementType::from_name(&at.str(ELEMENT_TYPE)?)
        .ok_or_else(|| layout("no valid element_type attribute".into()))?;
    let attrs = a
        .iter()
        .filter(|(k, _)| !COMMON_ATTRS.contains(&k.as_str()))
        .filter_map(|(k, v)| meta_of(v).map(|m| (k.clone(), m)))
        .collect::<std::collections::BTreeMap<_, _>>()
        .into_iter()
        .collect();
    let failure = read_failure(r, &g)?;
    let mut rec = SceneRecord {
        id: id.to_string(),
        spec,
        mesh: Mesh {
            nodes: Vec::new(),
            element_type,
            connectivity: Vec::new(),
        },
        dof_names,
        energy_parts,
        prescribed: Vec::new(),
        sets: Vec::new(),
        attrs,
        steps_requested: at.count(STEPS_REQUESTED)?,
        steps: Vec::new(),
        load: Series {
            name: load_name.clone(),
            unit: String::new(),
            doc: String::new(),
            values: Vec::new(),
        },
        measures: Vec::new(),
        fields: Vec::new(),
        limit_points: Vec::new(),
        warnings: list_lines(&at.str(WARNINGS)?),
        failure,
        n_free: at.count(N_FREE_DOFS)?,
        wall_time_s: at.f64(WALL_TIME)?,
    };
    if !r.exists(&format!("{g}/{MESH}")) {
        return Ok(rec);
    }
    let mesh = format!("{g}/{MESH}");
    let (nodes, _) = r.f64s(&format!("{mesh}/{NODES}"))?;
    let (conn, _) = r.u32s(&format!("{mesh}/{ELEMENTS}"))?;
    rec.mesh.nodes = nodes.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    rec.mesh.connectivity = conn;
    let (pres, _) = r.u32s(&format!("{mesh}/{PRESCRIBED}"))?;
    rec.prescribed = pres.chunks_exact(2).map(|c| (c[0], c[1] as u8)).collect();
    for name in r.datasets(&mesh)? {
        if [NODES, ELEMENTS, PRESCRIBED].contains(&name.as_str()) {
            continue;
        }
        let path = format!("{mesh}/{name}");
        let doc = attr_str(&r.attrs(&path)?, DEFINITION).unwrap_or_default();
        let (values, shape) = r.u32s(&path)?;
        rec.sets.push(IdSet {
            name,
            doc,
            values,
            width: shape.get(1).map_or(1, |&w| w as usize),
        });
    }
    let st = format!("{g}/{STEPS}");
    let f = |k: &str| r.f64s(&format!("{st}/{k}")).map(|x| x.0);
    let u = |k: &str| r.u32s(&format!("{st}/{k}")).map(|x| x.0);
    let (lf, energy, res, de) = (
        f(LOAD_FACTOR)?,
        f(TOTAL_ENERGY)?,
        f(RESIDUAL)?,
        f(ENERGY_CHANGE)?,
    );
    let (it, lv, cu, fa) = (u(ITERATIONS)?, u(LEVELS)?, u(CUTS)?, u(FACTORIZATIONS)?);
    let (np, fnp, es) = (u(NEGATIVE_PIVOTS)?, u(FINAL_NEGATIVE_PIVOTS)?, u(ESCAPES)?);
    let method = r.strings(&format!("{st}/{METHOD}"))?;
    // Files written before the local solves or the path control existed
    // have none of their series.
    let names = r.datasets(&st)?;
    let has = |k: &str| names.iter().any(|d| d == k);
    let opt_u = |k: &str| -> Result<Vec<u32>, StoreError> {
        if has(k) {
            u(k)
        } else {
            Ok(vec![0; lf.len()])
        }
    };
    let opt_f = |k: &str| -> Result<Vec<f64>, StoreError> {
        if has(k) {
            f(k)
        } else {
            Ok(vec![0.0; lf.len()])
        }
    };
    let local = opt_u(LOCAL_SOLVES)?;
    let (crossed, snap, perr, flow) = (
        opt_u(LIMIT_POINTS_CROSSED)?,
        opt_f(SNAP_ENERGY)?,
        opt_f(PATH_ERROR)?,
        opt_u(FLOW_STEPS)?,
    );
    rec.steps = (0..lf.len())
        .map(|k| StepStats {
            load_factor: lf[k],
            energy: energy[k],
            residual: res[k],
            energy_change: de[k],
            iterations: it[k] as usize,
            levels: lv[k] as usize,
            cuts: cu[k] as usize,
            limit_points: crossed[k] as usize,
            snap_energy: snap[k],
            path_error: perr[k],
            flow_steps: flow[k] as usize,
            factorizations: fa[k] as usize,
            local_solves: local.get(k).copied().unwrap_or(0) as usize,
            negative_pivots: np[k] as usize,
            final_negative_pivots: fnp[k] as usize,
            escapes: es[k] as usize,
            method: method.get(k).cloned().unwrap_or_default(),
        })
        .collect();
    for name in r.datasets(&st)? {
        if COMMON_SERIES.contains(&name.as_str()) {
            continue;
        }
        let path = format!("{st}/{name}");
        let da = r.attrs(&path)?;
        let s = Series {
            unit: attr_str(&da, UNITS).unwrap_or_default(),
            doc: attr_str(&da, DEFINITION).unwrap_or_default(),
            values: r.f64s(&path)?.0,
            name,
        };
        if s.name == load_name {
            rec.load = s;
        } else {
            rec.measures.push(s);
        }
    }
    rec.limit_points = read_limit_points(r, &g)?;
    if fields {
        rec.fields = (0..rec.steps.len())
            .map(|k| read_fields(r, &g, k, &rec))
            .collect::<Result<_, _>>()?;
    }
    Ok(rec)
}

/// The limit points of scene group `g` (none in files written before the
/// path control).
fn read_limit_points(r: &Reader<'_>, g: &str) -> Result<Vec<LimitPoint>, StoreError> {
    let t = format!("{g}/{LIMIT_POINTS}");
    if !r.exists(&t) {
        return Ok(Vec::new());
    }
    let f = |k: &str| r.f64s(&format!("{t}/{k}")).map(|x| x.0);
    let step = r.u32s(&format!("{t}/{STEP}"))?.0;
    let (before, at, released, moved) = (
        f("load_factor_before")?,
        f(LOAD_FACTOR)?,
        f("energy_released")?,
        f("largest_move")?,
    );
    let flow = r.u32s(&format!("{t}/{FLOW_STEPS}"))?.0;
    let method = r.strings(&format!("{t}/{METHOD}"))?;
    Ok((0..step.len())
        .map(|k| LimitPoint {
            step: step[k] as usize,
            load_factor_before: before[k],
            load_factor: at[k],
            energy_released: released[k],
            largest_move_um: moved[k],
            flow_steps: flow[k] as usize,
            method: method.get(k).cloned().unwrap_or_default(),
        })
        .collect())
}

fn list_lines(s: &str) -> Vec<String> {
    s.lines()
        .map(str::to_string)
        .filter(|x| !x.is_empty())
        .collect()
}

/// The fields of stored step `k` of the scene group `g`.
pub(crate) fn read_fields(
    r: &Reader<'_>,
    g: &str,
    k: usize,
    rec: &SceneRecord,
) -> Result<Fields, StoreError> {
    let fg = format!("{g}/{FIELDS}/{}", field_group(k));
    let n = rec.mesh.n_nodes();
    let d = rec.dof_names.len();
    let (uv, _) = r.f64s(&format!("{fg}/{DISPLACEMENT}"))?;
    let mut displacement = vec![0.0; n * d];
    for i in 0..n {
        displacement[d * i] = uv[2 * i];
        displacement[d * i + 1] = uv[2 * i + 1];
    }
    for (c, name) in rec.dof_names.iter().enumerate().skip(2) {
        let (v, _) = r.f64s(&format!("{fg}/{name}"))?;
        for i in 0..n {
            displacement[d * i + c] = v[i];
        }
    }
    let (reaction, _) = r.f64s(&format!("{fg}/{REACTION}"))?;
    let (energy, _) = r.f64s(&format!("{fg}/{ENERGY}"))?;
    let mut element = Vec::new();
    for name in r.datasets(&fg)? {
        if name == DISPLACEMENT
            || name == REACTION
            || name == ENERGY
            || rec.dof_names.contains(&name)
        {
            continue;
        }
        let path = format!("{fg}/{name}");
        element.push(ElementField {
            unit: attr_str(&r.attrs(&path)?, UNITS).unwrap_or_default(),
            values: r.f64s(&path)?.0,
            name,
        });
    }
    Ok(Fields {
        displacement,
        reaction,
        energy,
        element,
    })
}

fn read_failure(r: &Reader<'_>, g: &str) -> Result<Option<Failure>, StoreError> {
    let path = format!("{g}/{FAILURE}");
    if !r.exists(&path) {
        return Ok(None);
    }
    let a = r.attrs(&path)?;
    let scene = g.rsplit('/').next().unwrap_or(g);
    let at = Attrs::new(&a, r.shown, scene);
    let text = at.str(ERROR)?;
    if at.str(STAGE)? != "solve" {
        return Ok(Some(Failure::Build(text)));
    }
    let col = |x: &str| format!("{path}/{CAUSE}{x}");
    let methods = r.strings(&col("method"))?;
    let codes = r.strings(&col("failure"))?;
    let detail = r.f64s(&col("detail"))?.0;
    let lf = r.f64s(&col("load_factor"))?.0;
    let ex = r.u32s(&col("extrapolated"))?.0;
    let it = r.u32s(&col("iterations"))?.0;
    let res = r.f64s(&col("residual"))?.0;
    let de = r.f64s(&col("energy_change"))?.0;
    let np = r.u32s(&col("negative_pivots"))?.0;
    // Files before the unphysical cause have no reasons.
    let reasons = if r.exists(&col("reason")) {
        r.strings(&col("reason"))?
    } else {
        vec![String::new(); methods.len()]
    };
    let causes = (0..methods.len())
        .map(|k| Cause {
            method: methods[k].clone(),
            failure: if codes[k] == "unphysical" {
                LevelFailure::Unphysical(reasons[k].clone())
            } else {
                failure_from(&codes[k], detail[k], &text)
            },
            load_factor: lf[k],
            extrapolated: ex[k] != 0,
            iterations: it[k] as usize,
            residual: res[k],
            energy_change: de[k],
            negative_pivots: np[k] as usize,
        })
        .collect();
    Ok(Some(Failure::Solve(SolveFailure {
        step: at.count(STEP)?,
        steps: at.count(STEPS_ATTR)?,
        load_factor: at.f64(FAILED_LOAD_FACTOR)?,
        converged_load_factor: at.f64(CONVERGED_LOAD_FACTOR)?,
        smallest_increment: at.f64(SMALLEST_INCREMENT)?,
        causes,
        residual_history: r.f64s(&format!("{path}/{RESIDUAL_HISTORY}"))?.0,
    })))
}
