//! Writing whole files, the root of every file, and times.

use std::path::Path;

use hdf5_pure::{AttrValue, FileBuilder};

use crate::error::StoreError;
use crate::keys::*;
use crate::record::{scene_tree, FieldPrecision};
use crate::tree::{into_builder, vstr, Tree};
use crate::{FORMAT, FORMAT_VERSION};
use fibernet_core::record::SceneRecord;

/// Seconds since 1970 as `YYYY-MM-DDTHH:MM:SSZ` (proleptic Gregorian, UTC).
pub fn iso8601_utc(secs: u64) -> String {
    let days = (secs / 86400) as i64;
    let rem = secs % 86400;
    // Howard Hinnant's civil_from_days.
    let z = days + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

/// The current time as [`iso8601_utc`].
pub fn now_utc() -> String {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    iso8601_utc(now)
}

/// Root-level metadata of a file.
#[derive(Debug, Clone)]
pub struct FileMeta {
    /// The command line that produced the file.
    pub command: String,
    /// The whole input configuration, JSON.
    pub config_json: String,
}

/// The root attributes and `/config` of a file.
pub fn root_tree(meta: &FileMeta) -> Tree {
    let mut t = Tree::default();
    t.attr(FORMAT_ATTR, vstr(FORMAT))
        .attr(FORMAT_VERSION_ATTR, AttrValue::I64(FORMAT_VERSION))
        .attr(FIBERNET_VERSION, vstr(env!("CARGO_PKG_VERSION")))
        .attr(CREATED, vstr(now_utc()))
        .attr(COMMAND, vstr(meta.command.clone()));
    t.group(CONFIG).attr(JSON, vstr(meta.config_json.clone()));
    t.group(SCENES);
    t
}

/// Write `tree` as a new file, atomically (temporary name, then rename; a
/// failed write removes the temporary file).
pub fn write_tree_file(path: &Path, tree: &Tree) -> Result<(), StoreError> {
    let mut fb = FileBuilder::new();
    for (n, v) in &tree.attrs {
        fb.set_attr(n, v.clone());
    }
    for (n, d) in &tree.datasets {
        d.build(fb.create_dataset(n));
    }
    for (n, sub) in &tree.groups {
        let mut g = fb.create_group(n);
        into_builder(sub, &mut g);
        fb.add_group(g.finish());
    }
    let bytes = fb.finish().map_err(|e| StoreError::Hdf5 {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let tmp = path.with_extension("h5.tmp");
    let io = |p: &Path, e: std::io::Error| StoreError::Io {
        path: p.display().to_string(),
        cause: e,
    };
    if let Err(e) = std::fs::write(&tmp, &bytes) {
        std::fs::remove_file(&tmp).ok();
        return Err(io(&tmp, e));
    }
    if let Err(e) = std::fs::rename(&tmp, path) {
        std::fs::remove_file(&tmp).ok();
        return Err(io(path, e));
    }
    Ok(())
}

/// Write a new file holding `scenes`, atomically, with its XDMF description beside it.
pub fn write_file(path: &Path, meta: &FileMeta, scenes: &[SceneRecord]) -> Result<(), StoreError> {
    let mut t = root_tree(meta);
    let sg = t
        .groups
        .iter_mut()
        .find(|(n, _)| n == SCENES)
        .map(|(_, g)| g)
        .expect("root has scenes");
    for sc in scenes {
        sg.groups
            .push((sc.id.clone(), scene_tree(sc, FieldPrecision::F64)));
    }
    write_tree_file(path, &t)?;
    crate::xdmf::write_beside(path)
}
