//! Boundary conditions and loads of a discretised structure.
//!
//! Every node carries the same number of degrees of freedom `d` (three for
//! beam frames: `ux, uy, theta`; two for plane continua: `ux, uy`). The DOF
//! `d * node + k` (component `k < d`) is either free or prescribed, or tied
//! to a free DOF of another node (it takes that DOF's value: a pinned
//! crosslink shares the translations of two fibers' nodes and keeps their
//! rotations apart).
//! Prescribed values are reached linearly with the load factor `lambda`
//! (`u = lambda * target`), and nodal forces and moments are scaled by
//! `lambda` too: the load path is `lambda` from 0 to 1.

use std::collections::BTreeMap;

use crate::error::CoreError;

/// Component index of `ux` within a node's DOFs.
pub const UX: usize = 0;
/// Component index of `uy` within a node's DOFs.
pub const UY: usize = 1;
/// Component index of `theta` within a node's DOFs (beam frames).
pub const THETA: usize = 2;

/// Names of the DOFs of a beam-frame node.
pub const FRAME_DOFS: [&str; 3] = ["ux", "uy", "theta"];
/// Names of the DOFs of a plane-continuum node.
pub const PLANE_DOFS: [&str; 2] = ["ux", "uy"];

/// Prescribed displacements and nodal loads at full load (`lambda = 1`).
#[derive(Debug, Clone)]
pub struct Loads {
    /// DOFs per node.
    pub dofs_per_node: usize,
    /// Prescribed DOFs and their target values (um or rad), sorted by DOF.
    pub prescribed: BTreeMap<u32, f64>,
    /// Nodal forces (pN) and moments (pN um) at full load, by DOF.
    pub forces: BTreeMap<u32, f64>,
    /// Tied DOFs: each takes the value of its master DOF (free, not tied itself).
    pub ties: BTreeMap<u32, u32>,
}

impl Default for Loads {
    /// Loads of a beam frame (three DOFs per node).
    fn default() -> Self {
        Loads::new(3)
    }
}

impl Loads {
    /// No constraints and no loads on nodes of `dofs_per_node` DOFs.
    pub fn new(dofs_per_node: usize) -> Self {
        Loads {
            dofs_per_node,
            prescribed: BTreeMap::new(),
            forces: BTreeMap::new(),
            ties: BTreeMap::new(),
        }
    }

    fn dof(&self, node: u32, component: usize) -> u32 {
        debug_assert!(component < self.dofs_per_node);
        self.dofs_per_node as u32 * node + component as u32
    }

    /// Clamp a node: every DOF prescribed to zero.
    pub fn clamp(&mut self, node: u32) -> &mut Self {
        for k in 0..self.dofs_per_node {
            let d = self.dof(node, k);
            self.prescribed.insert(d, 0.0);
        }
        self
    }

    /// Prescribe one component of a node (`UX`, `UY` or `THETA`) at full load.
    pub fn prescribe(&mut self, node: u32, component: usize, value: f64) -> &mut Self {
        let d = self.dof(node, component);
        self.prescribed.insert(d, value);
        self
    }

    /// Add a nodal load on one component at full load.
    pub fn force(&mut self, node: u32, component: usize, value: f64) -> &mut Self {
        let d = self.dof(node, component);
        *self.forces.entry(d).or_insert(0.0) += value;
        self
    }

    /// Tie one component of `node` to the same component of `master`.
    pub fn tie(&mut self, node: u32, component: usize, master: u32) -> &mut Self {
        let (d, m) = (self.dof(node, component), self.dof(master, component));
        self.ties.insert(d, m);
        self
    }

    /// Node and component of a DOF.
    pub fn split(&self, dof: u32) -> (u32, usize) {
        let d = self.dofs_per_node as u32;
        (dof / d, (dof % d) as usize)
    }

    /// `"ux"`, `"uy"` or `"theta"` for a DOF.
    pub fn component_name(&self, dof: u32) -> &'static str {
        match self.split(dof).1 {
            UX => "ux",
            UY => "uy",
            THETA => "theta",
            _ => "?",
        }
    }

    /// Check node ids against `n_nodes`, finiteness, and that no load acts on a
    /// prescribed DOF.
    pub fn validate(&self, n_nodes: usize) -> Result<(), CoreError> {
        let n_dof = self.dofs_per_node as u64 * n_nodes as u64;
        for (&dof, &v) in &self.prescribed {
            if dof as u64 >= n_dof {
                return Err(CoreError::invalid(
                    "prescribed",
                    format!("node id must be < {n_nodes}, got {}", self.split(dof).0),
                ));
            }
            if !v.is_finite() {
                return Err(CoreError::invalid(
                    format!(
                        "prescribed (node {}, {})",
                        self.split(dof).0,
                        self.component_name(dof)
                    ),
                    format!("value must be finite, got {v}"),
                ));
            }
        }
        for (&dof, &v) in &self.forces {
            if dof as u64 >= n_dof {
                return Err(CoreError::invalid(
                    "forces",
                    format!("node id must be < {n_nodes}, got {}", self.split(dof).0),
                ));
            }
            let at = format!(
                "forces (node {}, {})",
                self.split(dof).0,
                self.component_name(dof)
            );
            if !v.is_finite() {
                return Err(CoreError::invalid(
                    at,
                    format!("value must be finite, got {v}"),
                ));
            }
            if self.prescribed.contains_key(&dof) {
                return Err(CoreError::invalid(
                    at,
                    "a load may not act on a prescribed or fixed DOF".to_string(),
                ));
            }
        }
        for (&dof, &master) in &self.ties {
            let at = format!(
                "ties (node {}, {})",
                self.split(dof).0,
                self.component_name(dof)
            );
            if dof as u64 >= n_dof || master as u64 >= n_dof {
                return Err(CoreError::invalid(
                    at,
                    format!("node ids must be < {n_nodes}"),
                ));
            }
            if dof == master || self.split(dof).1 != self.split(master).1 {
                return Err(CoreError::invalid(
                    at,
                    "must tie to the same component of another node",
                ));
            }
            if self.prescribed.contains_key(&dof) || self.prescribed.contains_key(&master) {
                return Err(CoreError::invalid(
                    at,
                    "a tied DOF must be free, as must its master",
                ));
            }
            if self.ties.contains_key(&master) {
                return Err(CoreError::invalid(at, "its master is tied itself"));
            }
        }
        Ok(())
    }
}
