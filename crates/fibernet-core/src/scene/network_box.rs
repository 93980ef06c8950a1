//! Network boxes: a random network in a rectangle, the bottom edge clamped,
//! the top edge moved as one with its rotations held, the side edges free.
//! The `stretch` kind pulls the top edge up by `eps H` (uniaxial tension).
//!
//! ```toml
//! kind = "stretch"
//! name = "box"
//! [domain]
//! width_um = 60.0
//! height_um = 60.0
//! [network]                # as in a cell scene
//! concentration_mg_ml = 3.0
//! n_el = 2
//! [strain]                 # nominal strain of the box, 0 to max in steps
//! max = 0.1
//! step = 0.02
//! ```
//!
//! Pruning is exact for this load too: fiber ends on the free side edges are
//! free ends, and the moving top-edge nodes play the part of cell nodes with
//! clamped rotations.
//!
//! Per step it measures, with `U` the strain energy, `W x H` the box and
//! `h_ref` the slab depth of the concentration mapping:
//! - the nominal stress `sum of the top-edge reactions along the pull / (W h_ref)`, Pa;
//! - the nominal strain energy density `U / (W H h_ref)`, J/m^3;
//! - the stretching, bending and shear shares of `U`;
//! - the share of elements whose `E_stretch / E_bend > 1`.

use serde::{Deserialize, Serialize};

use super::cells::below_rigidity;
use super::{Description, IdSet, KindSpec, LoadPath, Measure, Meta, Scene};
use super::{FIBER, NETWORK_STATS, PRUNE_REPORT, SEED};
use crate::error::CoreError;
use crate::frame::Frame;
use crate::loads::{Loads, THETA, UX, UY};
use crate::model::{EnergyModel, FieldModel, Fields, FrameModel};
use crate::network::{discretize, prune, NetworkStats, NodeKind, PruneReport};
use crate::params::material::Material;
use crate::params::scene::{ContractionSpec, DomainSpec, NetworkGenSpec};
use crate::params::solver::SolverSpec;

/// A network box scene (the `stretch` kind).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSceneSpec {
    /// Scene name (the group name in the result file).
    #[serde(default)]
    pub name: Option<String>,
    /// The box `[-W/2, W/2] x [-H/2, H/2]`.
    pub domain: DomainSpec,
    /// Network generation.
    pub network: NetworkGenSpec,
    /// Fiber material.
    #[serde(default)]
    pub material: Material,
    /// Nominal strain steps: 0 to `max` by `step` (`max` below 2).
    pub strain: ContractionSpec,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
}

impl BoxSceneSpec {
    /// Check every field.
    pub fn validate(&self) -> Result<(), CoreError> {
        self.domain.validate()?;
        self.network.validate()?;
        self.material.validate("material")?;
        self.solver.validate("solver")?;
        self.strain.validate("strain", 2.0)
    }

    /// The load path: nominal strain from 0 to `strain.max`.
    pub fn load_path(&self) -> LoadPath {
        LoadPath {
            name: STRAIN,
            unit: "",
            full: self.strain.max,
        }
    }
}

impl KindSpec for BoxSceneSpec {
    fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    fn set_name(&mut self, name: &str) {
        self.name = Some(name.to_string());
    }
    fn seed(&self) -> Option<u64> {
        Some(self.network.seed)
    }
    fn set_seed(&mut self, seed: u64) -> Result<(), CoreError> {
        self.network.seed = seed;
        Ok(())
    }
    fn solver(&self) -> &SolverSpec {
        &self.solver
    }
    fn n_steps(&self) -> usize {
        self.strain.n_steps()
    }
    fn load_path(&self) -> LoadPath {
        BoxSceneSpec::load_path(self)
    }
    fn size_hint(&self) -> f64 {
        self.domain.width_um * self.domain.height_um
    }
    fn validate(&self) -> Result<(), CoreError> {
        BoxSceneSpec::validate(self)
    }
    fn build(&self) -> Result<Box<dyn Scene>, CoreError> {
        Ok(Box::new(BoxScene::build(self)?))
    }
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate> {
        Some(
            self.network
                .estimate(&self.domain, self.material.radius_um, self.strain.n_steps()),
        )
    }
}

