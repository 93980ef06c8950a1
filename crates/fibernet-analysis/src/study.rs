//! The sensitivity atlas: the paper's headline numbers for every variant of
//! a study (a model choice changed one at a time around a base point, or
//! the base scenes read with another zone rule), each with its seed spread,
//! the effect of every axis on every number, and how many seeds each
//! number needs for a standard error below 20 % of its value.
//!
//! Headline quantities (pooled over the seeds of a variant; the spread is
//! over the per-seed values):
//! - `ar1_zone_50`, `ar16_zone_50`: the LA zone (r / r0) of a single cell of
//!   AR 1 and 16 at the step nearest 50 % contraction;
//! - `ar1_onset`: the first contraction at which the first LA ring of a
//!   circular cell is stretching dominated;
//! - `critical_ar1_50`, `critical_ar16_50`: the two-cell critical
//!   contraction at 50 um (strip rule `E_R > 1` whatever the zone rule);
//! - `ds_la_ar16`, `ds_sa_ar16`: `dS` of an AR 16 cell at its largest
//!   contraction (mean over seeds; no pooled value);
//! - `background_er`: `E_R` of the AR 1 rings from 30 um beyond the surface
//!   outwards (LA and SA sectors) at the first step, under the variant's
//!   ring value (the paper's premise: below 1, bending dominated).
//!
//! "none" (no zone, no onset, no tract) is shown as such; for the effects it
//! counts as the surface (zones, `a / r0`) or as the largest contraction
//! reached (onset, critical contraction).

use serde::{Deserialize, Serialize};

use crate::analysis::SceneAnalysis;
use crate::ensemble::{critical_ensemble, pool_rings, spread, Spread};
use crate::rings::Ring;
use crate::zone::{zone_by, ZoneRule};

/// The separator between a variant's label and a cell scene id.
pub const VARIANT_SEP: &str = "--";
/// The base point's label.
pub const BASE: &str = "base";
/// Rings this far beyond the surface and more are the background, um.
pub const BACKGROUND_FROM_UM: f64 = 30.0;

/// The variant label of a scene id (`None` for ids without one).
pub fn variant_of(id: &str) -> Option<&str> {
    id.split_once(VARIANT_SEP).map(|(l, _)| l)
}

/// Whether a scene belongs to the base of a study, or to no study.
pub fn is_base(id: &str) -> bool {
    matches!(variant_of(id), None | Some(BASE))
}

/// A headline quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// LA zone of AR 1 at 50 %.
    Ar1Zone50,
    /// LA zone of AR 16 at 50 %.
    Ar16Zone50,
    /// First stretching-dominated ring of AR 1.
    Ar1Onset,
    /// Critical contraction of two AR 1 cells 50 um apart.
    CriticalAr1At50,
    /// Critical contraction of two AR 16 cells 50 um apart.
    CriticalAr16At50,
    /// dS along LA, AR 16.
    DsLaAr16,
    /// dS along SA, AR 16.
    DsSaAr16,
    /// Background E_R at the first step.
    BackgroundEr,
}

/// Every quantity, in table order.
pub const QUANTITIES: [Quantity; 8] = [
    Quantity::Ar1Zone50,
    Quantity::Ar16Zone50,
    Quantity::Ar1Onset,
    Quantity::CriticalAr1At50,
    Quantity::CriticalAr16At50,
    Quantity::DsLaAr16,
    Quantity::DsSaAr16,
    Quantity::BackgroundEr,
];

