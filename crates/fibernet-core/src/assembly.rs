//! DOF numbering, the sparse pattern of the tangent, and refilling it.
//!
//! Any mesh (elements of `arity` nodes) with `d` DOFs per node: the element
//! vector of element `e` holds the `d` DOFs of each of its nodes in order, so
//! it has `k = arity * d` entries. Prescribed DOFs are eliminated: the
//! unknowns are the free DOFs only, in increasing global order; a tied DOF
//! (a pinned crosslink's shared translation) takes its master's free index,
//! so its element entries add into the master's rows. The tangent
//! is stored as the upper triangle of a compressed-sparse-column matrix over
//! the free DOFs; the pattern is built once per structure and every element
//! keeps, for each of its `k^2` local entries, the position of that entry in
//! the value array (or [`NONE`] for an entry in a prescribed row or column,
//! or below the diagonal). Refilling the values is then one scatter per
//! element with no search.

use crate::loads::Loads;
use crate::mesh::MeshRef;

/// Marker for "no free DOF" / "no stored entry".
pub const NONE: u32 = u32::MAX;

/// Numbering of the free DOFs and the prescribed ones.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// DOFs per node.
    pub dofs_per_node: usize,
    /// Free index of every global DOF, or [`NONE`] when prescribed.
    pub free_of: Vec<u32>,
    /// Global DOF of every free index.
    pub free_dofs: Vec<u32>,
    /// Prescribed global DOFs and their targets at full load.
    pub prescribed: Vec<(u32, f64)>,
    /// Tied global DOFs and their masters (a tied DOF shares its master's free index).
    pub tied: Vec<(u32, u32)>,
}

impl DofMap {
    /// Number the DOFs of `n_nodes` nodes under `loads` (which fixes the DOFs per node).
    pub fn new(n_nodes: usize, loads: &Loads) -> Self {
        let n_dof = loads.dofs_per_node * n_nodes;
        let mut free_of = vec![0u32; n_dof];
        let mut free_dofs = Vec::with_capacity(n_dof.saturating_sub(loads.prescribed.len()));
        for &dof in loads.prescribed.keys().chain(loads.ties.keys()) {
            free_of[dof as usize] = NONE;
        }
        for (dof, slot) in free_of.iter_mut().enumerate() {
            if *slot != NONE {
                *slot = free_dofs.len() as u32;
                free_dofs.push(dof as u32);
            }
        }
        for (&dof, &master) in &loads.ties {
            free_of[dof as usize] = free_of[master as usize];
        }
        DofMap {
            dofs_per_node: loads.dofs_per_node,
            free_of,
            free_dofs,
            prescribed: loads.prescribed.iter().map(|(&d, &v)| (d, v)).collect(),
            tied: loads.ties.iter().map(|(&d, &m)| (d, m)).collect(),
        }
    }

    /// Number of free DOFs.
    pub fn n_free(&self) -> usize {
        self.free_dofs.len()
    }

    /// Number of global DOFs (`dofs_per_node` per node).
    pub fn n_dof(&self) -> usize {
        self.free_of.len()
    }

    /// Prescribed DOFs as `(node, component)`.
    pub fn prescribed_components(&self) -> Vec<(u32, u8)> {
        let d = self.dofs_per_node as u32;
        self.prescribed
            .iter()
            .map(|&(dof, _)| (dof / d, (dof % d) as u8))
            .collect()
    }

    /// Write the full displacement vector at load factor `lambda` from the free values `u`.
    pub fn expand(&self, u: &[f64], lambda: f64, full: &mut [f64]) {
        self.expand_changed(u, lambda, full);
    }

    /// [`DofMap::expand`], telling whether any entry of `full` changed (to
    /// the bit): an evaluation at an unchanged state may reuse what it
    /// computed from `full` before.
    pub fn expand_changed(&self, u: &[f64], lambda: f64, full: &mut [f64]) -> bool {
        let mut changed = false;
        let mut put = |slot: &mut f64, v: f64| {
            changed |= slot.to_bits() != v.to_bits();
            *slot = v;
        };
        for (k, &dof) in self.free_dofs.iter().enumerate() {
            put(&mut full[dof as usize], u[k]);
        }
        for &(dof, v) in &self.prescribed {
            put(&mut full[dof as usize], lambda * v);
        }
        for &(dof, master) in &self.tied {
            let v = full[master as usize];
            put(&mut full[dof as usize], v);
        }
        changed
    }

