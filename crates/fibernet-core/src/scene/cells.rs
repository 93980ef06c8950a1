//! The `cell` kind: a random network around one or two contracting cells.
//!
//! Model (Nair et al., Sec. 2; `docs/model.md`): a Mikado network in the
//! domain; each cell an ellipse of area `A` (default 50 um^2) with semi-axes
//! `a = r0 sqrt(AR)`, `b = r0 / sqrt(AR)`; the fibers inside it removed; the
//! node where a fiber crosses the surface follows the cell: at contraction
//! `eps` it moves from `p` to `c + (1 - eps)(p - c)`, i.e. by `-eps (p - c)`,
//! linear in `eps`, so the load factor is `eps / eps_max` and the target
//! displacement is `-eps_max (p - c)`. Its rotation is free unless
//! `clamp_rotation`. Every node on the domain edge is clamped.
//!
//! A traction-controlled cell (`boundary = "traction"`, `pressure_pa`)
//! instead pulls its surface nodes with a uniform inward pressure, lumped on
//! their tributary arcs ([`super::traction`]); the load is the pressure,
//! ramped linearly over the `contraction.max / contraction.step` steps, and
//! the contraction is measured. Either way every step reports the cell's
//! mean contraction and the mean pressure it exerts.
//!
//! ```toml
//! name = "single-cell-ar4"        # kind = "cell" may be omitted
//! [domain]
//! width_um = 120.0
//! height_um = 120.0
//! [network]
//! fiber_length_um = 10.0
//! concentration_mg_ml = 3.0      # or line_density_per_um = 1.115
//! seed = 1
//! n_el = 4
//! [material]                     # optional; defaults E = 200 MPa, nu = 0.3, r = 0.125 um
//! radius_um = 0.125
//! [cells]
//! aspect_ratio = 4.0
//! count = 1                      # 2: two cells on the x axis, separation_um apart
//! [contraction]
//! max = 0.55
//! step = 0.025
//! ```
//!
//! Per step it measures the boundary check ([`super::boundary`]).

use serde::{Deserialize, Serialize};

use super::boundary::{band_elements, check, BoundaryCheck};
use super::far_field::{self, BuiltFarField, FarFieldSpec};
use super::random_network::{self, id_set, RandomNetwork};
use super::traction::{mean_contraction, Surface};
use super::{Description, KindSpec, LoadPath, Measure, Meta, Scene};
pub use super::{FIBER, NETWORK_STATS, PRUNE_REPORT, SEED};
use crate::error::{num, CoreError};
use crate::frame::Frame;
use crate::geometry::Ellipse;
use crate::loads::{Loads, THETA, UX, UY};
use crate::model::{FieldModel, Fields, FrameModel, StateFields, AXIAL_STRAIN};
pub use crate::network::NetworkStats;
use crate::network::{prune, NodeKind, Refinement, Restraint};
use crate::params::material::Material;
use crate::params::network::{NetworkSpec, PrescribedSpec};
use crate::params::scene::{positive, ContractionSpec, DomainSpec, NetworkGenSpec, RefineSpec};
use crate::params::solver::SolverSpec;

fn default_area() -> f64 {
    50.0
}
fn default_count() -> usize {
    1
}

/// The cells of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellsSpec {
    /// Aspect ratio `a / b` (>= 1).
    pub aspect_ratio: f64,
    /// Cell area `pi a b`, um^2.
    /// Default: `50.0`.
    #[serde(default = "default_area")]
    pub area_um2: f64,
    /// One cell at the centre, or two on the x axis.
    /// Default: `1`.
    #[serde(default = "default_count")]
    pub count: usize,
    /// Centre-to-centre separation of two cells, um.
    #[serde(default)]
    pub separation_um: Option<f64>,
    /// Direction of the long axes from x, degrees.
    /// Default: `0.0`.
    #[serde(default)]
    pub angle_deg: f64,
    /// Clamp the rotation of the nodes on the cell surface (default: free).
    #[serde(default)]
    pub clamp_rotation: bool,
    /// How the cell moves its surface: prescribed contraction (default) or a pressure.
    #[serde(default, skip_serializing_if = "CellBoundary::is_default")]
    pub boundary: CellBoundary,
    /// Inward pressure of a traction cell at the last step, Pa (= pN/um^2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_pa: Option<f64>,
}

