//! The analysis of a whole result file: every scene's measures by kind,
//! the phase diagrams, and what was left out and why. The file itself is
//! read through [`Source`] (implemented by `fibernet_sweep::analyze::FileSource`
//! over the store's result file), so this crate
//! knows no file format.

use serde::{Deserialize, Serialize};

use fibernet_core::record::{Failure, SceneRecord};
use fibernet_core::scene::Kind;

use crate::analysis::{analyze_scene, Options, SceneAnalysis};
use crate::data::SceneData;
use crate::error::AnalysisError;
use crate::fiber::{analyze_fiber, FiberAnalysis};
use crate::network_box::{analyze_box, BoxAnalysis};
use crate::phase::{self, SingleCellPhase, TwoCellPhase};
use crate::rheology::{self, RheologyGroup};
use crate::sheet::{analyze_sheet, SheetAnalysis};

/// Where scene records come from.
pub trait Source {
    /// Scene ids, sorted.
    fn scene_ids(&self) -> Result<Vec<String>, AnalysisError>;
    /// The record of scene `id`; `fields`: with every step's fields.
    fn record(&self, id: &str, fields: bool) -> Result<SceneRecord, AnalysisError>;
}

/// How a scene entered the pooled measures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Use {
    /// Every requested step, pooled.
    Pooled,
    /// The solver stopped early: its converged steps are pooled.
    Truncated,
    /// Left out, for this reason.
    Excluded(String),
}

impl Use {
    /// `pooled`, `truncated` or `excluded`.
    pub fn label(&self) -> &'static str {
        match self {
            Use::Pooled => "pooled",
            Use::Truncated => "truncated",
            Use::Excluded(_) => "excluded",
        }
    }
}

/// One scene of the file as the analysis saw it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneEntry {
    /// Scene id.
    pub id: String,
    /// Kind.
    pub kind: String,
    /// Aspect ratio of its cells (NaN for other kinds).
    pub aspect_ratio: f64,
    /// Centre separation of two cells, um (NaN otherwise).
    pub separation_um: f64,
    /// Seed (0 without one).
    pub seed: u64,
    /// Steps stored and requested.
    pub steps: (usize, usize),
    /// The load quantity of the last stored step (NaN without one).
    pub last_load: f64,
    /// Stored steps whose accepted state is a saddle.
    pub saddle_steps: usize,
    /// Limit points the solver's path crossed over the stored steps.
    #[serde(default)]
    pub limit_points: usize,
    /// Largest share of the energy within one fiber length of the edge (NaN when not measured).
    pub boundary_share: f64,
    /// Wall time of building and solving it, s.
    pub wall_time_s: f64,
    /// How it entered the pooled measures.
    pub used: Use,
}

/// The per-scene analyses of a file, by kind.
#[derive(Debug, Clone, Default)]
pub struct Parts {
    /// Cell scenes.
    pub scenes: Vec<SceneAnalysis>,
    /// Network boxes.
    pub boxes: Vec<BoxAnalysis>,
    /// Single fibers.
    pub fibers: Vec<FiberAnalysis>,
    /// Neo-Hookean sheets.
    pub sheets: Vec<SheetAnalysis>,
}

impl Parts {
    /// Add one analysis by its kind.
    pub fn push(&mut self, a: KindAnalysis) {
        match a {
            KindAnalysis::Cell(a) => self.scenes.push(*a),
            KindAnalysis::Box(b) => self.boxes.push(b),
            KindAnalysis::Fiber(f) => self.fibers.push(f),
            KindAnalysis::Sheet(f) => self.sheets.push(*f),
        }
    }
}

/// Everything `analyze` computes for a file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FileAnalysis {
    /// The options used.
    pub options: Options,
    /// Per cell scene that was pooled (truncated ones included).
    pub scenes: Vec<SceneAnalysis>,
    /// Per network-box scene.
    pub boxes: Vec<BoxAnalysis>,
    /// Per single-fiber scene.
    pub fibers: Vec<FiberAnalysis>,
    /// Per neo-Hookean sheet scene.
    #[serde(default)]
    pub sheets: Vec<SheetAnalysis>,
    /// Shear ensembles, one per network.
    pub rheology: Vec<RheologyGroup>,
    /// The calibration map over the ensembles given by line density.
    pub calibration: Option<crate::calibration::CalibrationMap>,
    /// Single-cell phase diagram.
    pub single: Option<SingleCellPhase>,
    /// Two-cell phase diagram.
    pub two: Option<TwoCellPhase>,
    /// Every scene of the file and how it was used.
    pub table: Vec<SceneEntry>,
}

