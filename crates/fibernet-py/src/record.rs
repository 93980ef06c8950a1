//! Reading result files: a scene's record (mesh, per-step statistics,
//! measures, attributes, warnings, failure) and the fields of one step as
//! numpy arrays (each a `Vec` handed to numpy, no copy), and the analysis
//! of `fibernet analyze` on a scene (as JSON, the Python half makes arrays).

use std::path::{Path, PathBuf};

use fibernet_analysis::analysis::Options;
use fibernet_analysis::file::{analyze_record, KindAnalysis};
use fibernet_core::record::SceneRecord;
use fibernet_core::scene::Meta;
use fibernet_store::ResultFile;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyIndexError, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert;

fn open(path: &Path) -> PyResult<ResultFile> {
    ResultFile::open(path).map_err(convert::store)
}

/// The ids of the scenes in the result file at `path`.
#[pyfunction]
pub fn scene_ids(path: PathBuf) -> PyResult<Vec<String>> {
    open(&path)?.scene_ids().map_err(convert::store)
}

/// The record of scene `id` in the file at `path` (without its fields:
/// `Record.fields(k)` reads one step's).
#[pyfunction]
pub fn read(path: PathBuf, id: String) -> PyResult<Record> {
    let f = open(&path)?;
    let ids = f.scene_ids().map_err(convert::store)?;
    if !ids.contains(&id) {
        return Err(PyKeyError::new_err(format!(
            "{}: no scene {id:?}; the file holds {ids:?}",
            path.display()
        )));
    }
    let rec = f.record(&id, false).map_err(convert::store)?;
    Ok(Record { path, rec })
}

/// A 2-D array from row-major `values` with `width` columns.
fn matrix<'py>(py: Python<'py>, values: Vec<f64>, width: usize) -> PyResult<Bound<'py, PyAny>> {
    let rows = values.len() / width.max(1);
    Ok(PyArray1::from_vec(py, values)
        .reshape([rows, width])?
        .into_any())
}

/// One scene of a result file.
#[pyclass(module = "fibernet._fibernet", frozen)]
pub struct Record {
    path: PathBuf,
    rec: SceneRecord,
}

#[pymethods]
impl Record {
    /// The scene's id.
    #[getter]
    fn id(&self) -> String {
        self.rec.id.clone()
    }

    /// The file it was read from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The scene kind.
    #[getter]
    fn kind(&self) -> String {
        self.rec.spec.kind().to_string()
    }

