//! Errors and values across the boundary: a library error becomes a
//! `ValueError` (bad input: it names the field and the rule) or an
//! `OSError` (a file), with the library's whole message chain.

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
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

/// A sweep error: invalid input as `ValueError`, files as `OSError`, the
/// rest as `RuntimeError`.
pub fn sweep(e: fibernet_sweep::error::SweepError) -> PyErr {
    use fibernet_sweep::error::SweepError as E;
    match &e {
        E::Core(_) => PyValueError::new_err(chain(&e)),
        E::Store(_) | E::Io { .. } => PyOSError::new_err(chain(&e)),
        _ => PyRuntimeError::new_err(chain(&e)),
    }
}

/// A store error (reading a file) as an `OSError`.
pub fn store(e: fibernet_store::StoreError) -> PyErr {
    PyOSError::new_err(chain(&e))
}

/// A JSON value given by the Python half as a TOML value (JSON `null` has
/// no TOML form and is refused, naming the key).
pub fn toml_value(key: &str, v: serde_json::Value) -> Result<toml::Value, PyErr> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => {
            return Err(PyValueError::new_err(format!(
                "{key}: None has no value in a scene file; leave the key out for its default"
            )))
        }
        J::Bool(b) => toml::Value::Boolean(b),
        J::Number(n) => match n.as_i64() {
            Some(i) => toml::Value::Integer(i),
            None => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        J::String(s) => toml::Value::String(s),
        J::Array(a) => toml::Value::Array(
            a.into_iter()
                .enumerate()
                .map(|(i, x)| toml_value(&format!("{key}[{i}]"), x))
                .collect::<Result<_, _>>()?,
        ),
        J::Object(o) => toml::Value::Table(
            o.into_iter()
                .map(|(k, x)| {
                    let path = if key.is_empty() {
                        k.clone()
                    } else {
                        format!("{key}.{k}")
                    };
                    toml_value(&path, x).map(|t| (k, t))
                })
                .collect::<Result<_, _>>()?,
        ),
    })
}

/// `user` laid over `base`: objects merged key by key, anything else
/// replaced (the options of the analysis given in part).
pub fn overlay(base: &mut serde_json::Value, user: serde_json::Value) {
    match (base, user) {
        (serde_json::Value::Object(b), serde_json::Value::Object(u)) => {
            for (k, v) in u {
                match b.get_mut(&k) {
                    Some(slot) => overlay(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}