impl Quantity {
    /// Short name (a column of the stored table).
    pub fn name(&self) -> &'static str {
        match self {
            Quantity::Ar1Zone50 => "ar1_zone_50",
            Quantity::Ar16Zone50 => "ar16_zone_50",
            Quantity::Ar1Onset => "ar1_onset",
            Quantity::CriticalAr1At50 => "critical_ar1_50",
            Quantity::CriticalAr16At50 => "critical_ar16_50",
            Quantity::DsLaAr16 => "ds_la_ar16",
            Quantity::DsSaAr16 => "ds_sa_ar16",
            Quantity::BackgroundEr => "background_er",
        }
    }

    /// A label of a few characters (chart axes).
    pub fn short(&self) -> &'static str {
        match self {
            Quantity::Ar1Zone50 => "zone 1",
            Quantity::Ar16Zone50 => "zone 16",
            Quantity::Ar1Onset => "onset 1",
            Quantity::CriticalAr1At50 => "crit 1",
            Quantity::CriticalAr16At50 => "crit 16",
            Quantity::DsLaAr16 => "dS LA",
            Quantity::DsSaAr16 => "dS SA",
            Quantity::BackgroundEr => "bg E_R",
        }
    }

    /// What it is, with its unit.
    pub fn doc(&self) -> &'static str {
        match self {
            Quantity::Ar1Zone50 => "LA zone of a circular cell at 50 % contraction (r / r0)",
            Quantity::Ar16Zone50 => "LA zone of an AR 16 cell at 50 % contraction (r / r0)",
            Quantity::Ar1Onset => {
                "contraction at which a circular cell's first LA ring is stretching dominated"
            }
            Quantity::CriticalAr1At50 => "critical contraction of two AR 1 cells 50 um apart",
            Quantity::CriticalAr16At50 => "critical contraction of two AR 16 cells 50 um apart",
            Quantity::DsLaAr16 => "dS along LA of an AR 16 cell at its largest contraction",
            Quantity::DsSaAr16 => "dS along SA of an AR 16 cell at its largest contraction",
            Quantity::BackgroundEr => "E_R 30 um and more beyond a circular cell at the first step",
        }
    }

    /// The paper's value, where it gives one.
    pub fn paper(&self) -> Option<f64> {
        match self {
            Quantity::Ar1Zone50 => Some(2.5),
            Quantity::Ar16Zone50 => Some(10.0),
            Quantity::Ar1Onset => Some(0.35),
            Quantity::CriticalAr1At50 => Some(0.8),
            Quantity::CriticalAr16At50 => Some(0.1),
            Quantity::DsLaAr16 => Some(0.1),
            Quantity::DsSaAr16 => Some(0.04),
            Quantity::BackgroundEr => None,
        }
    }
}

/// One quantity of one variant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Value {
    /// The pooled value (None: "none", or not measurable).
    pub pooled: Option<f64>,
    /// Whether the variant has the scenes the quantity needs.
    pub available: bool,
    /// The value "none" stands for in effects (the surface, the largest contraction).
    pub none_as: f64,
    /// Spread of the per-seed values.
    pub seeds: Spread,
}

impl Value {
    fn missing() -> Self {
        Value {
            pooled: None,
            available: false,
            none_as: f64::NAN,
            seeds: spread(&[]),
        }
    }

    /// The number used for effects: the pooled value, or what "none" stands for.
    pub fn numeric(&self) -> f64 {
        if !self.available {
            return f64::NAN;
        }
        self.pooled.unwrap_or(self.none_as)
    }
}

fn single<'a>(scenes: &[&'a SceneAnalysis], ar: f64) -> Vec<&'a SceneAnalysis> {
    scenes
        .iter()
        .copied()
        .filter(|s| s.separation_um.is_none() && (s.aspect_ratio - ar).abs() < 1e-9)
        .collect()
}

fn pair<'a>(scenes: &[&'a SceneAnalysis], ar: f64, d: f64) -> Vec<&'a SceneAnalysis> {
    scenes
        .iter()
        .copied()
        .filter(|s| {
            s.separation_um.is_some_and(|x| (x - d).abs() < 1e-9)
                && (s.aspect_ratio - ar).abs() < 1e-9
        })
        .collect()
}

/// The step of `c` nearest `eps`, if within half a percent.
fn step_at(c: &[f64], eps: f64) -> Option<usize> {
    let k = (0..c.len()).min_by(|&a, &b| (c[a] - eps).abs().total_cmp(&(c[b] - eps).abs()))?;
    ((c[k] - eps).abs() < 0.005).then_some(k)
}

fn zone_at(m: &[&SceneAnalysis], eps: f64, rule: &ZoneRule) -> Value {
    let Some(first) = m.first() else {
        return Value::missing();
    };
    let Some(k) = step_at(&first.contraction, eps) else {
        return Value::missing();
    };
    let r0 = first.r0_um;
    let at: Vec<&[Ring]> = m
        .iter()
        .filter(|s| s.la.len() > k)
        .map(|s| s.la[k].as_slice())
        .collect();
    let per: Vec<Option<f64>> = at
        .iter()
        .map(|p| zone_by(p, r0, rule).map(|z| z.r_over_r0))
        .collect();
    Value {
        pooled: zone_by(&pool_rings(&at), r0, rule).map(|z| z.r_over_r0),
        available: true,
        none_as: first.semi_axes_um[0] / r0,
        seeds: spread(&per),
    }
}