    /// The gradient on the free DOFs from a full per-DOF vector `f` (tied
    /// DOFs add into their master's entry).
    pub fn gather(&self, f: &[f64], g: &mut [f64]) {
        for (k, &dof) in self.free_dofs.iter().enumerate() {
            g[k] = f[dof as usize];
        }
        for &(dof, master) in &self.tied {
            g[self.free_of[master as usize] as usize] += f[dof as usize];
        }
    }

    /// The free indices (or [`NONE`]) of the element vector of `nodes`.
    pub fn element_free(&self, nodes: &[u32], out: &mut [u32]) {
        let d = self.dofs_per_node;
        for (a, &n) in nodes.iter().enumerate() {
            for k in 0..d {
                out[d * a + k] = self.free_of[d * n as usize + k];
            }
        }
    }
}

/// The upper-triangular CSC pattern of the free-DOF tangent, with the
/// scatter positions of every element of every block (block 0: the model's
/// own mesh).
#[derive(Debug, Clone)]
pub struct Pattern {
    /// Column pointers (length `n_free + 1`).
    pub col_ptr: Vec<u32>,
    /// Row indices, sorted within each column.
    pub row_idx: Vec<u32>,
    /// The scatter positions of each element block, in the order given.
    pub blocks: Vec<Positions>,
    /// Position of each diagonal entry in the value array.
    pub diag_pos: Vec<u32>,
}

/// A block of elements in a pattern: a mesh and the DOF components its
/// elements use at each node (all of them for the mesh's own model; `[0, 1]`
/// for a continuum block on nodes that carry a rotation too). Its element
/// vector holds, node by node, the listed components.
#[derive(Debug, Clone, Copy)]
pub struct Block<'a> {
    /// The elements.
    pub mesh: MeshRef<'a>,
    /// The DOF components of each node, in the element vector's order.
    pub components: &'a [usize],
}

/// The scatter positions of one element block in a pattern's value array.
#[derive(Debug, Clone, Default)]
pub struct Positions {
    /// Entries of an element vector (`arity * components`).
    pub element_dofs: usize,
    /// Per element, `element_dofs^2` positions (local entry `(a, b)` at
    /// `element_dofs * a + b`), or [`NONE`].
    pub element_pos: Vec<u32>,
}

impl Positions {
    /// The scatter positions of element `e`.
    #[inline]
    pub fn positions(&self, e: usize) -> &[u32] {
        let kk = self.element_dofs * self.element_dofs;
        &self.element_pos[e * kk..(e + 1) * kk]
    }

    /// Add the dense element matrix `ke` of element `e` into `values`.
    #[inline]
    pub fn scatter(&self, e: usize, ke: impl Fn(usize, usize) -> f64, values: &mut [f64]) {
        let k = self.element_dofs;
        let pos = self.positions(e);
        for a in 0..k {
            for b in 0..k {
                let p = pos[k * a + b];
                if p != NONE {
                    values[p as usize] += ke(a, b);
                }
            }
        }
    }
}

/// The free indices (or [`NONE`]) of the element vector of `nodes` in a
/// block using `components` of each node.
fn block_free(dofs: &DofMap, nodes: &[u32], components: &[usize], out: &mut [u32]) {
    let (d, c) = (dofs.dofs_per_node, components.len());
    for (a, &n) in nodes.iter().enumerate() {
        for (j, &k) in components.iter().enumerate() {
            out[c * a + j] = dofs.free_of[d * n as usize + k];
        }
    }
}

const ALL_COMPONENTS: [usize; 8] = [0, 1, 2, 3, 4, 5, 6, 7];

impl<'a> Block<'a> {
    /// `mesh` with every DOF of each node.
    pub fn whole(mesh: MeshRef<'a>, dofs: &DofMap) -> Self {
        Block {
            mesh,
            components: &ALL_COMPONENTS[..dofs.dofs_per_node],
        }
    }
}

