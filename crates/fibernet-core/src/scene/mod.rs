//! Scene kinds: what a scene file describes and how it becomes an energy
//! model with a load path.
//!
//! A scene file (TOML) names its kind, `kind = "cell" | "stretch" | ...`
//! (`cell` when omitted); `fibernet run --network` makes a `network` scene
//! from the JSON network format. Every kind is one module here holding its
//! parameters and its builder, and provides, through [`Scene`]:
//! - its energy model ([`FieldModel`]: a frame of beams, a triangulated sheet, ...);
//! - its load path: what the load factor of an output step means
//!   ([`LoadPath`]: a contraction, a strain);
//! - its derived per-step measures (the boundary check of a cell scene,
//!   the nominal stress of a stretched box), named with units;
//! - its description for the result file (attributes and node or element sets).
//!
//! The runner (`fibernet-sweep`), the file codec (`fibernet-store`) and the
//! analysis see only these, so adding a kind means one module here, its
//! name in [`Kind`] and one variant of [`SceneSpec`] (ARCHITECTURE.md).

pub mod boundary;
pub mod cells;
#[cfg(test)]
mod embedded_shear_tests;
pub mod far_field;
pub mod fiber;
pub mod kind;
pub mod neo_hookean;
pub mod network;
pub mod network_box;
pub mod random_network;
pub mod traction;

pub use boundary::BoundaryCheck;
pub use cells::{CellScene, CellSceneSpec, CellsSpec, NetworkStats};
pub use fiber::{FiberScene, FiberSceneSpec};
pub use kind::Kind;
pub use network::NetworkScene;
pub use network_box::{BoxScene, BoxSceneSpec, ShearSceneSpec};

use serde::{Deserialize, Serialize};

use crate::error::CoreError;
use crate::model::{FieldModel, Fields};
use crate::network::Refinement;
use crate::params::network::NetworkSpec;
use crate::params::scene::RefineSpec;
use crate::params::solver::SolverSpec;

/// A scene of any kind, as given in a scene file (`kind` selects the variant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SceneSpec {
    /// A random network around one or two contracting cells.
    Cell(CellSceneSpec),
    /// A frame given node by node (the JSON network format).
    Network(Box<NetworkSpec>),
    /// A random network box, bottom edge clamped, top edge pulled up.
    Stretch(BoxSceneSpec),
    /// A square random network box, bottom edge clamped, top edge sheared.
    Shear(ShearSceneSpec),
    /// One fiber, clamped at its base, its top moved sideways with its rotation held.
    Fiber(FiberSceneSpec),
    /// The cells in a neo-Hookean sheet (the networks' continuum twin).
    NeoHookean(neo_hookean::NeoHookeanSceneSpec),
}

