//! Studies (`kind = "study"`): a cell sweep as the base point and model
//! axes varied one at a time around it, each variant a whole cell sweep
//! whose scene ids carry the variant's label (`<label>--<cell id>`);
//! measure axes vary how the base scenes are read (no new solves); named
//! points (the calibrated network) are extra variants.
//!
//! ```toml
//! name = "atlas"
//! kind = "study"
//! seeds = [1, 2]                 # per variant
//! base_seeds = [1, 2, 3, 4]      # at the base point (default: seeds)
//! [base]                         # a cell sweep file without name and seeds
//! network = { concentration_mg_ml = 3.0, n_el = 4 }
//! contraction = { max = 0.55, step = 0.05 }
//! single_cell = { aspect_ratios = [1.0, 16.0] }
//! [axes]                         # dotted paths into the base, one at a time
//! "network.fiber_length_um" = [5.0, 20.0]
//! "network.crosslinks" = ["pinned"]
//! [measures]                     # how the base scenes are read
//! er_measure = ["mean", "median"]
//! threshold = [0.5, 2.0]
//! zone_end = ["last_above"]
//! [[points]]                     # named variants: several paths at once
//! name = "calibrated"
//! set = { "network.fiber_length_um" = 12.0, "material.radius_um" = 0.1 }
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use fibernet_analysis::zone::{ErMeasure, ZoneEnd, ZoneRule};

use crate::axes::set_path;
use crate::error::SweepError;
use crate::grid::CellSweep;
use crate::plan::{invalid, sorted_unique, validate_seeds, OutputSpec, Planned};

pub use fibernet_analysis::study::{BASE, VARIANT_SEP};

/// Analysis-only axes: each value is one variant read off the base scenes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeasureAxes {
    /// Ring values other than the ratio of sums.
    pub er_measure: Vec<ErMeasure>,
    /// Thresholds other than 1.
    pub threshold: Vec<f64>,
    /// Zone ends other than the first failing ring.
    pub zone_end: Vec<ZoneEnd>,
}

/// A named point: several paths set together.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedPoint {
    /// Its label (a variant label).
    pub name: String,
    /// What it says about itself (for the report), e.g. what it was calibrated on.
    #[serde(default)]
    pub note: String,
    /// Dotted paths into the base and their values.
    pub set: BTreeMap<String, toml::Value>,
}

/// A study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Study name.
    pub name: String,
    /// Always `study`.
    pub kind: String,
    /// Seeds of every variant.
    pub seeds: Vec<u64>,
    /// Seeds of the base point (default: `seeds`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub base_seeds: Vec<u64>,
    /// The base point: a cell sweep without `name` and `seeds`.
    pub base: toml::Table,
    /// Model axes, varied one at a time.
    #[serde(default)]
    pub axes: BTreeMap<String, Vec<toml::Value>>,
    /// Measure axes.
    #[serde(default)]
    pub measures: MeasureAxes,
    /// Named points.
    #[serde(default)]
    pub points: Vec<NamedPoint>,
    /// What is stored.
    #[serde(default)]
    pub output: OutputSpec,
}

/// What a variant changes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Change {
    /// Nothing: the base point.
    Base,
    /// One model axis set to a value: (dotted path, value as text).
    Model(String, String),
    /// The base scenes read with another zone rule: (axis name, value as text).
    Measure(String, String, ZoneRule),
    /// A named point and its note.
    Point(String),
}

/// One variant of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    /// Label (the scene id prefix; the base's for measure variants).
    pub label: String,
    /// The axis it belongs to (`base`, a dotted path, a measure name, or the point's name).
    pub axis: String,
    /// What it changes.
    pub change: Change,
}

impl Variant {
    /// The label whose scenes this variant reads.
    pub fn scenes(&self) -> &str {
        match self.change {
            Change::Measure(..) => BASE,
            _ => &self.label,
        }
    }

