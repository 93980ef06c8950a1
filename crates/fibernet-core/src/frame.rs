//! A plane frame: nodes, two-node beam elements and their sections.
//!
//! This is the structure the solvers see. Random fiber networks, single beams
//! and verification cases all become a [`Frame`]; checks that concern the
//! geometry alone (ids in range, zero-length or duplicate elements) live here.

use std::collections::HashSet;

use crate::error::CoreError;
use crate::mesh::{ElementType, MeshRef};
use crate::params::material::Section;

/// Nodes (um), elements (node pairs) and per-element sections.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Reference node positions `(x, y)`, um.
    pub nodes: Vec<[f64; 2]>,
    /// Elements as pairs of node ids.
    pub elements: Vec<[u32; 2]>,
    /// Distinct sections.
    pub sections: Vec<Section>,
    /// Section id of every element (index into `sections`).
    pub element_section: Vec<u32>,
}

impl Frame {
    /// A frame whose elements all share one section.
    pub fn uniform(nodes: Vec<[f64; 2]>, elements: Vec<[u32; 2]>, section: Section) -> Self {
        let m = elements.len();
        Frame {
            nodes,
            elements,
            sections: vec![section],
            element_section: vec![0; m],
        }
    }

    /// The frame as a mesh of two-node elements.
    pub fn mesh(&self) -> MeshRef<'_> {
        MeshRef {
            nodes: &self.nodes,
            element_type: ElementType::Beam2,
            connectivity: self.elements.as_flattened(),
        }
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.elements.len()
    }

    /// The section of element `e`.
    #[inline]
    pub fn section(&self, e: usize) -> &Section {
        &self.sections[self.element_section[e] as usize]
    }

    /// Reference length of element `e`, um.
    pub fn element_length(&self, e: usize) -> f64 {
        let [i, j] = self.elements[e];
        let (a, b) = (self.nodes[i as usize], self.nodes[j as usize]);
        (b[0] - a[0]).hypot(b[1] - a[1])
    }

    /// Check ids, lengths and duplicates. Element lengths below
    /// `min_length_rel` times the largest element length count as zero length.
    pub fn validate(&self) -> Result<(), CoreError> {
        let n = self.nodes.len();
        if n == 0 {
            return Err(CoreError::invalid(
                "nodes",
                "must hold at least two nodes, got none",
            ));
        }
        if self.elements.is_empty() {
            return Err(CoreError::invalid(
                "elements",
                "must hold at least one element, got none",
            ));
        }
        for (i, p) in self.nodes.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(CoreError::invalid(
                    format!("nodes[{i}]"),
                    format!("coordinates must be finite, got [{}, {}]", p[0], p[1]),
                ));
            }
        }
        if self.element_section.len() != self.elements.len() {
            return Err(CoreError::invalid(
                "element_section",
                "must have one entry per element",
            ));
        }
        let scale = self
            .nodes
            .iter()
            .flat_map(|p| [p[0].abs(), p[1].abs()])
            .fold(0.0_f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let mut seen = HashSet::with_capacity(self.elements.len());
        for (e, &[i, j]) in self.elements.iter().enumerate() {
            for (k, id) in [i, j].into_iter().enumerate() {
                if id as usize >= n {
                    return Err(CoreError::invalid(
                        format!("elements[{e}][{k}]"),
                        format!("node id must be < {n} (the number of nodes), got {id}"),
                    ));
                }
            }
            if i == j {
                return Err(CoreError::invalid(
                    format!("elements[{e}]"),
                    format!("must join two different nodes, got [{i}, {j}]"),
                ));
            }
            let l = self.element_length(e);
            if l <= 1e-12 * scale {
                return Err(CoreError::invalid(
                    format!("elements[{e}]"),
                    format!("has zero length (nodes {i} and {j} coincide, length {l:e} um)"),
                ));
            }
            if !seen.insert((i.min(j), i.max(j))) {
                return Err(CoreError::invalid(
                    format!("elements[{e}]"),
                    format!("duplicates an earlier element joining nodes {i} and {j}"),
                ));
            }
        }
        for (k, s) in self.element_section.iter().enumerate() {
            if *s as usize >= self.sections.len() {
                return Err(CoreError::invalid(
                    format!("element_section[{k}]"),
                    format!("must be < {}, got {s}", self.sections.len()),
                ));
            }
        }
        Ok(())
    }
}
