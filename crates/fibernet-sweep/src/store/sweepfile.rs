//! A sweep's result file, written scene by scene.
//!
//! The file is created whole (root attributes, `/config`, `/sweep` with the
//! sweep's identity, an empty `/scenes`), then opened for in-place editing;
//! each finished scene is staged and committed on its own. hdf5-pure appends
//! new data and repoints the superblock last, so a commit is all or nothing:
//! a killed sweep loses at most the scenes in flight (measured in
//! `shared/notes/hdf5.md`: every committed step intact in 38 of 38 killed
//! files). A failed commit stays queued, so the file is reopened after one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hdf5_pure::{AttrValue, File};

use super::read::attr_str;
use super::tree::{into_staged, read_tree, vstr, Tree};
use super::write::{root_tree, write_tree_file, FileMeta};
use super::FORMAT;
use crate::error::SweepError;

/// Identity of a sweep, stored in `/sweep`: the same sweep (by config) in
/// every shard, so shards can be merged and runs resumed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepIdentity {
    /// Sweep name.
    pub name: String,
    /// Hash of the canonical configuration (hex FNV-1a 64).
    pub config_hash: String,
    /// Number of scenes of the whole sweep.
    pub total_scenes: usize,
}

/// FNV-1a 64-bit hash of `text`, as 16 hex digits.
pub fn fnv1a_hex(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// An open sweep file.
pub struct SweepFile {
    path: PathBuf,
    file: Option<File>,
}

fn h5(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError::Hdf5 {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Read the identity of a sweep file (its format checked).
pub fn read_identity(path: &Path) -> Result<(SweepIdentity, String), SweepError> {
    let rf = super::read::ResultFile::open(path)?;
    let a = rf.attrs("sweep").map_err(|_| SweepError::NotAResultFile {
        path: path.display().to_string(),
        reason: "it has no /sweep group (a `fibernet run` file, not a sweep)".into(),
    })?;
    let name = attr_str(&a, "name").unwrap_or_default();
    let config_hash = attr_str(&a, "config_hash").unwrap_or_default();
    let total_scenes = a.get("total_scenes").and_then(|v| v.as_i64()).unwrap_or(0) as usize;
    let config = attr_str(&rf.attrs("config")?, "json").unwrap_or_default();
    Ok((
        SweepIdentity {
            name,
            config_hash,
            total_scenes,
        },
        config,
    ))
}

impl SweepFile {
    /// Create a new sweep file at `path` (replacing nothing: the caller checks).
    pub fn create(path: &Path, meta: &FileMeta, id: &SweepIdentity) -> Result<Self, SweepError> {
        let mut t: Tree = root_tree(meta);
        t.group("sweep")
            .attr("name", vstr(id.name.clone()))
            .attr("config_hash", vstr(id.config_hash.clone()))
            .attr("total_scenes", AttrValue::I64(id.total_scenes as i64));
        write_tree_file(path, &t)?;
        Self::open(path)
    }

    /// Open an existing sweep file for appending.
    pub fn open(path: &Path) -> Result<Self, SweepError> {
        let f = File::open_rw(path).map_err(|e| h5(path, e))?;
        let attrs = f.root().attrs().map_err(|e| h5(path, e))?;
        if attr_str(&attrs, "format").as_deref() != Some(FORMAT) {
            return Err(SweepError::NotAResultFile {
                path: path.display().to_string(),
                reason: "its root attribute `format` is not \"fibernet\"".into(),
            });
        }
        Ok(SweepFile {
            path: path.to_path_buf(),
            file: Some(f),
        })
    }

    fn file(&mut self) -> Result<&File, SweepError> {
        if self.file.is_none() {
            self.file = Some(File::open_rw(&self.path).map_err(|e| h5(&self.path, e))?);
        }
        Ok(self.file.as_ref().expect("opened"))
    }

    /// Status of every scene in the file (`complete` or `failed`).
    pub fn statuses(&mut self) -> Result<BTreeMap<String, String>, SweepError> {
        let path = self.path.clone();
        let f = self.file()?;
        let g = f.group("scenes").map_err(|e| h5(&path, e))?;
        let mut out = BTreeMap::new();
        for id in g.groups().map_err(|e| h5(&path, e))? {
            let a = f
                .group(&format!("scenes/{id}"))
                .and_then(|s| s.attrs())
                .map_err(|e| h5(&path, e))?;
            out.insert(id, attr_str(&a, "status").unwrap_or_default());
        }
        Ok(out)
    }

    /// Commit what is staged; on failure drop the handle (the staged batch
    /// with it) so the next operation starts from the file on disk.
    fn commit(&mut self) -> Result<(), SweepError> {
        let res = self.file()?.commit();
        if let Err(e) = res {
            self.file = None;
            return Err(h5(&self.path, e));
        }
        Ok(())
    }

    /// Remove scene `id` (a failed one about to be redone).
    pub fn remove_scene(&mut self, id: &str) -> Result<(), SweepError> {
        let path = self.path.clone();
        self.file()?
            .root()
            .delete(&format!("scenes/{id}"))
            .map_err(|e| h5(&path, e))?;
        self.commit()
    }

    /// Add scene `id` with the contents `tree`, committed on its own.
    pub fn add_scene(&mut self, id: &str, tree: &Tree) -> Result<(), SweepError> {
        let path = self.path.clone();
        let f = self.file()?;
        if let Err(e) = f
            .root()
            .create_group_with(&format!("scenes/{id}"), |g| into_staged(tree, g))
        {
            self.file = None;
            return Err(h5(&path, e));
        }
        self.commit()
    }

    /// Replace the group at `path` (removed first if present) by `tree`,
    /// committed on its own. `analyze` uses it, so running it twice gives the
    /// same contents.
    pub fn replace_group(&mut self, path: &str, tree: &Tree) -> Result<(), SweepError> {
        let p = self.path.clone();
        let exists = self.file()?.group(path).is_ok();
        if exists {
            self.file()?.root().delete(path).map_err(|e| h5(&p, e))?;
            self.commit()?;
        }
        let f = self.file()?;
        if let Err(e) = f.root().create_group_with(path, |g| into_staged(tree, g)) {
            self.file = None;
            return Err(h5(&p, e));
        }
        self.commit()
    }

    /// Read scene `id` back as a tree.
    pub fn read_scene(&mut self, id: &str) -> Result<Tree, SweepError> {
        let path = self.path.clone();
        read_tree(self.file()?, &format!("scenes/{id}")).map_err(|e| h5(&path, e))
    }
}

/// Read the group at `group` of any result file as a tree (read-only, no lock).
pub fn read_group_tree(path: &Path, group: &str) -> Result<Tree, SweepError> {
    let props =
        hdf5_pure::FileAccessProperties::new().with_locking(hdf5_pure::FileLocking::Disabled);
    let f = File::open_with_options(path, props).map_err(|e| h5(path, e))?;
    read_tree(&f, group).map_err(|e| h5(path, e))
}

/// Read scene `id` of any result file as a tree (opened read-only, without
/// the OS lock, so a file being written can be read).
pub fn read_scene_tree(path: &Path, id: &str) -> Result<Tree, SweepError> {
    let props =
        hdf5_pure::FileAccessProperties::new().with_locking(hdf5_pure::FileLocking::Disabled);
    let f = File::open_with_options(path, props).map_err(|e| h5(path, e))?;
    read_tree(&f, &format!("scenes/{id}")).map_err(|e| h5(path, e))
}