/// How a cell moves the nodes on its surface.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CellBoundary {
    /// Prescribed displacement `-eps (p - c)` (the paper's).
    #[default]
    Displacement,
    /// A uniform inward pressure (`pressure_pa` at the last step); the
    /// contraction is an outcome.
    Traction,
}

impl CellBoundary {
    /// True for the default (prescribed displacement); keeps it out of
    /// serialised specs, so files and hashes of earlier versions still match.
    pub fn is_default(&self) -> bool {
        *self == CellBoundary::Displacement
    }
}

impl CellsSpec {
    /// Semi-axes `(a, b)`: `a = r0 sqrt(AR)`, `b = r0 / sqrt(AR)`, `r0 = sqrt(area / pi)`.
    pub fn semi_axes(&self) -> (f64, f64) {
        let r0 = self.r0();
        (r0 * self.aspect_ratio.sqrt(), r0 / self.aspect_ratio.sqrt())
    }

    /// Radius `r0` of the circle of the same area, um.
    pub fn r0(&self) -> f64 {
        (self.area_um2 / std::f64::consts::PI).sqrt()
    }

    /// Cell centres: the origin, or `(-d/2, 0)` and `(d/2, 0)` rotated by `angle_deg`.
    pub fn centres(&self) -> Vec<[f64; 2]> {
        if self.count == 2 {
            let d = self.separation_um.unwrap_or(0.0) / 2.0;
            let (s, c) = self.angle_deg.to_radians().sin_cos();
            vec![[-d * c, -d * s], [d * c, d * s]]
        } else {
            vec![[0.0, 0.0]]
        }
    }

