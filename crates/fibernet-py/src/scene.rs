//! `Scene`: a validated scene of any kind, from a scene file's text, a
//! dictionary (as JSON) or a network in the JSON format; changed by dotted
//! keys as a sweep axis changes it; solved into a result file.

use std::path::PathBuf;
use std::sync::Mutex;

use fibernet_core::params::NetworkSpec;
use fibernet_core::scene::SceneSpec;
use fibernet_core::solve::StepRecord;
use fibernet_store::record::FieldPrecision;
use fibernet_store::write::FileMeta;
use fibernet_sweep::single::run_to_file_until;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert;

/// A scene: what a scene file describes, validated.
#[pyclass(module = "fibernet._fibernet", frozen)]
pub struct Scene {
    spec: SceneSpec,
    /// The table it was read from (absent for a JSON network): what
    /// `with_changes` changes.
    table: Option<toml::Table>,
    id: String,
}

/// `spec` validated, or the `ValueError` that names the field and the rule.
fn checked(spec: SceneSpec) -> PyResult<SceneSpec> {
    spec.validate().map_err(convert::invalid)?;
    Ok(spec)
}

/// A scene's id: its `name`, else `fallback`, else `scene`.
fn id_of(spec: &SceneSpec, fallback: Option<String>) -> String {
    spec.name()
        .map(str::to_string)
        .or(fallback)
        .unwrap_or_else(|| "scene".into())
}

/// What the progress callback is given for a converged step (`step` from 1).
fn step_dict<'py>(
    py: Python<'py>,
    r: &StepRecord,
    spec: &SceneSpec,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let load = spec.load_path();
    d.set_item("step", r.step)?;
    d.set_item("steps", spec.n_steps())?;
    d.set_item("load_factor", r.load_factor)?;
    d.set_item("load_name", load.name)?;
    d.set_item("load", load.at(r.load_factor))?;
    d.set_item("method", r.method.to_string())?;
    d.set_item("iterations", r.counts.iterations)?;
    d.set_item("residual", r.residual)?;
    d.set_item("energy_pn_um", r.energy)?;
    d.set_item("negative_pivots", r.negative_pivots)?;
    Ok(d)
}

