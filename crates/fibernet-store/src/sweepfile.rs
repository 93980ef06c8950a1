//! A sweep's result file, written scene by scene.
//!
//! The file is created whole (root attributes, `/config`, `/sweep` with the
//! sweep's identity, an empty `/scenes`), then opened for in-place editing;
//! each scene is begun (status `running`), each of its converged steps'
//! fields is committed as it comes, and its record is committed when it is
//! done. hdf5-pure appends
//! new data and repoints the superblock last, so a commit is all or nothing:
//! a killed sweep loses at most the scenes in flight (measured: every
//! committed step intact in 38 of 38 files killed while writing). A failed
//! commit stays queued, so the file is reopened after one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hdf5_pure::{AttrValue, File};

use fibernet_core::record::Status;

use crate::attrs::Attrs;
use crate::error::StoreError;
use crate::file::{check_format, open_read};
use crate::keys::*;
use crate::tree::{into_staged, read_tree, vstr, Tree};
use crate::write::{root_tree, write_tree_file, FileMeta};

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

fn h5(path: &Path, e: hdf5_pure::Error) -> StoreError {
    StoreError::Hdf5 {
        path: path.display().to_string(),
        message: crate::error::hdf5_message(&e),
    }
}

/// Open `path` for editing. Commits are not forced to disk one by one
/// (`SyncPolicy::OnClose`: the writes reach the operating system as each
/// commit returns, so a killed process loses nothing committed, and one
/// `fsync` is issued when the file is closed): committing every step's
/// fields costs a write, not a disk flush.
fn open_rw(path: &Path) -> Result<File, StoreError> {
    let props =
        hdf5_pure::FileAccessProperties::new().with_sync_policy(hdf5_pure::SyncPolicy::OnClose);
    File::open_rw_with_options(path, props).map_err(|e| h5(path, e))
}

