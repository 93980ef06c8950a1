//! Reading result files back (for `info`, analysis and tests).

use std::path::Path;

use hdf5_pure::{AttrValue, File};

use super::FORMAT;
use crate::error::SweepError;

/// An open result file whose `format` attribute has been checked.
pub struct ResultFile {
    path: String,
    file: File,
}

/// The string value of an attribute, if it is a string.
pub fn attr_str(
    attrs: &std::collections::HashMap<String, AttrValue>,
    name: &str,
) -> Option<String> {
    attrs.get(name).and_then(|a| a.as_str().map(str::to_string))
}

impl ResultFile {
    /// Open and check the layout marker.
    pub fn open(path: &Path) -> Result<Self, SweepError> {
        let shown = path.display().to_string();
        if !path.exists() {
            return Err(SweepError::Io {
                path: shown,
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            });
        }
        // Read-only access needs no OS lock; without one a file that a sweep
        // is still writing can be inspected.
        let props =
            hdf5_pure::FileAccessProperties::new().with_locking(hdf5_pure::FileLocking::Disabled);
        let file =
            File::open_with_options(path, props).map_err(|e| SweepError::NotAResultFile {
                path: shown.clone(),
                reason: format!("cannot be read as HDF5 ({e})"),
            })?;
        let attrs = file
            .root()
            .attrs()
            .map_err(|e| SweepError::NotAResultFile {
                path: shown.clone(),
                reason: e.to_string(),
            })?;
        match attr_str(&attrs, "format") {
            Some(f) if f == FORMAT => Ok(ResultFile { path: shown, file }),
            _ => Err(SweepError::NotAResultFile {
                path: shown,
                reason: "its root attribute `format` is not \"fibernet\"".into(),
            }),
        }
    }

    fn err(&self, e: impl std::fmt::Display) -> SweepError {
        SweepError::Hdf5 {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    /// Scene ids in the file, sorted.
    pub fn scene_ids(&self) -> Result<Vec<String>, SweepError> {
        let mut v = self
            .file
            .group("scenes")
            .and_then(|g| g.groups())
            .map_err(|e| self.err(e))?;
        v.sort();
        Ok(v)
    }

    /// Attributes of a group or dataset at `path`.
    pub fn attrs(
        &self,
        path: &str,
    ) -> Result<std::collections::HashMap<String, AttrValue>, SweepError> {
        match self.file.group(path) {
            Ok(g) => g.attrs().map_err(|e| self.err(e)),
            Err(_) => self
                .file
                .dataset(path)
                .and_then(|d| d.attrs())
                .map_err(|e| self.err(format!("{path}: {e}"))),
        }
    }

    /// A dataset as f64 values with its shape.
    pub fn f64s(&self, path: &str) -> Result<(Vec<f64>, Vec<u64>), SweepError> {
        let d = self
            .file
            .dataset(path)
            .map_err(|e| self.err(format!("{path}: {e}")))?;
        let shape = d.shape().map_err(|e| self.err(e))?;
        let v = d.read_f64().map_err(|e| self.err(format!("{path}: {e}")))?;
        Ok((v, shape))
    }

    /// A dataset as u32 values with its shape.
    pub fn u32s(&self, path: &str) -> Result<(Vec<u32>, Vec<u64>), SweepError> {
        let d = self
            .file
            .dataset(path)
            .map_err(|e| self.err(format!("{path}: {e}")))?;
        let shape = d.shape().map_err(|e| self.err(e))?;
        let v = d.read_u32().map_err(|e| self.err(format!("{path}: {e}")))?;
        Ok((v, shape))
    }
}
