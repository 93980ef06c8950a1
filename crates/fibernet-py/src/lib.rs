//! `fibernet._fibernet`: the compiled half of the Python package `fibernet`
//! (PyO3, the stable ABI from CPython 3.9).
//!
//! It is thin by design: every scene is parsed and validated by
//! `fibernet-core` (the messages of the command line, raised as
//! `ValueError`), solved by `fibernet-sweep`'s runner into the same HDF5
//! file `fibernet run` writes, read back by `fibernet-store`, and measured
//! by `fibernet-analysis`; sweeps and `reproduce` are the command line's own
//! library calls. The Python half (`python/fibernet/`) adds the progress
//! bar, the `Result` object and the measure dataclasses. Field arrays cross
//! as a `Vec` handed to numpy (no second copy); the analysis, options and
//! zone rules as Python objects (pythonize, NaN and infinities kept).

mod convert;
mod record;
mod runs;
mod scene;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _fibernet(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scene::Scene>()?;
    m.add_class::<record::Record>()?;
    m.add_function(wrap_pyfunction!(record::scene_ids, m)?)?;
    m.add_function(wrap_pyfunction!(record::read, m)?)?;
    m.add_function(wrap_pyfunction!(record::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(record::default_options, m)?)?;
    m.add_function(wrap_pyfunction!(record::write_xdmf, m)?)?;
    m.add_function(wrap_pyfunction!(record::zone_by, m)?)?;
    m.add_function(wrap_pyfunction!(runs::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(runs::reproduce, m)?)?;
    m.add_function(wrap_pyfunction!(runs::presets, m)?)?;
    m.add_function(wrap_pyfunction!(runs::preset_text, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