/// Read the identity of a sweep file (its format checked).
pub fn read_identity(path: &Path) -> Result<(SweepIdentity, String), StoreError> {
    let rf = crate::file::ResultFile::open(path)?;
    let a = rf.attrs(SWEEP).map_err(|_| StoreError::NotAResultFile {
        path: path.display().to_string(),
        reason: "it has no /sweep group (a `fibernet run` file, not a sweep)".into(),
    })?;
    let shown = path.display().to_string();
    let at = Attrs::new(&a, &shown, "");
    let name = at.str(SWEEP_NAME)?;
    let config_hash = at.str(CONFIG_HASH)?;
    let total_scenes = at.count(TOTAL_SCENES)?;
    let config = Attrs::new(&rf.attrs(CONFIG)?, &shown, "").str(JSON)?;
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
    pub fn create(path: &Path, meta: &FileMeta, id: &SweepIdentity) -> Result<Self, StoreError> {
        let mut t: Tree = root_tree(meta);
        t.group(SWEEP)
            .attr(SWEEP_NAME, vstr(id.name.clone()))
            .attr(CONFIG_HASH, vstr(id.config_hash.clone()))
            .attr(TOTAL_SCENES, AttrValue::I64(id.total_scenes as i64));
        write_tree_file(path, &t)?;
        Self::open(path)
    }

    /// Create a new result file at `path` without a sweep identity (a
    /// single run's), open for streaming its scenes.
    pub fn create_plain(path: &Path, meta: &FileMeta) -> Result<Self, StoreError> {
        write_tree_file(path, &root_tree(meta))?;
        Self::open(path)
    }

    /// Open an existing sweep file for appending.
    pub fn open(path: &Path) -> Result<Self, StoreError> {
        let f = open_rw(path)?;
        check_format(&f, &path.display().to_string())?;
        Ok(SweepFile {
            path: path.to_path_buf(),
            file: Some(f),
        })
    }

    fn file(&mut self) -> Result<&File, StoreError> {
        if self.file.is_none() {
            self.file = Some(open_rw(&self.path)?);
        }
        Ok(self.file.as_ref().expect("opened"))
    }

    /// Status of every scene in the file (`None`: a group whose status
    /// names none, redone on resume).
    pub fn statuses(&mut self) -> Result<BTreeMap<String, Option<Status>>, StoreError> {
        let path = self.path.clone();
        let f = self.file()?;
        let g = f.group(SCENES).map_err(|e| h5(&path, e))?;
        let mut out = BTreeMap::new();
        for id in g.groups().map_err(|e| h5(&path, e))? {
            let a = f
                .group(&format!("{SCENES}/{id}"))
                .and_then(|s| s.attrs())
                .map_err(|e| h5(&path, e))?;
            out.insert(id, crate::file::status_in(&a));
        }
        Ok(out)
    }

    /// Commit what is staged; on failure drop the handle (the staged batch
    /// with it) so the next operation starts from the file on disk.
    fn commit(&mut self) -> Result<(), StoreError> {
        let res = self.file()?.commit();
        if let Err(e) = res {
            self.file = None;
            return Err(h5(&self.path, e));
        }
        Ok(())
    }

    /// Begin scene `id`, whose steps follow one by one: its group with the
    /// status `running` and an empty `fields/`, committed. A run killed
    /// before [`SweepFile::finish_scene`] leaves the scene so, and a resumed
    /// sweep removes and redoes it.
    pub fn begin_scene(&mut self, id: &str) -> Result<(), StoreError> {
        let path = self.path.clone();
        let f = self.file()?;
        let made = f
            .root()
            .create_group_with(&format!("{SCENES}/{id}"), |g| {
                g.set_attr(STATUS, vstr(Status::Running.as_str()));
                g.create_group_with(FIELDS, |_| {});
            })
            .map(|_| ());
        if let Err(e) = made {
            self.file = None;
            return Err(h5(&path, e));
        }
        self.commit()
    }

    /// Add the fields of stored step `k` (0-based) of the running scene
    /// `id`, committed: what is written no longer stays in memory.
    pub fn add_step_fields(&mut self, id: &str, k: usize, tree: &Tree) -> Result<(), StoreError> {
        let path = self.path.clone();
        let f = self.file()?;
        let made = f
            .root()
            .create_group_with(&format!("{SCENES}/{id}/{FIELDS}/{}", field_group(k)), |g| {
                into_staged(tree, g)
            })
            .map(|_| ());
        if let Err(e) = made {
            self.file = None;
            return Err(h5(&path, e));
        }
        self.commit()
    }

    /// Finish the running scene `id` with `tree` (its attributes, status
    /// included, and its groups; a `fields` group in it is ignored: the
    /// steps were added before), committed.
    pub fn finish_scene(&mut self, id: &str, tree: &Tree) -> Result<(), StoreError> {
        let path = self.path.clone();
        let scene = format!("{SCENES}/{id}");
        let f = self.file()?;
        let staged = || -> Result<(), hdf5_pure::Error> {
            let g = f.group(&scene)?;
            for (n, v) in &tree.attrs {
                g.set_attr(n, v.clone())?;
            }
            for (n, sub) in &tree.groups {
                if n == FIELDS {
                    continue;
                }
                f.root()
                    .create_group_with(&format!("{scene}/{n}"), |c| into_staged(sub, c))?;
            }
            for (n, d) in &tree.datasets {
                g.create_dataset(n, |b| d.build(b))?;
            }
            Ok(())
        };
        if let Err(e) = staged() {
            self.file = None;
            return Err(h5(&path, e));
        }
        self.commit()
    }

    /// Remove scene `id` (a failed one about to be redone).
    pub fn remove_scene(&mut self, id: &str) -> Result<(), StoreError> {
        let path = self.path.clone();
        self.file()?
            .root()
            .delete(&format!("{SCENES}/{id}"))
            .map_err(|e| h5(&path, e))?;
        self.commit()
    }

    /// Add scene `id` with the contents `tree`, committed on its own.
    pub fn add_scene(&mut self, id: &str, tree: &Tree) -> Result<(), StoreError> {
        let path = self.path.clone();
        let f = self.file()?;
        if let Err(e) = f
            .root()
            .create_group_with(&format!("{SCENES}/{id}"), |g| into_staged(tree, g))
        {
            self.file = None;
            return Err(h5(&path, e));
        }
        self.commit()
    }

    /// Replace the group at `path` (removed first if present) by `tree`,
    /// committed on its own. `analyze` uses it, so running it twice gives the
    /// same contents.
    pub fn replace_group(&mut self, path: &str, tree: &Tree) -> Result<(), StoreError> {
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

    /// Remove the group at `path` if there is one, committed on its own.
    pub fn remove_group(&mut self, path: &str) -> Result<(), StoreError> {
        let p = self.path.clone();
        if self.file()?.group(path).is_ok() {
            self.file()?.root().delete(path).map_err(|e| h5(&p, e))?;
            self.commit()?;
        }
        Ok(())
    }

    /// Read scene `id` back as a tree.
    pub fn read_scene(&mut self, id: &str) -> Result<Tree, StoreError> {
        let path = self.path.clone();
        read_tree(self.file()?, &format!("{SCENES}/{id}")).map_err(|e| h5(&path, e))
    }
}

/// Read the group at `group` of any result file as a tree (read-only, no lock).
pub fn read_group_tree(path: &Path, group: &str) -> Result<Tree, StoreError> {
    let f = open_read(path)?;
    read_tree(&f, group).map_err(|e| h5(path, e))
}

/// Read scene `id` of any result file as a tree (opened read-only, without
/// the OS lock, so a file being written can be read).
pub fn read_scene_tree(path: &Path, id: &str) -> Result<Tree, StoreError> {
    let f = open_read(path)?;
    read_tree(&f, &format!("{SCENES}/{id}")).map_err(|e| h5(path, e))
}