impl SceneSpec {
    /// Parse a scene file (TOML). Without a `kind` key it is a cell scene.
    /// Every kind refuses unknown keys; messages name the key.
    pub fn from_toml(text: &str) -> Result<Self, CoreError> {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| CoreError::invalid("scene file", e.to_string()))?;
        if !table.contains_key("kind") {
            // Parsed from the text itself, so messages keep line numbers;
            // the key's dotted path comes from the same parse of the table
            // (whose messages end "in `network.n_el`").
            return toml::from_str(text).map(SceneSpec::Cell).map_err(|e| {
                let from_table = toml::Value::Table(table.clone())
                    .try_into::<cells::CellSceneSpec>()
                    .err()
                    .map(|t| t.to_string());
                let key = from_table
                    .as_deref()
                    .and_then(|m| m.rsplit_once("in `"))
                    .and_then(|(_, k)| k.split_once('`'))
                    .map(|(k, _)| k.to_string());
                CoreError::invalid(key.unwrap_or_else(|| "scene file".into()), e.to_string())
            });
        }
        Self::from_table(table)
    }

    /// A scene from a parsed TOML table (without `kind`: a cell scene).
    pub fn from_table(mut table: toml::Table) -> Result<Self, CoreError> {
        let kind = match table.remove("kind") {
            None => Kind::DEFAULT.name().to_string(),
            Some(toml::Value::String(k)) => k,
            Some(other) => {
                return Err(CoreError::invalid(
                    "kind",
                    format!("must be a string such as \"cell\", got {other}"),
                ))
            }
        };
        let value = toml::Value::Table(table);
        let bad = |e: toml::de::Error| CoreError::invalid("scene file", e.to_string());
        match Kind::from_name(&kind) {
            Some(Kind::Cell) => Ok(SceneSpec::Cell(value.try_into().map_err(bad)?)),
            Some(Kind::Stretch) => Ok(SceneSpec::Stretch(value.try_into().map_err(bad)?)),
            Some(Kind::Shear) => Ok(SceneSpec::Shear(value.try_into().map_err(bad)?)),
            Some(Kind::Fiber) => Ok(SceneSpec::Fiber(value.try_into().map_err(bad)?)),
            Some(Kind::NeoHookean) => Ok(SceneSpec::NeoHookean(value.try_into().map_err(bad)?)),
            Some(Kind::Network) => Err(CoreError::invalid(
                "kind",
                "network scenes come from the JSON network format: use `fibernet run --network FILE.json`",
            )),
            None => Err(CoreError::invalid(
                "kind",
                format!("must be one of {}, got {kind:?}", Kind::file_names()),
            )),
        }
    }

    /// The network box of a `stretch` or `shear` scene.
    pub fn network_box(&self) -> Option<&BoxSceneSpec> {
        match self {
            SceneSpec::Stretch(s) => Some(s),
            SceneSpec::Shear(s) => Some(&s.0),
            _ => None,
        }
    }

    /// The kind.
    pub fn kind(&self) -> Kind {
        match self {
            SceneSpec::Cell(_) => Kind::Cell,
            SceneSpec::Network(_) => Kind::Network,
            SceneSpec::Stretch(_) => Kind::Stretch,
            SceneSpec::Shear(_) => Kind::Shear,
            SceneSpec::Fiber(_) => Kind::Fiber,
            SceneSpec::NeoHookean(_) => Kind::NeoHookean,
        }
    }

    /// The parameters of the kind, behind the interface every kind provides.
    pub fn params(&self) -> &dyn KindSpec {
        match self {
            SceneSpec::Cell(s) => s,
            SceneSpec::Network(s) => s.as_ref(),
            SceneSpec::Stretch(s) => s,
            SceneSpec::Shear(s) => s,
            SceneSpec::Fiber(s) => s,
            SceneSpec::NeoHookean(s) => s,
        }
    }

    /// The same, mutable.
    pub fn params_mut(&mut self) -> &mut dyn KindSpec {
        match self {
            SceneSpec::Cell(s) => s,
            SceneSpec::Network(s) => s.as_mut(),
            SceneSpec::Stretch(s) => s,
            SceneSpec::Shear(s) => s,
            SceneSpec::Fiber(s) => s,
            SceneSpec::NeoHookean(s) => s,
        }
    }

    /// The scene's own name, if it gives one.
    pub fn name(&self) -> Option<&str> {
        self.params().name()
    }

    /// Set the scene's name (sweeps name every scene by its id).
    pub fn set_name(&mut self, name: &str) {
        self.params_mut().set_name(name)
    }

    /// The random-network seed, for kinds that have one.
    pub fn seed(&self) -> Option<u64> {
        self.params().seed()
    }

    /// Set the random-network seed (an error for kinds without one).
    pub fn set_seed(&mut self, seed: u64) -> Result<(), CoreError> {
        self.params_mut().set_seed(seed)
    }

    /// The solver options.
    pub fn solver(&self) -> &SolverSpec {
        self.params().solver()
    }

    /// Number of output steps.
    pub fn n_steps(&self) -> usize {
        self.params().n_steps()
    }

    /// What the load factor of an output step means.
    pub fn load_path(&self) -> LoadPath {
        self.params().load_path()
    }

    /// A size estimate for scheduling (larger scenes start first).
    pub fn size_hint(&self) -> f64 {
        self.params().size_hint()
    }

    /// Check every field and the rules that join them.
    pub fn validate(&self) -> Result<(), CoreError> {
        self.params().validate()
    }

    /// The two-pass refinement the scene asks for, if any.
    pub fn refine(&self) -> Option<RefineSpec> {
        self.params().refine()
    }

    /// Build the scene with the segments of `refinement` refined (the
    /// second pass of [`SceneSpec::refine`]).
    pub fn build_refined(&self, refinement: &Refinement) -> Result<Box<dyn Scene>, CoreError> {
        self.params().build_refined(refinement)
    }

    /// Build the scene: its network or mesh, its energy model and load path.
    pub fn build(&self) -> Result<Box<dyn Scene>, CoreError> {
        self.params().build()
    }

    /// Refuse a scene whose estimated memory exceeds `limit_gb` before it is
    /// built, naming its size and what makes it large.
    pub fn check_size(&self, limit_gb: f64) -> Result<(), CoreError> {
        let Some(e) = self.params().estimate() else {
            return Ok(());
        };
        if e.gigabytes() <= limit_gb {
            return Ok(());
        }
        Err(CoreError::invalid(
            "scene size",
            format!(
                "about {:.2e} nodes, {:.2e} elements and {:.2e} DOFs would need about {:.1} GB, \
                 above the limit of {limit_gb} GB (raise it with --max-memory-gb); {}",
                e.nodes,
                e.elements,
                e.dofs,
                e.gigabytes(),
                e.hint
            ),
        ))
    }
}

