//! The stored analysis: `/scenes/<id>/analysis` of every analysed scene and
//! `/phase_diagrams`, written by `fibernet analyze` and read back by `plot`
//! and `reproduce` (so figures never recompute the measures). Every group,
//! dataset and attribute, with its shape and unit: docs/file-layout.md,
//! "The analysis" and "The phase diagrams". The diagrams are pure functions
//! of the scene analyses: reading a file back assembles them again from the
//! stored scene analyses.
//!
//! Each stored analysis is one module: [`cell`] and [`sheet`] are defined
//! by their types through the [`crate::codec`], boxes and fibers are named
//! series ([`series`]), and [`phase`] writes the diagrams and the scene
//! table ([`table`]). The attribute `analysis_kind` of a scene's group says
//! which.

pub mod cell;
mod parts;
pub mod phase;
mod series;
pub mod sheet;
pub mod table;

use std::path::Path;

use hdf5_pure::AttrValue;

use fibernet_analysis::analysis::Options;
use fibernet_analysis::fiber::FiberAnalysis;
use fibernet_analysis::file::{FileAnalysis, Parts, Use};
use fibernet_analysis::network_box::BoxAnalysis;

use crate::error::StoreError;
use crate::file::ResultFile;
use crate::keys::*;
use crate::record::attr_str;
use crate::sweepfile::SweepFile;
use crate::tree::Tree;
pub use phase::RHEOLOGY;

/// Attribute: which analysis the group holds (`cell`, `box`, `fiber` or `sheet`).
const ANALYSIS_KIND: &str = "analysis_kind";
/// The analysis kind of network boxes.
const BOX: &str = "box";
/// The analysis kind of single fibers.
const FIBER: &str = "fiber";

/// Store `fa` in the file at `path`, replacing what a previous analysis
/// stored (so running it twice gives the same contents).
pub fn store(path: &Path, fa: &FileAnalysis) -> Result<(), StoreError> {
    let shown = path.display().to_string();
    let layout = |scene: &str, e: crate::codec::Error| StoreError::Layout {
        path: shown.clone(),
        scene: scene.to_string(),
        reason: format!("its analysis cannot be stored: {e}"),
    };
    let group = |id: &str| format!("{SCENES}/{id}/{ANALYSIS}");
    let mut f = SweepFile::open(path)?;
    for a in &fa.scenes {
        let t = cell::write(a, &fa.options).map_err(|e| layout(&a.id, e))?;
        f.replace_group(&group(&a.id), &t)?;
    }
    for b in &fa.boxes {
        let mut t = series::series_tree(BOX, &b.to_series());
        series::summary_attrs(&mut t, &b.summary, "pa");
        f.replace_group(&group(&b.id), &t)?;
    }
    for a in &fa.fibers {
        let mut t = series::series_tree(FIBER, &a.to_series());
        series::summary_attrs(&mut t, &a.summary, "pn");
        t.attr("knee_estimate", AttrValue::F64(a.knee_estimate));
        f.replace_group(&group(&a.id), &t)?;
    }
    for a in &fa.sheets {
        let t = sheet::write(a).map_err(|e| layout(&a.id, e))?;
        f.replace_group(&group(&a.id), &t)?;
    }
    for e in fa
        .table
        .iter()
        .filter(|e| matches!(e.used, Use::Excluded(_)))
    {
        f.remove_group(&group(&e.id))?;
    }
    let t = phase::write(fa).map_err(|e| layout("", e))?;
    f.replace_group(PHASE_DIAGRAMS, &t)?;
    Ok(())
}

/// Read back what `analyze` stored in the file at `path` (the phase
/// diagrams assembled again from the stored scene analyses). Fails when the
/// file has not been analysed.
pub fn read(path: &Path) -> Result<FileAnalysis, StoreError> {
    let f = ResultFile::open(path)?;
    if !f.exists(PHASE_DIAGRAMS) {
        return Err(StoreError::NotAResultFile {
            path: path.display().to_string(),
            reason: "it holds no analysis: run `fibernet analyze` on it first".into(),
        });
    }
    let layout = |scene: &str, reason: String| StoreError::Layout {
        path: path.display().to_string(),
        scene: scene.to_string(),
        reason,
    };
    let mut parts = Parts::default();
    // The options the analysis ran with (files from before they were
    // stored: the defaults, with each scene's ring width below).
    let stored_options = f
        .attrs(PHASE_DIAGRAMS)
        .ok()
        .and_then(|a| attr_str(&a, ANALYSIS_OPTIONS))
        .and_then(|j| serde_json::from_str::<Options>(&j).ok());
    let mut options = stored_options.unwrap_or_default();
    let table_group = format!("{PHASE_DIAGRAMS}/{}", table::TABLE);
    let table = if f.exists(&table_group) {
        table::read(&f.tree(&table_group)?)
            .map_err(|e| layout("", format!("its scene table: {e}")))?
    } else {
        Vec::new()
    };
    for e in table.iter().filter(|e| !matches!(e.used, Use::Excluded(_))) {
        let id = e.id.as_str();
        let g = format!("{SCENES}/{id}/{ANALYSIS}");
        if !f.exists(&g) {
            continue;
        }
        let t: Tree = f.tree(&g)?;
        let bad =
            |what: &str, e: crate::codec::Error| layout(id, format!("its {what} analysis: {e}"));
        let lacks = |what: &str| layout(id, format!("its {what} analysis lacks a column"));
        match t.get_attr(ANALYSIS_KIND).and_then(|v| v.as_str()) {
            Some(cell::CELL) => {
                if stored_options.is_none() {
                    if let Some(w) = cell::ring_width_um(&t) {
                        options.rings.width_um = w;
                    }
                }
                parts.scenes.push(cell::read(&t, id).map_err(|e| bad("cell", e))?);
            }
            Some(sheet::SHEET) => parts.sheets.push(sheet::read(&t, id).map_err(|e| bad("sheet", e))?),
            Some(BOX) => {
                let rec = f.record(id, false)?;
                let cols = series::read_series(&f, &g)?;
                parts
                    .boxes
                    .push(BoxAnalysis::from_series(&rec, &cols).ok_or_else(|| lacks(BOX))?);
            }
            Some(FIBER) => {
                let rec = f.record(id, false)?;
                let cols = series::read_series(&f, &g)?;
                parts
                    .fibers
                    .push(FiberAnalysis::from_series(&rec, &cols).ok_or_else(|| lacks(FIBER))?);
            }
            other => {
                return Err(layout(
                    id,
                    match other {
                        Some(k) => format!(
                            "its analysis has `{ANALYSIS_KIND}` {k:?}: must be {}, {}, {BOX} or {FIBER}",
                            cell::CELL,
                            sheet::SHEET
                        ),
                        None => format!("its analysis has no attribute `{ANALYSIS_KIND}`"),
                    },
                ))
            }
        }
    }
    Ok(FileAnalysis::assemble(options, parts, table))
}