/// How the top edge moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxLoad {
    /// Up by `eps H`: uniaxial tension.
    Stretch,
}

/// Name of the load quantity of box scenes (a dataset under `steps/`).
pub const STRAIN: &str = "strain";
/// Id set: clamped bottom-edge nodes.
pub const BOTTOM: &str = "bottom_nodes";
/// Id set: moving top-edge nodes.
pub const TOP: &str = "top_nodes";

/// The per-step measures of a box scene.
pub const MEASURES: [Measure; 6] = [
    Measure {
        name: "nominal_stress_pa",
        unit: "Pa",
        doc: "sum of the top-edge reactions along the pull / (W h_ref)",
    },
    Measure {
        name: "energy_density_j_m3",
        unit: "J/m^3",
        doc: "strain energy / (W H h_ref)",
    },
    Measure {
        name: "stretch_share",
        unit: "",
        doc: "stretching share of the strain energy",
    },
    Measure {
        name: "bend_share",
        unit: "",
        doc: "bending share of the strain energy",
    },
    Measure {
        name: "shear_share",
        unit: "",
        doc: "shear share of the strain energy",
    },
    Measure {
        name: "stretch_dominated_share",
        unit: "",
        doc: "share of the elements with E_stretch / E_bend > 1",
    },
];

/// A built box scene.
#[derive(Debug, Clone)]
pub struct BoxScene {
    /// The scene as given.
    pub spec: BoxSceneSpec,
    /// How the top edge moves.
    pub load: BoxLoad,
    /// The frame with its boundary conditions.
    pub model: FrameModel,
    /// Fiber of every element.
    pub fiber: Vec<u32>,
    /// Clamped bottom-edge nodes.
    pub bottom: Vec<u32>,
    /// Moving top-edge nodes.
    pub top: Vec<u32>,
    /// What pruning removed.
    pub prune: PruneReport,
    /// Network facts.
    pub stats: NetworkStats,
}

impl BoxScene {
    /// Generate, prune and discretise the network of a `stretch` scene.
    pub fn build(spec: &BoxSceneSpec) -> Result<Self, CoreError> {
        Self::build_with(spec, BoxLoad::Stretch)
    }

    /// The same with the load chosen.
    pub fn build_with(spec: &BoxSceneSpec, load: BoxLoad) -> Result<Self, CoreError> {
        spec.validate()?;
        let net = &spec.network;
        let (mut g, stats) =
            crate::network::generate(&spec.domain, net, spec.material.radius_um, &[]);
        // Edge nodes: bottom clamped, top moving (as cell nodes), sides free.
        let hy = spec.domain.height_um / 2.0;
        let tol = 1e-9 * (spec.domain.width_um + spec.domain.height_um);
        for (k, p) in g.kind.iter_mut().zip(&g.nodes) {
            if *k == NodeKind::Boundary {
                *k = if p[1] <= -hy + tol {
                    NodeKind::Boundary
                } else if p[1] >= hy - tol {
                    NodeKind::Cell(0)
                } else {
                    NodeKind::FreeEnd
                };
            }
        }
        let report = prune::prune(&mut g, net.prune_dangling, true, net.n_el);
        let held = g.kind.contains(&NodeKind::Boundary);
        let pulled = g.kind.contains(&NodeKind::Cell(0));
        if g.segments.is_empty() || !held || !pulled {
            return Err(below_rigidity(
                "the top edge to the bottom edge",
                net.seed,
                &stats,
            ));
        }
        let d = discretize(&g, net.n_el);
        let eps = spec.strain.max;
        let h = spec.domain.height_um;
        let mut loads = Loads::default();
        let (mut bottom, mut top) = (Vec::new(), Vec::new());
        for (i, k) in d.kind.iter().enumerate() {
            match *k {
                NodeKind::Boundary => {
                    loads.clamp(i as u32);
                    bottom.push(i as u32);
                }
                NodeKind::Cell(_) => {
                    let (ux, uy) = match load {
                        BoxLoad::Stretch => (0.0, eps * h),
                    };
                    loads
                        .prescribe(i as u32, UX, ux)
                        .prescribe(i as u32, UY, uy)
                        .prescribe(i as u32, THETA, 0.0);
                    top.push(i as u32);
                }
                _ => {}
            }
        }
        let frame = Frame::uniform(d.nodes, d.elements, spec.material.section());
        let model = FrameModel::new(frame, loads)?;
        Ok(BoxScene {
            spec: spec.clone(),
            load,
            model,
            fiber: d.fiber,
            bottom,
            top,
            prune: report,
            stats,
        })
    }