    /// The zone rule it reads them with.
    pub fn rule(&self) -> ZoneRule {
        match &self.change {
            Change::Measure(_, _, r) => *r,
            _ => ZoneRule::default(),
        }
    }
}

/// A value as it appears in a label.
fn text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn serde_name<T: Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|j| j.as_str().map(str::to_string))
        .unwrap_or_default()
}

impl StudySpec {
    /// The study from a parsed file (its `kind` removed).
    pub fn from_table(mut raw: toml::Table) -> Result<Self, SweepError> {
        raw.insert("kind".into(), toml::Value::String("study".into()));
        let s: StudySpec = toml::Value::Table(raw)
            .try_into()
            .map_err(|e: toml::de::Error| invalid("study file", e.to_string()))?;
        for key in ["name", "seeds"] {
            if s.base.contains_key(key) {
                return Err(invalid(
                    &format!("base.{key}"),
                    "is set by the study; remove it",
                ));
            }
        }
        Ok(s)
    }

    /// Every variant, the base first.
    pub fn variants(&self) -> Result<Vec<Variant>, SweepError> {
        let mut out = vec![Variant {
            label: BASE.into(),
            axis: BASE.into(),
            change: Change::Base,
        }];
        for (path, values) in &self.axes {
            if values.is_empty() {
                return Err(invalid(&format!("axes.{path}"), "lists no values"));
            }
            let last = path.rsplit('.').next().unwrap_or(path);
            if matches!(last, "seed" | "seeds" | "name") {
                return Err(invalid(
                    &format!("axes.{path}"),
                    "cannot be a study axis: the study sets names and seeds itself (`seeds`, `base_seeds`), so its variants would solve the base again",
                ));
            }
            for v in values {
                out.push(Variant {
                    label: format!("{last}-{}", text(v)),
                    axis: path.clone(),
                    change: Change::Model(path.clone(), text(v)),
                });
            }
        }
        let m = &self.measures;
        let base = ZoneRule::default();
        for &e in &m.er_measure {
            out.push(Variant {
                label: format!("er_measure-{}", serde_name(&e)),
                axis: "er_measure".into(),
                change: Change::Measure(
                    "er_measure".into(),
                    serde_name(&e),
                    ZoneRule { measure: e, ..base },
                ),
            });
        }
        for &t in &m.threshold {
            if !(t.is_finite() && t > 0.0) {
                return Err(invalid(
                    "measures.threshold",
                    format!("must be positive, got {t}"),
                ));
            }
            out.push(Variant {
                label: format!("threshold-{t}"),
                axis: "threshold".into(),
                change: Change::Measure(
                    "threshold".into(),
                    format!("{t}"),
                    ZoneRule {
                        threshold: t,
                        ..base
                    },
                ),
            });
        }
        for &e in &m.zone_end {
            out.push(Variant {
                label: format!("zone_end-{}", serde_name(&e)),
                axis: "zone_end".into(),
                change: Change::Measure(
                    "zone_end".into(),
                    serde_name(&e),
                    ZoneRule { end: e, ..base },
                ),
            });
        }
        for p in &self.points {
            out.push(Variant {
                label: p.name.clone(),
                axis: p.name.clone(),
                change: Change::Point(p.note.clone()),
            });
        }
        let mut labels: Vec<&str> = out.iter().map(|v| v.label.as_str()).collect();
        for l in &labels {
            if l.is_empty() || l.contains('/') || l.contains(VARIANT_SEP) {
                return Err(invalid(
                    "study",
                    format!(
                        "variant label {l:?} must be non-empty, without '/' and {VARIANT_SEP:?}"
                    ),
                ));
            }
            if *l == fibernet_analysis::domain_check::TWIN {
                return Err(invalid(
                    "study",
                    format!("variant label {l:?} is reserved for domain-check twins"),
                ));
            }
        }
        labels.sort_unstable();
        if let Some(w) = labels.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid("study", format!("variant {} appears twice", w[0])));
        }
        Ok(out)
    }

    /// The cell sweep of one solved variant.
    pub fn sweep_of(&self, v: &Variant) -> Result<CellSweep, SweepError> {
        let mut t = self.base.clone();
        t.insert("name".into(), toml::Value::String(self.name.clone()));
        let seeds = if v.label == BASE && !self.base_seeds.is_empty() {
            &self.base_seeds
        } else {
            &self.seeds
        };
        t.insert(
            "seeds".into(),
            toml::Value::Array(
                seeds
                    .iter()
                    .map(|&s| toml::Value::Integer(s as i64))
                    .collect(),
            ),
        );
        let sets: Vec<(String, toml::Value)> = match &v.change {
            Change::Base | Change::Measure(..) => Vec::new(),
            Change::Model(path, value) => {
                let v = self.axes[path]
                    .iter()
                    .find(|x| text(x) == *value)
                    .cloned()
                    .ok_or_else(|| {
                        invalid(&format!("axes.{path}"), format!("has no value {value}"))
                    })?;
                vec![(path.clone(), v)]
            }
            Change::Point(_) => self
                .points
                .iter()
                .find(|p| p.name == v.label)
                .map(|p| p.set.iter().map(|(k, x)| (k.clone(), x.clone())).collect())
                .unwrap_or_default(),
        };
        for (path, value) in sets {
            set_path(&mut t, &path, value)
                .map_err(|e| invalid(&format!("variant {}: {path}", v.label), e))?;
        }
        toml::Value::Table(t)
            .try_into()
            .map_err(|e: toml::de::Error| invalid(&format!("variant {}", v.label), e.to_string()))
    }

    /// Every scene of every solved variant, ids `<label>--<cell id>`.
    ///
    /// Refused: a variant whose cells are traction cells (the study reads
    /// zones at prescribed contractions), and two solved variants, the base
    /// among them, that solve the same model (an axis value equal to the
    /// base's, or the same value written twice as `5` and `5.0`).
    pub fn plan(&self) -> Result<Vec<Planned>, SweepError> {
        validate_seeds(&self.seeds)?;
        if !self.base_seeds.is_empty() {
            validate_seeds(&self.base_seeds)?;
        }
        let mut out = Vec::new();
        let mut models: Vec<(String, String)> = Vec::new();
        for v in self.variants()? {
            if matches!(v.change, Change::Measure(..)) {
                continue;
            }
            let mut sweep = self.sweep_of(&v)?;
            if sweep.cells.boundary != fibernet_core::scene::cells::CellBoundary::Displacement {
                let field = match &v.change {
                    Change::Base => "base.cells.boundary".to_string(),
                    _ => format!("variant {}: cells.boundary", v.label),
                };
                return Err(invalid(
                    &field,
                    "must be \"displacement\" in a study: its measures read zones at prescribed contractions, which traction cells do not have (solve traction cells with `fibernet sweep`)",
                ));
            }
            // The model without seeds and provenance: what the solves differ in.
            let seeds = std::mem::take(&mut sweep.seeds);
            sweep.provenance = None;
            let model = serde_json::to_string(&sweep).unwrap_or_default();
            sweep.seeds = seeds;
            if let Some((other, _)) = models.iter().find(|(_, m)| *m == model) {
                return Err(invalid(
                    &format!("variant {}", v.label),
                    format!(
                        "solves the same model as {other}: remove the axis value that equals it"
                    ),
                ));
            }
            models.push((v.label.clone(), model));
            for mut p in sweep.plan().map_err(|e| match e {
                SweepError::Core(c) => invalid(&format!("variant {}", v.label), c.to_string()),
                other => other,
            })? {
                p.id = format!("{}{VARIANT_SEP}{}", v.label, p.id);
                p.spec.set_name(&p.id);
                out.push(p);
            }
        }
        sorted_unique(out)
    }
}
