//! A random network around one or two contracting cells.
//!
//! Model (DESIGN section 1): a Mikado network in the domain; each cell an
//! ellipse of area `A` (default 50 um^2) with semi-axes `a = r0 sqrt(AR)`,
//! `b = r0 / sqrt(AR)`; the fibers inside it removed; the node where a fiber
//! crosses the surface follows the cell: at contraction `eps` it moves from
//! `p` to `c + (1 - eps)(p - c)`, i.e. by `-eps (p - c)`, linear in `eps`, so
//! the load factor is `eps / eps_max` and the target displacement is
//! `-eps_max (p - c)`. Its rotation is free unless `clamp_rotation`. Every
//! node on the domain edge is clamped.

use serde::{Deserialize, Serialize};

use super::boundary::{band_elements, check, BoundaryCheck};
use crate::error::CoreError;
use crate::frame::Frame;
use crate::geometry::Ellipse;
use crate::loads::{Loads, THETA, UX, UY};
use crate::model::{FrameModel, StateFields};
use crate::network::{discretize, graph, mikado, prune, NodeKind, PruneReport};
use crate::params::network::{NetworkSpec, PrescribedSpec};
use crate::params::scene::SceneSpec;

/// Facts about the generated network.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct NetworkStats {
    /// Line density asked for, 1/um.
    pub line_density_per_um: f64,
    /// Mean crosslink spacing `pi / (2 rho)`, um.
    pub crosslink_spacing_um: f64,
    /// `L / l_c` (the rigidity threshold of 2D Mikado networks is near 3.6).
    pub length_over_spacing: f64,
    /// Fibers generated (before clipping).
    pub fibers_generated: usize,
    /// Fibers that reach into the domain.
    pub fibers_in_domain: usize,
    /// Crossings found.
    pub crossings: usize,
    /// Points merged by the merge tolerance.
    pub merged_points: usize,
}

/// A built cell scene: the frame model and what the analysis needs to know.
#[derive(Debug, Clone)]
pub struct CellScene {
    /// The scene as given.
    pub spec: SceneSpec,
    /// The frame with its boundary conditions (load factor = eps / eps_max).
    pub model: FrameModel,
    /// Fiber of every element.
    pub fiber: Vec<u32>,
    /// Clamped nodes (domain edge).
    pub fixed_nodes: Vec<u32>,
    /// Nodes on cell surfaces.
    pub cell_nodes: Vec<u32>,
    /// Which cell each of `cell_nodes` belongs to.
    pub cell_of: Vec<u8>,
    /// The cells.
    pub cells: Vec<Ellipse>,
    /// What pruning removed.
    pub prune: PruneReport,
    /// Network facts.
    pub stats: NetworkStats,
    in_band: Vec<bool>,
}

