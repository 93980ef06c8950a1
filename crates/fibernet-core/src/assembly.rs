//! DOF numbering, the sparse pattern of the tangent, and refilling it.
//!
//! Prescribed DOFs are eliminated: the unknowns are the free DOFs only, in
//! increasing global order. The tangent is stored as the upper triangle of a
//! compressed-sparse-column matrix over the free DOFs; the pattern is built
//! once per structure and every element keeps, for each of its 36 local
//! entries, the position of that entry in the value array (or [`NONE`] for an
//! entry in a prescribed row or column, or below the diagonal). Refilling the
//! values is then one scatter per element with no search.

use crate::frame::Frame;
use crate::loads::Loads;

/// Marker for "no free DOF" / "no stored entry".
pub const NONE: u32 = u32::MAX;

/// Numbering of the free DOFs and the prescribed ones.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// Free index of every global DOF, or [`NONE`] when prescribed.
    pub free_of: Vec<u32>,
    /// Global DOF of every free index.
    pub free_dofs: Vec<u32>,
    /// Prescribed global DOFs and their targets at full load.
    pub prescribed: Vec<(u32, f64)>,
}

impl DofMap {
    /// Number the DOFs of a frame with `n_nodes` nodes under `loads`.
    pub fn new(n_nodes: usize, loads: &Loads) -> Self {
        let n_dof = 3 * n_nodes;
        let mut free_of = vec![0u32; n_dof];
        let mut free_dofs = Vec::with_capacity(n_dof - loads.prescribed.len());
        for &dof in loads.prescribed.keys() {
            free_of[dof as usize] = NONE;
        }
        for (dof, slot) in free_of.iter_mut().enumerate() {
            if *slot != NONE {
                *slot = free_dofs.len() as u32;
                free_dofs.push(dof as u32);
            }
        }
        DofMap {
            free_of,
            free_dofs,
            prescribed: loads.prescribed.iter().map(|(&d, &v)| (d, v)).collect(),
        }
    }

    /// Number of free DOFs.
    pub fn n_free(&self) -> usize {
        self.free_dofs.len()
    }

    /// Number of global DOFs (three per node).
    pub fn n_dof(&self) -> usize {
        self.free_of.len()
    }

    /// Write the full displacement vector at load factor `lambda` from the free values `u`.
    pub fn expand(&self, u: &[f64], lambda: f64, full: &mut [f64]) {
        for (k, &dof) in self.free_dofs.iter().enumerate() {
            full[dof as usize] = u[k];
        }
        for &(dof, v) in &self.prescribed {
            full[dof as usize] = lambda * v;
        }
    }
}

/// The upper-triangular CSC pattern of the free-DOF tangent, with the
/// scatter positions of every element.
#[derive(Debug, Clone)]
pub struct Pattern {
    /// Column pointers (length `n_free + 1`).
    pub col_ptr: Vec<u32>,
    /// Row indices, sorted within each column.
    pub row_idx: Vec<u32>,
    /// Position in the value array of local entry `(a, b)` at `6 a + b`, or [`NONE`].
    pub element_pos: Vec<[u32; 36]>,
    /// Position of each diagonal entry in the value array.
    pub diag_pos: Vec<u32>,
}

impl Pattern {
    /// Build the pattern of `frame` under the numbering `dofs`.
    pub fn new(frame: &Frame, dofs: &DofMap) -> Self {
        let n = dofs.n_free();
        // Every free DOF gets a diagonal entry, so a node without elements
        // still has a (zero) pivot for the floppiness checks to report.
        let mut cols: Vec<Vec<u32>> = (0..n as u32).map(|j| vec![j]).collect();
        let local = |e: usize| -> [u32; 6] {
            let [i, j] = frame.elements[e];
            let mut l = [NONE; 6];
            for k in 0..3 {
                l[k] = dofs.free_of[3 * i as usize + k];
                l[3 + k] = dofs.free_of[3 * j as usize + k];
            }
            l
        };
        for e in 0..frame.n_elements() {
            let l = local(e);
            for &a in &l {
                for &b in &l {
                    if a != NONE && b != NONE && a <= b {
                        cols[b as usize].push(a);
                    }
                }
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0u32);
        for c in &mut cols {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len() as u32);
        }
        let find = |row: u32, col: u32| -> u32 {
            let (s, t) = (
                col_ptr[col as usize] as usize,
                col_ptr[col as usize + 1] as usize,
            );
            let k = row_idx[s..t]
                .binary_search(&row)
                .expect("entry is in the pattern by construction");
            (s + k) as u32
        };
        let element_pos = (0..frame.n_elements())
            .map(|e| {
                let l = local(e);
                let mut pos = [NONE; 36];
                for a in 0..6 {
                    for b in 0..6 {
                        let (ra, cb) = (l[a], l[b]);
                        if ra != NONE && cb != NONE && ra <= cb {
                            pos[6 * a + b] = find(ra, cb);
                        }
                    }
                }
                pos
            })
            .collect();
        let diag_pos = (0..n as u32).map(|j| find(j, j)).collect();
        Pattern {
            col_ptr,
            row_idx,
            element_pos,
            diag_pos,
        }
    }

    /// Number of stored entries (upper triangle).
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Number of rows and columns.
    pub fn dim(&self) -> usize {
        self.col_ptr.len() - 1
    }

    /// `y = K x` for the symmetric matrix whose upper triangle is `values`.
    pub fn sym_mul(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        sym_mul_upper(&self.col_ptr, &self.row_idx, values, x, y);
    }
}

/// `y = A x` for a symmetric `A` stored as the upper triangle of a CSC matrix.
pub fn sym_mul_upper(col_ptr: &[u32], row_idx: &[u32], values: &[f64], x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..col_ptr.len() - 1 {
        for k in col_ptr[j] as usize..col_ptr[j + 1] as usize {
            let i = row_idx[k] as usize;
            let v = values[k];
            y[i] += v * x[j];
            if i != j {
                y[j] += v * x[i];
            }
        }
    }
}