impl FileAnalysis {
    /// Assemble the phase diagrams and shear ensembles from scene analyses.
    pub fn assemble(options: Options, parts: Parts, table: Vec<SceneEntry>) -> Self {
        let rheology = rheology::ensembles(&parts.boxes);
        // A study's variants are not pooled with its base point.
        let variants = parts.scenes.iter().any(|s| !crate::study::is_base(&s.id));
        let base: Vec<SceneAnalysis> = if variants {
            parts
                .scenes
                .iter()
                .filter(|s| crate::study::is_base(&s.id))
                .cloned()
                .collect()
        } else {
            Vec::new()
        };
        let base = if variants { &base } else { &parts.scenes };
        FileAnalysis {
            options,
            single: phase::single_cell(base),
            two: phase::two_cell(base),
            calibration: crate::calibration::map(&rheology),
            rheology,
            scenes: parts.scenes,
            boxes: parts.boxes,
            fibers: parts.fibers,
            sheets: parts.sheets,
            table,
        }
    }

    /// The scenes left out or truncated, one line each: id, aspect ratio,
    /// seed, how far it got and why (domain-check twins, never pooled, are
    /// not listed: [`crate::domain_check`]).
    pub fn exceptions(&self) -> Vec<String> {
        self.table
            .iter()
            .filter(|e| e.used != Use::Pooled && !crate::domain_check::is_twin(e))
            .map(|e| {
                let reach = if e.last_load.is_finite() {
                    format!("last stored load {:.3}", e.last_load)
                } else {
                    "no stored step".to_string()
                };
                let what = match &e.used {
                    Use::Excluded(r) => format!("excluded: {r}"),
                    _ => "truncated: its converged steps are pooled".to_string(),
                };
                let what_scene = if e.aspect_ratio.is_finite() {
                    format!("AR {}", e.aspect_ratio)
                } else {
                    e.kind.clone()
                };
                format!(
                    "{} ({what_scene}, seed {}, {} of {} steps, {reach}): {what}",
                    e.id, e.seed, e.steps.0, e.steps.1
                )
            })
            .collect()
    }
}

/// Whether `rec` is a traction-controlled cell scene.
fn is_traction(rec: &SceneRecord) -> bool {
    matches!(&rec.spec, fibernet_core::scene::SceneSpec::Cell(c)
        if c.cells.boundary == fibernet_core::scene::cells::CellBoundary::Traction)
}

/// The entry of a record, before it is used.
fn entry(rec: &SceneRecord) -> SceneEntry {
    let (ar, sep) = match &rec.spec {
        fibernet_core::scene::SceneSpec::Cell(c) => (
            c.cells.aspect_ratio,
            c.cells.separation_um.unwrap_or(f64::NAN),
        ),
        fibernet_core::scene::SceneSpec::NeoHookean(c) => (
            c.cells.aspect_ratio,
            c.cells.separation_um.unwrap_or(f64::NAN),
        ),
        _ => (f64::NAN, f64::NAN),
    };
    let share = rec
        .measure(fibernet_core::scene::cells::MEASURES[0].name)
        .map(|v| v.iter().copied().fold(0.0, f64::max))
        .unwrap_or(f64::NAN);
    SceneEntry {
        id: rec.id.clone(),
        kind: rec.spec.kind().to_string(),
        aspect_ratio: ar,
        separation_um: sep,
        seed: rec.spec.seed().unwrap_or(0),
        steps: (rec.steps.len(), rec.steps_requested),
        last_load: rec.load.values.last().copied().unwrap_or(f64::NAN),
        saddle_steps: rec.saddle_steps(),
        limit_points: rec.steps.iter().map(|s| s.limit_points).sum(),
        boundary_share: share,
        wall_time_s: rec.wall_time_s,
        used: Use::Pooled,
    }
}

/// The analysis of one record by its kind: `None` for kinds without one
/// (`network`) and for records without stored steps.
pub enum KindAnalysis {
    /// A cell scene.
    Cell(Box<SceneAnalysis>),
    /// A network box.
    Box(BoxAnalysis),
    /// A single fiber.
    Fiber(FiberAnalysis),
    /// A neo-Hookean sheet.
    Sheet(Box<SheetAnalysis>),
}

