//! The mesh of any energy model: node positions and elements of one type.
//!
//! Beams are two-node line elements; the plane continuum uses triangles of
//! three or six nodes. Connectivity is stored flat, `arity` node ids per
//! element, so every model, the assembly and the file layout share one form.

use serde::{Deserialize, Serialize};

use crate::geometry::P2;

/// The element type of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ElementType {
    /// Two-node beam (a line segment).
    Beam2,
    /// Three-node triangle.
    Tri3,
    /// Six-node triangle (corners, then mid-side nodes 01, 12, 20).
    Tri6,
}

impl ElementType {
    /// Nodes per element.
    pub fn arity(self) -> usize {
        match self {
            ElementType::Beam2 => 2,
            ElementType::Tri3 => 3,
            ElementType::Tri6 => 6,
        }
    }

    /// The name stored in result files (`beam2`, `tri3`, `tri6`).
    pub fn name(self) -> &'static str {
        match self {
            ElementType::Beam2 => "beam2",
            ElementType::Tri3 => "tri3",
            ElementType::Tri6 => "tri6",
        }
    }

    /// The type of a stored name.
    pub fn from_name(name: &str) -> Option<Self> {
        [ElementType::Beam2, ElementType::Tri3, ElementType::Tri6]
            .into_iter()
            .find(|t| t.name() == name)
    }

    /// The XDMF topology type (ParaView, meshio).
    pub fn xdmf_topology(self) -> &'static str {
        match self {
            ElementType::Beam2 => "Polyline",
            ElementType::Tri3 => "Triangle",
            ElementType::Tri6 => "Triangle_6",
        }
    }
}

/// A borrowed mesh: nodes and flat connectivity.
#[derive(Debug, Clone, Copy)]
pub struct MeshRef<'a> {
    /// Reference node positions, um.
    pub nodes: &'a [P2],
    /// Element type.
    pub element_type: ElementType,
    /// Node ids, `arity` per element.
    pub connectivity: &'a [u32],
}

impl MeshRef<'_> {
    /// Nodes per element.
    pub fn arity(&self) -> usize {
        self.element_type.arity()
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.connectivity.len() / self.arity()
    }

    /// Node ids of element `e`.
    pub fn element(&self, e: usize) -> &[u32] {
        let k = self.arity();
        &self.connectivity[k * e..k * (e + 1)]
    }

    /// An owned copy.
    pub fn to_owned(&self) -> Mesh {
        Mesh {
            nodes: self.nodes.to_vec(),
            element_type: self.element_type,
            connectivity: self.connectivity.to_vec(),
        }
    }
}

/// An owned mesh (what a result record holds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// Reference node positions, um.
    pub nodes: Vec<P2>,
    /// Element type.
    pub element_type: ElementType,
    /// Node ids, `arity` per element.
    pub connectivity: Vec<u32>,
}

impl Mesh {
    /// Borrow it.
    pub fn view(&self) -> MeshRef<'_> {
        MeshRef {
            nodes: &self.nodes,
            element_type: self.element_type,
            connectivity: &self.connectivity,
        }
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.connectivity.len() / self.element_type.arity()
    }

    /// Node ids of element `e`.
    pub fn element(&self, e: usize) -> &[u32] {
        let k = self.element_type.arity();
        &self.connectivity[k * e..k * (e + 1)]
    }

    /// Reference centroid of element `e` (the midpoint for beams), um.
    pub fn centroid(&self, e: usize) -> P2 {
        let ids = self.element(e);
        let k = match self.element_type {
            ElementType::Tri6 => 3,
            t => t.arity(),
        };
        let mut c = [0.0; 2];
        for &i in &ids[..k] {
            c[0] += self.nodes[i as usize][0];
            c[1] += self.nodes[i as usize][1];
        }
        [c[0] / k as f64, c[1] / k as f64]
    }
}