    /// Check the cell fields and that the cells with `margin_um` around
    /// them fit in `domain`; `margin` says what the margin is ("one fiber
    /// length", "one far-field element").
    pub fn validate_in(
        &self,
        domain: &DomainSpec,
        margin_um: f64,
        margin: &str,
    ) -> Result<(), CoreError> {
        let c = self;
        if !(c.aspect_ratio.is_finite() && c.aspect_ratio >= 1.0) {
            return Err(CoreError::invalid(
                "cells.aspect_ratio",
                format!("must be >= 1, got {}", c.aspect_ratio),
            ));
        }
        positive("cells.area_um2", c.area_um2)?;
        match (c.boundary, c.pressure_pa) {
            (CellBoundary::Displacement, None) => {}
            (CellBoundary::Displacement, Some(_)) => {
                return Err(CoreError::invalid(
                    "cells.pressure_pa",
                    "applies only to boundary = \"traction\"",
                ));
            }
            (CellBoundary::Traction, None) => {
                return Err(CoreError::invalid(
                    "cells.pressure_pa",
                    "is needed for boundary = \"traction\" (the inward pressure at the last step, Pa)",
                ));
            }
            (CellBoundary::Traction, Some(p)) => positive("cells.pressure_pa", p)?,
        }
        if !c.angle_deg.is_finite() {
            return Err(CoreError::invalid(
                "cells.angle_deg",
                format!("must be finite, got {}", c.angle_deg),
            ));
        }
        let (a, _) = c.semi_axes();
        match (c.count, c.separation_um) {
            (1, None) => {}
            (1, Some(_)) => {
                return Err(CoreError::invalid(
                    "cells.separation_um",
                    "applies only to count = 2",
                ));
            }
            (2, None) => {
                return Err(CoreError::invalid(
                    "cells.separation_um",
                    "is needed for count = 2",
                ))
            }
            (2, Some(d)) => {
                positive("cells.separation_um", d)?;
                if d <= 2.0 * a {
                    return Err(CoreError::invalid(
                        "cells.separation_um",
                        format!("must exceed the cell length 2a = {:.3} um (the cells would overlap), got {d}", 2.0 * a),
                    ));
                }
            }
            (n, _) => {
                return Err(CoreError::invalid(
                    "cells.count",
                    format!("must be 1 or 2, got {n}"),
                ))
            }
        }
        // The cells and `margin_um` around them must lie inside the domain.
        let l = margin_um;
        let (wx, wy) = (domain.width_um / 2.0, domain.height_um / 2.0);
        let (sa, ca) = c.angle_deg.to_radians().sin_cos();
        let (a, b) = c.semi_axes();
        let ex = ((a * ca).powi(2) + (b * sa).powi(2)).sqrt();
        let ey = ((a * sa).powi(2) + (b * ca).powi(2)).sqrt();
        for (k, p) in c.centres().iter().enumerate() {
            if p[0].abs() + ex + l > wx || p[1].abs() + ey + l > wy {
                return Err(CoreError::invalid(
                    "cells",
                    format!(
                        "cell {k} (half extents {} x {} um at ({}, {})) plus a margin of {} um ({margin}) does not fit in the domain (domain.width_um x domain.height_um) of {} x {} um",
                        num(ex), num(ey), num(p[0]), num(p[1]), num(l), num(domain.width_um), num(domain.height_um)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The cells as ellipses (reference geometry).
    pub fn ellipses(&self) -> Vec<Ellipse> {
        let (a, b) = self.semi_axes();
        let angle = self.angle_deg.to_radians();
        self.centres()
            .into_iter()
            .map(|c| Ellipse {
                centre: c,
                a,
                b,
                angle,
            })
            .collect()
    }
}

/// A whole cell scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellSceneSpec {
    /// Scene name (the group name in the result file).
    #[serde(default)]
    pub name: Option<String>,
    /// Domain.
    pub domain: DomainSpec,
    /// Network generation.
    pub network: NetworkGenSpec,
    /// Fiber material.
    #[serde(default)]
    pub material: Material,
    /// Cells.
    pub cells: CellsSpec,
    /// Contraction steps.
    #[serde(default)]
    pub contraction: ContractionSpec,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
    /// A continuum far field around the network instead of a clamped edge.
    /// Default: none (the domain edge is clamped).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub far_field: Option<FarFieldSpec>,
}

impl CellSceneSpec {
    /// Whether [`CellScene::to_network_spec`] can write this scene as the
    /// same problem in the JSON network format: welded crosslinks (the
    /// format shares every node's rotation), cells of prescribed
    /// contraction, and no `network.refine` (the refined mesh exists only
    /// after a first solve).
    pub fn check_exportable(&self) -> Result<(), CoreError> {
        if self.network.crosslinks != crate::params::scene::Crosslink::Welded {
            return Err(CoreError::invalid(
                "network.crosslinks",
                format!(
                    "the JSON network format shares every node's rotation, so only welded networks export, got {:?}",
                    self.network.crosslinks
                ),
            ));
        }
        if self.cells.boundary != CellBoundary::Displacement {
            return Err(CoreError::invalid(
                "cells.boundary",
                "export-network writes cells of prescribed contraction (the --contraction it asks for), got a traction cell",
            ));
        }
        if self.far_field.is_some() {
            return Err(CoreError::invalid(
                "far_field",
                "the JSON network format holds beams only; remove [far_field] to export (the edge is then clamped)",
            ));
        }
        if self.network.refine.is_some() {
            return Err(CoreError::invalid(
                "network.refine",
                "export-network writes the network as generated, and the refined one is known only after a first solve; remove network.refine (or set network.n_el) to export",
            ));
        }
        Ok(())
    }

    /// Parse TOML text; serde's messages name missing and unknown keys.
    pub fn from_toml(text: &str) -> Result<Self, CoreError> {
        toml::from_str(text).map_err(|e| CoreError::invalid("scene file", e.to_string()))
    }

    /// The scene name, or `fallback`.
    pub fn name_or(&self, fallback: &str) -> String {
        self.name.clone().unwrap_or_else(|| fallback.to_string())
    }

    /// Number of contraction steps, `max / step` (validated to be whole).
    pub fn n_steps(&self) -> usize {
        self.contraction.n_steps()
    }

    /// The load path: contraction from 0 to `contraction.max`, or for a
    /// traction cell the pressure from 0 to `pressure_pa`.
    pub fn load_path(&self) -> LoadPath {
        match self.cells.boundary {
            CellBoundary::Displacement => LoadPath {
                name: CONTRACTION,
                unit: "",
                full: self.contraction.max,
            },
            CellBoundary::Traction => LoadPath {
                name: PRESSURE,
                unit: "Pa",
                full: self.cells.pressure_pa.unwrap_or(f64::NAN),
            },
        }
    }

    /// Check every field and the rules that join them.
    pub fn validate(&self) -> Result<(), CoreError> {
        self.domain.validate()?;
        self.network.validate()?;
        self.material.validate("material")?;
        self.solver.validate("solver")?;
        self.cells.validate_in(
            &self.domain,
            self.network.fiber_length_um,
            "one fiber length, network.fiber_length_um",
        )?;
        self.contraction.validate("contraction", 1.0)?;
        if let Some(f) = &self.far_field {
            f.validate()?;
            // Pruning keeps a cluster held by the edge alone when its cells
            // hold nothing (traction): a clamped edge holds it, an edge node
            // shared with the far field only pins it, and it could turn.
            if self.cells.boundary == CellBoundary::Traction {
                return Err(CoreError::invalid(
                    "far_field",
                    "is not available with traction cells (cells.boundary = \"traction\"): their network's clusters may hang from one edge node; use displacement cells or remove [far_field]",
                ));
            }
        }
        Ok(())
    }
}

impl KindSpec for CellSceneSpec {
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
        CellSceneSpec::n_steps(self)
    }
    fn load_path(&self) -> LoadPath {
        CellSceneSpec::load_path(self)
    }
    fn size_hint(&self) -> f64 {
        self.domain.width_um * self.domain.height_um
    }
    fn validate(&self) -> Result<(), CoreError> {
        CellSceneSpec::validate(self)
    }
    fn build(&self) -> Result<Box<dyn Scene>, CoreError> {
        Ok(Box::new(CellScene::build(self)?))
    }
    fn refine(&self) -> Option<RefineSpec> {
        self.network.refine
    }
    fn build_refined(&self, refinement: &Refinement) -> Result<Box<dyn Scene>, CoreError> {
        Ok(Box::new(CellScene::build_refined(self, Some(refinement))?))
    }
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate> {
        Some(self.network.estimate(&self.domain, self.material.radius_um))
    }
}

/// Name of the load quantity of cell scenes (a dataset under `steps/`).
pub const CONTRACTION: &str = "contraction";
/// Name of the load quantity of traction cells, Pa.
pub const PRESSURE: &str = "pressure";
/// Attribute: how the cells move their surface (`displacement`, `traction`).
pub const CELL_BOUNDARY: &str = "cell_boundary";
/// Attribute: aspect ratio of the cells.
pub const ASPECT_RATIO: &str = "aspect_ratio";
/// Attribute: number of cells.
pub const CELL_COUNT: &str = "cell_count";
/// Attribute: centre separation of two cells, um.
pub const SEPARATION: &str = "separation_um";
/// Attribute: radius of the circle of the cell area, um.
pub const R0: &str = "r0_um";
/// Attribute: the cells (JSON: centres, semi-axes, angle).
pub const CELLS: &str = "cells";
/// Id set: clamped (domain edge) nodes.
pub const FIXED: &str = "fixed";
/// Id set: nodes on the cell surfaces.
pub const CELL_NODES: &str = "cell_nodes";
/// Id set: the cell of each cell node.
pub const CELL_OF: &str = "cell_of";

/// The per-step measures of a cell scene: the boundary check, the cells'
/// mean contraction and the mean pressure they exert.
pub const MEASURES: [Measure; 4] = [
    Measure {
        name: "boundary_energy_share",
        unit: "",
        doc: "share of the strain energy in elements within one fiber length of the domain edge",
    },
    Measure {
        name: "boundary_max_strain",
        unit: "",
        doc: "largest absolute axial strain within one fiber length of the domain edge",
    },
    Measure {
        name: CELL_CONTRACTION,
        unit: "",
        doc: "mean over the cell-surface nodes of -u . (p - c) / |p - c|^2",
    },
    Measure {
        name: CELL_PRESSURE,
        unit: "Pa",
        doc: "mean inward pressure the cells exert: sum of the surface nodes' forces along the inward normal / (h_ref x perimeter)",
    },
];
/// The per-step measures of a cell scene with a far field: those of
/// [`MEASURES`] and the far field's share of the strain energy.
pub const MEASURES_FAR_FIELD: [Measure; 5] = [
    MEASURES[0],
    MEASURES[1],
    MEASURES[2],
    MEASURES[3],
    Measure {
        name: "far_field_energy_share",
        unit: "",
        doc: "share of the strain energy held by the continuum far field",
    },
];
/// Measure: the cells' mean contraction.
pub const CELL_CONTRACTION: &str = "cell_contraction";
/// Measure: the mean inward pressure the cells exert, Pa.
pub const CELL_PRESSURE: &str = "cell_pressure_pa";

/// A built cell scene: the frame model and what the analysis needs to know.
#[derive(Debug, Clone)]
pub struct CellScene {
    /// The scene as given.
    pub spec: CellSceneSpec,
    /// The frame with its boundary conditions (load factor = eps / eps_max).
    pub model: FrameModel,
    /// The network's element maps and facts.
    pub network: RandomNetwork,
    /// Clamped nodes (domain edge).
    pub fixed_nodes: Vec<u32>,
    /// Nodes on cell surfaces.
    pub cell_nodes: Vec<u32>,
    /// Which cell each of `cell_nodes` belongs to.
    pub cell_of: Vec<u8>,
    /// The cells.
    pub cells: Vec<Ellipse>,
    /// The cell surfaces as their nodes see them (arcs and normals).
    pub surface: Surface,
    /// The continuum far field, if the scene has one.
    pub far_field: Option<BuiltFarField>,
    in_band: Vec<bool>,
}

/// The cells as the JSON of the `cells` attribute: centres, semi-axes, angle.
pub fn cells_json(cells: &[Ellipse]) -> String {
    let v: Vec<_> = cells
        .iter()
        .map(|c| serde_json::json!({"centre_um": c.centre, "a_um": c.a, "b_um": c.b, "angle_rad": c.angle}))
        .collect();
    serde_json::Value::Array(v).to_string()
}

/// Below this many expected fiber crossings of a cell surface, a network
/// that does not reach the cell is blamed on the cell's size.
const FEW_CROSSINGS: f64 = 8.0;
/// ... where the network is well above its rigidity threshold (`L / l_c`
/// near 3.6): below this, the network is blamed.
const RIGID_L_OVER_LC: f64 = 5.0;

/// The refusal of a network with no fiber path from its moving nodes to its
/// clamps, with the measured `L / l_c` and what to change.
pub(crate) fn below_rigidity(what: &str, seed: u64, stats: &NetworkStats) -> CoreError {
    let r = stats.length_over_spacing;
    let why = if r < 3.6 {
        "below the rigidity threshold of 2D Mikado networks (L / l_c near 3.6)".to_string()
    } else {
        "above the rigidity threshold of large 2D Mikado networks (L / l_c near 3.6), but so close to it \
         that this finite box has no spanning path"
            .to_string()
    };
    CoreError::invalid(
        "network",
        format!(
            "no fiber path joins {what} in this network (seed {seed}): L / l_c = {r:.2} (rho = {:.4} 1/um), {why}; \
             raise the concentration or the fiber length",
            stats.line_density_per_um
        ),
    )
}

impl CellScene {
    /// Generate, cut, prune and discretise the network of `spec`.
    pub fn build(spec: &CellSceneSpec) -> Result<Self, CoreError> {
        Self::build_refined(spec, None)
    }

    /// The same with the segments of `refinement` given its element count.
    pub fn build_refined(
        spec: &CellSceneSpec,
        refinement: Option<&Refinement>,
    ) -> Result<Self, CoreError> {
        spec.validate()?;
        let (wx, wy) = (spec.domain.width_um, spec.domain.height_um);
        let net = &spec.network;
        let cells = spec.cells.ellipses();
        let (mut g, stats) =
            crate::network::generate(&spec.domain, net, spec.material.radius_um, &cells);
        let hold = match (spec.cells.boundary, spec.cells.clamp_rotation) {
            (CellBoundary::Traction, _) => Restraint::None,
            (CellBoundary::Displacement, false) => Restraint::Position,
            (CellBoundary::Displacement, true) => Restraint::PositionAndRotation,
        };
        let report = prune::prune(&mut g, net.prune_dangling, hold, net.n_el);
        let touches_edge = g.kind.contains(&NodeKind::Boundary);
        if g.segments.is_empty() || !touches_edge {
            let what = if cells.len() > 1 {
                "the cells to the domain edge"
            } else {
                "the cell to the domain edge"
            };
            // In a rigid network, a cell whose surface meets only a few
            // fibers (an isotropic line field of length density rho crosses
            // a curve of length P about 2 rho P / pi times) is the cause.
            let crossings = cells
                .iter()
                .map(|e| 2.0 * stats.line_density_per_um * e.perimeter() / std::f64::consts::PI)
                .fold(f64::INFINITY, f64::min);
            if crossings < FEW_CROSSINGS && stats.length_over_spacing >= RIGID_L_OVER_LC {
                return Err(CoreError::invalid(
                    "cells.area_um2",
                    format!(
                        "no fiber path joins {what} in this network (seed {}): a cell surface meets about {} fibers \
                         (2 rho P / pi with rho = {:.4} 1/um), too few to hold it; give the cells a larger area \
                         (got {} um^2) or raise the density",
                        net.seed,
                        crate::error::num(crossings),
                        stats.line_density_per_um,
                        crate::error::num(spec.cells.area_um2)
                    ),
                ));
            }
            return Err(below_rigidity(what, net.seed, &stats));
        }
        let mut d = random_network::elements(&g, net, spec.material.radius_um, refinement);
        let eps = spec.contraction.max;
        let mut loads = Loads::default();
        let (mut fixed_nodes, mut cell_nodes, mut cell_of) = (Vec::new(), Vec::new(), Vec::new());
        let mut edge_nodes = Vec::new();
        for (i, k) in d.kind.iter().enumerate() {
            match *k {
                NodeKind::Boundary if spec.far_field.is_some() => edge_nodes.push(i as u32),
                NodeKind::Boundary => {
                    loads.clamp(i as u32);
                    fixed_nodes.push(i as u32);
                }
                NodeKind::Cell(c) => {
                    let p = d.nodes[i];
                    let cc = cells[c as usize].centre;
                    if spec.cells.boundary == CellBoundary::Displacement {
                        loads.prescribe(i as u32, UX, -eps * (p[0] - cc[0]));
                        loads.prescribe(i as u32, UY, -eps * (p[1] - cc[1]));
                    }
                    if spec.cells.clamp_rotation {
                        loads.prescribe(i as u32, THETA, 0.0);
                    }
                    cell_nodes.push(i as u32);
                    cell_of.push(c);
                }
                _ => {}
            }
        }
        let points: Vec<_> = cell_nodes.iter().map(|&i| d.nodes[i as usize]).collect();
        let surface = Surface::new(&cells, &points, &cell_of);
        if let (CellBoundary::Traction, Some(p)) = (spec.cells.boundary, spec.cells.pressure_pa) {
            let forces = surface.pressure_forces(p, net.h_ref_um);
            for (&i, f) in cell_nodes.iter().zip(&forces) {
                loads.force(i, UX, f[0]).force(i, UY, f[1]);
            }
        }
        random_network::tie_translations(&mut loads, &d.ties);
        let network = RandomNetwork::new(&mut d, report, stats);
        let l = net.fiber_length_um;
        let in_band = band_elements(&d.nodes, &d.elements, wx, wy, l);
        let section = spec.material.section();
        let (model, far_field) = match &spec.far_field {
            None => (
                FrameModel::new(Frame::uniform(d.nodes, d.elements, section), loads)?,
                None,
            ),
            Some(ff) => {
                let mut nodes = d.nodes;
                let half = [wx / 2.0, wy / 2.0];
                let (sheet, built) =
                    far_field::attach(ff, net.h_ref_um, &mut nodes, &edge_nodes, half, &mut loads)?;
                fixed_nodes = built.outer_nodes.clone();
                let frame = Frame::uniform(nodes, d.elements, section);
                (FrameModel::with_sheet(frame, loads, sheet)?, Some(built))
            }
        };
        Ok(CellScene {
            spec: spec.clone(),
            model,
            network,
            fixed_nodes,
            cell_nodes,
            cell_of,
            cells,
            surface,
            far_field,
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

    /// The cells' mean contraction and the mean pressure they exert (Pa)
    /// from full displacement and reaction vectors (three values per node).
    pub fn cell_measures(&self, displacement: &[f64], reaction: &[f64]) -> (f64, f64) {
        let nodes = &self.model.frame.nodes;
        let pick = |v: &[f64]| -> Vec<[f64; 2]> {
            self.cell_nodes
                .iter()
                .map(|&i| [v[3 * i as usize], v[3 * i as usize + 1]])
                .collect()
        };
        let points: Vec<_> = self.cell_nodes.iter().map(|&i| nodes[i as usize]).collect();
        let u = pick(displacement);
        let r = pick(reaction);
        (
            mean_contraction(&self.cells, &points, &self.cell_of, &u),
            self.surface
                .mean_pressure_pa(&r, self.spec.network.h_ref_um),
        )
    }

    /// The boundary check of a solved state.
    pub fn boundary_check(&self, fields: &StateFields) -> BoundaryCheck {
        let energy: Vec<f64> = fields.energy.iter().map(|e| e.total()).collect();
        check(&self.in_band, &energy, 1, &fields.axial_strain)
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

impl Scene for CellScene {
    fn model(&mut self) -> &mut dyn FieldModel {
        &mut self.model
    }
    fn n_steps(&self) -> usize {
        self.spec.n_steps()
    }
    fn load(&self) -> LoadPath {
        self.spec.load_path()
    }
    fn measures(&self) -> &'static [Measure] {
        if self.far_field.is_some() {
            &MEASURES_FAR_FIELD
        } else {
            &MEASURES
        }
    }
    fn measure(&self, fields: &Fields) -> Vec<f64> {
        let strain = fields.element_field(AXIAL_STRAIN).unwrap_or(&[]);
        let c = check(&self.in_band, &fields.energy, 3, strain);
        let (contraction, pressure) = self.cell_measures(&fields.displacement, &fields.reaction);
        let mut m = vec![c.energy_share, c.max_strain, contraction, pressure];
        if self.far_field.is_some() {
            let sheet = self.model.sheet_energy(&fields.displacement);
            let network: f64 = fields.energy.iter().sum();
            let total = sheet + network;
            m.push(if total > 0.0 { sheet / total } else { 0.0 });
        }
        m
    }
    /// A traction cell's surface node that reached its centre (radial
    /// contraction at least 1) ends the path: the pressure exceeds what the
    /// network holds, and beyond it the surface folds through itself.
    fn check_state(&self, fields: &Fields) -> Option<String> {
        if self.spec.cells.boundary != CellBoundary::Traction {
            return None;
        }
        let nodes = &self.model.frame.nodes;
        let d = &fields.displacement;
        let points: Vec<_> = self.cell_nodes.iter().map(|&i| nodes[i as usize]).collect();
        let u: Vec<_> = self
            .cell_nodes
            .iter()
            .map(|&i| [d[3 * i as usize], d[3 * i as usize + 1]])
            .collect();
        let (worst, cell) =
            super::traction::largest_contraction(&self.cells, &points, &self.cell_of, &u);
        (worst >= 1.0).then(|| {
            format!(
                "a surface node of traction cell {cell} passed its centre (radial contraction {worst:.3} >= 1): \
                 the pressure exceeds what this network holds; lower cells.pressure_pa ({} Pa at the last step)",
                self.spec.cells.pressure_pa.unwrap_or(f64::NAN)
            )
        })
    }
    fn warnings(&self, measured: &[Vec<f64>]) -> Vec<String> {
        let worst = measured.iter().map(|m| m[0]).fold(0.0, f64::max);
        let check = BoundaryCheck {
            energy_share: worst,
            max_strain: 0.0,
        };
        if check.warns() && self.far_field.is_some() {
            vec![format!(
                "boundary check failed: up to {:.1} % of the network's strain energy lies within one fiber length of its edge, where the far field takes over (limit {:.0} %): the continuum stands in for the network at small strains only; check the rings against a larger domain",
                100.0 * worst,
                100.0 * super::boundary::BOUNDARY_ENERGY_WARNING
            )]
        } else if check.warns() {
            vec![format!(
                "boundary check failed: up to {:.1} % of the strain energy lies within one fiber length of the domain edge (limit {:.0} %); enlarge the domain",
                100.0 * worst,
                100.0 * super::boundary::BOUNDARY_ENERGY_WARNING
            )]
        } else {
            Vec::new()
        }
    }
    fn describe(&self) -> Description {
        let c = &self.spec.cells;
        let boundary = match c.boundary {
            CellBoundary::Displacement => "displacement",
            CellBoundary::Traction => "traction",
        };
        let mut attrs = vec![
            (ASPECT_RATIO.to_string(), Meta::F64(c.aspect_ratio)),
            (CELL_BOUNDARY.to_string(), Meta::Str(boundary.to_string())),
            RandomNetwork::seed_attr(self.spec.network.seed),
            (CELL_COUNT.to_string(), Meta::I64(c.count as i64)),
        ];
        if let Some(d) = c.separation_um {
            attrs.push((SEPARATION.to_string(), Meta::F64(d)));
        }
        attrs.push((R0.to_string(), Meta::F64(c.r0())));
        attrs.push((CELLS.to_string(), Meta::Str(cells_json(&self.cells))));
        attrs.extend(self.network.attrs());
        let fixed_doc = match &self.far_field {
            Some(_) => "clamped nodes (the far field's outer edge)",
            None => "clamped nodes (domain edge)",
        };
        let mut sets = vec![
            self.network.fiber_set(),
            id_set(FIXED, fixed_doc, self.fixed_nodes.clone()),
            id_set(
                CELL_NODES,
                "nodes on the cell surfaces",
                self.cell_nodes.clone(),
            ),
            id_set(
                CELL_OF,
                "cell of each of cell_nodes",
                self.cell_of.iter().map(|&c| c as u32).collect(),
            ),
        ];
        if let (Some(f), Some(spec)) = (&self.far_field, &self.spec.far_field) {
            attrs.extend(f.attrs(spec));
            sets.push(f.element_set());
        }
        Description { attrs, sets }
    }
    fn solver(&self) -> &SolverSpec {
        &self.spec.solver
    }
    fn element_segments(&self) -> Option<&[u32]> {
        Some(&self.network.segment)
    }
    fn summary(&self) -> String {
        let far = self.model.sheet.as_ref().map_or(String::new(), |s| {
            format!(" and {} far-field triangles", s.n_elements())
        });
        format!(
            "{} elements{far}, {} free DOFs; pruned (exact) {}",
            self.model.frame.n_elements(),
            crate::model::EnergyModel::n_free(&self.model),
            serde_json::to_string(&self.network.prune).expect("serialises")
        )
    }
}