fn onset(m: &[&SceneAnalysis], rule: &ZoneRule) -> Value {
    if m.is_empty() {
        return Value::missing();
    }
    let longest = m
        .iter()
        .max_by_key(|s| s.contraction.len())
        .expect("members");
    let c = &longest.contraction;
    let first_ring = |p: &[Ring]| p.first().is_some_and(|r| rule.above(r));
    let pooled = (0..c.len()).find_map(|k| {
        let at: Vec<&[Ring]> = m
            .iter()
            .filter(|s| s.la.len() > k)
            .map(|s| s.la[k].as_slice())
            .collect();
        first_ring(&pool_rings(&at)).then_some(c[k])
    });
    let per: Vec<Option<f64>> = m
        .iter()
        .map(|s| {
            (0..s.contraction.len()).find_map(|k| first_ring(&s.la[k]).then_some(s.contraction[k]))
        })
        .collect();
    Value {
        pooled,
        available: true,
        none_as: c.last().copied().unwrap_or(f64::NAN),
        seeds: spread(&per),
    }
}

fn critical(m: &[&SceneAnalysis]) -> Value {
    if m.is_empty() {
        return Value::missing();
    }
    let (pooled, seeds) = critical_ensemble(m);
    let reach = m
        .iter()
        .filter_map(|s| s.contraction.last().copied())
        .fold(f64::NAN, f64::max);
    Value {
        pooled,
        available: true,
        none_as: reach,
        seeds,
    }
}

fn ds(m: &[&SceneAnalysis], la: bool) -> Value {
    let vals: Vec<Option<f64>> = m
        .iter()
        .filter_map(|s| {
            let (li, si) = &s.orientation_initial;
            let (l, x) = s.orientation.last()?;
            Some(Some(if la { l.s - li.s } else { x.s - si.s }))
        })
        .collect();
    if vals.is_empty() {
        return Value::missing();
    }
    let sp = spread(&vals);
    Value {
        pooled: (sp.n > 0).then_some(sp.mean),
        available: true,
        none_as: f64::NAN,
        seeds: sp,
    }
}

/// The background rings of a scene's first step: LA and SA rings from
/// [`BACKGROUND_FROM_UM`] beyond the surface.
fn background_rings(s: &SceneAnalysis) -> Vec<Ring> {
    let (Some(la), Some(sa)) = (s.la.first(), s.sa.first()) else {
        return Vec::new();
    };
    let [a, b] = s.semi_axes_um;
    la.iter()
        .filter(|r| r.r_inner >= a + BACKGROUND_FROM_UM)
        .chain(sa.iter().filter(|r| r.r_inner >= b + BACKGROUND_FROM_UM))
        .copied()
        .collect()
}

/// The rings of `rings` pooled into one ring (energies summed, mean and
/// median count-weighted).
fn one_ring(rings: &[Ring]) -> Option<Ring> {
    let profiles: Vec<&[Ring]> = rings.iter().map(std::slice::from_ref).collect();
    pool_rings(&profiles).pop()
}

fn background(m: &[&SceneAnalysis], rule: &ZoneRule) -> Value {
    if m.is_empty() {
        return Value::missing();
    }
    let per_scene: Vec<Vec<Ring>> = m.iter().map(|s| background_rings(s)).collect();
    let all: Vec<Ring> = per_scene.iter().flatten().copied().collect();
    let per: Vec<Option<f64>> = per_scene
        .iter()
        .map(|r| {
            one_ring(r)
                .map(|x| rule.value(&x))
                .filter(|v| v.is_finite())
        })
        .collect();
    Value {
        pooled: one_ring(&all)
            .map(|x| rule.value(&x))
            .filter(|v| v.is_finite()),
        available: !all.is_empty(),
        none_as: f64::NAN,
        seeds: spread(&per),
    }
}

/// Every quantity of the scenes `scenes` read with `rule`.
pub fn quantities(scenes: &[&SceneAnalysis], rule: &ZoneRule) -> Vec<Value> {
    QUANTITIES
        .iter()
        .map(|q| match q {
            Quantity::Ar1Zone50 => zone_at(&single(scenes, 1.0), 0.5, rule),
            Quantity::Ar16Zone50 => zone_at(&single(scenes, 16.0), 0.5, rule),
            Quantity::Ar1Onset => onset(&single(scenes, 1.0), rule),
            Quantity::CriticalAr1At50 => critical(&pair(scenes, 1.0, 50.0)),
            Quantity::CriticalAr16At50 => critical(&pair(scenes, 16.0, 50.0)),
            Quantity::DsLaAr16 => ds(&single(scenes, 16.0), true),
            Quantity::DsSaAr16 => ds(&single(scenes, 16.0), false),
            Quantity::BackgroundEr => background(&single(scenes, 1.0), rule),
        })
        .collect()
}

