//! Boundary conditions and loads of a frame.
//!
//! A degree of freedom `3 * node + k` (`k = 0, 1, 2` for `ux, uy, theta`) is
//! either free or prescribed. Prescribed values are reached linearly with the
//! load factor `lambda` (`u = lambda * target`), and nodal forces and moments
//! are scaled by `lambda` too: the load path is `lambda` from 0 to 1.

use std::collections::BTreeMap;

use crate::error::CoreError;

/// Component index of `ux` within a node's DOFs.
pub const UX: usize = 0;
/// Component index of `uy` within a node's DOFs.
pub const UY: usize = 1;
/// Component index of `theta` within a node's DOFs.
pub const THETA: usize = 2;

/// Prescribed displacements and nodal loads at full load (`lambda = 1`).
#[derive(Debug, Clone, Default)]
pub struct Loads {
    /// Prescribed DOFs and their target values (um or rad), sorted by DOF.
    pub prescribed: BTreeMap<u32, f64>,
    /// Nodal forces (pN) and moments (pN um) at full load, by DOF.
    pub forces: BTreeMap<u32, f64>,
}

impl Loads {
    /// Clamp a node: all three DOFs prescribed to zero.
    pub fn clamp(&mut self, node: u32) -> &mut Self {
        for k in 0..3 {
            self.prescribed.insert(3 * node + k as u32, 0.0);
        }
        self
    }

    /// Prescribe one component of a node (`UX`, `UY` or `THETA`) at full load.
    pub fn prescribe(&mut self, node: u32, component: usize, value: f64) -> &mut Self {
        self.prescribed.insert(3 * node + component as u32, value);
        self
    }

    /// Add a nodal load on one component at full load.
    pub fn force(&mut self, node: u32, component: usize, value: f64) -> &mut Self {
        *self
            .forces
            .entry(3 * node + component as u32)
            .or_insert(0.0) += value;
        self
    }

    /// Check node ids against `n_nodes`, finiteness, and that no load acts on a
    /// prescribed DOF.
    pub fn validate(&self, n_nodes: usize) -> Result<(), CoreError> {
        let n_dof = 3 * n_nodes as u64;
        for (&dof, &v) in &self.prescribed {
            if dof as u64 >= n_dof {
                return Err(CoreError::invalid(
                    "prescribed",
                    format!("node id must be < {n_nodes}, got {}", dof / 3),
                ));
            }
            if !v.is_finite() {
                return Err(CoreError::invalid(
                    format!("prescribed (node {}, {})", dof / 3, component_name(dof)),
                    format!("value must be finite, got {v}"),
                ));
            }
        }
        for (&dof, &v) in &self.forces {
            if dof as u64 >= n_dof {
                return Err(CoreError::invalid(
                    "forces",
                    format!("node id must be < {n_nodes}, got {}", dof / 3),
                ));
            }
            if !v.is_finite() {
                return Err(CoreError::invalid(
                    format!("forces (node {}, {})", dof / 3, component_name(dof)),
                    format!("value must be finite, got {v}"),
                ));
            }
            if self.prescribed.contains_key(&dof) {
                return Err(CoreError::invalid(
                    format!("forces (node {}, {})", dof / 3, component_name(dof)),
                    "a load may not act on a prescribed or fixed DOF".to_string(),
                ));
            }
        }
        Ok(())
    }
}

/// `"ux"`, `"uy"` or `"theta"` for a DOF index.
pub fn component_name(dof: u32) -> &'static str {
    match dof % 3 {
        0 => "ux",
        1 => "uy",
        _ => "theta",
    }
}
