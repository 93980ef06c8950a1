//! Sweeps and `reproduce` from Python: the command line's own library
//! calls (`fibernet_sweep::schedule::run_sweep`,
//! `fibernet_sweep::reproduce::reproduce`), resumable as they are. They run
//! on a thread of their own while the calling thread, the GIL released,
//! checks Python's signals every 50 ms: Ctrl-C starts no further scene
//! (those being solved finish and are written), then raises
//! `KeyboardInterrupt`; a rerun resumes. `on_scene`, a callable, receives a
//! dictionary as each scene's solve ends (on the scene's thread, the GIL
//! taken): progress in a notebook, or a stop (an exception it raises starts
//! no further scene and is raised when the run ends).

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use fibernet_store::write::FileMeta;
use fibernet_sweep::plan::{Shard, SweepSpec};
use fibernet_sweep::reproduce::Reproduce;
use fibernet_sweep::schedule::{run_sweep, RunOptions, SceneDone, SceneHook};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert;

/// `jobs` and `max_memory_gb` by the command line's rules, named as Python
/// spells them.
fn check(jobs: Option<usize>, max_memory_gb: f64) -> PyResult<usize> {
    fibernet_sweep::limits::max_memory_gb("max_memory_gb", max_memory_gb)
        .map_err(PyValueError::new_err)?;
    fibernet_sweep::limits::jobs("jobs", jobs).map_err(PyValueError::new_err)
}

/// Run `f` (given the stop flag) on a thread of its own, checking Python's
/// signals meanwhile; the result and the signal's exception, if one came.
fn interruptible<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(Arc<AtomicBool>) -> T + Send,
) -> PyResult<(T, Option<PyErr>)> {
    let stop = Arc::new(AtomicBool::new(false));
    let mut signal: Option<PyErr> = None;
    let joined = py.detach(|| {
        std::thread::scope(|s| {
            let flag = stop.clone();
            let h = s.spawn(move || f(flag));
            while !h.is_finished() {
                std::thread::sleep(Duration::from_millis(50));
                if signal.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        stop.store(true, Ordering::Relaxed);
                        signal = Some(e);
                    }
                }
            }
            h.join()
        })
    });
    let out = joined.map_err(|_| PyRuntimeError::new_err("the sweep's thread panicked"))?;
    Ok((out, signal))
}

/// The first exception an `on_scene` callable raised.
type HookError = Arc<Mutex<Option<PyErr>>>;

/// The sweep's hook calling `on_scene` with a dictionary of the scene
/// (`id`, `status`, `steps`, `steps_requested`, `wall_time_s`, `finished`,
/// `to_solve`); an exception it raises sets `stop` and is kept in `error`,
/// and the callable is not called again.
fn scene_hook(
    on_scene: Option<Py<PyAny>>,
    stop: Arc<AtomicBool>,
    error: HookError,
) -> Option<SceneHook> {
    let f = on_scene?;
    Some(SceneHook(Arc::new(move |d: &SceneDone<'_>| {
        // Once the callable raised, it is not called again (scenes that
        // were being solved on other workers still finish and are written).
        if error.lock().unwrap_or_else(|p| p.into_inner()).is_some() {
            return;
        }
        Python::attach(|py| {
            let call = || -> PyResult<()> {
                let x = PyDict::new(py);
                x.set_item("id", d.id)?;
                x.set_item("status", d.status.as_str())?;
                x.set_item("steps", d.steps)?;
                x.set_item("steps_requested", d.steps_requested)?;
                x.set_item("wall_time_s", d.wall_time_s)?;
                x.set_item("finished", d.finished)?;
                x.set_item("to_solve", d.to_solve)?;
                f.call1(py, (x,))?;
                Ok(())
            };
            if let Err(e) = call() {
                stop.store(true, Ordering::Relaxed);
                let mut slot = error.lock().unwrap_or_else(|p| p.into_inner());
                slot.get_or_insert(e);
            }
        })
    })))
}

/// The run's outcome as Python sees it: the signal's exception first, then
/// the `on_scene` callable's.
fn raised(signal: Option<PyErr>, error: &HookError) -> Option<PyErr> {
    signal.or_else(|| error.lock().unwrap_or_else(|p| p.into_inner()).take())
}

/// The preset names of `reproduce`.
#[pyfunction]
pub fn presets() -> Vec<&'static str> {
    fibernet_sweep::presets::NAMES.to_vec()
}