    /// The scene's configuration (every default filled in), as JSON.
    fn spec_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.rec.spec).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Node positions, um: `(n_nodes, 2)` float64.
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self.rec.mesh.nodes.iter().flatten().copied().collect();
        matrix(py, flat, 2)
    }

    /// Element connectivity: `(n_elements, arity)` uint32 node ids.
    fn elements<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let arity = self.rec.mesh.element_type.arity();
        let rows = self.rec.mesh.connectivity.len() / arity.max(1);
        Ok(PyArray1::from_vec(py, self.rec.mesh.connectivity.clone())
            .reshape([rows, arity])?
            .into_any())
    }

    /// The element type (`beam2`, `tri3`, `tri6`).
    #[getter]
    fn element_type(&self) -> String {
        self.rec.mesh.element_type.name().to_string()
    }

    /// The DOF names of a node (`ux`, `uy`, `theta` for beams).
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.rec.dof_names.clone()
    }

    /// The energy parts of an element (`stretch`, `bend`, `shear`).
    #[getter]
    fn energy_parts(&self) -> Vec<String> {
        self.rec.energy_parts.clone()
    }

    /// Per-step statistics and measures, one array per column: the load
    /// (under its name), the solver's statistics and the kind's measures.
    fn steps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let s = &self.rec.steps;
        let f = |g: fn(&fibernet_core::record::StepStats) -> f64| -> Vec<f64> {
            s.iter().map(g).collect()
        };
        let n = |g: fn(&fibernet_core::record::StepStats) -> usize| -> Vec<i64> {
            s.iter().map(|x| g(x) as i64).collect()
        };
        d.set_item("load_factor", PyArray1::from_vec(py, f(|x| x.load_factor)))?;
        d.set_item(
            &self.rec.load.name,
            PyArray1::from_vec(py, self.rec.load.values.clone()),
        )?;
        d.set_item("energy_pn_um", PyArray1::from_vec(py, f(|x| x.energy)))?;
        d.set_item("residual", PyArray1::from_vec(py, f(|x| x.residual)))?;
        d.set_item(
            "energy_change_pn_um",
            PyArray1::from_vec(py, f(|x| x.energy_change)),
        )?;
        d.set_item(
            "snap_energy_pn_um",
            PyArray1::from_vec(py, f(|x| x.snap_energy)),
        )?;
        d.set_item("path_error", PyArray1::from_vec(py, f(|x| x.path_error)))?;
        for (name, v) in [
            ("iterations", n(|x| x.iterations)),
            ("levels", n(|x| x.levels)),
            ("cuts", n(|x| x.cuts)),
            ("limit_points", n(|x| x.limit_points)),
            ("flow_steps", n(|x| x.flow_steps)),
            ("factorizations", n(|x| x.factorizations)),
            ("local_solves", n(|x| x.local_solves)),
            ("negative_pivots", n(|x| x.negative_pivots)),
            ("final_negative_pivots", n(|x| x.final_negative_pivots)),
            ("escapes", n(|x| x.escapes)),
        ] {
            d.set_item(name, PyArray1::from_vec(py, v))?;
        }
        d.set_item(
            "method",
            s.iter().map(|x| x.method.clone()).collect::<Vec<_>>(),
        )?;
        for m in &self.rec.measures {
            d.set_item(&m.name, PyArray1::from_vec(py, m.values.clone()))?;
        }
        Ok(d)
    }

    /// Units of the load and the measures: `{name: unit}`.
    fn units(&self) -> std::collections::BTreeMap<String, String> {
        std::iter::once((self.rec.load.name.clone(), self.rec.load.unit.clone()))
            .chain(
                self.rec
                    .measures
                    .iter()
                    .map(|m| (m.name.clone(), m.unit.clone())),
            )
            .collect()
    }

    /// The scene's attributes: `{name: float | int | str}`.
    fn attrs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.rec.attrs {
            match v {
                Meta::F64(x) => d.set_item(k, *x)?,
                Meta::I64(x) => d.set_item(k, *x)?,
                Meta::Str(x) => d.set_item(k, x)?,
            }
        }
        Ok(d)
    }

    /// The named node and element sets of the mesh: `{name: uint32 array}`.
    fn sets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for s in &self.rec.sets {
            let a = PyArray1::from_vec(py, s.values.clone());
            if s.width > 1 {
                d.set_item(&s.name, a.reshape([s.values.len() / s.width, s.width])?)?;
            } else {
                d.set_item(&s.name, a)?;
            }
        }
        Ok(d)
    }

    /// The scene's warnings (the boundary check, saddles, ...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.rec.warnings.clone()
    }

    /// Why the path stopped (`None`: every step converged).
    #[getter]
    fn failure(&self) -> Option<String> {
        self.rec.failure.as_ref().map(|f| f.to_string())
    }

    /// The short code of each failed attempt (`interrupted`,
    /// `max_iterations`, ...; empty without a failure).
    #[getter]
    fn failure_causes(&self) -> Vec<String> {
        match &self.rec.failure {
            Some(fibernet_core::record::Failure::Solve(f)) => f
                .causes
                .iter()
                .map(|c| c.failure.code().to_string())
                .collect(),
            Some(fibernet_core::record::Failure::Build(_)) => vec!["build".into()],
            None => Vec::new(),
        }
    }

    /// Output steps asked for.
    #[getter]
    fn steps_requested(&self) -> usize {
        self.rec.steps_requested
    }

    /// Steps stored (converged).
    fn __len__(&self) -> usize {
        self.rec.steps.len()
    }

    /// Free DOFs.
    #[getter]
    fn n_free(&self) -> usize {
        self.rec.n_free
    }

    /// Wall time of the solve, s.
    #[getter]
    fn wall_time_s(&self) -> f64 {
        self.rec.wall_time_s
    }

    /// The fields of stored step `k` (0-based; negative from the end):
    /// `displacement` and `reaction` `(n_nodes, dofs per node)` (um, rad;
    /// pN, pN um), `energy` `(n_elements, parts)` pN um, and each element
    /// field by its name (`axial_strain`, `local_rotation`, ...).
    fn fields<'py>(&self, py: Python<'py>, k: isize) -> PyResult<Bound<'py, PyDict>> {
        let n = self.rec.steps.len() as isize;
        let i = if k < 0 { n + k } else { k };
        if !(0..n).contains(&i) {
            return Err(PyIndexError::new_err(format!(
                "step {k} of a scene with {n} stored steps"
            )));
        }
        let f = open(&self.path)?;
        let fields = f
            .step_fields(&self.rec, i as usize)
            .map_err(convert::store)?;
        let d = PyDict::new(py);
        let per_node = self.rec.dof_names.len();
        d.set_item("displacement", matrix(py, fields.displacement, per_node)?)?;
        d.set_item("reaction", matrix(py, fields.reaction, per_node)?)?;
        d.set_item(
            "energy",
            matrix(py, fields.energy, self.rec.energy_parts.len())?,
        )?;
        for e in fields.element {
            d.set_item(&e.name, PyArray1::from_vec(py, e.values))?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Record(id='{}', kind='{}', steps={}/{}, nodes={}, elements={}{}, file='{}')",
            self.rec.id,
            self.rec.spec.kind(),
            self.rec.steps.len(),
            self.rec.steps_requested,
            self.rec.mesh.n_nodes(),
            self.rec.mesh.n_elements(),
            if self.rec.failure.is_some() {
                ", failed"
            } else {
                ""
            },
            self.path.display()
        )
    }
}