    /// The component of the top-edge motion (`UY` for stretch).
    fn pull_component(&self) -> usize {
        match self.load {
            BoxLoad::Stretch => UY,
        }
    }
}

/// Energy shares and the share of stretching-dominated elements, from
/// per-element energies `(stretch, bend, shear)`.
pub fn energy_shares(energy: &[f64]) -> ([f64; 3], f64) {
    let mut sum = [0.0; 3];
    let mut dominated = 0usize;
    let m = energy.len() / 3;
    for e in energy.chunks_exact(3) {
        sum[0] += e[0];
        sum[1] += e[1];
        sum[2] += e[2];
        if e[0] > e[1] {
            dominated += 1;
        }
    }
    let total = sum[0] + sum[1] + sum[2];
    let share = |x: f64| if total > 0.0 { x / total } else { f64::NAN };
    (
        [share(sum[0]), share(sum[1]), share(sum[2])],
        if m > 0 {
            dominated as f64 / m as f64
        } else {
            f64::NAN
        },
    )
}

impl Scene for BoxScene {
    fn model(&mut self) -> &mut dyn FieldModel {
        &mut self.model
    }
    fn n_steps(&self) -> usize {
        self.spec.strain.n_steps()
    }
    fn load(&self) -> LoadPath {
        self.spec.load_path()
    }
    fn measures(&self) -> &'static [Measure] {
        &MEASURES
    }
    fn measure(&self, fields: &Fields) -> Vec<f64> {
        let (w, h) = (self.spec.domain.width_um, self.spec.domain.height_um);
        let h_ref = self.spec.network.h_ref_um;
        let c = self.pull_component();
        let force: f64 = self
            .top
            .iter()
            .map(|&i| fields.reaction[3 * i as usize + c])
            .sum();
        let energy: f64 = fields.energy.iter().sum();
        let (shares, dominated) = energy_shares(&fields.energy);
        vec![
            force / (w * h_ref),
            energy / (w * h * h_ref),
            shares[0],
            shares[1],
            shares[2],
            dominated,
        ]
    }
    fn warnings(&self, _measured: &[Vec<f64>]) -> Vec<String> {
        Vec::new()
    }
    fn describe(&self) -> Description {
        let set = |name: &str, doc: &str, values: Vec<u32>| IdSet {
            name: name.to_string(),
            doc: doc.to_string(),
            values,
        };
        Description {
            attrs: vec![
                (SEED.to_string(), Meta::I64(self.spec.network.seed as i64)),
                (
                    PRUNE_REPORT.to_string(),
                    Meta::Str(serde_json::to_string(&self.prune).expect("serialises")),
                ),
                (
                    NETWORK_STATS.to_string(),
                    Meta::Str(serde_json::to_string(&self.stats).expect("serialises")),
                ),
            ],
            sets: vec![
                set(FIBER, "fiber of each element", self.fiber.clone()),
                set(BOTTOM, "clamped bottom-edge nodes", self.bottom.clone()),
                set(TOP, "moving top-edge nodes", self.top.clone()),
            ],
        }
    }
    fn solver(&self) -> &SolverSpec {
        &self.spec.solver
    }
    fn summary(&self) -> String {
        format!(
            "{} elements, {} free DOFs, {} top and {} bottom nodes",
            self.model.frame.n_elements(),
            self.model.n_free(),
            self.top.len(),
            self.bottom.len()
        )
    }
}