#[pymethods]
impl Scene {
    /// A scene from the text of a scene file (TOML); `fallback_id` names it
    /// when it has no `name` (the file's stem).
    #[staticmethod]
    #[pyo3(signature = (text, fallback_id=None))]
    fn from_toml_str(text: &str, fallback_id: Option<String>) -> PyResult<Self> {
        if text.trim_start().starts_with('{') {
            return Err(PyValueError::new_err(
                "this is JSON, not a scene file (TOML): a network in the JSON format is read with Scene.from_network_json",
            ));
        }
        // Parsed as text for the parser's messages with line numbers, and
        // kept as a table for `with_changes`.
        let spec = checked(SceneSpec::from_toml(text).map_err(convert::invalid)?)?;
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| PyValueError::new_err(format!("scene file: {e}")))?;
        Ok(Scene {
            id: id_of(&spec, fallback_id),
            spec,
            table: Some(table),
        })
    }

    /// A scene from a dictionary of its tables (nested dictionaries, as a
    /// scene file nests them).
    #[staticmethod]
    fn from_dict(tables: &Bound<'_, PyDict>) -> PyResult<Self> {
        let toml::Value::Table(table) = convert::toml_value("", tables.as_any())? else {
            unreachable!("a dict converts to a table")
        };
        Self::from_table(table, None)
    }

    /// A network in the JSON format (nodes, elements, material, loads,
    /// steps); `fallback_id` names it.
    #[staticmethod]
    #[pyo3(signature = (text, fallback_id=None))]
    fn from_network_json(text: &str, fallback_id: Option<String>) -> PyResult<Self> {
        let spec = NetworkSpec::from_json(text).map_err(convert::invalid)?;
        let spec = checked(SceneSpec::Network(Box::new(spec)))?;
        Ok(Scene {
            id: fallback_id.unwrap_or_else(|| "network".into()),
            spec,
            table: None,
        })
    }

    /// The same scene with the values of `changes` (a dictionary of dotted
    /// keys, `{"network.n_el": 2}`) set, validated again.
    fn with_changes(&self, changes: &Bound<'_, PyDict>) -> PyResult<Self> {
        let Some(table) = &self.table else {
            return Err(PyValueError::new_err(
                "a network given in the JSON format has no dotted keys to change; edit its JSON",
            ));
        };
        let mut table = table.clone();
        for (k, v) in changes.iter() {
            let key: String = k.extract()?;
            let value = convert::toml_value(&key, &v)?;
            fibernet_sweep::axes::set_path(&mut table, &key, value)
                .map_err(|e| PyValueError::new_err(format!("{key}: {e}")))?;
        }
        Self::from_table(table, Some(self.id.clone()))
    }

    /// The same scene with its sheet's `mu` (a `neo_hookean` scene) or its
    /// far field's `mu` (a cell scene with `[far_field]`) taken from the
    /// small-strain shear modulus `G0` of the shear ensemble at
    /// `concentration_mg_ml` in the analysed result file `results` (what
    /// `fibernet run --mu-from` does).
    fn with_mu_from(&self, results: PathBuf, concentration_mg_ml: f64) -> PyResult<Self> {
        let mut spec = self.spec.clone();
        fibernet_sweep::mu_from::set_mu_from(&mut spec, &results, concentration_mg_ml)
            .map_err(convert::sweep)?;
        Ok(Scene {
            spec: checked(spec)?,
            // The table no longer describes the scene; changes start again
            // from a file or a dictionary.
            table: None,
            id: self.id.clone(),
        })
    }

    /// A JSON network scene's network in the JSON format (`None` for
    /// other kinds): what pickling keeps of it.
    fn network_json(&self) -> PyResult<Option<String>> {
        match &self.spec {
            SceneSpec::Network(n) => serde_json::to_string(&**n)
                .map(Some)
                .map_err(|e| PyValueError::new_err(e.to_string())),
            _ => Ok(None),
        }
    }

    /// The scene kind (`cell`, `stretch`, `shear`, `fiber`, `neo_hookean`, `network`).
    #[getter]
    fn kind(&self) -> String {
        self.spec.kind().to_string()
    }

    /// The scene's id: its `name`, else the file's stem.
    #[getter]
    fn id(&self) -> String {
        self.id.clone()
    }

    /// The number of output steps.
    #[getter]
    fn n_steps(&self) -> usize {
        self.spec.n_steps()
    }

    /// What the load factor of a step means: `(name, unit)`.
    #[getter]
    fn load(&self) -> (String, String) {
        let l = self.spec.load_path();
        (l.name.to_string(), l.unit.to_string())
    }

    /// The scene with every default filled in, as JSON (what the result
    /// file stores as its configuration).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.spec).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The table the scene was read from (with its changes), as TOML
    /// (`None` for a JSON network).
    fn to_toml(&self) -> PyResult<Option<String>> {
        self.table
            .as_ref()
            .map(|t| toml::to_string(t).map_err(|e| PyValueError::new_err(e.to_string())))
            .transpose()
    }

    /// Build and solve into the result file `path` (the file `fibernet run`
    /// writes, with its XDMF `.xmf` beside it), the GIL released. `on_step` is
    /// called with a dictionary per converged step; Python's signals are
    /// checked after each: Ctrl-C ends the path there, the converged steps
    /// written, and raises `KeyboardInterrupt`. Returns a summary.
    #[pyo3(signature = (path, on_step=None, max_memory_gb=8.0, command=String::new()))]
    fn solve_to<'py>(
        &self,
        py: Python<'py>,
        path: PathBuf,
        on_step: Option<Py<PyAny>>,
        max_memory_gb: f64,
        command: String,
    ) -> PyResult<Bound<'py, PyDict>> {
        fibernet_sweep::limits::max_memory_gb("max_memory_gb", max_memory_gb)
            .map_err(PyValueError::new_err)?;
        fibernet_sweep::limits::output("path", &path)
            .map_err(pyo3::exceptions::PyOSError::new_err)?;
        self.spec
            .check_size(max_memory_gb)
            .map_err(convert::invalid)?;
        let meta = FileMeta {
            command,
            config_json: serde_json::to_string(&self.spec)
                .map_err(|e| PyValueError::new_err(e.to_string()))?,
        };
        let (spec, id) = (&self.spec, self.id.as_str());
        let raised: Mutex<Option<PyErr>> = Mutex::new(None);
        // Nothing panics while holding the lock; a poisoned one is used as is.
        let lock = || raised.lock().unwrap_or_else(|e| e.into_inner());
        let keep = |e: PyErr| {
            lock().get_or_insert(e);
        };
        let result = py.detach(|| {
            let mut seen = |r: &StepRecord| {
                if let Some(cb) = &on_step {
                    Python::attach(|py| {
                        if let Err(e) = step_dict(py, r, spec).and_then(|d| cb.call1(py, (d,))) {
                            keep(e);
                        }
                    });
                }
            };
            let mut stop = || {
                Python::attach(|py| {
                    if let Err(e) = py.check_signals() {
                        keep(e);
                    }
                });
                lock().is_some()
            };
            run_to_file_until(
                id,
                spec,
                &path,
                &meta,
                FieldPrecision::F64,
                &mut seen,
                &mut stop,
            )
        });
        let rec = result.map_err(convert::sweep)?;
        if let Some(e) = raised.into_inner().unwrap_or_else(|e| e.into_inner()) {
            // The file holds the converged steps; the Python half opens it.
            return Err(e);
        }
        let d = PyDict::new(py);
        d.set_item("steps", rec.steps.len())?;
        d.set_item("steps_requested", rec.steps_requested)?;
        d.set_item("failure", rec.failure.as_ref().map(|f| f.to_string()))?;
        d.set_item("warnings", rec.warnings.clone())?;
        d.set_item("n_free", rec.n_free)?;
        d.set_item("n_elements", rec.mesh.n_elements())?;
        d.set_item("wall_time_s", rec.wall_time_s)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let (name, unit) = self.load();
        format!(
            "Scene(kind='{}', id='{}', steps={}, load='{}'{})",
            self.spec.kind(),
            self.id,
            self.spec.n_steps(),
            name,
            if unit.is_empty() {
                String::new()
            } else {
                format!(" [{unit}]")
            }
        )
    }
}

impl Scene {
    /// A scene from a table (a scene file's or a dictionary's), validated.
    fn from_table(table: toml::Table, fallback_id: Option<String>) -> PyResult<Self> {
        let spec = checked(SceneSpec::from_table(table.clone()).map_err(convert::invalid)?)?;
        Ok(Scene {
            id: id_of(&spec, fallback_id),
            spec,
            table: Some(table),
        })
    }
}
