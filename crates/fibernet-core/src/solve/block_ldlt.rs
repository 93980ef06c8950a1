//! Sparse `LDL^T` in node blocks, with the whole symbolic structure computed once.
//!
//! A frame's tangent couples the `B = 3` DOFs of a node (`u_x, u_y, theta`)
//! with the same neighbours: the DOFs of a node have equal closed
//! neighbourhoods in the matrix graph (supervariables). Grouped into blocks
//! of `B` (a node with fewer free DOFs is padded with identity rows that
//! couple to nothing), `K` is a sparse matrix of dense `B x B` blocks, and
//! the factorisation
//!
//! ```text
//! P K P^T = L D L^T,    L unit lower triangular,  D diagonal,
//! ```
//!
//! is computed block row by block row (up-looking, as `ldl_numeric` in
//! T. A. Davis, "Algorithm 849: a concise sparse Cholesky factorization
//! package", ACM TOMS 31 (2005) 587, here with blocks). With `Z_kj = L_kj D_j`
//! (for `j < k`, `L_jj` the unit lower factor of the diagonal block `j`):
//!
//! ```text
//! Z_kj = (A_kj - sum_{i<j} Z_ki L_ji^T) L_jj^{-T},   L_kj = Z_kj D_j^{-1},
//! L_kk D_k L_kk^T = A_kk - sum_{j<k} Z_kj L_kj^T     (dense, no pivoting),
//! ```
//!
//! the sum over `i` accumulated by scattering each finished `Z_kj` into the
//! rows below it. The pivots are those of the scalar `LDL^T` of `P K P^T` in
//! the blocked order without pivoting, so their signs give the inertia
//! (Sylvester's law) exactly as the scalar factorisation does.
//!
//! What a general sparse factorisation recomputes at every call is done once
//! here: the block elimination tree, the pattern of every row of `L` (the
//! `ereach` of each row, 23 % of faer's simplicial factorisation on these
//! tangents), and the place of each `L_kj` in its column. A numeric
//! factorisation is then a scatter of the values and dense `B x B` kernels
//! with one index load per block instead of one per scalar.
//!
//! The ordering is AMD (faer's) of the block graph, which is what AMD finds
//! on the scalar graph by its own supervariable detection.

use crate::assembly::NONE;

/// A dense `B x B` block, row-major (`b[row][column]`).
type Blk<const B: usize> = [[f64; B]; B];

/// Grouping of the scalar DOFs into blocks of consecutive indices with equal
/// closed neighbourhoods, at most `max` DOFs each.
#[derive(Debug, Clone)]
pub(crate) struct Blocks {
    /// First DOF of every block, and `n` at the end.
    pub start: Vec<u32>,
}