impl CellScene {
    /// Generate, cut, prune and discretise the network of `spec`.
    pub fn build(spec: &SceneSpec) -> Result<Self, CoreError> {
        spec.validate()?;
        let (wx, wy) = (spec.domain.width_um, spec.domain.height_um);
        let net = &spec.network;
        let l = net.fiber_length_um;
        let rho = net.line_density(spec.material.radius_um);
        let l_c = std::f64::consts::PI / (2.0 * rho);
        let fibers = mikado::generate(wx, wy, l, rho, net.seed);
        let (a, b) = spec.cells.semi_axes();
        let angle = spec.cells.angle_deg.to_radians();
        let cells: Vec<Ellipse> = spec
            .cells
            .centres()
            .into_iter()
            .map(|c| Ellipse {
                centre: c,
                a,
                b,
                angle,
            })
            .collect();
        let mut g = graph::build(&fibers, &cells, wx, wy, l, net.merge_tolerance * l);
        let stats = NetworkStats {
            line_density_per_um: rho,
            crosslink_spacing_um: l_c,
            length_over_spacing: l / l_c,
            fibers_generated: mikado::fiber_count(wx, wy, l, rho),
            fibers_in_domain: fibers.len(),
            crossings: g.crossings,
            merged_points: g.merged,
        };
        let report = prune::prune(
            &mut g,
            net.prune_dangling,
            spec.cells.clamp_rotation,
            net.n_el,
        );
        let touches_edge = g.kind.contains(&NodeKind::Boundary);
        if g.segments.is_empty() || !touches_edge {
            return Err(CoreError::invalid(
                "network",
                format!(
                    "no fiber path joins the cell{} to the domain edge: the network is below rigidity \
                     (L / l_c = {:.2}, rho = {rho:.4} 1/um; 2D Mikado networks become rigid near L / l_c = 3.6)",
                    if cells.len() > 1 { "s" } else { "" },
                    l / l_c
                ),
            ));
        }
        let d = discretize(&g, net.n_el);
        let eps = spec.contraction.max;
        let mut loads = Loads::default();
        let (mut fixed_nodes, mut cell_nodes, mut cell_of) = (Vec::new(), Vec::new(), Vec::new());
        for (i, k) in d.kind.iter().enumerate() {
            match *k {
                NodeKind::Boundary => {
                    loads.clamp(i as u32);
                    fixed_nodes.push(i as u32);
                }
                NodeKind::Cell(c) => {
                    let p = d.nodes[i];
                    let cc = cells[c as usize].centre;
                    loads.prescribe(i as u32, UX, -eps * (p[0] - cc[0]));
                    loads.prescribe(i as u32, UY, -eps * (p[1] - cc[1]));
                    if spec.cells.clamp_rotation {
                        loads.prescribe(i as u32, THETA, 0.0);
                    }
                    cell_nodes.push(i as u32);
                    cell_of.push(c);
                }
                _ => {}
            }
        }
        let in_band = band_elements(&d.nodes, &d.elements, wx, wy, l);
        let frame = Frame::uniform(d.nodes, d.elements, spec.material.section());
        let model = FrameModel::new(frame, loads)?;
        Ok(CellScene {
            spec: spec.clone(),
            model,
            fiber: d.fiber,
            fixed_nodes,
            cell_nodes,
            cell_of,
            cells,
            prune: report,
            stats,
            in_band,
        })
    }

    /// Number of output steps (`contraction.max / contraction.step`).
    pub fn n_steps(&self) -> usize {
        self.spec.n_steps()
    }

    /// The contraction at load factor `lambda`.
    pub fn contraction(&self, lambda: f64) -> f64 {
        lambda * self.spec.contraction.max
    }

    /// The boundary check of a solved state.
    pub fn boundary_check(&self, fields: &StateFields) -> BoundaryCheck {
        check(&self.in_band, &fields.energy, &fields.axial_strain)
    }

    /// The network with its boundary conditions at contraction `eps`, in the
    /// JSON network format: the same problem for any other FE code (and for
    /// `fibernet run --network`). The load steps are those that reach `eps`
    /// with this scene's contraction step, so the load path is the same.
    pub fn to_network_spec(&self, eps: f64) -> NetworkSpec {
        let f = &self.model.frame;
        let step = self.spec.contraction.step;
        let steps = ((eps / step).round() as usize).max(1);
        let prescribed = self
            .cell_nodes
            .iter()
            .zip(&self.cell_of)
            .map(|(&i, &c)| {
                let p = f.nodes[i as usize];
                let cc = self.cells[c as usize].centre;
                PrescribedSpec {
                    node: i,
                    ux: Some(-eps * (p[0] - cc[0])),
                    uy: Some(-eps * (p[1] - cc[1])),
                    theta: self.spec.cells.clamp_rotation.then_some(0.0),
                }
            })
            .collect();
        NetworkSpec {
            description: Some(format!(
                "{} at contraction {eps}: network of {} elements exported by fibernet",
                self.spec.name_or("scene"),
                f.n_elements()
            )),
            nodes: f.nodes.clone(),
            elements: f.elements.clone(),
            material: self.spec.material,
            fixed: self.fixed_nodes.clone(),
            prescribed,
            forces: Vec::new(),
            steps,
            solver: self.spec.solver,
        }
    }
}
