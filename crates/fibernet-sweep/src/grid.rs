//! Sweep files (TOML, `data/sweeps/`): grids of cell scenes.
//!
//! ```toml
//! name = "paper"
//! seeds = [1, 2, 3, 4]                # independent networks per grid point
//! [network]                           # as in a scene file, without `seed`
//! concentration_mg_ml = 3.0
//! n_el = 4
//! [contraction]
//! max = 0.55
//! step = 0.025
//! [domain]                            # domain sizing rule (see `Sizing`)
//! margin_um = 60.0
//! margin_per_semi_axis = 3.0
//! [single_cell]
//! aspect_ratios = [1.0, 2.0, 4.0, 8.0, 16.0]
//! [two_cell]
//! aspect_ratios = [1.0, 2.0, 4.0, 8.0, 16.0]
//! separations_um = [50.0, 62.5, 75.0, 87.5, 100.0]
//! ```

use serde::{Deserialize, Serialize};

use fibernet_core::params::material::Material;
use fibernet_core::params::scene::{
    CellsSpec, ContractionSpec, DomainSpec, NetworkGenSpec, SceneSpec,
};
use fibernet_core::params::SolverSpec;

use crate::error::SweepError;

/// How each scene's domain is sized from its cells (DESIGN section 4).
///
/// Half widths: `x_ext + m` along x and `y_ext + m` along y, where `x_ext`
/// and `y_ext` are the extents of the cells (`a + d/2` and `b`) and
/// `m = margin_um + margin_per_semi_axis * a`; rounded up to `round_to_um`.
/// With the defaults (60 um, 3) an AR 1 cell gets 160 x 160 um, AR 4 190 x 180
/// um, AR 16 250 x 220 um; the boundary checks at those sizes held 0.5 to 1.9 %
/// of the energy near the edge (seed 1, BENCHMARKS.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sizing {
    /// Margin beyond the cells, um.
    pub margin_um: f64,
    /// Extra margin per um of the long semi-axis `a`.
    pub margin_per_semi_axis: f64,
    /// Round domain sides up to a multiple of this, um.
    pub round_to_um: f64,
}

impl Default for Sizing {
    fn default() -> Self {
        Sizing {
            margin_um: 60.0,
            margin_per_semi_axis: 3.0,
            round_to_um: 10.0,
        }
    }
}

/// The single-cell grid: aspect ratios (times seeds times contraction steps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingleCellGrid {
    /// Aspect ratios.
    pub aspect_ratios: Vec<f64>,
    /// Contraction steps of this grid (default: the sweep's).
    #[serde(default)]
    pub contraction: Option<ContractionSpec>,
}

/// The two-cell grid: aspect ratios times centre separations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoCellGrid {
    /// Aspect ratios.
    pub aspect_ratios: Vec<f64>,
    /// Centre-to-centre separations, um.
    pub separations_um: Vec<f64>,
    /// Contraction steps of this grid (default: the sweep's); the paper's
    /// two-cell map reaches about 90 %.
    #[serde(default)]
    pub contraction: Option<ContractionSpec>,
}

/// Cell options shared by every scene of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CellOptions {
    /// Cell area, um^2.
    pub area_um2: f64,
    /// Clamp the rotation of cell-surface nodes.
    pub clamp_rotation: bool,
}

impl Default for CellOptions {
    fn default() -> Self {
        CellOptions {
            area_um2: 50.0,
            clamp_rotation: false,
        }
    }
}

/// What a sweep stores of each scene.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Precision of the per-step fields.
    pub field_precision: crate::store::write::FieldPrecision,
}

/// A whole sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Sweep name.
    pub name: String,
    /// Network seeds: one realisation per seed and grid point.
    pub seeds: Vec<u64>,
    /// Network generation (its `seed` is taken from `seeds`).
    pub network: NetworkGenSpec,
    /// Fiber material.
    #[serde(default)]
    pub material: Material,
    /// Contraction steps.
    #[serde(default)]
    pub contraction: ContractionSpec,
    /// Domain sizing.
    #[serde(default)]
    pub domain: Sizing,
    /// Cell options.
    #[serde(default)]
    pub cells: CellOptions,
    /// Single-cell grid.
    #[serde(default)]
    pub single_cell: Option<SingleCellGrid>,
    /// Two-cell grid.
    #[serde(default)]
    pub two_cell: Option<TwoCellGrid>,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
    /// What is stored.
    #[serde(default)]
    pub output: OutputSpec,
}

/// Which grid a scene belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GridKind {
    /// One cell.
    SingleCell,
    /// Two cells.
    TwoCell,
}

/// One scene of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// Scene id (group name).
    pub id: String,
    /// Grid.
    pub kind: GridKind,
    /// Aspect ratio.
    pub aspect_ratio: f64,
    /// Separation (two cells), um.
    pub separation_um: Option<f64>,
    /// Seed.
    pub seed: u64,
    /// The scene.
    pub spec: SceneSpec,
}

fn invalid(field: &str, rule: impl Into<String>) -> SweepError {
    SweepError::Core(fibernet_core::CoreError::invalid(field, rule))
}

