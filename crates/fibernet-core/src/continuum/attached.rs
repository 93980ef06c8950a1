//! A neo-Hookean sheet attached to a frame: continuum elements on nodes that
//! carry `(ux, uy, theta)`, sharing the frame's DOF numbering and tangent
//! pattern. The sheet's energy depends on the translations only; its
//! element vector holds `(ux, uy)` of each node (a [`Block`] with
//! components `[0, 1]`), so a node shared by fibers and sheet (where a fiber
//! crosses into the continuum) keeps its rotation free, and a node of the
//! sheet alone has its rotation prescribed (it has no stiffness).
//!
//! `U_sheet(u) = sum_e U_e(u_e)` with the element energies of
//! [`super::triangle`]; it adds to the frame's energy, gradient and tangent
//! ([`crate::model::FrameModel::with_sheet`]).

use crate::assembly::{Block, Positions};
use crate::error::CoreError;
use crate::geometry::P2;
use crate::mesh::{ElementType, MeshRef};

use super::sheet::{gather, scatter_force, SheetMaterial};
use super::triangle::{self, Tri3, Tri6};

/// The DOF components a sheet element uses at each node.
pub const SHEET_COMPONENTS: [usize; 2] = [0, 1];

/// Continuum elements on the nodes of a frame.
#[derive(Debug, Clone)]
pub struct AttachedSheet {
    /// Tri3 or Tri6.
    pub element_type: ElementType,
    /// Frame node ids, `arity` per element (corners counter-clockwise).
    pub connectivity: Vec<u32>,
    /// Material and thickness.
    pub material: SheetMaterial,
}

impl AttachedSheet {
    /// Check the elements against the frame's `nodes`: Tri3 or Tri6, node
    /// ids in range, a positive reference area each, a valid material.
    pub fn new(
        nodes: &[P2],
        element_type: ElementType,
        connectivity: Vec<u32>,
        material: SheetMaterial,
    ) -> Result<Self, CoreError> {
        super::sheet::check_mesh(nodes, element_type, &connectivity, material, "far_field.")?;
        Ok(AttachedSheet {
            element_type,
            connectivity,
            material,
        })
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.connectivity.len() / self.element_type.arity()
    }

    /// The elements as a mesh over the frame's `nodes`.
    pub fn mesh<'a>(&'a self, nodes: &'a [P2]) -> MeshRef<'a> {
        MeshRef {
            nodes,
            element_type: self.element_type,
            connectivity: &self.connectivity,
        }
    }

    /// The pattern block of the elements.
    pub fn block<'a>(&'a self, nodes: &'a [P2]) -> Block<'a> {
        Block {
            mesh: self.mesh(nodes),
            components: &SHEET_COMPONENTS,
        }
    }

    /// Reference area of element `e`, um^2.
    pub fn area(&self, nodes: &[P2], e: usize) -> f64 {
        let ids = self.ids(e);
        match self.element_type {
            ElementType::Tri3 => {
                triangle::area::<Tri3, 3>(&[0, 1, 2].map(|k| nodes[ids[k] as usize]))
            }
            _ => triangle::area::<Tri6, 6>(&[0, 1, 2, 3, 4, 5].map(|k| nodes[ids[k] as usize])),
        }
    }

    fn ids(&self, e: usize) -> &[u32] {
        let k = self.element_type.arity();
        &self.connectivity[k * e..k * (e + 1)]
    }

    /// The strain energy of the sheet, pN um, at the full displacement
    /// `full` (3 entries per node; infinite when an element inverts).
    pub fn energy(&self, nodes: &[P2], full: &[f64]) -> f64 {
        let (law, t) = (self.material.law(), self.material.thickness_um);
        (0..self.n_elements())
            .map(|e| {
                let ids = self.ids(e);
                match self.element_type {
                    ElementType::Tri3 => {
                        let (x, d) = gather::<3>(nodes, full, ids, 3);
                        triangle::energy::<Tri3, 3>(&x, &d, law, t)
                    }
                    _ => {
                        let (x, d) = gather::<6>(nodes, full, ids, 3);
                        triangle::energy::<Tri6, 6>(&x, &d, law, t)
                    }
                }
            })
            .sum()
    }

    /// Add the sheet's internal forces (and their magnitudes, for the
    /// round-off floor) into `fint`, `fabs` and its tangent into `h` at the
    /// sheet block's positions; returns its energy (infinite when an element
    /// inverts).
    pub(crate) fn add(
        &self,
        nodes: &[P2],
        full: &[f64],
        fint: &mut [f64],
        fabs: &mut [f64],
        mut h: Option<(&Positions, &mut [f64])>,
    ) -> f64 {
        let (law, t) = (self.material.law(), self.material.thickness_um);
        let mut energy = 0.0;
        for e in 0..self.n_elements() {
            let ids = self.ids(e);
            let ok = match self.element_type {
                ElementType::Tri3 => {
                    let (x, d) = gather::<3>(nodes, full, ids, 3);
                    triangle::element::<Tri3, 3, 6>(&x, &d, law, t).map(|(en, f, k)| {
                        energy += en;
                        scatter_force(fint, fabs, ids, f.as_slice(), 3);
                        if let Some((pos, h)) = h.as_mut() {
                            pos.scatter(e, |a, b| k[(a, b)], h);
                        }
                    })
                }
                _ => {
                    let (x, d) = gather::<6>(nodes, full, ids, 3);
                    triangle::element::<Tri6, 6, 12>(&x, &d, law, t).map(|(en, f, k)| {
                        energy += en;
                        scatter_force(fint, fabs, ids, f.as_slice(), 3);
                        if let Some((pos, h)) = h.as_mut() {
                            pos.scatter(e, |a, b| k[(a, b)], h);
                        }
                    })
                }
            };
            if ok.is_none() {
                energy = f64::INFINITY;
            }
        }
        energy
    }

    /// Add a drag of an element's size `sqrt(A)` (a length, as the fibers'
    /// drag per unit length gives), shared among its nodes by the HRZ rule
    /// (as [`super::sheet::SheetModel`] lumps its area), to the translations
    /// of `full` (3 entries per node).
    pub(crate) fn drag(&self, nodes: &[P2], full: &mut [f64]) {
        for e in 0..self.n_elements() {
            let area = self.area(nodes, e);
            let a = area / area.sqrt();
            for (k, &n) in self.ids(e).iter().enumerate() {
                let w = super::sheet::hrz_weight(self.element_type, k, a);
                full[3 * n as usize] += w;
                full[3 * n as usize + 1] += w;
            }
        }
    }
}
