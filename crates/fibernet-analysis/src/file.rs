//! The analysis of a whole result file: every scene's measures by kind,
//! the phase diagrams, and what was left out and why. The file itself is
//! read through [`Source`] (implemented by `fibernet-store`), so this crate
//! knows no file format.

use serde::{Deserialize, Serialize};

use fibernet_core::record::SceneRecord;

use crate::analysis::{analyze_scene, Options, SceneAnalysis};
use crate::data::SceneData;
use crate::error::AnalysisError;
use crate::network_box::{analyze_box, BoxAnalysis};
use crate::phase::{self, SingleCellPhase, TwoCellPhase};

/// What a source tells of a scene without reading it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneHead {
    /// Scene kind.
    pub kind: String,
    /// Complete (no failure).
    pub complete: bool,
    /// Stored steps.
    pub steps: usize,
}

/// Where scene records come from.
pub trait Source {
    /// Scene ids, sorted.
    fn scene_ids(&self) -> Result<Vec<String>, AnalysisError>;
    /// Kind and status of scene `id`.
    fn head(&self, id: &str) -> Result<SceneHead, AnalysisError>;
    /// The record of scene `id`; `fields`: with every step's fields.
    fn record(&self, id: &str, fields: bool) -> Result<SceneRecord, AnalysisError>;
}

/// Everything `analyze` computes for a file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FileAnalysis {
    /// The options used.
    pub options: Options,
    /// Per cell scene.
    pub scenes: Vec<SceneAnalysis>,
    /// Per network-box scene.
    pub boxes: Vec<BoxAnalysis>,
    /// Single-cell phase diagram.
    pub single: Option<SingleCellPhase>,
    /// Two-cell phase diagram.
    pub two: Option<TwoCellPhase>,
}

impl FileAnalysis {
    /// Assemble the phase diagrams from scene analyses.
    pub fn assemble(options: Options, scenes: Vec<SceneAnalysis>, boxes: Vec<BoxAnalysis>) -> Self {
        FileAnalysis {
            options,
            single: phase::single_cell(&scenes),
            two: phase::two_cell(&scenes),
            scenes,
            boxes,
        }
    }
}

/// The analysis of one record by its kind: `None` for kinds without one
/// (`network`) and for records without stored steps.
pub enum KindAnalysis {
    /// A cell scene.
    Cell(Box<SceneAnalysis>),
    /// A network box.
    Box(BoxAnalysis),
}

/// Analyse one record.
pub fn analyze_record(
    rec: &SceneRecord,
    o: &Options,
) -> Result<Option<KindAnalysis>, AnalysisError> {
    if rec.steps.is_empty() {
        return Ok(None);
    }
    Ok(match rec.spec.kind() {
        "cell" => Some(KindAnalysis::Cell(Box::new(analyze_scene(
            &SceneData::from_record(rec)?,
            o,
        )))),
        "stretch" => Some(KindAnalysis::Box(analyze_box(rec)?)),
        _ => None,
    })
}

/// Analyse every complete scene of `src`; `progress` sees each id analysed.
pub fn analyze_all(
    src: &dyn Source,
    o: &Options,
    progress: &mut dyn FnMut(&str),
) -> Result<FileAnalysis, AnalysisError> {
    let (mut scenes, mut boxes) = (Vec::new(), Vec::new());
    for id in src.scene_ids()? {
        let head = src.head(&id)?;
        if !head.complete || head.steps == 0 || head.kind == "network" {
            continue;
        }
        let rec = src.record(&id, true)?;
        match analyze_record(&rec, o)? {
            Some(KindAnalysis::Cell(a)) => scenes.push(*a),
            Some(KindAnalysis::Box(b)) => boxes.push(b),
            None => continue,
        }
        progress(&id);
    }
    Ok(FileAnalysis::assemble(*o, scenes, boxes))
}
