//! Merging the files of a sharded sweep into one.
//!
//! Every input must hold the same sweep (same configuration hash); a scene
//! found complete in any input is taken from there (a failed copy is used
//! only when no complete one exists). Scenes are copied one by one, so
//! memory holds one scene at a time.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fibernet_core::record::Status;
use fibernet_store::sweepfile::{read_identity, read_scene_tree, SweepFile};
use fibernet_store::write::FileMeta;
use fibernet_store::{ResultFile, StoreError};

use crate::error::SweepError;

/// What a merge did.
#[derive(Debug, Clone, Default)]
pub struct MergeSummary {
    /// Scenes written.
    pub scenes: usize,
    /// Of which complete.
    pub complete: usize,
    /// Scenes of the sweep found in no input.
    pub missing: usize,
}

/// Merge `inputs` into the new file `output`.
pub fn merge(inputs: &[PathBuf], output: &Path, command: &str) -> Result<MergeSummary, SweepError> {
    if inputs.is_empty() {
        return Err(SweepError::Core(fibernet_core::CoreError::invalid(
            "inputs",
            "give at least one file to merge",
        )));
    }
    if output.exists() {
        return Err(SweepError::Io {
            path: output.display().to_string(),
            cause: std::io::Error::new(
                std::io::ErrorKind::AlreadyExists,
                "exists; merge writes a new file, remove it first",
            ),
        });
    }
    let (first, config) = read_identity(&inputs[0])?;
    let mut chosen: BTreeMap<String, (PathBuf, bool)> = BTreeMap::new();
    for p in inputs {
        let (id, _) = read_identity(p)?;
        if id.config_hash != first.config_hash {
            return Err(StoreError::NotAResultFile {
                path: p.display().to_string(),
                reason: format!(
                    "it holds sweep {:?} (config hash {}), but {} holds {:?} (config hash {}): different sweeps are not merged",
                    id.name,
                    id.config_hash,
                    inputs[0].display(),
                    first.name,
                    first.config_hash
                ),
            }
            .into());
        }
        let rf = ResultFile::open(p)?;
        for sid in rf.scene_ids()? {
            let complete = rf.status(&sid)? == Some(Status::Complete);
            match chosen.get(&sid) {
                Some((_, true)) => {}
                Some((_, false)) if !complete => {}
                _ => {
                    chosen.insert(sid, (p.clone(), complete));
                }
            }
        }
    }
    let meta = FileMeta {
        command: command.to_string(),
        config_json: config,
    };
    let mut out = SweepFile::create(output, &meta, &first)?;
    let mut summary = MergeSummary::default();
    for (sid, (src, complete)) in &chosen {
        let tree = read_scene_tree(src, sid)?;
        out.add_scene(sid, &tree)?;
        summary.scenes += 1;
        summary.complete += usize::from(*complete);
    }
    summary.missing = first.total_scenes.saturating_sub(summary.scenes);
    drop(out);
    fibernet_store::xdmf::write_beside(output)?;
    Ok(summary)
}