/// A variant as the atlas sees it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AtlasRow {
    /// Variant label.
    pub label: String,
    /// Its axis (`base`, a dotted path, a measure name, a point's name).
    pub axis: String,
    /// Its value on the axis, as text.
    pub value: String,
    /// One value per quantity, in [`QUANTITIES`] order.
    pub values: Vec<Value>,
}

/// The atlas of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Atlas {
    /// Study name.
    pub name: String,
    /// Rows, the base first.
    pub rows: Vec<AtlasRow>,
    /// Seeds each quantity needs at the base point for a standard error below
    /// 20 % of its value (None: not measurable there).
    pub seeds_needed: Vec<Option<usize>>,
}

/// What one variant is: its label, axis, value text, the label of the
/// scenes it reads and the rule it reads them with.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantRef {
    /// Label.
    pub label: String,
    /// Axis.
    pub axis: String,
    /// Value on the axis, as text.
    pub value: String,
    /// Label of the scenes it reads.
    pub scenes: String,
    /// Zone rule.
    pub rule: ZoneRule,
}

/// Seeds needed for a standard error `std / sqrt(n)` below 20 % of `|mean|`.
pub fn seeds_needed(s: &Spread) -> Option<usize> {
    if s.n < 2 || !s.std.is_finite() || s.mean == 0.0 {
        return None;
    }
    let n = (s.std / (0.2 * s.mean.abs())).powi(2).ceil() as usize;
    Some(n.max(1))
}

/// The atlas of `scenes` (every scene of a study file) over `variants`.
pub fn atlas(name: &str, scenes: &[SceneAnalysis], variants: &[VariantRef]) -> Atlas {
    let rows: Vec<AtlasRow> = variants
        .iter()
        .map(|v| {
            let members: Vec<&SceneAnalysis> = scenes
                .iter()
                .filter(|s| variant_of(&s.id) == Some(v.scenes.as_str()))
                .collect();
            AtlasRow {
                label: v.label.clone(),
                axis: v.axis.clone(),
                value: v.value.clone(),
                values: quantities(&members, &v.rule),
            }
        })
        .collect();
    let seeds_needed = rows
        .iter()
        .find(|r| r.label == BASE)
        .map(|r| r.values.iter().map(|v| seeds_needed(&v.seeds)).collect())
        .unwrap_or_else(|| vec![None; QUANTITIES.len()]);
    Atlas {
        name: name.to_string(),
        rows,
        seeds_needed,
    }
}

impl Atlas {
    /// The axes in row order (the base first), each once.
    pub fn axes(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for r in &self.rows {
            if !out.contains(&r.axis.as_str()) {
                out.push(&r.axis);
            }
        }
        out
    }

    /// The effect of `axis` on quantity `q`: the largest change of its
    /// numeric value over the axis's variants, relative to the base value
    /// (NaN where not measurable).
    pub fn effect(&self, axis: &str, q: usize) -> f64 {
        let Some(base) = self.rows.iter().find(|r| r.label == BASE) else {
            return f64::NAN;
        };
        let b = base.values[q].numeric();
        self.rows
            .iter()
            .filter(|r| r.axis == axis)
            .map(|r| ((r.values[q].numeric() - b) / b.abs()).abs())
            .filter(|x| x.is_finite())
            .fold(f64::NAN, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_needed_from_the_spread() {
        let s = spread(&[Some(1.0), Some(3.0)]);
        // mean 2, std sqrt(2): (sqrt 2 / 0.4)^2 = 12.5 -> 13.
        assert_eq!(seeds_needed(&s), Some(13));
        assert_eq!(seeds_needed(&spread(&[Some(1.0)])), None);
        assert!(is_base("single-ar1-seed1") && is_base("base--single-ar1-seed1"));
        assert!(!is_base("n_el-2--single-ar1-seed1"));
        assert_eq!(variant_of("n_el-2--single-ar1-seed1"), Some("n_el-2"));
    }
}
