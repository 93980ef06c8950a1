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

use super::sheet::SheetMaterial;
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
    pub(crate) positions: Positions,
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
        if !matches!(element_type, ElementType::Tri3 | ElementType::Tri6) {
            return Err(CoreError::invalid(
                "far_field.element",
                "a sheet is made of Tri3 or Tri6 elements",
            ));
        }
        let arity = element_type.arity();
        if connectivity.is_empty() || !connectivity.len().is_multiple_of(arity) {
            return Err(CoreError::invalid(
                "far_field",
                format!("connectivity must hold {arity} node ids per element"),
            ));
        }
        if let Some(&bad) = connectivity.iter().find(|&&i| i as usize >= nodes.len()) {
            return Err(CoreError::invalid(
                "far_field",
                format!("node id {bad} out of range ({} nodes)", nodes.len()),
            ));
        }
        for (field, v) in [
            ("far_field.mu_pa", material.mu_pa),
            ("far_field.thickness_um", material.thickness_um),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::invalid(
                    field,
                    format!("must be a positive finite number, got {v}"),
                ));
            }
        }
        let sheet = AttachedSheet {
            element_type,
            connectivity,
            material,
            positions: Positions::default(),
        };
        for e in 0..sheet.n_elements() {
            let a = sheet.area(nodes, e);
            if a.is_nan() || a <= 0.0 {
                return Err(CoreError::invalid(
                    "far_field",
                    format!("element {e} has reference area {a} (must be positive: nodes counter-clockwise)"),
                ));
            }
        }
        Ok(sheet)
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
        let (mu, t) = (self.material.mu_pa, self.material.thickness_um);
        (0..self.n_elements())
            .map(|e| {
                let ids = self.ids(e);
                match self.element_type {
                    ElementType::Tri3 => {
                        let (x, d) = gather::<3>(nodes, full, ids);
                        triangle::energy::<Tri3, 3>(&x, &d, mu, t)
                    }
                    _ => {
                        let (x, d) = gather::<6>(nodes, full, ids);
                        triangle::energy::<Tri6, 6>(&x, &d, mu, t)
                    }
                }
            })
            .sum()
    }

    /// Add the sheet's internal forces (and their magnitudes, for the
    /// round-off floor) into `fint`, `fabs` and its tangent into `h`;
    /// returns its energy (infinite when an element inverts).
    pub(crate) fn add(
        &self,
        nodes: &[P2],
        full: &[f64],
        fint: &mut [f64],
        fabs: &mut [f64],
        mut h: Option<&mut [f64]>,
    ) -> f64 {
        let (mu, t) = (self.material.mu_pa, self.material.thickness_um);
        let mut energy = 0.0;
        for e in 0..self.n_elements() {
            let ids = self.ids(e);
            let ok = match self.element_type {
                ElementType::Tri3 => {
                    let (x, d) = gather::<3>(nodes, full, ids);
                    triangle::element::<Tri3, 3, 6>(&x, &d, mu, t).map(|(en, f, k)| {
                        energy += en;
                        scatter_force(fint, fabs, ids, f.as_slice());
                        if let Some(h) = h.as_deref_mut() {
                            self.positions.scatter(e, |a, b| k[(a, b)], h);
                        }
                    })
                }
                _ => {
                    let (x, d) = gather::<6>(nodes, full, ids);
                    triangle::element::<Tri6, 6, 12>(&x, &d, mu, t).map(|(en, f, k)| {
                        energy += en;
                        scatter_force(fint, fabs, ids, f.as_slice());
                        if let Some(h) = h.as_deref_mut() {
                            self.positions.scatter(e, |a, b| k[(a, b)], h);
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

    /// Add a drag per unit area, lumped by the HRZ rule (as
    /// [`super::sheet::SheetModel`] does) and divided by `length_um` so it
    /// is a drag per unit length like the fibers', to the translations of
    /// `full` (3 entries per node).
    pub(crate) fn drag(&self, nodes: &[P2], length_um: f64, full: &mut [f64]) {
        for e in 0..self.n_elements() {
            let a = self.area(nodes, e) / length_um;
            for (k, &n) in self.ids(e).iter().enumerate() {
                let w = match (self.element_type, k) {
                    (ElementType::Tri3, _) => a / 3.0,
                    (_, 0..=2) => a / 19.0,
                    _ => 16.0 * a / 57.0,
                };
                full[3 * n as usize] += w;
                full[3 * n as usize + 1] += w;
            }
        }
    }
}

fn gather<const N: usize>(nodes: &[P2], full: &[f64], ids: &[u32]) -> ([P2; N], [[f64; 2]; N]) {
    let mut x = [[0.0; 2]; N];
    let mut d = [[0.0; 2]; N];
    for a in 0..N {
        let i = ids[a] as usize;
        x[a] = nodes[i];
        d[a] = [full[3 * i], full[3 * i + 1]];
    }
    (x, d)
}

fn scatter_force(fint: &mut [f64], fabs: &mut [f64], ids: &[u32], f: &[f64]) {
    for (a, &i) in ids.iter().enumerate() {
        for c in 0..2 {
            let dof = 3 * i as usize + c;
            fint[dof] += f[2 * a + c];
            fabs[dof] += f[2 * a + c].abs();
        }
    }
}