impl SweepSpec {
    /// Parse TOML; unknown keys are errors, and so is `network.seed`.
    pub fn from_toml(text: &str) -> Result<Self, SweepError> {
        let raw: toml::Table =
            toml::from_str(text).map_err(|e| invalid("sweep file", e.to_string()))?;
        if raw.get("network").and_then(|n| n.get("seed")).is_some() {
            return Err(invalid(
                "network.seed",
                "is set per scene from `seeds` in a sweep; remove it",
            ));
        }
        toml::from_str(text).map_err(|e| invalid("sweep file", e.to_string()))
    }

    /// The canonical configuration (JSON) whose hash identifies the sweep.
    pub fn canonical_json(&self) -> String {
        serde_json::to_string(self).expect("a sweep spec serialises")
    }

    /// The domain of a scene with cells of aspect ratio `ar`, separation `d`.
    pub fn domain_for(&self, ar: f64, d: Option<f64>) -> DomainSpec {
        let r0 = (self.cells.area_um2 / std::f64::consts::PI).sqrt();
        let (a, b) = (r0 * ar.sqrt(), r0 / ar.sqrt());
        let s = &self.domain;
        let m = s.margin_um + s.margin_per_semi_axis * a;
        let round = |w: f64| (w / s.round_to_um).ceil() * s.round_to_um;
        DomainSpec {
            width_um: round(2.0 * (a + d.unwrap_or(0.0) / 2.0 + m)),
            height_um: round(2.0 * (b + m)),
        }
    }

    /// Every scene of the sweep, validated, sorted by id.
    pub fn plan(&self) -> Result<Vec<Planned>, SweepError> {
        if self.name.is_empty() || self.name.contains('/') {
            return Err(invalid(
                "name",
                format!("must be a non-empty name without '/', got {:?}", self.name),
            ));
        }
        if self.seeds.is_empty() {
            return Err(invalid("seeds", "must list at least one seed"));
        }
        let mut s = self.seeds.clone();
        s.sort_unstable();
        s.dedup();
        if s.len() != self.seeds.len() {
            return Err(invalid(
                "seeds",
                format!("must not repeat a seed, got {:?}", self.seeds),
            ));
        }
        let sz = &self.domain;
        for (f, v) in [
            ("domain.margin_um", sz.margin_um),
            ("domain.round_to_um", sz.round_to_um),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(
                    f,
                    format!("must be a positive finite number, got {v}"),
                ));
            }
        }
        if !(sz.margin_per_semi_axis.is_finite() && sz.margin_per_semi_axis >= 0.0) {
            return Err(invalid(
                "domain.margin_per_semi_axis",
                format!("must be >= 0, got {}", sz.margin_per_semi_axis),
            ));
        }
        let mut points: Vec<(GridKind, f64, Option<f64>, ContractionSpec)> = Vec::new();
        if let Some(g) = &self.single_cell {
            if g.aspect_ratios.is_empty() {
                return Err(invalid("single_cell.aspect_ratios", "is empty"));
            }
            let c = g.contraction.unwrap_or(self.contraction);
            points.extend(
                g.aspect_ratios
                    .iter()
                    .map(|&ar| (GridKind::SingleCell, ar, None, c)),
            );
        }
        if let Some(g) = &self.two_cell {
            if g.aspect_ratios.is_empty() || g.separations_um.is_empty() {
                return Err(invalid(
                    "two_cell",
                    "needs at least one aspect ratio and one separation",
                ));
            }
            let c = g.contraction.unwrap_or(self.contraction);
            for &ar in &g.aspect_ratios {
                points.extend(
                    g.separations_um
                        .iter()
                        .map(|&d| (GridKind::TwoCell, ar, Some(d), c)),
                );
            }
        }
        if points.is_empty() {
            return Err(invalid(
                "sweep",
                "the grid is empty: give [single_cell] or [two_cell] with values",
            ));
        }
        let mut out = Vec::new();
        for (kind, ar, d, contraction) in points {
            for &seed in &self.seeds {
                let id = match (kind, d) {
                    (GridKind::SingleCell, _) => format!("single-ar{ar}-seed{seed}"),
                    (GridKind::TwoCell, Some(d)) => format!("two-ar{ar}-d{d}-seed{seed}"),
                    (GridKind::TwoCell, None) => unreachable!("two-cell points carry a separation"),
                };
                let spec = SceneSpec {
                    name: Some(id.clone()),
                    domain: self.domain_for(ar, d),
                    network: NetworkGenSpec {
                        seed,
                        ..self.network
                    },
                    material: self.material,
                    cells: CellsSpec {
                        aspect_ratio: ar,
                        area_um2: self.cells.area_um2,
                        count: if d.is_some() { 2 } else { 1 },
                        separation_um: d,
                        angle_deg: 0.0,
                        clamp_rotation: self.cells.clamp_rotation,
                    },
                    contraction,
                    solver: self.solver,
                };
                spec.validate()
                    .map_err(|e| invalid(&format!("scene {id}"), e.to_string()))?;
                out.push(Planned {
                    id,
                    kind,
                    aspect_ratio: ar,
                    separation_um: d,
                    seed,
                    spec,
                });
            }
        }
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