impl Pattern {
    /// Build the pattern of `mesh` under the numbering `dofs`.
    pub fn new(mesh: MeshRef<'_>, dofs: &DofMap) -> Self {
        Pattern::with_blocks(&[Block::whole(mesh, dofs)], dofs)
    }

    /// The pattern of several element blocks over one numbering, with the
    /// scatter positions of each block.
    pub fn with_blocks(blocks: &[Block<'_>], dofs: &DofMap) -> Self {
        let n = dofs.n_free();
        // Every free DOF gets a diagonal entry, so a node without elements
        // still has a (zero) pivot for the floppiness checks to report.
        // Rows of every column, duplicates included, in one flat buffer
        // (counted first), then sorted and deduplicated column by column.
        let mut count = vec![1u32; n + 1];
        count[n] = 0;
        let each_element = |f: &mut dyn FnMut(&[u32])| {
            for b in blocks {
                let mut l = vec![NONE; b.mesh.arity() * b.components.len()];
                for e in 0..b.mesh.n_elements() {
                    block_free(dofs, b.mesh.element(e), b.components, &mut l);
                    f(&l);
                }
            }
        };
        each_element(&mut |l| {
            for &a in l {
                for &b in l {
                    if a != NONE && b != NONE && a <= b {
                        count[b as usize] += 1;
                    }
                }
            }
        });
        let mut start = vec![0usize; n + 1];
        for j in 0..n {
            start[j + 1] = start[j] + count[j] as usize;
        }
        let mut rows = vec![0u32; start[n]];
        let mut next = start.clone();
        for j in 0..n {
            rows[next[j]] = j as u32;
            next[j] += 1;
        }
        each_element(&mut |l| {
            for &a in l {
                for &b in l {
                    if a != NONE && b != NONE && a <= b {
                        rows[next[b as usize]] = a;
                        next[b as usize] += 1;
                    }
                }
            }
        });
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(start[n] / 2);
        col_ptr.push(0u32);
        for j in 0..n {
            let c = &mut rows[start[j]..start[j + 1]];
            c.sort_unstable();
            let mut last = NONE;
            for &r in c.iter() {
                if r != last {
                    row_idx.push(r);
                    last = r;
                }
            }
            col_ptr.push(row_idx.len() as u32);
        }
        drop(rows);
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
        let positions = blocks
            .iter()
            .map(|b| {
                let k = b.mesh.arity() * b.components.len();
                let m = b.mesh.n_elements();
                let mut l = vec![NONE; k];
                let mut element_pos = vec![NONE; m * k * k];
                for e in 0..m {
                    block_free(dofs, b.mesh.element(e), b.components, &mut l);
                    let pos = &mut element_pos[e * k * k..(e + 1) * k * k];
                    for a in 0..k {
                        for c in 0..k {
                            let (ra, cb) = (l[a], l[c]);
                            if ra != NONE && cb != NONE && ra <= cb {
                                pos[k * a + c] = find(ra, cb);
                            }
                        }
                    }
                }
                Positions {
                    element_dofs: k,
                    element_pos,
                }
            })
            .collect();
        let diag_pos = (0..n as u32).map(|j| find(j, j)).collect();
        Pattern {
            col_ptr,
            row_idx,
            blocks: positions,
            diag_pos,
        }
    }

    /// Entries of an element vector of the model's own mesh (block 0).
    pub fn element_dofs(&self) -> usize {
        self.blocks[0].element_dofs
    }

    /// The scatter positions of element `e` of the model's own mesh.
    #[inline]
    pub fn positions(&self, e: usize) -> &[u32] {
        self.blocks[0].positions(e)
    }

    /// Add the dense element matrix `ke` (row-major, `element_dofs^2`) of
    /// element `e` of the model's own mesh into `values`.
    #[inline]
    pub fn scatter(&self, e: usize, ke: impl Fn(usize, usize) -> f64, values: &mut [f64]) {
        self.blocks[0].scatter(e, ke, values);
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