/// How the analysis of a file uses the record `head` (read with or without
/// its fields): pooled, truncated at its last converged step, or left out
/// and why (a given network, a traction cell, a failed build, no step, a
/// saddle as an accepted state unless `o.include_saddles`).
pub fn use_of(head: &SceneRecord, o: &Options) -> Use {
    let saddle_steps = head.saddle_steps();
    match &head.failure {
        _ if head.spec.kind() == Kind::Network => {
            Use::Excluded("a given network: no pooled measure".into())
        }
        _ if is_traction(head) => Use::Excluded(
            "a traction cell: its contraction is measured (cell_contraction), not prescribed, and the ring, zone and phase analyses pool prescribed contractions".into(),
        ),
        Some(Failure::Build(reason)) => Use::Excluded(format!("could not be built: {reason}")),
        _ if head.steps.is_empty() => Use::Excluded("no step converged".into()),
        _ if saddle_steps > 0 && !o.include_saddles => Use::Excluded(format!(
            "the accepted state is a saddle (negative pivots left) at {saddle_steps} of its steps"
        )),
        Some(Failure::Solve(_)) => Use::Truncated,
        None => Use::Pooled,
    }
}

/// Analyse one record.
pub fn analyze_record(
    rec: &SceneRecord,
    o: &Options,
) -> Result<Option<KindAnalysis>, AnalysisError> {
    if rec.steps.is_empty() {
        return Ok(None);
    }
    use fibernet_core::scene::SceneSpec;
    // Matched on the kind itself, so a new kind cannot go unanalysed
    // silently: it does not compile until it says what its analysis is.
    Ok(match &rec.spec {
        SceneSpec::Cell(_) => {
            let mut a = analyze_scene(&SceneData::from_record(rec)?, o);
            a.limit_points = rec.steps.iter().map(|s| s.limit_points).collect();
            Some(KindAnalysis::Cell(Box::new(a)))
        }
        SceneSpec::Stretch(_) | SceneSpec::Shear(_) => Some(KindAnalysis::Box(analyze_box(rec)?)),
        SceneSpec::Fiber(_) => Some(KindAnalysis::Fiber(analyze_fiber(rec)?)),
        SceneSpec::NeoHookean(_) => Some(KindAnalysis::Sheet(Box::new(analyze_sheet(
            rec,
            o.pixel_um,
            o.displacement_threshold_um,
        )?))),
        // A network given node by node has no measure of the paper's.
        SceneSpec::Network(_) => None,
    })
}

/// Analyse every scene of `src`: complete ones are pooled, failed ones with
/// their converged steps, and scenes without steps or with a saddle as an
/// accepted state (unless `o.include_saddles`) are left out; every scene is
/// in the table with how it was used. `progress` sees each line of news.
pub fn analyze_all(
    src: &dyn Source,
    o: &Options,
    progress: &mut dyn FnMut(&str),
) -> Result<FileAnalysis, AnalysisError> {
    let (mut parts, mut table) = (Parts::default(), Vec::new());
    let mut widths: Vec<(String, f64)> = Vec::new();
    for id in src.scene_ids()? {
        let head = src.record(&id, false)?;
        if let fibernet_core::scene::SceneSpec::Cell(c) = &head.spec {
            widths.push((id.clone(), c.domain.width_um));
        }
        let mut e = entry(&head);
        let kind = head.spec.kind();
        e.used = use_of(&head, o);
        if !matches!(e.used, Use::Excluded(_)) {
            let rec = src.record(&id, true)?;
            match analyze_record(&rec, o)? {
                Some(a) => parts.push(a),
                None => e.used = Use::Excluded(format!("no analysis for the {kind} kind")),
            }
        }
        progress(&match &e.used {
            Use::Pooled => format!("analyzed {id}"),
            Use::Truncated => format!("analyzed {id}: truncated at its last converged step"),
            Use::Excluded(r) => format!("left out {id}: {r}"),
        });
        table.push(e);
    }
    let width_of = |id: &str| widths.iter().find(|(i, _)| i == id).map(|w| w.1);
    crate::domain_check::pair(&mut parts, &mut table, &width_of);
    Ok(FileAnalysis::assemble(*o, parts, table))
}
