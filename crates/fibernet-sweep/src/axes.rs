//! Sweeps of any scene kind other than `cell`: a base scene crossed with
//! axes of its own parameters, times seeds.
//!
//! ```toml
//! name = "stretch-concentrations"
//! kind = "stretch"
//! seeds = [1, 2, 3, 4]
//! [scene]                      # a scene file of that kind, without kind, name and seed
//! domain = { width_um = 60.0, height_um = 60.0 }
//! network = { concentration_mg_ml = 3.0, n_el = 2 }
//! strain = { max = 0.1, step = 0.02 }
//! [axes]                       # dotted paths into the scene, crossed with each other
//! "network.concentration_mg_ml" = [2.0, 3.0, 4.0, 5.0]
//! ```
//!
//! `points` (optional) lists tables of dotted paths set together (zipped,
//! not crossed: a calibration map's realisations), each point crossed with
//! the axes:
//!
//! ```toml
//! [[points]]
//! "network.fiber_length_um" = 10.0
//! "material.radius_um" = 0.125
//! ```
//!
//! Scene ids are `<kind>-<last key><value>-...-seed<S>` (point keys, then
//! axes, in key order), e.g. `stretch-concentration_mg_ml3-seed1`. Kinds
//! without a random network (`fiber`) take no seeds: one scene per point.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use fibernet_core::scene::SceneSpec;

use crate::error::SweepError;
use crate::plan::{invalid, sorted_unique, validate_seeds, OutputSpec, Planned};

/// A base scene crossed with parameter axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSweep {
    /// Sweep name.
    pub name: String,
    /// Scene kind.
    pub kind: String,
    /// Network seeds: one realisation per seed and grid point (none for
    /// kinds without a random network).
    #[serde(default)]
    pub seeds: Vec<u64>,
    /// The base scene (empty: the kind's defaults).
    #[serde(default)]
    pub scene: toml::Table,
    /// Points: dotted paths set together, each point crossed with the axes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<BTreeMap<String, toml::Value>>,
    /// Parameter axes: dotted key paths into the scene and their values.
    #[serde(default)]
    pub axes: BTreeMap<String, Vec<toml::Value>>,
    /// What is stored.
    #[serde(default)]
    pub output: OutputSpec,
}

/// Set the value at the dotted `path` of `table`, creating tables on the way.
pub fn set_path(table: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let keys: Vec<&str> = path.split('.').collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(format!("{path:?} is not a dotted key path"));
    }
    let mut t = table;
    for k in &keys[..keys.len() - 1] {
        let next = t
            .entry(k.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = next
            .as_table_mut()
            .ok_or_else(|| format!("{path:?}: {k} is not a table"))?;
    }
    t.insert(keys[keys.len() - 1].to_string(), value);
    Ok(())
}

/// A value as it appears in a scene id (floats without a trailing `.0`).
fn label(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => format!("{x}"),
        toml::Value::Integer(i) => format!("{i}"),
        toml::Value::String(s) => s.clone(),
        toml::Value::Boolean(b) => format!("{b}"),
        other => other.to_string(),
    }
}

impl SceneSweep {
    /// The sweep of `kind` from a parsed file (without `kind`).
    pub fn from_table(kind: &str, mut raw: toml::Table) -> Result<Self, SweepError> {
        raw.insert("kind".into(), toml::Value::String(kind.to_string()));
        let s: SceneSweep = toml::Value::Table(raw)
            .try_into()
            .map_err(|e: toml::de::Error| invalid("sweep file", e.to_string()))?;
        s.check()?;
        Ok(s)
    }

    /// Refuse what the sweep sets itself: the scene's kind, name and seed.
    pub fn check(&self) -> Result<(), SweepError> {
        let kind = &self.kind;
        for key in ["kind", "name"] {
            if self.scene.contains_key(key) {
                return Err(invalid(
                    &format!("scene.{key}"),
                    format!("is set by the sweep (kind {kind:?}, names from scene ids); remove it"),
                ));
            }
        }
        if self
            .scene
            .get("network")
            .and_then(|n| n.get("seed"))
            .is_some()
        {
            return Err(invalid(
                "scene.network.seed",
                "is set per scene from `seeds` in a sweep; remove it",
            ));
        }
        Ok(())
    }

    /// Every scene of the sweep, validated, sorted by id.
    pub fn plan(&self) -> Result<Vec<Planned>, SweepError> {
        let kind = self.kind.as_str();
        self.check()?;
        let points: Vec<BTreeMap<String, toml::Value>> = if self.points.is_empty() {
            vec![BTreeMap::new()]
        } else {
            self.points.clone()
        };
        let axes: Vec<(&String, &Vec<toml::Value>)> = self.axes.iter().collect();
        for (k, v) in &axes {
            if v.is_empty() {
                return Err(invalid(&format!("axes.{k}"), "lists no values"));
            }
        }
        // Every combination of axis values (odometer order).
        let mut combos: Vec<Vec<usize>> = vec![Vec::new()];
        for (_, values) in &axes {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    (0..values.len()).map(move |i| {
                        let mut c = c.clone();
                        c.push(i);
                        c
                    })
                })
                .collect();
        }
        let mut out = Vec::new();
        for (point, combo) in points
            .iter()
            .flat_map(|p| combos.iter().map(move |c| (p, c)))
        {
            let mut table = self.scene.clone();
            let mut labels = vec![kind.to_string()];
            for (key, value) in point {
                set_path(&mut table, key, value.clone())
                    .map_err(|e| invalid(&format!("points.{key}"), e))?;
                let last = key.rsplit('.').next().unwrap_or(key);
                labels.push(format!("{last}{}", label(value)));
            }
            for ((key, values), &i) in axes.iter().zip(combo) {
                set_path(&mut table, key, values[i].clone())
                    .map_err(|e| invalid(&format!("axes.{key}"), e))?;
                let last = key.rsplit('.').next().unwrap_or(key);
                labels.push(format!("{last}{}", label(&values[i])));
            }
            table.insert("kind".into(), toml::Value::String(kind.to_string()));
            let seeded = SceneSpec::from_table(table.clone())
                .map_err(|e| invalid(&format!("scene {}", labels.join("-")), e.to_string()))?
                .seed()
                .is_some();
            if seeded {
                validate_seeds(&self.seeds)?;
            } else if !self.seeds.is_empty() {
                return Err(invalid(
                    "seeds",
                    format!("a {kind} scene has no random network: give no seeds"),
                ));
            }
            let seeds: Vec<Option<u64>> = if seeded {
                self.seeds.iter().map(|&s| Some(s)).collect()
            } else {
                vec![None]
            };
            for seed in seeds {
                let id = match seed {
                    Some(seed) => format!("{}-seed{seed}", labels.join("-")),
                    None => labels.join("-"),
                };
                let mut spec = SceneSpec::from_table(table.clone())
                    .map_err(|e| invalid(&format!("scene {id}"), e.to_string()))?;
                if let Some(seed) = seed {
                    spec.set_seed(seed)?;
                }
                let seed = seed.unwrap_or(0);
                spec.set_name(&id);
                spec.validate()
                    .map_err(|e| invalid(&format!("scene {id}"), e.to_string()))?;
                out.push(Planned {
                    cost: spec.size_hint(),
                    id,
                    seed,
                    spec,
                });
            }
        }
        sorted_unique(out)
    }
}
