//! Network boxes: a random network in a rectangle, one edge clamped, the
//! opposite edge moved as one with its rotations held, the other two edges
//! free. With `loaded_edge = "top"` (the default) the bottom edge is clamped
//! and the top edge moves; with `"right"` the left edge is clamped and the
//! right edge moves (the same box turned by 90 degrees with its load). The
//! `stretch` kind moves the loaded edge away by `eps` times the distance `D`
//! between the two edges (uniaxial tension); with `loaded_edge = "all"` it
//! moves every edge node `p` (from the box centre) by `eps p`, rotations
//! held (equibiaxial strain, for the in-plane bulk modulus); a network with
//! no fiber path spanning both pairs of opposite edges is refused there. The `shear`
//! kind moves it along
//! itself by `gamma D` in a square box at least ten fiber lengths wide
//! (simple shear, the paper's Appendix A and B).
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
//! [strain]                 # nominal strain of the box: equal steps, or
//! max = 0.1                # `first` and `steps` graded geometrically
//! step = 0.02              # (default: 30 steps from 0.1 % to 50 %)
//! ```
//!
//! Pruning is exact for this load too: fiber ends on the free side edges are
//! free ends, and the moving top-edge nodes play the part of cell nodes with
//! clamped rotations.
//!
//! Per step it measures, with `U` the strain energy, `W x H` the box and
//! `h_ref` the slab depth of the concentration mapping:
//! - the nominal stress `sum of the loaded-edge reactions along its motion /
//!   (edge length h_ref)` (the shear stress `tau` in shear), Pa; in the
//!   equibiaxial box the mean in-plane normal stress
//!   `sigma_m = sum_i r_i . p_i / (2 W H h_ref) = (dU / d eps) / (2 W H h_ref)`,
//!   so that the small-strain in-plane bulk modulus is `K = sigma_m / (2 eps)`
//!   (for a linear isotropic solid `U = 2 K eps^2 W H h_ref`);
//! - the nominal strain energy density `U / (W H h_ref)`, J/m^3;
//! - the stretching, bending and shear shares of `U`;
//! - the share of elements whose `E_stretch / E_bend > 1`.

use serde::{Deserialize, Serialize};

use super::cells::below_rigidity;
use super::random_network::{self, id_set, RandomNetwork};
use super::{Description, KindSpec, LoadPath, Measure, Scene};
use crate::error::CoreError;
use crate::frame::Frame;
use crate::geometry::P2;
use crate::loads::{Loads, THETA, UX, UY};
use crate::model::{EnergyModel, FieldModel, Fields, FrameModel};
use crate::network::{prune, NodeKind, Refinement};
use crate::params::material::Material;
use crate::params::scene::{DomainSpec, NetworkGenSpec, RefineSpec, StrainSpec};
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
    /// The moving edge (the opposite one is clamped).
    /// Default: `"top"`.
    #[serde(default, skip_serializing_if = "Edge::is_top")]
    pub loaded_edge: Edge,
    /// Nominal strain steps (`max` below 2).
    #[serde(default)]
    pub strain: StrainSpec,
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

/// A shear box: the parameters of a network box, sheared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ShearSceneSpec(pub BoxSceneSpec);

impl ShearSceneSpec {
    /// Check every field, the square box and its width of at least ten fiber lengths.
    pub fn validate(&self) -> Result<(), CoreError> {
        let s = &self.0;
        s.validate()?;
        let (w, h) = (s.domain.width_um, s.domain.height_um);
        if (w - h).abs() > 1e-9 * w {
            return Err(CoreError::invalid(
                "domain",
                format!(
                    "a shear box is square, got {} x {} um",
                    crate::error::num(w),
                    crate::error::num(h)
                ),
            ));
        }
        if s.loaded_edge == Edge::All {
            return Err(CoreError::invalid(
                "loaded_edge",
                "a shear box moves one edge, \"top\" or \"right\", got \"all\"",
            ));
        }
        let l = s.network.fiber_length_um;
        if w < 10.0 * l {
            return Err(CoreError::invalid(
                "domain.width_um",
                format!(
                    "must be at least ten fiber lengths ({} um) for a shear box, got {w}",
                    10.0 * l
                ),
            ));
        }
        Ok(())
    }
}