/// The sweep file text of preset `name`.
#[pyfunction]
pub fn preset_text(name: &str) -> PyResult<String> {
    fibernet_sweep::presets::text(name)
        .map(str::to_string)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "preset must be one of {:?}, got {name:?}",
                fibernet_sweep::presets::NAMES
            ))
        })
}

/// Run the sweep file text `sweep_toml` into the result file `out`
/// (resumed where it holds complete scenes); a summary.
#[pyfunction]
#[pyo3(signature = (sweep_toml, out, jobs=None, quiet=true, max_memory_gb=8.0, only=None, shard=None, smallest_first=false, command=String::new(), on_scene=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    sweep_toml: &str,
    out: PathBuf,
    jobs: Option<usize>,
    quiet: bool,
    max_memory_gb: f64,
    only: Option<String>,
    shard: Option<String>,
    smallest_first: bool,
    command: String,
    on_scene: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let jobs = check(jobs, max_memory_gb)?;
    fibernet_sweep::limits::output("out", &out).map_err(pyo3::exceptions::PyOSError::new_err)?;
    let shard: Option<Shard> = shard
        .map(|s| {
            s.parse()
                .map_err(|e: String| PyValueError::new_err(format!("shard: {e}")))
        })
        .transpose()?;
    let spec = SweepSpec::from_toml(sweep_toml).map_err(convert::sweep)?;
    let meta = FileMeta {
        command,
        config_json: spec.canonical_json(),
    };
    let error = HookError::default();
    let (s, signal) = interruptible(py, |stop| {
        let opts = RunOptions {
            jobs,
            shard,
            quiet,
            max_memory_gb,
            smallest_first,
            only,
            on_scene: scene_hook(on_scene, stop.clone(), error.clone()),
            stop: Some(stop),
        };
        run_sweep(&spec, &out, opts, &meta)
    })?;
    let s = s.map_err(convert::sweep)?;
    if let Some(e) = raised(signal, &error) {
        return Err(e);
    }
    let d = PyDict::new(py);
    d.set_item("name", spec.name())?;
    d.set_item("total", s.total)?;
    d.set_item("selected", s.selected)?;
    d.set_item("completed", s.completed)?;
    d.set_item("skipped", s.skipped)?;
    d.set_item("redone", s.redone)?;
    d.set_item(
        "failed",
        s.failed
            .iter()
            .map(|(id, e)| (id.clone(), e.to_string()))
            .collect::<Vec<_>>(),
    )?;
    d.set_item("wall_time_s", s.wall_time_s)?;
    d.set_item("path", out)?;
    Ok(d)
}

/// `fibernet reproduce` on the sweep text `sweep_toml` into the folder
/// `out` (`None`: `reproduce-<sweep name>`); a summary with the claims.
#[pyfunction]
#[pyo3(signature = (sweep_toml, out=None, jobs=None, quiet=true, max_memory_gb=8.0, include_saddles=false, beside=None, command=String::new(), on_scene=None))]
#[allow(clippy::too_many_arguments)]
pub fn reproduce<'py>(
    py: Python<'py>,
    sweep_toml: &str,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    quiet: bool,
    max_memory_gb: f64,
    include_saddles: bool,
    beside: Option<PathBuf>,
    command: String,
    on_scene: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let jobs = check(jobs, max_memory_gb)?;
    let error = HookError::default();
    let (done, signal) = interruptible(py, |stop| {
        let r = Reproduce {
            sweep_toml,
            out: out.as_deref(),
            jobs,
            max_memory_gb,
            include_saddles,
            beside: beside.as_deref(),
            quiet,
            command,
            on_scene: scene_hook(on_scene, stop.clone(), error.clone()),
            stop: Some(stop),
        };
        fibernet_sweep::reproduce::reproduce(&r, &mut |_| {})
    })?;
    if let Some(e) = raised(signal, &error) {
        return Err(e);
    }
    let done = done.map_err(convert::sweep)?;
    let d = PyDict::new(py);
    d.set_item("out", done.out.clone())?;
    d.set_item("results", done.results.clone())?;
    d.set_item("total", done.summary.total)?;
    d.set_item("completed", done.summary.completed)?;
    d.set_item("skipped", done.summary.skipped)?;
    d.set_item(
        "failed",
        done.summary
            .failed
            .iter()
            .map(|(id, e)| (id.clone(), e.to_string()))
            .collect::<Vec<_>>(),
    )?;
    d.set_item("figures", done.figures.clone())?;
    d.set_item("exceptions", done.exceptions.clone())?;
    d.set_item("claims", pythonize::pythonize(py, &done.claims)?)?;
    d.set_item("wall_time_s", done.seconds)?;
    Ok(d)
}