/// The analysis options of `fibernet analyze` with their defaults.
#[pyfunction]
pub fn default_options<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    Ok(pythonize::pythonize(py, &Options::default())?)
}

/// `user` (a dictionary, any part) over the defaults of `T`, refusing
/// unknown keys, as `T`.
fn overlaid<T>(py: Python<'_>, user: Option<&Bound<'_, PyDict>>, what: &str) -> PyResult<T>
where
    T: Default + serde::Serialize + serde::de::DeserializeOwned,
{
    let base = pythonize::pythonize(py, &T::default())?;
    let base = base.cast::<PyDict>()?;
    if let Some(u) = user {
        convert::overlay(base, u, what, "")?;
    }
    pythonize::depythonize::<T>(base.as_any())
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

/// The analysis of scene `id` in the file at `path` by `fibernet analyze`'s
/// code with `options` (any part of the options, the rest default, each
/// checked), as a dictionary tagged `analysis_kind` (`cell`, `box`,
/// `fiber`, `sheet`) and `used` (how `fibernet analyze` uses the scene:
/// `pooled`, `truncated`, or `excluded: why`), or `None` for a scene
/// without steps or without a measure (`network`).
#[pyfunction]
#[pyo3(signature = (path, id, options=None))]
pub fn analyze<'py>(
    py: Python<'py>,
    path: PathBuf,
    id: String,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let o: Options = overlaid(py, options, "analysis option")?;
    o.validate().map_err(convert::analysis)?;
    let (analysis, used) = py.detach(|| -> PyResult<_> {
        let rec = open(&path)?.record(&id, true).map_err(convert::store)?;
        let used = match fibernet_analysis::file::use_of(&rec, &o) {
            fibernet_analysis::file::Use::Excluded(why) => format!("excluded: {why}"),
            u => u.label().to_string(),
        };
        let a = analyze_record(&rec, &o).map_err(convert::analysis)?;
        Ok((a, used))
    })?;
    let Some(a) = analysis else {
        return Ok(None);
    };
    let (kind, value) = match a {
        KindAnalysis::Cell(c) => ("cell", pythonize::pythonize(py, &*c)?),
        KindAnalysis::Box(b) => ("box", pythonize::pythonize(py, &b)?),
        KindAnalysis::Fiber(f) => ("fiber", pythonize::pythonize(py, &f)?),
        KindAnalysis::Sheet(s) => ("sheet", pythonize::pythonize(py, &*s)?),
    };
    let d = value.cast::<PyDict>()?;
    d.set_item("analysis_kind", kind)?;
    d.set_item("used", used)?;
    Ok(Some(value))
}

/// Write the XDMF description beside the result file at `path` (what
/// `fibernet run` writes; ParaView opens it).
#[pyfunction]
pub fn write_xdmf(path: PathBuf) -> PyResult<PathBuf> {
    fibernet_store::xdmf::write_beside(&path).map_err(convert::store)?;
    Ok(fibernet_store::xdmf::path_for(&path))
}

/// The zone of a ring profile (`rings`: the rings of one step, as the
/// analysis gives them) under a zone rule (`rule`: `measure`, `threshold`,
/// `end`, any part, the rest default) with `r0_um` um, by the studies'
/// code, as a dictionary; `None` when the first ring is not above the
/// threshold.
#[pyfunction]
#[pyo3(signature = (rings, r0_um, rule=None))]
pub fn zone_by<'py>(
    py: Python<'py>,
    rings: &Bound<'py, PyAny>,
    r0_um: f64,
    rule: Option<&Bound<'py, PyDict>>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    use fibernet_analysis::rings::Ring;
    use fibernet_analysis::zone::{zone_by, ZoneRule};
    if !(r0_um.is_finite() && r0_um > 0.0) {
        return Err(PyValueError::new_err(format!(
            "r0_um must be a positive finite number, got {r0_um}"
        )));
    }
    let rings: Vec<Ring> =
        pythonize::depythonize(rings).map_err(|e| PyValueError::new_err(format!("rings: {e}")))?;
    let rule: ZoneRule = overlaid(py, rule, "zone rule")?;
    rule.validate().map_err(convert::analysis)?;
    zone_by(&rings, r0_um, &rule)
        .map(|z| pythonize::pythonize(py, &z).map_err(PyErr::from))
        .transpose()
}
