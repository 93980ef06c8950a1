//! One scene into a result file of its own (`fibernet run`), its fields
//! written step by step as they converge.
//!
//! The file is created under `<name>.h5.tmp` and renamed when the scene is
//! done, so a killed run never leaves a file under the final name; between
//! steps the scene group has the status `running` and every committed step
//! is intact (hdf5-pure commits are all or nothing). Only one step's fields
//! are in memory at a time.

use std::path::{Path, PathBuf};

use fibernet_core::model::Fields;
use fibernet_core::record::SceneRecord;
use fibernet_core::scene::SceneSpec;
use fibernet_core::solve::StepRecord;
use fibernet_store::record::{scene_tree, step_fields_tree, FieldLayout, FieldPrecision};
use fibernet_store::sweepfile::SweepFile;
use fibernet_store::write::FileMeta;
use fibernet_store::StoreError;

use crate::error::SweepError;
use crate::runner::{run_scene_until, StepSink};

/// Writes each step's fields into the open file, the first one after
/// beginning the scene; the first error stops the writing and is kept.
struct FileSink<'f> {
    file: &'f mut SweepFile,
    id: String,
    precision: FieldPrecision,
    begun: bool,
    error: Option<StoreError>,
}

impl StepSink for FileSink<'_> {
    fn step(&mut self, layout: &FieldLayout, k: usize, fields: Fields) {
        if self.error.is_some() {
            return;
        }
        let tree = step_fields_tree(layout, &fields, self.precision);
        drop(fields);
        let begin = if self.begun {
            Ok(())
        } else {
            self.begun = true;
            self.file.begin_scene(&self.id)
        };
        if let Err(e) = begin.and_then(|_| self.file.add_step_fields(&self.id, k, &tree)) {
            self.error = Some(e);
        }
    }
}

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
    let mut file = SweepFile::create_plain(&tmp, meta)?;
    let result = (|| -> Result<SceneRecord, SweepError> {
        let mut sink = FileSink {
            file: &mut file,
            id: id.to_string(),
            precision,
            begun: false,
            error: None,
        };
        let rec = run_scene_until(id, spec, on_step, Some(&mut sink), stop)?;
        let (begun, error) = (sink.begun, sink.error.take());
        if let Some(e) = error {
            return Err(e.into());
        }
        let tree = scene_tree(&rec, precision);
        if begun {
            file.finish_scene(id, &tree)?;
        } else {
            file.add_scene(id, &tree)?;
        }
        Ok(rec)
    })();
    drop(file);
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
