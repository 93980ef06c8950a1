//! One scene into a result file of its own (`fibernet run`), its fields
//! written step by step as they converge.
//!
//! The file is created under `<name>.h5.tmp` and renamed when the scene is
//! done, so a killed run never leaves a file under the final name; between
//! steps the scene group has the status `running` and every committed step
//! is intact (hdf5-pure commits are all or nothing). The steps are written
//! by a thread of their own while the next one solves ([`crate::stream`]).

use std::path::{Path, PathBuf};

use fibernet_core::parallel;
use fibernet_core::record::SceneRecord;
use fibernet_core::scene::SceneSpec;
use fibernet_core::solve::StepRecord;
use fibernet_store::record::FieldPrecision;
use fibernet_store::sweepfile::SweepFile;
use fibernet_store::write::FileMeta;

use crate::error::SweepError;
use crate::runner::run_scene_until;
use crate::stream::StepWriter;

/// The temporary name a file is written under before it is renamed.
pub fn temporary_path(path: &Path) -> PathBuf {
    path.with_extension("h5.tmp")
}

/// Build and solve `spec` into a new file at `path` (replacing one that is
/// there) with its XDMF description beside it, the fields at precision
/// `precision` written as each step converges. The record returned holds
/// no fields. A scene that cannot be built is an error and writes nothing.
pub fn run_to_file(
    id: &str,
    spec: &SceneSpec,
    path: &Path,
    meta: &FileMeta,
    precision: FieldPrecision,
    on_step: &mut dyn FnMut(&StepRecord),
) -> Result<SceneRecord, SweepError> {
    run_to_file_until(id, spec, path, meta, precision, on_step, &mut || false)
}

/// [`run_to_file`], asking `stop` after every converged step whether to
/// end the path there ([`crate::runner::run_scene_until`]): the file is
/// then complete with the steps converged and the cause `interrupted`.
pub fn run_to_file_until(
    id: &str,
    spec: &SceneSpec,
    path: &Path,
    meta: &FileMeta,
    precision: FieldPrecision,
    on_step: &mut dyn FnMut(&StepRecord),
    stop: &mut dyn FnMut() -> bool,
) -> Result<SceneRecord, SweepError> {
    let tmp = temporary_path(path);
    let result = (|| -> Result<SceneRecord, SweepError> {
        let file = SweepFile::create_plain(&tmp, meta)?;
        let mut writer = StepWriter::start(file, id, precision)?;
        // The scene runs alone: its element kernels may use every core.
        let rec = parallel::with_threads(parallel::available(), || {
            run_scene_until(id, spec, on_step, Some(&mut writer), stop)
        })?;
        let (file, _) = writer.finish(&rec)?;
        drop(file);
        Ok(rec)
    })();
    let rec = match result {
        Ok(rec) => rec,
        Err(e) => {
            std::fs::remove_file(&tmp).ok();
            return Err(e);
        }
    };
    std::fs::rename(&tmp, path).map_err(|e| {
        std::fs::remove_file(&tmp).ok();
        SweepError::Io {
            path: path.display().to_string(),
            cause: e,
        }
    })?;
    fibernet_store::xdmf::write_beside(path)?;
    Ok(rec)
}