impl KindSpec for ShearSceneSpec {
    fn name(&self) -> Option<&str> {
        self.0.name()
    }
    fn set_name(&mut self, name: &str) {
        self.0.set_name(name)
    }
    fn seed(&self) -> Option<u64> {
        self.0.seed()
    }
    fn set_seed(&mut self, seed: u64) -> Result<(), CoreError> {
        self.0.set_seed(seed)
    }
    fn solver(&self) -> &SolverSpec {
        &self.0.solver
    }
    fn n_steps(&self) -> usize {
        self.0.strain.n_steps()
    }
    fn load_path(&self) -> LoadPath {
        self.0.load_path()
    }
    fn size_hint(&self) -> f64 {
        self.0.size_hint()
    }
    fn validate(&self) -> Result<(), CoreError> {
        ShearSceneSpec::validate(self)
    }
    fn build(&self) -> Result<Box<dyn Scene>, CoreError> {
        self.validate()?;
        Ok(Box::new(BoxScene::build_with(&self.0, BoxLoad::Shear)?))
    }
    fn refine(&self) -> Option<RefineSpec> {
        self.0.network.refine
    }
    fn build_refined(&self, refinement: &Refinement) -> Result<Box<dyn Scene>, CoreError> {
        self.validate()?;
        Ok(Box::new(BoxScene::build_refined(
            &self.0,
            BoxLoad::Shear,
            Some(refinement),
        )?))
    }
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate> {
        self.0.estimate()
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
    fn refine(&self) -> Option<RefineSpec> {
        self.network.refine
    }
    fn build_refined(&self, refinement: &Refinement) -> Result<Box<dyn Scene>, CoreError> {
        Ok(Box::new(BoxScene::build_refined(
            self,
            BoxLoad::Stretch,
            Some(refinement),
        )?))
    }
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate> {
        Some(self.network.estimate(&self.domain, self.material.radius_um))
    }
}

/// The moving edge of a box.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Edge {
    /// The top edge moves, the bottom edge is clamped.
    #[default]
    Top,
    /// The right edge moves, the left edge is clamped.
    Right,
    /// Every edge moves with the box's equibiaxial strain: `u = eps p`
    /// (`stretch` only).
    All,
}

impl Edge {
    fn is_top(&self) -> bool {
        *self == Edge::Top
    }
}

/// How the loaded edge moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxLoad {
    /// Away from the clamped edge by `eps D`: uniaxial tension.
    Stretch,
    /// Along itself by `gamma D`: simple shear.
    Shear,
}

/// Name of the load quantity of box scenes (a dataset under `steps/`).
pub const STRAIN: &str = "strain";
/// Id set: clamped-edge nodes (the bottom edge unless `loaded_edge = "right"`).
pub const BOTTOM: &str = "bottom_nodes";
/// Id set: moving-edge nodes (the top edge unless `loaded_edge = "right"`; every edge with `"all"`).
pub const TOP: &str = "top_nodes";

