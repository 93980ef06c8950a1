//! Reading result files back: scene records, stored analyses, attributes.

use std::path::Path;

use hdf5_pure::{AttrValue, File};

use fibernet_core::record::{SceneRecord, Status};

use crate::error::StoreError;
use crate::keys::*;
use crate::record::{attr_str, read_record, Reader};
use crate::{FORMAT, FORMAT_VERSION, OLDEST_FORMAT_VERSION};

/// An open result file whose `format` and `format_version` have been checked.
pub struct ResultFile {
    path: String,
    file: File,
}

/// Open `path` read-only without the OS lock (so a file a sweep is still
/// writing can be inspected), streaming: hdf5-pure's buffered open reads
/// the whole file into memory (16 GB for the paper preset's file, whose
/// analysis then peaked at 18.2 GB); the streaming one reads metadata and
/// chunks on demand, through a metadata cache of [`METADATA_CACHE_BYTES`].
pub(crate) fn open_read(path: &Path) -> Result<File, StoreError> {
    let shown = path.display().to_string();
    if !path.exists() {
        return Err(StoreError::Io {
            path: shown,
            cause: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    let props = hdf5_pure::FileAccessProperties::new()
        .with_locking(hdf5_pure::FileLocking::Disabled)
        .with_metadata_cache(hdf5_pure::MetadataCacheConfig::new(METADATA_CACHE_BYTES));
    File::open_streaming_with_options(path, props).map_err(|e| StoreError::NotAResultFile {
        path: shown,
        reason: truncated(path, &e.to_string())
            .unwrap_or_else(|| format!("it cannot be read as HDF5 ({e})")),
    })
}

/// The truncation message for `path` if `message` asks for bytes past its end.
fn truncated(path: &Path, message: &str) -> Option<String> {
    let len = std::fs::metadata(path).ok()?.len();
    crate::error::truncation(message, len)
}

/// Budget of the metadata cache of a streaming read (object headers, heaps,
/// chunk indices), bytes.
pub const METADATA_CACHE_BYTES: usize = 64 << 20;

/// Check the root attributes of an open file: the layout marker and version.
pub(crate) fn check_format(file: &File, shown: &str) -> Result<(), StoreError> {
    let bad = |reason: String| StoreError::NotAResultFile {
        path: shown.to_string(),
        reason,
    };
    let attrs = file.root().attrs().map_err(|e| {
        let m = crate::error::hdf5_message(&e);
        bad(truncated(Path::new(shown), &m).unwrap_or(m))
    })?;
    if attr_str(&attrs, FORMAT_ATTR).as_deref() != Some(FORMAT) {
        return Err(bad("its root attribute `format` is not \"fibernet\"".into()));
    }
    let version = attrs
        .get(FORMAT_VERSION_ATTR)
        .and_then(|v| v.as_i64())
        .unwrap_or(0);
    if !(OLDEST_FORMAT_VERSION..=FORMAT_VERSION).contains(&version) {
        return Err(bad(format!(
            "it has layout version {version} (written by fibernet {}), and this fibernet {} reads versions {OLDEST_FORMAT_VERSION} to {FORMAT_VERSION}; \
             rerun the scenes (`fibernet run` or `fibernet sweep` into a new file) to get the current layout",
            attr_str(&attrs, FIBERNET_VERSION).unwrap_or_else(|| "?".into()),
            env!("CARGO_PKG_VERSION")
        )));
    }
    Ok(())
}

impl ResultFile {
    /// Open and check the layout marker and version.
    pub fn open(path: &Path) -> Result<Self, StoreError> {
        let shown = path.display().to_string();
        let file = open_read(path)?;
        check_format(&file, &shown)?;
        Ok(ResultFile { path: shown, file })
    }

    /// The path as given.
    pub fn path(&self) -> &str {
        &self.path
    }

    pub(crate) fn reader(&self) -> Reader<'_> {
        Reader {
            file: &self.file,
            shown: &self.path,
        }
    }

    /// Ids of the finished scenes in the file (complete or failed), sorted;
    /// a scene a killed run left `running` is not one of them
    /// ([`ResultFile::running_ids`]).
    pub fn scene_ids(&self) -> Result<Vec<String>, StoreError> {
        let r = self.reader();
        let mut ids = Vec::new();
        for id in r.groups(SCENES)? {
            if !self.is_running(&id)? {
                ids.push(id);
            }
        }
        Ok(ids)
    }

    /// Ids of the scenes whose steps were being written when their run was
    /// stopped (status `running`: a resumed sweep redoes them), sorted.
    pub fn running_ids(&self) -> Result<Vec<String>, StoreError> {
        let r = self.reader();
        let mut ids = Vec::new();
        for id in r.groups(SCENES)? {
            if self.is_running(&id)? {
                ids.push(id);
            }
        }
        Ok(ids)
    }

    fn is_running(&self, id: &str) -> Result<bool, StoreError> {
        Ok(self.status(id)? == Some(Status::Running))
    }

    /// The status of scene `id` ([`status_in`]: `None` where it names none).
    pub fn status(&self, id: &str) -> Result<Option<Status>, StoreError> {
        Ok(status_in(&self.reader().attrs(&format!("{SCENES}/{id}"))?))
    }

    /// The field `name` of scene `id` at stored step `k` (0-based), if the
    /// file holds it (`None`: another kind, an older file, no such step).
    pub fn field_of_step(&self, id: &str, k: usize, name: &str) -> Option<Vec<f64>> {
        let path = format!("{SCENES}/{id}/{FIELDS}/{}/{name}", field_group(k));
        if !self.exists(&path) {
            return None;
        }
        self.f64s(&path).ok().map(|(v, _)| v)
    }

    /// Attributes of a group or dataset at `path`.
    pub fn attrs(
        &self,
        path: &str,
    ) -> Result<std::collections::HashMap<String, AttrValue>, StoreError> {
        self.reader().attrs(path)
    }

    /// True when a group or dataset exists at `path`.
    pub fn exists(&self, path: &str) -> bool {
        self.reader().exists(path)
    }

    /// A dataset as f64 values with its shape.
    pub fn f64s(&self, path: &str) -> Result<(Vec<f64>, Vec<u64>), StoreError> {
        self.reader().f64s(path)
    }

    /// A dataset as u32 values with its shape.
    pub fn u32s(&self, path: &str) -> Result<(Vec<u32>, Vec<u64>), StoreError> {
        self.reader().u32s(path)
    }

    /// Shape and element type of the dataset at `path`.
    pub fn shape_dtype(&self, path: &str) -> Result<(Vec<u64>, hdf5_pure::DType), StoreError> {
        let r = self.reader();
        let d = self.file.dataset(path).map_err(|e| r.err(path, e))?;
        let shape = d.shape().map_err(|e| r.err(path, e))?;
        let dtype = d.dtype().map_err(|e| r.err(path, e))?;
        Ok((shape, dtype))
    }

    /// A string dataset.
    pub fn strings(&self, path: &str) -> Result<Vec<String>, StoreError> {
        self.reader().strings(path)
    }

    /// The group at `path` as a tree (for the codec).
    pub fn tree(&self, path: &str) -> Result<crate::tree::Tree, StoreError> {
        crate::tree::read_tree(&self.file, path).map_err(|e| self.reader().err(path, e))
    }

    /// Datasets of the group at `path`, sorted.
    pub fn datasets(&self, path: &str) -> Result<Vec<String>, StoreError> {
        self.reader().datasets(path)
    }

    /// Subgroups of the group at `path`, sorted.
    pub fn groups(&self, path: &str) -> Result<Vec<String>, StoreError> {
        self.reader().groups(path)
    }

    /// The record of scene `id`; `fields`: with every step's fields.
    pub fn record(&self, id: &str, fields: bool) -> Result<SceneRecord, StoreError> {
        read_record(&self.reader(), id, fields)
    }

    /// The fields of stored step `k` of a record read without them.
    pub fn step_fields(
        &self,
        rec: &SceneRecord,
        k: usize,
    ) -> Result<fibernet_core::model::Fields, StoreError> {
        crate::record::read_fields(&self.reader(), &format!("{SCENES}/{}", rec.id), k, rec)
    }
}

/// The status in a scene group's attributes `a`: `None` where the
/// attribute is missing or names no status (a group a stopped run left
/// half written, or one this layout does not know): not complete.
pub fn status_in(a: &std::collections::HashMap<String, hdf5_pure::AttrValue>) -> Option<Status> {
    attr_str(a, STATUS).as_deref().and_then(Status::parse)
}
