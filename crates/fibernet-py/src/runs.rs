//! Sweeps and `reproduce` from Python: the command line's own library
//! calls (`fibernet_sweep::schedule::run_sweep`,
//! `fibernet_sweep::reproduce::reproduce`), resumable as they are, the GIL
//! released while they run.

use std::path::PathBuf;

use fibernet_store::write::FileMeta;
use fibernet_sweep::plan::SweepSpec;
use fibernet_sweep::reproduce::Reproduce;
use fibernet_sweep::schedule::{run_sweep, RunOptions};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert;

fn check(jobs: usize, max_memory_gb: f64) -> PyResult<()> {
    if jobs == 0 {
        return Err(PyValueError::new_err("jobs must be >= 1, got 0"));
    }
    if !(max_memory_gb.is_finite() && max_memory_gb > 0.0) {
        return Err(PyValueError::new_err(format!(
            "max_memory_gb must be a positive finite number, got {max_memory_gb}"
        )));
    }
    Ok(())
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
#[pyo3(signature = (sweep_toml, out, jobs, quiet=true, max_memory_gb=8.0, only=None, command=String::new()))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    sweep_toml: &str,
    out: PathBuf,
    jobs: usize,
    quiet: bool,
    max_memory_gb: f64,
    only: Option<String>,
    command: String,
) -> PyResult<Bound<'py, PyDict>> {
    check(jobs, max_memory_gb)?;
    let spec = SweepSpec::from_toml(sweep_toml).map_err(convert::sweep)?;
    let meta = FileMeta {
        command,
        config_json: spec.canonical_json(),
    };
    let opts = RunOptions {
        jobs,
        shard: None,
        quiet,
        max_memory_gb,
        smallest_first: false,
        only,
    };
    let s = py
        .detach(|| run_sweep(&spec, &out, opts, &meta))
        .map_err(convert::sweep)?;
    let d = PyDict::new(py);
    d.set_item("name", spec.name())?;
    d.set_item("total", s.total)?;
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
/// `out` (`None`: `reproduce-<sweep name>`); a summary with the claims
/// (as JSON objects).
#[pyfunction]
#[pyo3(signature = (sweep_toml, out, jobs, quiet=true, max_memory_gb=8.0, include_saddles=false, beside=None, command=String::new()))]
#[allow(clippy::too_many_arguments)]
pub fn reproduce<'py>(
    py: Python<'py>,
    sweep_toml: &str,
    out: Option<PathBuf>,
    jobs: usize,
    quiet: bool,
    max_memory_gb: f64,
    include_saddles: bool,
    beside: Option<PathBuf>,
    command: String,
) -> PyResult<Bound<'py, PyDict>> {
    check(jobs, max_memory_gb)?;
    let r = Reproduce {
        sweep_toml,
        out: out.as_deref(),
        jobs,
        max_memory_gb,
        include_saddles,
        beside: beside.as_deref(),
        quiet,
        command,
    };
    let done = py
        .detach(|| fibernet_sweep::reproduce::reproduce(&r, &mut |_| {}))
        .map_err(convert::sweep)?;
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
    d.set_item(
        "claims_json",
        serde_json::to_string(&done.claims).map_err(|e| PyValueError::new_err(e.to_string()))?,
    )?;
    d.set_item("wall_time_s", done.seconds)?;
    Ok(d)
}
