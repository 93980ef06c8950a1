//! The far field of a rectangular network: the annulus between the
//! network's edge and a rectangle `size_factor` times larger, meshed with
//! the nodes where fibers cross the edge as its inner vertices
//! ([`super::annulus`]), in the network's node numbering.
//!
//! The inner polygon runs counter-clockwise along the domain edge through
//! every edge node of the network and the four corners (a corner is a
//! sheet node unless a network node sits on it). The edge length at the
//! network defaults to the mean spacing of those vertices, so the sheet is
//! about as fine as the fibers' ends along the edge.

use super::annulus::{self, AnnulusSpec};
use crate::error::CoreError;
use crate::geometry::P2;
use crate::mesh::ElementType;

/// How to mesh the far field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FarFieldGrid {
    /// Outer rectangle over the network's domain, per side (>= 2).
    pub size_factor: f64,
    /// Edge length at the network, um (`None`: the mean spacing of the
    /// edge's vertices).
    pub h_inner_um: Option<f64>,
    /// Edge length far out, over the network's larger side.
    pub h_far_over_width: f64,
    /// Growth of the edge length per unit distance.
    pub grading: f64,
    /// Smallest angle, degrees.
    pub min_angle_deg: f64,
    /// Six-node triangles (else three-node).
    pub quadratic: bool,
}

/// The far field in the network's numbering.
#[derive(Debug, Clone, PartialEq)]
pub struct FarField {
    /// Positions of the sheet's own nodes, numbered after the network's.
    pub new_nodes: Vec<P2>,
    /// Tri3 or Tri6.
    pub element_type: ElementType,
    /// Node ids (network ids for the edge nodes, then the new ones).
    pub connectivity: Vec<u32>,
    /// Nodes on the outer rectangle (to clamp).
    pub outer_nodes: Vec<u32>,
    /// The half size of the outer rectangle, um.
    pub outer_half_um: [f64; 2],
    /// Smallest corner angle, degrees.
    pub min_angle_deg: f64,
}

/// Position of `p` along the rectangle `[-hx, hx] x [-hy, hy]`'s edge,
/// counter-clockwise from `(-hx, -hy)`; `None` off the edge (by more than
/// `tol`).
fn along_edge(p: P2, hx: f64, hy: f64, tol: f64) -> Option<f64> {
    if (p[1] + hy).abs() < tol {
        Some(p[0] + hx)
    } else if (p[0] - hx).abs() < tol {
        Some(2.0 * hx + p[1] + hy)
    } else if (p[1] - hy).abs() < tol {
        Some(2.0 * hx + 2.0 * hy + hx - p[0])
    } else if (p[0] + hx).abs() < tol {
        Some(4.0 * hx + 2.0 * hy + hy - p[1])
    } else {
        None
    }
}

/// Mesh the far field around the network whose `edge` nodes lie on the
/// edge of its domain `[-hx, hx] x [-hy, hy]` (`half_um`).
pub fn surround(
    nodes: &[P2],
    edge: &[u32],
    half_um: [f64; 2],
    grid: &FarFieldGrid,
) -> Result<FarField, CoreError> {
    let [hx, hy] = half_um;
    if !(grid.size_factor.is_finite() && grid.size_factor >= 2.0) {
        return Err(CoreError::invalid(
            "far_field.size_factor",
            format!("must be >= 2, got {}", grid.size_factor),
        ));
    }
    if !(grid.h_far_over_width.is_finite() && grid.h_far_over_width > 0.0) {
        return Err(CoreError::invalid(
            "far_field.h_far_over_width",
            format!("must be positive, got {}", grid.h_far_over_width),
        ));
    }
    // The network's own tolerance for a node on the edge (graph::build).
    let tol = 2e-9 * (hx + hy);
    let mut ring: Vec<(f64, Option<u32>, P2)> = Vec::with_capacity(edge.len() + 4);
    for &n in edge {
        let p = nodes[n as usize];
        let t = along_edge(p, hx, hy, tol).ok_or_else(|| {
            CoreError::invalid(
                "far_field",
                format!(
                    "edge node {n} at ({}, {}) um is not on the domain's edge",
                    p[0], p[1]
                ),
            )
        })?;
        ring.push((t, Some(n), p));
    }
    for c in [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]] {
        let taken = ring
            .iter()
            .any(|(_, _, p)| (p[0] - c[0]).abs() < tol && (p[1] - c[1]).abs() < tol);
        if !taken {
            let t = along_edge(c, hx, hy, tol).expect("a corner is on the edge");
            ring.push((t, None, c));
        }
    }
    ring.sort_by(|a, b| a.0.total_cmp(&b.0));
    let perimeter = 4.0 * (hx + hy);
    let h_inner = grid.h_inner_um.unwrap_or(perimeter / ring.len() as f64);
    let width = 2.0 * hx.max(hy);
    let spec = AnnulusSpec {
        inner: ring.iter().map(|r| r.2).collect(),
        outer_half_um: [grid.size_factor * hx, grid.size_factor * hy],
        h_inner_um: h_inner,
        h_far_um: (grid.h_far_over_width * width).max(h_inner),
        grading: grid.grading,
        min_angle_deg: grid.min_angle_deg,
        quadratic: grid.quadratic,
    };
    let m = annulus::mesh(&spec)?;
    // Annulus node -> network id (edge nodes) or a new id after them.
    let mut id = vec![u32::MAX; m.nodes.len()];
    for (k, &a) in m.inner_nodes.iter().enumerate() {
        if let Some(n) = ring[k].1 {
            id[a as usize] = n;
        }
    }
    let mut new_nodes = Vec::new();
    for (a, slot) in id.iter_mut().enumerate() {
        if *slot == u32::MAX {
            *slot = (nodes.len() + new_nodes.len()) as u32;
            new_nodes.push(m.nodes[a]);
        }
    }
    Ok(FarField {
        new_nodes,
        element_type: m.element_type,
        connectivity: m.connectivity.iter().map(|&a| id[a as usize]).collect(),
        outer_nodes: m.outer_nodes.iter().map(|&a| id[a as usize]).collect(),
        outer_half_um: spec.outer_half_um,
        min_angle_deg: m.min_angle_deg,
    })
}
