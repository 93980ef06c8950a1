//! Sweep files and their plans: every sweep file names a scene kind
//! (`kind`, `cell` when omitted) and expands into a sorted list of scenes,
//! one per grid point and seed, each with a deterministic id.
//!
//! - `cell` sweeps ([`CellSweep`]): the paper's single-cell and two-cell grids;
//! - any other kind ([`SceneSweep`]): a base scene crossed with axes of its
//!   parameters.

use serde::{Deserialize, Serialize};

use fibernet_core::scene::Kind;
use fibernet_core::scene::SceneSpec;

pub use crate::axes::SceneSweep;
use crate::error::SweepError;
pub use crate::grid::CellSweep;

/// What a sweep stores of each scene.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Precision of the per-step fields.
    pub field_precision: fibernet_store::FieldPrecision,
}

/// A sweep file of any kind (stored as its JSON: a cell sweep as it is,
/// any other with its `kind`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SweepSpec {
    /// Grids of cell scenes.
    Cell(Box<CellSweep>),
    /// A base scene of any other kind crossed with parameter axes.
    Scenes(SceneSweep),
    /// A study: a cell sweep and model axes varied one at a time around it.
    Study(Box<crate::study::StudySpec>),
}

/// One scene of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// Scene id (group name).
    pub id: String,
    /// Seed.
    pub seed: u64,
    /// A size estimate for ordering (domain area, um^2): large scenes start first.
    pub cost: f64,
    /// The scene.
    pub spec: SceneSpec,
}

pub(crate) fn invalid(field: &str, rule: impl Into<String>) -> SweepError {
    SweepError::Core(fibernet_core::CoreError::invalid(field, rule))
}

/// At least one seed, none repeated.
pub(crate) fn validate_seeds(seeds: &[u64]) -> Result<(), SweepError> {
    if seeds.is_empty() {
        return Err(invalid("seeds", "must list at least one seed"));
    }
    let mut s = seeds.to_vec();
    s.sort_unstable();
    s.dedup();
    if s.len() != seeds.len() {
        return Err(invalid(
            "seeds",
            format!("must not repeat a seed, got {seeds:?}"),
        ));
    }
    Ok(())
}

/// Sort planned scenes by id and refuse repeated ids.
pub(crate) fn sorted_unique(mut out: Vec<Planned>) -> Result<Vec<Planned>, SweepError> {
    out.sort_by(|a, b| a.id.cmp(&b.id));
    for w in out.windows(2) {
        if w[0].id == w[1].id {
            return Err(invalid(
                "sweep",
                format!("scene {} appears twice (repeated grid values)", w[0].id),
            ));
        }
    }
    Ok(out)
}

impl SweepSpec {
    /// The planned scenes of the sweep whose canonical JSON is `config`
    /// that are not among `ids` (`None` when `config` is not a sweep's or
    /// does not plan).
    pub fn missing(config: &str, ids: &[String]) -> Option<Vec<String>> {
        let spec: SweepSpec = serde_json::from_str(config).ok()?;
        let plan = spec.plan().ok()?;
        Some(
            plan.into_iter()
                .map(|p| p.id)
                .filter(|id| !ids.contains(id))
                .collect(),
        )
    }

    /// Parse a sweep file (TOML); unknown keys are errors, and so is a seed
    /// in the scene (seeds come from `seeds`).
    pub fn from_toml(text: &str) -> Result<Self, SweepError> {
        let mut raw: toml::Table =
            toml::from_str(text).map_err(|e| invalid("sweep file", e.to_string()))?;
        let kind = match raw.remove("kind") {
            None => Kind::DEFAULT.name().to_string(),
            Some(toml::Value::String(k)) => k,
            Some(other) => {
                return Err(invalid(
                    "kind",
                    format!("must be a string such as \"cell\", got {other}"),
                ))
            }
        };
        let bad = |e: toml::de::Error| invalid("sweep file", e.to_string());
        if kind == "study" {
            return Ok(SweepSpec::Study(Box::new(
                crate::study::StudySpec::from_table(raw)?,
            )));
        }
        match Kind::from_name(&kind).filter(|k| Kind::IN_FILES.contains(k)) {
            Some(Kind::Cell) => {
                if raw.get("network").and_then(|n| n.get("seed")).is_some() {
                    return Err(invalid(
                        "network.seed",
                        "is set per scene from `seeds` in a sweep; remove it",
                    ));
                }
                // Parsed from the text itself when it names no kind, so
                // messages keep their line numbers.
                let spec = if text_has_kind(text) {
                    toml::Value::Table(raw).try_into().map_err(bad)?
                } else {
                    toml::from_str(text).map_err(bad)?
                };
                Ok(SweepSpec::Cell(Box::new(spec)))
            }
            Some(other) => Ok(SweepSpec::Scenes(SceneSweep::from_table(
                other.name(),
                raw,
            )?)),
            None => Err(invalid(
                "kind",
                format!("must be one of {}, study, got {kind:?}", Kind::file_names()),
            )),
        }
    }

    /// The sweep name.
    pub fn name(&self) -> &str {
        match self {
            SweepSpec::Cell(s) => &s.name,
            SweepSpec::Scenes(s) => &s.name,
            SweepSpec::Study(s) => &s.name,
        }
    }

    /// The seeds.
    pub fn seeds(&self) -> &[u64] {
        match self {
            SweepSpec::Cell(s) => &s.seeds,
            SweepSpec::Scenes(s) => &s.seeds,
            SweepSpec::Study(s) => &s.seeds,
        }
    }

    /// What is stored of each scene.
    pub fn output(&self) -> OutputSpec {
        match self {
            SweepSpec::Cell(s) => s.output,
            SweepSpec::Scenes(s) => s.output,
            SweepSpec::Study(s) => s.output,
        }
    }

    /// The canonical configuration (JSON) whose hash identifies the sweep.
    pub fn canonical_json(&self) -> String {
        serde_json::to_string(self).expect("a sweep spec serialises")
    }

    /// Every scene of the sweep, validated, sorted by id.
    pub fn plan(&self) -> Result<Vec<Planned>, SweepError> {
        let name = self.name();
        if name.is_empty() || name.contains('/') {
            return Err(invalid(
                "name",
                format!("must be a non-empty name without '/', got {name:?}"),
            ));
        }
        match self {
            SweepSpec::Cell(s) => s.plan(),
            SweepSpec::Scenes(s) => s.plan(),
            SweepSpec::Study(s) => s.plan(),
        }
    }
}

fn text_has_kind(text: &str) -> bool {
    toml::from_str::<toml::Table>(text)
        .map(|t| t.contains_key("kind"))
        .unwrap_or(false)
}

/// A shard `K/N`: the scenes whose index in id order is `K - 1` modulo `N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("shard must be K/N with 1 <= K <= N, got {s}");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl Shard {
    /// The scenes of this shard (deterministic: by index in id order).
    pub fn select(&self, plan: &[Planned]) -> Vec<Planned> {
        plan.iter()
            .enumerate()
            .filter(|(i, _)| i % self.n == self.k - 1)
            .map(|(_, p)| p.clone())
            .collect()
    }
}
