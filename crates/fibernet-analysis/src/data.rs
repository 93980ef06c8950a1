//! The data of one solved cell scene that the measures need, taken from its
//! [`SceneRecord`].

use fibernet_core::geometry::{Ellipse, P2};
use fibernet_core::mesh::ElementType;
use fibernet_core::model::{AXIAL_STRAIN, BEAM_ENERGY_PARTS};
use fibernet_core::record::SceneRecord;
use fibernet_core::scene::far_field::FAR_FIELD_NETWORK_NODES;
use fibernet_core::scene::SceneSpec;

use crate::error::AnalysisError;

/// One solved cell scene, in memory.
#[derive(Debug, Clone, Default)]
pub struct SceneData {
    /// Scene id.
    pub id: String,
    /// Aspect ratio of the cells.
    pub aspect_ratio: f64,
    /// Network seed.
    pub seed: u64,
    /// Centre separation of two cells, um.
    pub separation_um: Option<f64>,
    /// Radius of the circle of the cell area, um.
    pub r0_um: f64,
    /// Slab depth for energy densities (`energy / (area h_ref)`), um.
    pub h_ref_um: f64,
    /// Domain width and height, um.
    pub domain_um: [f64; 2],
    /// The cells (reference geometry).
    pub cells: Vec<Ellipse>,
    /// Reference node positions, um.
    pub nodes: Vec<P2>,
    /// Elements.
    pub elements: Vec<[u32; 2]>,
    /// Contraction of every stored step.
    pub contraction: Vec<f64>,
    /// Per step, per element: stretch, bend, shear energy, pN um.
    pub energy: Vec<Vec<[f64; 3]>>,
    /// Per step, per node: ux, uy (um), theta (empty when not loaded).
    pub displacement: Vec<Vec<[f64; 3]>>,
    /// Per step, per element: chord strain (empty when not loaded).
    pub axial_strain: Vec<Vec<f64>>,
}

impl SceneData {
    /// The view of a cell-scene record: its typed parameters, mesh and
    /// fields (displacements and strains only when the record holds fields).
    pub fn from_record(rec: &SceneRecord) -> Result<Self, AnalysisError> {
        let bad = |reason: String| AnalysisError::Data {
            scene: rec.id.clone(),
            reason,
        };
        let SceneSpec::Cell(spec) = &rec.spec else {
            return Err(bad(format!(
                "is a {} scene, not a cell scene",
                rec.spec.kind()
            )));
        };
        if rec.mesh.element_type != ElementType::Beam2 {
            return Err(bad("its mesh is not made of beams".into()));
        }
        let parts: Vec<usize> = BEAM_ENERGY_PARTS
            .iter()
            .map(|p| {
                rec.energy_part(p)
                    .ok_or_else(|| bad(format!("has no energy part {p:?}")))
            })
            .collect::<Result<_, _>>()?;
        let np = rec.energy_parts.len();
        let d = rec.dof_names.len();
        // With a far field the sheet's nodes follow the network's: the
        // measures see the network only.
        let n_network = rec
            .attrs
            .iter()
            .find(|(k, _)| k == FAR_FIELD_NETWORK_NODES)
            .and_then(|(_, m)| match m {
                fibernet_core::scene::Meta::I64(n) => usize::try_from(*n).ok(),
                _ => None,
            })
            .unwrap_or(rec.mesh.nodes.len())
            .min(rec.mesh.nodes.len());
        let energy = rec
            .fields
            .iter()
            .map(|f| {
                f.energy
                    .chunks_exact(np)
                    .map(|e| [e[parts[0]], e[parts[1]], e[parts[2]]])
                    .collect()
            })
            .collect();
        let displacement = rec
            .fields
            .iter()
            .map(|f| {
                f.displacement
                    .chunks_exact(d)
                    .take(n_network)
                    .map(|u| [u[0], u[1], if d > 2 { u[2] } else { 0.0 }])
                    .collect()
            })
            .collect();
        let axial_strain = rec
            .fields
            .iter()
            .map(|f| {
                f.element_field(AXIAL_STRAIN)
                    .map(<[f64]>::to_vec)
                    .ok_or_else(|| bad("has no axial strain".into()))
            })
            .collect::<Result<_, _>>()?;
        Ok(SceneData {
            id: rec.id.clone(),
            aspect_ratio: spec.cells.aspect_ratio,
            seed: spec.network.seed,
            separation_um: spec.cells.separation_um,
            r0_um: spec.cells.r0(),
            h_ref_um: spec.network.h_ref_um,
            domain_um: [spec.domain.width_um, spec.domain.height_um],
            cells: spec.cells.ellipses(),
            nodes: rec.mesh.nodes[..n_network].to_vec(),
            elements: rec
                .mesh
                .connectivity
                .chunks_exact(2)
                .map(|c| [c[0], c[1]])
                .collect(),
            contraction: rec.load.values.clone(),
            energy,
            displacement,
            axial_strain,
        })
    }

    /// The centre of the cells (the mean of their centres): where maps are centred.
    pub fn cells_centre(&self) -> P2 {
        let n = self.cells.len().max(1) as f64;
        let (x, y) = self
            .cells
            .iter()
            .fold((0.0, 0.0), |(x, y), c| (x + c.centre[0], y + c.centre[1]));
        [x / n, y / n]
    }

    /// Reference midpoint of element `e`.
    pub fn midpoint(&self, e: usize) -> P2 {
        let [i, j] = self.elements[e];
        let (a, b) = (self.nodes[i as usize], self.nodes[j as usize]);
        [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
    }

    /// Index of the stored step whose contraction is closest to `eps`.
    pub fn step_near(&self, eps: f64) -> Option<usize> {
        (0..self.contraction.len()).min_by(|&a, &b| {
            (self.contraction[a] - eps)
                .abs()
                .total_cmp(&(self.contraction[b] - eps).abs())
        })
    }
}

/// Polar coordinates of `p` about the cell: distance from the centre and the
/// angle from the long axis, in `(-pi, pi]`.
pub fn polar(cell: &Ellipse, p: P2) -> (f64, f64) {
    let q = cell.local(p);
    (q[0].hypot(q[1]), q[1].atan2(q[0]))
}

/// True when the polar angle `phi` (from the long axis) is within 45 degrees of it, either side.
pub fn in_la_quadrant(phi: f64) -> bool {
    phi.cos().abs() >= std::f64::consts::FRAC_1_SQRT_2
}