/// The per-step measures of a box scene.
pub const MEASURES: [Measure; 6] = [
    Measure {
        name: "nominal_stress_pa",
        unit: "Pa",
        doc: "sum of the loaded-edge reactions along its motion / (edge length h_ref); equibiaxial (loaded_edge all): mean in-plane normal stress sum r.p / (2 W H h_ref)",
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
    /// How the loaded edge moves.
    pub load: BoxLoad,
    /// The frame with its boundary conditions.
    pub model: FrameModel,
    /// The network's element maps and facts.
    pub network: RandomNetwork,
    /// Clamped-edge nodes.
    pub bottom: Vec<u32>,
    /// Moving-edge nodes.
    pub top: Vec<u32>,
}

impl BoxScene {
    /// Generate, prune and discretise the network of a `stretch` scene.
    pub fn build(spec: &BoxSceneSpec) -> Result<Self, CoreError> {
        Self::build_with(spec, BoxLoad::Stretch)
    }

    /// The same with the load chosen.
    pub fn build_with(spec: &BoxSceneSpec, load: BoxLoad) -> Result<Self, CoreError> {
        Self::build_refined(spec, load, None)
    }

    /// The same with the segments of `refinement` given its element count.
    pub fn build_refined(
        spec: &BoxSceneSpec,
        load: BoxLoad,
        refinement: Option<&Refinement>,
    ) -> Result<Self, CoreError> {
        spec.validate()?;
        let net = &spec.network;
        let (mut g, stats) =
            crate::network::generate(&spec.domain, net, spec.material.radius_um, &[]);
        // Edge nodes: one edge clamped, the opposite one moving (as cell
        // nodes), the other two free.
        let (w, h) = (spec.domain.width_um, spec.domain.height_um);
        let (axis, half, dist) = match spec.loaded_edge {
            Edge::Top | Edge::All => (1, h / 2.0, h),
            Edge::Right => (0, w / 2.0, w),
        };
        let all = spec.loaded_edge == Edge::All;
        let tol = 1e-9 * (w + h);
        for (k, p) in g.kind.iter_mut().zip(&g.nodes) {
            if *k == NodeKind::Boundary {
                *k = if all {
                    NodeKind::Cell(0)
                } else if p[axis] <= -half + tol {
                    NodeKind::Boundary
                } else if p[axis] >= half - tol {
                    NodeKind::Cell(0)
                } else {
                    NodeKind::FreeEnd
                };
            }
        }
        let report = prune::prune(
            &mut g,
            net.prune_dangling,
            prune::Restraint::PositionAndRotation,
            net.n_el,
        );
        let held = all || g.kind.contains(&NodeKind::Boundary);
        let pulled = g.kind.contains(&NodeKind::Cell(0));
        if g.segments.is_empty() || !held || !pulled {
            return Err(below_rigidity(
                "the loaded edge to the clamped edge",
                net.seed,
                &stats,
            ));
        }
        // An equibiaxial box measures the in-plane bulk modulus only where
        // fibers carry load both ways: one part must span both pairs of
        // edges (a network spanning one way only would measure a uniaxial
        // stiffness and call it `K`).
        if all && !g.spans_box([w / 2.0, h / 2.0], tol) {
            return Err(below_rigidity(
                "both pairs of opposite edges (loaded_edge = \"all\")",
                net.seed,
                &stats,
            ));
        }
        let mut d = random_network::elements(&g, net, spec.material.radius_um, refinement);
        let d_max = spec.strain.max * dist;
        let motion = |p: P2| match (load, spec.loaded_edge) {
            (BoxLoad::Stretch, Edge::Top) | (BoxLoad::Shear, Edge::Right) => (0.0, d_max),
            (BoxLoad::Stretch, Edge::Right) | (BoxLoad::Shear, Edge::Top) => (d_max, 0.0),
            (_, Edge::All) => (spec.strain.max * p[0], spec.strain.max * p[1]),
        };
        let mut loads = Loads::default();
        let (mut bottom, mut top) = (Vec::new(), Vec::new());
        for (i, k) in d.kind.iter().enumerate() {
            match *k {
                NodeKind::Boundary => {
                    loads.clamp(i as u32);
                    bottom.push(i as u32);
                }
                NodeKind::Cell(_) => {
                    let (ux, uy) = motion(d.nodes[i]);
                    loads
                        .prescribe(i as u32, UX, ux)
                        .prescribe(i as u32, UY, uy)
                        .prescribe(i as u32, THETA, 0.0);
                    top.push(i as u32);
                }
                _ => {}
            }
        }
        random_network::tie_translations(&mut loads, &d.ties);
        let network = RandomNetwork::new(&mut d, report, stats);
        let frame = Frame::uniform(d.nodes, d.elements, spec.material.section());
        let model = FrameModel::new(frame, loads)?;
        Ok(BoxScene {
            spec: spec.clone(),
            load,
            model,
            network,
            bottom,
            top,
        })
    }

    /// The nominal stress, Pa: the loaded edge's reactions along its motion
    /// over `edge length h_ref`, or in the equibiaxial box the mean in-plane
    /// normal stress `sum_i r_i . p_i / (2 W H h_ref)`.
    fn nominal_stress(&self, fields: &Fields) -> f64 {
        let (w, h) = (self.spec.domain.width_um, self.spec.domain.height_um);
        let h_ref = self.spec.network.h_ref_um;
        let r = |i: u32, c: usize| fields.reaction[3 * i as usize + c];
        let along =
            |c: usize, edge: f64| self.top.iter().map(|&i| r(i, c)).sum::<f64>() / (edge * h_ref);
        match (self.load, self.spec.loaded_edge) {
            (BoxLoad::Stretch, Edge::Top) => along(UY, w),
            (BoxLoad::Shear, Edge::Right) => along(UY, h),
            (BoxLoad::Stretch, Edge::Right) => along(UX, h),
            (BoxLoad::Shear, Edge::Top) => along(UX, w),
            (_, Edge::All) => {
                let nodes = &self.model.frame.nodes;
                let work: f64 = self
                    .top
                    .iter()
                    .map(|&i| {
                        let p = nodes[i as usize];
                        r(i, UX) * p[0] + r(i, UY) * p[1]
                    })
                    .sum();
                work / (2.0 * w * h * h_ref)
            }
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
    fn load_factors(&self) -> Option<Vec<f64>> {
        self.spec.strain.load_factors()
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
        let energy: f64 = fields.energy.iter().sum();
        let (shares, dominated) = energy_shares(&fields.energy);
        vec![
            self.nominal_stress(fields),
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
        let mut attrs = vec![RandomNetwork::seed_attr(self.spec.network.seed)];
        attrs.extend(self.network.attrs());
        Description {
            attrs,
            sets: vec![
                self.network.fiber_set(),
                id_set(BOTTOM, "clamped-edge nodes", self.bottom.clone()),
                id_set(TOP, "moving-edge nodes", self.top.clone()),
            ],
        }
    }
    fn solver(&self) -> &SolverSpec {
        &self.spec.solver
    }
    fn element_segments(&self) -> Option<&[u32]> {
        Some(&self.network.segment)
    }
    fn summary(&self) -> String {
        format!(
            "{} elements, {} free DOFs, {} moving and {} clamped edge nodes",
            self.model.frame.n_elements(),
            self.model.n_free(),
            self.top.len(),
            self.bottom.len()
        )
    }
}
