//! Errors and values across the boundary: a library error becomes a
//! `ValueError` (bad input: it names the field and the rule) or an
//! `OSError` (a file), with the library's whole message chain; a Python
//! value of a scene (a dictionary of tables, numbers, strings, lists, numpy
//! scalars) becomes the TOML value the scene parser reads, or an error that
//! names the key.

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use pyo3::PyErr;

/// The message of `e` with its sources, as the command line prints it.
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(c) = src {
        let t = c.to_string();
        if !s.contains(&t) {
            s.push_str(": ");
            s.push_str(&t);
        }
        src = c.source();
    }
    s
}

/// A core error (invalid input) as a `ValueError`.
pub fn invalid(e: fibernet_core::CoreError) -> PyErr {
    PyValueError::new_err(chain(&e))
}

/// An analysis error: a bad option as `ValueError`, the rest as `RuntimeError`.
pub fn analysis(e: fibernet_analysis::AnalysisError) -> PyErr {
    match &e {
        fibernet_analysis::AnalysisError::Option { .. } => PyValueError::new_err(chain(&e)),
        _ => PyRuntimeError::new_err(chain(&e)),
    }
}

/// A sweep error: invalid input as `ValueError`, files as `OSError`, a run
/// stopped by Ctrl-C as `KeyboardInterrupt`, the rest as `RuntimeError`.
pub fn sweep(e: fibernet_sweep::error::SweepError) -> PyErr {
    use fibernet_sweep::error::SweepError as E;
    match &e {
        E::Core(_) => PyValueError::new_err(chain(&e)),
        E::Store(_) | E::Io { .. } => PyOSError::new_err(chain(&e)),
        E::Interrupted { .. } => pyo3::exceptions::PyKeyboardInterrupt::new_err(chain(&e)),
        _ => PyRuntimeError::new_err(chain(&e)),
    }
}

/// A store error (reading a file) as an `OSError`.
pub fn store(e: fibernet_store::StoreError) -> PyErr {
    PyOSError::new_err(chain(&e))
}

fn at(key: &str, k: &str) -> String {
    if key.is_empty() {
        k.to_string()
    } else {
        format!("{key}.{k}")
    }
}

/// The TOML value of the Python value `v` at dotted key `key`: `bool`,
/// `int`, `float` (NaN and infinities kept, for the parser to judge),
/// `str`, `list`/`tuple`, `dict` with string keys, and numpy scalars and
/// 1-D arrays; anything else (`None` among them) is refused naming the key.
pub fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    let name = if key.is_empty() { "the scene" } else { key };
    if v.is_none() {
        return Err(PyValueError::new_err(format!(
            "{name}: None has no value in a scene file; leave the key out for its default"
        )));
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
            PyValueError::new_err(format!("{name}: the integer {v} does not fit in 64 bits"))
        });
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let Ok(k) = k.extract::<String>() else {
                return Err(PyValueError::new_err(format!(
                    "{name}: the key {k:?} is not a string"
                )));
            };
            let value = toml_value(&at(key, &k), &x)?;
            t.insert(k, value);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            a.push(toml_value(&format!("{name}[{i}]"), &x?)?);
        }
        return Ok(toml::Value::Array(a));
    }
    // numpy: a scalar (`np.int64(4)`) by its Python value, a 1-D array as a list.
    if v.hasattr("dtype")? && v.hasattr("tolist")? {
        return toml_value(key, &v.call_method0("tolist")?);
    }
    Err(PyValueError::new_err(format!(
        "{name}: a {} is not a value of a scene file (give a number, string, boolean, list or dict)",
        v.get_type().name()?
    )))
}

/// Lay the Python dictionary `user` over `base` (the defaults, as Python
/// objects): dictionaries merged key by key, other values replaced; a key
/// the defaults do not have is refused, naming it and `what`.
pub fn overlay(
    base: &Bound<'_, PyDict>,
    user: &Bound<'_, PyDict>,
    what: &str,
    prefix: &str,
) -> PyResult<()> {
    for (k, v) in user.iter() {
        let name: String = k.extract()?;
        let path = at(prefix, &name);
        let Some(slot) = base.get_item(&k)? else {
            let known: Vec<String> = base.keys().iter().map(|k| k.to_string()).collect();
            return Err(PyValueError::new_err(format!(
                "{what} {path}: unknown; expected one of {}",
                known.join(", ")
            )));
        };
        match (slot.cast::<PyDict>(), v.cast::<PyDict>()) {
            (Ok(b), Ok(u)) => overlay(b, u, what, &path)?,
            (Ok(_), Err(_)) => {
                return Err(PyValueError::new_err(format!(
                    "{what} {path}: a dict of its keys, got {}",
                    v.get_type().name()?
                )))
            }
            _ => base.set_item(&k, v)?,
        }
    }
    Ok(())
}