impl Blocks {
    /// Detect the blocks of the symmetric pattern given by its upper CSC
    /// triangle (rows sorted within each column).
    pub fn detect(col_ptr: &[u32], row_idx: &[u32], max: usize) -> Self {
        let n = col_ptr.len() - 1;
        // Closed neighbourhoods, sorted: column j contributes j to the rows
        // above it and its rows (itself last) to j.
        let mut count = vec![0u32; n + 1];
        for j in 0..n {
            for &i in &row_idx[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
                count[i as usize + 1] += 1;
                if i as usize != j {
                    count[j + 1] += 1;
                }
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let ptr = count.clone();
        let mut next = count;
        let mut adj = vec![0u32; ptr[n] as usize];
        for j in 0..n {
            for &i in &row_idx[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
                if i as usize != j {
                    adj[next[i as usize] as usize] = j as u32;
                    next[i as usize] += 1;
                }
                adj[next[j] as usize] = i;
                next[j] += 1;
            }
        }
        let row = |i: usize| &adj[ptr[i] as usize..ptr[i + 1] as usize];
        let mut start = vec![0u32];
        let mut first = 0usize;
        for i in 1..n {
            if i - first >= max || row(i) != row(first) {
                start.push(i as u32);
                first = i;
            }
        }
        if n > 0 {
            start.push(n as u32);
        }
        Blocks { start }
    }

    /// Number of blocks.
    pub fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// Largest block.
    pub fn max_size(&self) -> usize {
        self.start
            .windows(2)
            .map(|w| (w[1] - w[0]) as usize)
            .max()
            .unwrap_or(0)
    }

    /// Block of every DOF.
    pub fn of_dof(&self, n: usize) -> Vec<u32> {
        let mut of = vec![0u32; n];
        for (b, w) in self.start.windows(2).enumerate() {
            of[w[0] as usize..w[1] as usize].fill(b as u32);
        }
        of
    }

    /// The upper CSC pattern of the block graph (block columns, block rows
    /// `<=` the column, diagonal included, sorted).
    pub fn pattern(&self, col_ptr: &[u32], row_idx: &[u32]) -> (Vec<u32>, Vec<u32>) {
        let nb = self.len();
        let of = self.of_dof(col_ptr.len() - 1);
        let mut mark = vec![NONE; nb];
        let mut b_ptr = vec![0u32; nb + 1];
        let mut b_row = Vec::new();
        for c in 0..nb {
            let begin = b_row.len();
            // The diagonal block, whether or not a diagonal entry is stored.
            mark[c] = c as u32;
            b_row.push(c as u32);
            for j in self.start[c] as usize..self.start[c + 1] as usize {
                for &i in &row_idx[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
                    let r = of[i as usize];
                    if mark[r as usize] != c as u32 {
                        mark[r as usize] = c as u32;
                        b_row.push(r);
                    }
                }
            }
            b_row[begin..].sort_unstable();
            b_ptr[c + 1] = b_row.len() as u32;
        }
        (b_ptr, b_row)
    }
}

/// The block `LDL^T` of one pattern: its symbolic structure and the last
/// numeric factor.
#[derive(Debug, Clone)]
pub(crate) struct BlockLdlt<const B: usize> {
    nb: usize,
    /// Ordered matrix, lower triangle by block rows: row `k` holds the
    /// blocks `A_kj`, `j <= k`, sorted, diagonal last.
    a_ptr: Vec<u32>,
    a_col: Vec<u32>,
    a_val: Vec<Blk<B>>,
    /// Place in the flattened `a_val` of every stored scalar entry of `K`.
    scatter: Vec<u32>,
    /// Scalar entries of `K` stored a second time: the mirrored off-diagonal
    /// entries of diagonal blocks (entry, place).
    mirror: Vec<(u32, u32)>,
    /// Place in the flattened `a_val` of each DOF's diagonal, by ordered
    /// scalar index (`NONE` for padding).
    diag: Vec<u32>,
    /// Strictly lower blocks of `L` by block column, rows ascending.
    l_ptr: Vec<u32>,
    l_row: Vec<u32>,
    l_val: Vec<Blk<B>>,
    /// Pattern of every block row of `L` (columns ascending) and the place
    /// of each of its blocks in `l_row` / `l_val`.
    r_ptr: Vec<u32>,
    r_col: Vec<u32>,
    r_pos: Vec<u32>,
    /// Unit lower factor of every diagonal block, its pivots and their inverses.
    ld: Vec<Blk<B>>,
    d: Vec<[f64; B]>,
    d_inv: Vec<[f64; B]>,
    /// Row accumulator (all zero between factorisations).
    y: Vec<Blk<B>>,
}

const fn zero<const B: usize>() -> Blk<B> {
    [[0.0; B]; B]
}

impl<const B: usize> BlockLdlt<B> {
    /// Symbolic analysis of the scalar upper CSC pattern (`col_ptr`,
    /// `row_idx`) grouped into `blocks` (none larger than `B`) and ordered
    /// by `new_of_block` (new index of every block). Returns the solver and
    /// the ordered scalar index of every DOF (`B * block + place in block`).
    pub fn new(
        col_ptr: &[u32],
        row_idx: &[u32],
        blocks: &Blocks,
        new_of_block: &[u32],
    ) -> (Self, Vec<u32>) {
        let n = col_ptr.len() - 1;
        let nb = blocks.len();
        debug_assert!(blocks.max_size() <= B);
        let of = blocks.of_dof(n);
        let new_of: Vec<u32> = (0..n)
            .map(|i| {
                let b = of[i] as usize;
                B as u32 * new_of_block[b] + (i as u32 - blocks.start[b])
            })
            .collect();
        // Block entries (row >= column in the new order) of every scalar entry.
        let key = |i: usize, j: usize| {
            let (a, b) = (new_of[i] / B as u32, new_of[j] / B as u32);
            (a.max(b), a.min(b))
        };
        // Rows of the ordered block matrix: count distinct columns per row.
        let (bp, br) = blocks.pattern(col_ptr, row_idx);
        let mut a_ptr = vec![0u32; nb + 1];
        for c in 0..nb {
            for &r in &br[bp[c] as usize..bp[c + 1] as usize] {
                let (hi, _) = (
                    new_of_block[c].max(new_of_block[r as usize]),
                    new_of_block[c].min(new_of_block[r as usize]),
                );
                a_ptr[hi as usize + 1] += 1;
            }
        }
        for k in 0..nb {
            a_ptr[k + 1] += a_ptr[k];
        }
        let mut fill = a_ptr.clone();
        let mut a_col = vec![0u32; a_ptr[nb] as usize];
        for c in 0..nb {
            for &r in &br[bp[c] as usize..bp[c + 1] as usize] {
                let (x, y) = (new_of_block[c], new_of_block[r as usize]);
                let (hi, lo) = (x.max(y), x.min(y));
                a_col[fill[hi as usize] as usize] = lo;
                fill[hi as usize] += 1;
            }
        }
        for k in 0..nb {
            a_col[a_ptr[k] as usize..a_ptr[k + 1] as usize].sort_unstable();
        }
        let find = |hi: u32, lo: u32| -> u32 {
            let s = &a_col[a_ptr[hi as usize] as usize..a_ptr[hi as usize + 1] as usize];
            a_ptr[hi as usize] + s.binary_search(&lo).expect("block entry") as u32
        };
        // Scalar entries to places in the flattened blocks.
        let bb = (B * B) as u32;
        let mut scatter = vec![0u32; row_idx.len()];
        let mut mirror = Vec::new();
        let mut diag = vec![NONE; B * nb];
        for j in 0..n {
            for e in col_ptr[j] as usize..col_ptr[j + 1] as usize {
                let i = row_idx[e] as usize;
                let (hi, lo) = key(i, j);
                let p = find(hi, lo);
                let (ni, nj) = (new_of[i] % B as u32, new_of[j] % B as u32);
                // The block A_{hi,lo}: local row from the DOF in block hi.
                let (r, c) = if new_of[i] / B as u32 == hi {
                    (ni, nj)
                } else {
                    (nj, ni)
                };
                scatter[e] = p * bb + r * B as u32 + c;
                if hi == lo && r != c {
                    mirror.push((e as u32, p * bb + c * B as u32 + r));
                }
            }
        }
        // Diagonal places of every DOF (stored entry or not: the diagonal
        // block is dense); the places left are padding.
        for &ni in &new_of {
            let k = (ni / B as u32) as usize;
            let t = ni % B as u32;
            diag[ni as usize] = (a_ptr[k + 1] - 1) * bb + t * B as u32 + t;
        }
        let mut a_val = vec![zero::<B>(); a_col.len()];
        for k in 0..nb {
            // Padding: identity on the unused places of the diagonal block.
            let p = (a_ptr[k + 1] - 1) as usize;
            debug_assert_eq!(a_col[p] as usize, k);
            for t in 0..B {
                if diag[B * k + t] == NONE {
                    a_val[p][t][t] = 1.0;
                }
            }
        }
        // Elimination tree of the block matrix (Liu, with path compression).
        let mut parent = vec![NONE; nb];
        let mut ancestor = vec![NONE; nb];
        for k in 0..nb {
            for &j in &a_col[a_ptr[k] as usize..a_ptr[k + 1] as usize] {
                let mut i = j;
                while i != NONE && (i as usize) < k {
                    let next = ancestor[i as usize];
                    ancestor[i as usize] = k as u32;
                    if next == NONE {
                        parent[i as usize] = k as u32;
                    }
                    i = next;
                }
            }
        }
        // Row patterns of L: the reach of each row's entries in the tree.
        let mut flag = vec![NONE; nb];
        let mut r_ptr = vec![0u32; nb + 1];
        let mut r_col = Vec::new();
        let mut l_count = vec![0u32; nb + 1];
        for k in 0..nb {
            flag[k] = k as u32;
            let begin = r_col.len();
            for &j in &a_col[a_ptr[k] as usize..a_ptr[k + 1] as usize] {
                let mut i = j;
                while flag[i as usize] != k as u32 {
                    flag[i as usize] = k as u32;
                    r_col.push(i);
                    l_count[i as usize + 1] += 1;
                    i = parent[i as usize];
                    debug_assert!(i != NONE, "the reach ends at k");
                }
            }
            r_col[begin..].sort_unstable();
            r_ptr[k + 1] = r_col.len() as u32;
        }
        for j in 0..nb {
            l_count[j + 1] += l_count[j];
        }
        let l_ptr = l_count;
        let mut next = l_ptr.clone();
        let mut l_row = vec![0u32; r_col.len()];
        let mut r_pos = vec![0u32; r_col.len()];
        for k in 0..nb {
            for t in r_ptr[k] as usize..r_ptr[k + 1] as usize {
                let j = r_col[t] as usize;
                l_row[next[j] as usize] = k as u32;
                r_pos[t] = next[j];
                next[j] += 1;
            }
        }
        let nl = l_row.len();
        (
            BlockLdlt {
                nb,
                a_ptr,
                a_col,
                a_val,
                scatter,
                mirror,
                diag,
                l_ptr,
                l_row,
                l_val: vec![zero::<B>(); nl],
                r_ptr,
                r_col,
                r_pos,
                ld: vec![zero::<B>(); nb],
                d: vec![[0.0; B]; nb],
                d_inv: vec![[0.0; B]; nb],
                y: vec![zero::<B>(); nb],
            },
            new_of,
        )
    }

    /// Scalar dimension of the ordered, padded space (`B` per block).
    pub fn dim(&self) -> usize {
        B * self.nb
    }

    /// Multiply-adds of a factorisation per stored block of `L` (diagonal
    /// blocks included): `sum_j c_j^2 / sum_j c_j` over the block columns'
    /// counts `c_j`. Large (dense fill, long columns) where dense supernodal
    /// kernels pay; near its floor of 1 for the short columns of fiber
    /// networks.
    pub fn flop_ratio(&self) -> f64 {
        let (mut f, mut c) = (0.0, 0.0);
        for j in 0..self.nb {
            let cj = (self.l_ptr[j + 1] - self.l_ptr[j] + 1) as f64;
            f += cj * cj;
            c += cj;
        }
        f / c.max(1.0)
    }

    /// Stored scalar values of the factor (`L`'s blocks, the diagonal blocks).
    pub fn factor_nnz(&self) -> usize {
        B * B * (self.l_val.len() + self.nb)
    }

    /// Load the values of `K` (upper triangle, pattern order).
    pub fn load(&mut self, values: &[f64]) {
        let a = self.a_val.as_flattened_mut().as_flattened_mut();
        for (&p, &v) in self.scatter.iter().zip(values) {
            a[p as usize] = v;
        }
        for &(e, p) in &self.mirror {
            a[p as usize] = values[e as usize];
        }
    }

    /// Add `mu max(|A_ii|, MIN_POSITIVE)` to every diagonal entry.
    pub fn shift_diagonal(&mut self, mu: f64) {
        let a = self.a_val.as_flattened_mut().as_flattened_mut();
        for &p in self.diag.iter().filter(|&&p| p != NONE) {
            let d = a[p as usize];
            a[p as usize] = d + mu * d.abs().max(f64::MIN_POSITIVE);
        }
    }

    /// Numeric factorisation of the loaded matrix. A zero (or subnormal)
    /// pivot stops it: `Err(ordered scalar index)`.
    pub fn factor_ldlt(&mut self) -> Result<(), usize> {
        let y = &mut self.y;
        for k in 0..self.nb {
            let (a0, a1) = (self.a_ptr[k] as usize, self.a_ptr[k + 1] as usize);
            for p in a0..a1 - 1 {
                y[self.a_col[p] as usize] = self.a_val[p];
            }
            let mut s = self.a_val[a1 - 1];
            for t in self.r_ptr[k] as usize..self.r_ptr[k + 1] as usize {
                let j = self.r_col[t] as usize;
                let q = self.r_pos[t] as usize;
                let mut z = std::mem::replace(&mut y[j], zero::<B>());
                // Z = Y L_jj^{-T}: forward substitution along each row.
                let ljj = &self.ld[j];
                for row in z.iter_mut() {
                    for b in 1..B {
                        let mut v = row[b];
                        for g in 0..b {
                            v -= row[g] * ljj[b][g];
                        }
                        row[b] = v;
                    }
                }
                let dinv = &self.d_inv[j];
                let mut lkj = z;
                for row in lkj.iter_mut() {
                    for b in 0..B {
                        row[b] *= dinv[b];
                    }
                }
                // Rows between j and k: Y_m -= Z L_mj^T.
                for p in self.l_ptr[j] as usize..q {
                    let m = self.l_row[p] as usize;
                    sub_mul_t(&mut y[m], &z, &self.l_val[p]);
                }
                sub_mul_t(&mut s, &z, &lkj);
                self.l_val[q] = lkj;
            }
            // Dense LDL^T of the updated diagonal block, no pivoting.
            let mut l = zero::<B>();
            let mut d = [0.0; B];
            for b in 0..B {
                let mut dv = s[b][b];
                for g in 0..b {
                    dv -= l[b][g] * l[b][g] * d[g];
                }
                // Zero or subnormal (its inverse overflows): as faer does.
                if dv.abs() < f64::MIN_POSITIVE {
                    return Err(B * k + b);
                }
                d[b] = dv;
                l[b][b] = 1.0;
                for a in b + 1..B {
                    let mut v = s[a][b];
                    for g in 0..b {
                        v -= l[a][g] * l[b][g] * d[g];
                    }
                    l[a][b] = v / dv;
                }
            }
            self.ld[k] = l;
            self.d[k] = d;
            self.d_inv[k] = d.map(|v| 1.0 / v);
        }
        Ok(())
    }

    /// `LL^T` in effect: the `LDL^T`, refused unless every pivot is
    /// positive (then `L D^{1/2}` is the Cholesky factor; solves use `L D L^T`).
    pub fn factor_llt(&mut self) -> bool {
        self.factor_ldlt().is_ok() && self.count_pivots(|d| d <= 0.0) == 0
    }

    /// Number of pivots of the last factorisation (those of DOFs, not of
    /// padding) for which `pred` holds.
    pub fn count_pivots(&self, pred: impl Fn(f64) -> bool) -> usize {
        (0..B * self.nb)
            .filter(|&i| self.diag[i] != NONE && pred(self.d[i / B][i % B]))
            .count()
    }

    /// Replace every negative pivot `d_i` by `max(|d_i|, floor |A_ii|)`;
    /// returns how many.
    pub fn flip_negative_pivots(&mut self, floor: f64) -> usize {
        let a = self.a_val.as_flattened().as_flattened();
        let mut flipped = 0;
        for i in 0..B * self.nb {
            let p = self.diag[i];
            let d = &mut self.d[i / B][i % B];
            if p != NONE && *d < 0.0 {
                *d = d.abs().max(floor * a[p as usize].abs());
                self.d_inv[i / B][i % B] = 1.0 / *d;
                flipped += 1;
            }
        }
        flipped
    }

    /// `x <- (L D L^T)^{-1} x` in the ordered, padded space.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (x, _) = x.as_chunks_mut::<B>();
        for j in 0..self.nb {
            let ljj = &self.ld[j];
            let mut v = x[j];
            for b in 1..B {
                for g in 0..b {
                    v[b] -= ljj[b][g] * v[g];
                }
            }
            x[j] = v;
            for p in self.l_ptr[j] as usize..self.l_ptr[j + 1] as usize {
                let lmj = &self.l_val[p];
                let xm = &mut x[self.l_row[p] as usize];
                for a in 0..B {
                    let mut s = 0.0;
                    for b in 0..B {
                        s += lmj[a][b] * v[b];
                    }
                    xm[a] -= s;
                }
            }
        }
        for (xj, dj) in x.iter_mut().zip(&self.d_inv) {
            for b in 0..B {
                xj[b] *= dj[b];
            }
        }
        for j in (0..self.nb).rev() {
            let mut v = x[j];
            for p in self.l_ptr[j] as usize..self.l_ptr[j + 1] as usize {
                let lmj = &self.l_val[p];
                let xm = &x[self.l_row[p] as usize];
                for a in 0..B {
                    for b in 0..B {
                        v[b] -= lmj[a][b] * xm[a];
                    }
                }
            }
            let ljj = &self.ld[j];
            for b in (0..B).rev() {
                for g in b + 1..B {
                    v[b] -= ljj[g][b] * v[g];
                }
            }
            x[j] = v;
        }
    }

    /// `y = A x` with the loaded (possibly shifted) matrix, ordered space.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        let (x, _) = x.as_chunks::<B>();
        let (y, _) = y.as_chunks_mut::<B>();
        y.iter_mut().for_each(|v| *v = [0.0; B]);
        for k in 0..self.nb {
            for p in self.a_ptr[k] as usize..self.a_ptr[k + 1] as usize {
                let j = self.a_col[p] as usize;
                let a = &self.a_val[p];
                let (xk, xj) = (x[k], x[j]);
                for r in 0..B {
                    let mut s = 0.0;
                    for c in 0..B {
                        s += a[r][c] * xj[c];
                    }
                    y[k][r] += s;
                }
                if j != k {
                    for c in 0..B {
                        let mut s = 0.0;
                        for r in 0..B {
                            s += a[r][c] * xk[r];
                        }
                        y[j][c] += s;
                    }
                }
            }
        }
    }
}