/// What the parameters of every scene kind provide.
pub trait KindSpec {
    /// The scene's own name, if it gives one.
    fn name(&self) -> Option<&str>;
    /// Set the scene's name (sweeps name every scene by its id).
    fn set_name(&mut self, name: &str);
    /// The random-network seed, for kinds that have one.
    fn seed(&self) -> Option<u64>;
    /// Set the random-network seed (an error for kinds without one).
    fn set_seed(&mut self, seed: u64) -> Result<(), CoreError>;
    /// The solver options.
    fn solver(&self) -> &SolverSpec;
    /// Number of output steps.
    fn n_steps(&self) -> usize;
    /// What the load factor of an output step means.
    fn load_path(&self) -> LoadPath;
    /// A size estimate for scheduling: the domain area (um^2) of random
    /// networks, the element count of given networks.
    fn size_hint(&self) -> f64;
    /// Check every field and the rules that join them.
    fn validate(&self) -> Result<(), CoreError>;
    /// Build the scene.
    fn build(&self) -> Result<Box<dyn Scene>, CoreError>;
    /// The two-pass refinement asked for (kinds with a random network).
    fn refine(&self) -> Option<RefineSpec> {
        None
    }
    /// Build the scene with the segments of `refinement` refined (kinds
    /// with a random network; the others refuse).
    fn build_refined(&self, refinement: &Refinement) -> Result<Box<dyn Scene>, CoreError> {
        let _ = refinement;
        Err(CoreError::invalid(
            "network.refine",
            "applies to scenes with a random network (cell, stretch, shear)",
        ))
    }
    /// Its size before it is built, where it can be known.
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate>;
}

/// Attribute of random-network kinds: the network seed.
pub const SEED: &str = "seed";
/// Attribute of random-network kinds: what pruning removed (JSON, [`crate::network::PruneReport`]).
pub const PRUNE_REPORT: &str = "prune_report";
/// Attribute of random-network kinds: facts of the generated network (JSON, [`crate::network::NetworkStats`]).
pub const NETWORK_STATS: &str = "network_stats";
/// Id set of random-network kinds: the fiber of every element.
pub const FIBER: &str = "fiber";

/// What the load factor `lambda` of an output step means: the value
/// `lambda * full` of a named quantity (a contraction, a strain).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadPath {
    /// Name of the quantity (a dataset under `steps/`).
    pub name: &'static str,
    /// Its unit (empty when dimensionless).
    pub unit: &'static str,
    /// Its value at full load (`lambda = 1`).
    pub full: f64,
}

impl LoadPath {
    /// The quantity at load factor `lambda`.
    pub fn at(&self, lambda: f64) -> f64 {
        lambda * self.full
    }
}

/// A named per-step quantity: its name (a dataset under `steps/`), unit
/// and meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Measure {
    /// Dataset name.
    pub name: &'static str,
    /// Unit (empty when dimensionless).
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
}

/// A value of a scene attribute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Meta {
    /// Text (JSON included).
    Str(String),
    /// Floating point.
    F64(f64),
    /// Integer.
    I64(i64),
}

/// A named list of node or element ids (or per-element integers), with its meaning.
#[derive(Debug, Clone, PartialEq)]
pub struct IdSet {
    /// Dataset name (under `mesh/`).
    pub name: String,
    /// What the values are.
    pub doc: String,
    /// The values.
    pub values: Vec<u32>,
    /// Values per row: 1 for a list, `k` for a table of `k` columns
    /// (stored `(len / k, k)`, as a mesh's elements).
    pub width: usize,
}

/// What a kind adds to the common record: attributes and id sets.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Description {
    /// Attributes of the scene group.
    pub attrs: Vec<(String, Meta)>,
    /// Id sets stored under `mesh/`.
    pub sets: Vec<IdSet>,
}

/// A built scene: an energy model with its load path, measures and description.
pub trait Scene: Send {
    /// The energy model the solvers run on.
    fn model(&mut self) -> &mut dyn FieldModel;
    /// Number of output steps.
    fn n_steps(&self) -> usize;
    /// The load factors of the output steps when they are not equally
    /// spaced (`None`: `k / n_steps`).
    fn load_factors(&self) -> Option<Vec<f64>> {
        None
    }
    /// What the load factor of an output step means.
    fn load(&self) -> LoadPath;
    /// The derived per-step measures, in the order [`Scene::measure`] gives them.
    fn measures(&self) -> &'static [Measure];
    /// The measures of one solved state.
    fn measure(&self, fields: &Fields) -> Vec<f64>;
    /// Why a converged state is not a physical one (for example a traction
    /// cell whose surface passed its centre), if it is not: the runner
    /// then stops the path there with this cause and keeps the steps
    /// before it.
    fn check_state(&self, _fields: &Fields) -> Option<String> {
        None
    }
    /// Warnings about the stored steps (for example a domain too small),
    /// from their measures (one row per step, in the order of [`Scene::measures`]).
    fn warnings(&self, measured: &[Vec<f64>]) -> Vec<String>;
    /// Attributes and id sets for the result file.
    fn describe(&self) -> Description;
    /// Solver options.
    fn solver(&self) -> &SolverSpec;
    /// One line about the built model for progress output.
    fn summary(&self) -> String;
    /// The segment of every element, for kinds made of a random network's
    /// segments (what a refinement pass flags).
    fn element_segments(&self) -> Option<&[u32]> {
        None
    }
}