/// `s -= z w^T` for `B x B` blocks.
#[inline(always)]
fn sub_mul_t<const B: usize>(s: &mut Blk<B>, z: &Blk<B>, w: &Blk<B>) {
    for a in 0..B {
        for c in 0..B {
            let mut v = 0.0;
            for b in 0..B {
                v += z[a][b] * w[c][b];
            }
            s[a][c] -= v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Upper CSC of the entries of the dense symmetric `a` that are nonzero
    /// or on the diagonal where `diag` says so.
    fn upper(a: &[Vec<f64>], diag: &[bool]) -> (Vec<u32>, Vec<u32>, Vec<f64>) {
        let n = a.len();
        let (mut cp, mut ri, mut v) = (vec![0u32], Vec::new(), Vec::new());
        for j in 0..n {
            for (i, row) in a.iter().enumerate().take(j + 1) {
                if (i != j && row[j] != 0.0) || (i == j && diag[j]) {
                    ri.push(i as u32);
                    v.push(row[j]);
                }
            }
            cp.push(ri.len() as u32);
        }
        (cp, ri, v)
    }

    /// A matrix whose last DOF has no stored diagonal (a zero `K_ii`) and
    /// a block with a DOF of its own: the factor solves it and its pivots
    /// count the negative eigenvalues.
    #[test]
    fn unstored_diagonal_and_padding() {
        let a = vec![
            vec![4.0, 1.0, 0.5, 0.0, 0.0],
            vec![1.0, 3.0, 1.0, 0.0, 0.0],
            vec![0.5, 1.0, 2.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0, 5.0, 2.0],
            vec![0.0, 0.0, 0.0, 2.0, 0.0],
        ];
        let (cp, ri, v) = upper(&a, &[true, true, true, true, false]);
        let blocks = Blocks::detect(&cp, &ri, 3);
        let order: Vec<u32> = (0..blocks.len() as u32).collect();
        let (mut f, new_of) = BlockLdlt::<3>::new(&cp, &ri, &blocks, &order);
        f.load(&v);
        f.factor_ldlt().unwrap();
        let negative = f.count_pivots(|d| d < 0.0);
        let dense = nalgebra::DMatrix::from_fn(5, 5, |i, j| a[i][j]);
        let eig = nalgebra::SymmetricEigen::new(dense.clone()).eigenvalues;
        assert_eq!(negative, eig.iter().filter(|&&e| e < 0.0).count());
        assert_eq!(negative, 1, "K_44 = 0 under a stiff neighbour");
        let b = [1.0, -2.0, 0.5, 3.0, -1.0];
        let mut x = vec![0.0; f.dim()];
        for (i, &bi) in b.iter().enumerate() {
            x[new_of[i] as usize] = bi;
        }
        f.solve_in_place(&mut x);
        let want = dense
            .lu()
            .solve(&nalgebra::DVector::from_column_slice(&b))
            .unwrap();
        for i in 0..5 {
            assert!((x[new_of[i] as usize] - want[i]).abs() < 1e-12, "x[{i}]");
        }
        // Padding stays zero in the solution.
        let real: std::collections::HashSet<u32> = new_of.iter().copied().collect();
        for (p, v) in x.iter().enumerate() {
            if !real.contains(&(p as u32)) {
                assert_eq!(*v, 0.0);
            }
        }
    }

    #[test]
    fn blocks_group_equal_neighbourhoods_up_to_the_cap() {
        // Two "nodes" of 3 and 2 DOFs coupled fully, and a lone DOF.
        // Upper CSC of the 6 x 6 pattern: 0..5 all coupled, 5 alone.
        let mut col_ptr = vec![0u32];
        let mut row_idx = Vec::new();
        for j in 0..6u32 {
            if j < 5 {
                row_idx.extend(0..=j);
            } else {
                row_idx.push(5);
            }
            col_ptr.push(row_idx.len() as u32);
        }
        let b = Blocks::detect(&col_ptr, &row_idx, 3);
        assert_eq!(b.start, vec![0, 3, 5, 6]);
        assert_eq!(b.max_size(), 3);
        let b = Blocks::detect(&col_ptr, &row_idx, 2);
        assert_eq!(b.start, vec![0, 2, 4, 5, 6]);
    }
}
