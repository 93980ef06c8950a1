//! faer's sparse `LDL^T` and `LL^T` (faer 0.24, `sparse::linalg::cholesky`)
//! behind the ordered-space interface of `linear::SparseSolver`.
//!
//! The AMD ordering and faer's symbolic analysis are computed once. The
//! ordering is applied to the pattern: the backend holds `P K P^T` in the
//! triangle faer's numeric factorisation reads (upper for simplicial, lower
//! for supernodal) with a map from each stored entry of `K` to its place
//! there, and analyses it with the identity ordering. A factorisation then
//! scatters the values through the map instead of faer permuting and
//! re-sorting the matrix at every call (measured: 11-13 % of the
//! factorisation time, docs/history/benchmarks-log.md).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::linalg::cholesky::llt::factor::{LltParams, LltRegularization};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalLdltRef, CholeskySymbolicParams, LdltRef,
    LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

use crate::assembly::sym_mul_upper;
use crate::error::CoreError;
use crate::solve::SingularCause;

/// Which factor the backend holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FaerHeld {
    None,
    Ldlt,
    Llt,
}

/// faer's factorisation of one pattern.
pub(crate) struct FaerLdlt {
    n: usize,
    /// The stored triangle of `P K P^T` (CSC, the side faer reads).
    p_sym: SymbolicSparseColMat<u32>,
    side: Side,
    /// Position in the permuted storage of each stored entry of `K`.
    to_permuted: Vec<u32>,
    /// Position of the diagonal in the permuted storage, by permuted column.
    p_diag_of_col: Vec<u32>,
    symbolic: SymbolicCholesky<u32>,
    l_values: Vec<f64>,
    matrix: Vec<f64>,
    mem: MemBuffer,
    held: FaerHeld,
}

/// The AMD ordering of a symmetric pattern (upper CSC) by faer, and whether
/// faer's flop rule would factor it supernodally.
pub(crate) fn amd_order(
    col_ptr: &[u32],
    row_idx: &[u32],
    threshold: SupernodalThreshold,
) -> Result<(Vec<u32>, bool), CoreError> {
    let n = col_ptr.len() - 1;
    let a = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
    let amd = factorize_symbolic_cholesky(
        a,
        Side::Upper,
        SymmetricOrdering::Amd,
        CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: threshold,
            ..Default::default()
        },
    )
    .map_err(symbolic_err)?;
    let new_of: Vec<u32> = match amd.perm() {
        Some(p) => p.arrays().1.to_vec(),
        None => (0..n as u32).collect(),
    };
    Ok((
        new_of,
        matches!(amd.raw(), SymbolicCholeskyRaw::Supernodal(_)),
    ))
}

fn symbolic_err(e: faer::sparse::FaerError) -> CoreError {
    CoreError::Singular(SingularCause::Symbolic(format!("{e:?}")))
}

impl FaerLdlt {
    /// Analyse the upper CSC pattern; `threshold` picks faer's path.
    /// Returns the backend and the ordered index of every DOF.
    pub fn new(
        col_ptr: &[u32],
        row_idx: &[u32],
        diag_pos: &[u32],
        threshold: SupernodalThreshold,
    ) -> Result<(Self, Vec<u32>), CoreError> {
        let n = col_ptr.len() - 1;
        let (new_of, supernodal) = amd_order(col_ptr, row_idx, threshold)?;
        let side = if supernodal { Side::Lower } else { Side::Upper };
        // faer's analysis with the identity ordering reads its input as the
        // upper triangle whatever the side; the numeric one reads `side`.
        let upper = PermutedPattern::new(col_ptr, row_idx, &new_of, Side::Upper);
        let symbolic = {
            let a =
                SymbolicSparseColMatRef::new_checked(n, n, &upper.col_ptr, None, &upper.row_idx);
            factorize_symbolic_cholesky(
                a,
                Side::Upper,
                SymmetricOrdering::Identity,
                CholeskySymbolicParams {
                    supernodal_flop_ratio_threshold: if supernodal {
                        SupernodalThreshold::FORCE_SUPERNODAL
                    } else {
                        SupernodalThreshold::FORCE_SIMPLICIAL
                    },
                    ..Default::default()
                },
            )
            .map_err(symbolic_err)?
        };
        let permuted = match side {
            Side::Upper => upper,
            Side::Lower => PermutedPattern::new(col_ptr, row_idx, &new_of, Side::Lower),
        };
        let PermutedPattern {
            col_ptr: p_col_ptr,
            row_idx: p_row_idx,
            map: to_permuted,
        } = permuted;
        let p_sym = SymbolicSparseColMat::new_checked(n, n, p_col_ptr, None, p_row_idx);
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(
                Par::Seq,
                Spec::<LdltParams, f64>::default(),
            ),
            symbolic
                .factorize_numeric_llt_scratch::<f64>(Par::Seq, Spec::<LltParams, f64>::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let l_values = vec![0.0; symbolic.len_val()];
        let mut p_diag_of_col = vec![0u32; n];
        for (i, &p) in diag_pos.iter().enumerate() {
            p_diag_of_col[new_of[i] as usize] = to_permuted[p as usize];
        }
        Ok((
            FaerLdlt {
                n,
                p_sym,
                side,
                to_permuted,
                p_diag_of_col,
                symbolic,
                l_values,
                matrix: vec![0.0; row_idx.len()],
                mem: MemBuffer::new(req),
                held: FaerHeld::None,
            },
            new_of,
        ))
    }

    /// Dimension of the ordered space (that of the matrix).
    pub fn dim(&self) -> usize {
        self.n
    }

    /// True on faer's supernodal path.
    pub fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// Stored values of the factor.
    pub fn factor_nnz(&self) -> usize {
        self.l_values.len()
    }

    /// Scatter the upper triangle of `K` (pattern order) into the permuted storage.
    pub fn load(&mut self, values: &[f64]) {
        for (&p, &v) in self.to_permuted.iter().zip(values) {
            self.matrix[p as usize] = v;
        }
        self.held = FaerHeld::None;
    }

    /// Add `mu max(|A_ii|, MIN_POSITIVE)` to every diagonal entry.
    pub fn shift_diagonal(&mut self, mu: f64) {
        for &p in &self.p_diag_of_col {
            let d = self.matrix[p as usize];
            self.matrix[p as usize] = d + mu * d.abs().max(f64::MIN_POSITIVE);
        }
    }

    /// `LDL^T` of the loaded matrix; `Err(ordered column)` at a zero pivot.
    pub fn factor_ldlt(&mut self) -> Result<(), usize> {
        self.held = FaerHeld::None;
        let a = SparseColMatRef::new(self.p_sym.as_ref(), &self.matrix);
        let stack = MemStack::new(&mut self.mem);
        let res = self.symbolic.factorize_numeric_ldlt(
            &mut self.l_values,
            a,
            self.side,
            LdltRegularization::default(),
            Par::Seq,
            stack,
            Spec::<LdltParams, f64>::default(),
        );
        if let Err(e) = res {
            let faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index } = e;
            return Err(index);
        }
        self.held = FaerHeld::Ldlt;
        Ok(())
    }

    /// `LL^T` of the loaded matrix; false at a non-positive pivot.
    pub fn factor_llt(&mut self) -> bool {
        self.held = FaerHeld::None;
        let a = SparseColMatRef::new(self.p_sym.as_ref(), &self.matrix);
        let stack = MemStack::new(&mut self.mem);
        let res = self.symbolic.factorize_numeric_llt(
            &mut self.l_values,
            a,
            self.side,
            LltRegularization::default(),
            Par::Seq,
            stack,
            Spec::<LltParams, f64>::default(),
        );
        if res.is_ok() {
            self.held = FaerHeld::Llt;
        }
        res.is_ok()
    }

    /// Number of pivots `d_j` of the held `LDL^T` for which `pred` holds.
    pub fn count_pivots(&self, pred: impl Fn(f64) -> bool) -> usize {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                let cp = s.col_ptr();
                (0..self.n)
                    .filter(|&j| pred(self.l_values[cp[j] as usize]))
                    .count()
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                let f = SupernodalLdltRef::new(s, &self.l_values);
                let mut count = 0;
                for k in 0..s.n_supernodes() {
                    let v = f.supernode(k).val();
                    count += (0..v.ncols()).filter(|&i| pred(v[(i, i)])).count();
                }
                count
            }
        }
    }

    /// Replace every negative pivot of the held `LDL^T` by
    /// `max(|d_j|, floor |A_jj|)`; returns how many.
    pub fn flip_negative_pivots(&mut self, floor: f64) -> usize {
        assert_eq!(self.held, FaerHeld::Ldlt, "flip needs a held LDL^T");
        let mut flipped = 0;
        let (matrix, diag) = (&self.matrix, &self.p_diag_of_col);
        let mut fix = |d: &mut f64, j: usize| {
            if *d < 0.0 {
                *d = d.abs().max(floor * matrix[diag[j] as usize].abs());
                flipped += 1;
            }
        };
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                let cp = s.col_ptr();
                for j in 0..self.n {
                    fix(&mut self.l_values[cp[j] as usize], j);
                }
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                // Supernode k: a column-major block of `pattern + ncols` rows.
                let (begin, end) = (s.supernode_begin(), s.supernode_end());
                let cpv = s.col_ptr_for_val();
                for k in 0..s.n_supernodes() {
                    let ncols = (end[k] - begin[k]) as usize;
                    let nrows = s.supernode(k).pattern().len() + ncols;
                    let base = cpv[k] as usize;
                    for i in 0..ncols {
                        fix(
                            &mut self.l_values[base + i * nrows + i],
                            begin[k] as usize + i,
                        );
                    }
                }
            }
        }
        flipped
    }

    /// Solve with the held factor in place (ordered space).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let stack = MemStack::new(&mut self.mem);
        let b = MatMut::from_column_major_slice_mut(rhs, self.n, 1);
        match self.held {
            FaerHeld::Ldlt => LdltRef::new(&self.symbolic, &self.l_values)
                .solve_in_place_with_conj(Conj::No, b, Par::Seq, stack),
            FaerHeld::Llt => LltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
                Conj::No,
                b,
                Par::Seq,
                stack,
            ),
            FaerHeld::None => panic!("solve without a factorisation"),
        }
    }

    /// `y = A x` with the loaded (possibly shifted) matrix, ordered space.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        // A lower triangle by columns is the upper one by rows: the same
        // symmetric product serves both sides.
        sym_mul_upper(
            self.p_sym.col_ptr(),
            self.p_sym.row_idx(),
            &self.matrix,
            x,
            y,
        );
    }
}

/// The stored triangle of `P A P^T` for a symmetric `A` given by its upper
/// CSC triangle, with the map from each stored entry of `A` to its place.
struct PermutedPattern {
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    map: Vec<u32>,
}

impl PermutedPattern {
    /// `new_of[i]`: the permuted index of row `i`; `side`: the triangle kept.
    fn new(col_ptr: &[u32], row_idx: &[u32], new_of: &[u32], side: Side) -> Self {
        let n = col_ptr.len() - 1;
        let nnz = row_idx.len();
        // (row, column) in the permuted matrix of every stored entry.
        let mut entries: Vec<(u32, u32)> = Vec::with_capacity(nnz);
        for j in 0..n {
            for &i in &row_idx[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
                let (a, b) = (new_of[i as usize], new_of[j]);
                let (lo, hi) = (a.min(b), a.max(b));
                entries.push(match side {
                    Side::Upper => (lo, hi),
                    Side::Lower => (hi, lo),
                });
            }
        }
        // Entries ordered by (column, row) with two counting passes: by row,
        // then stably by column (linear in the entries).
        let bucket = |key: &dyn Fn(u32) -> u32, input: &[u32]| -> Vec<u32> {
            let mut start = vec![0u32; n + 1];
            for &k in input {
                start[key(k) as usize + 1] += 1;
            }
            for j in 0..n {
                start[j + 1] += start[j];
            }
            let mut out = vec![0u32; input.len()];
            for &k in input {
                let s = &mut start[key(k) as usize];
                out[*s as usize] = k;
                *s += 1;
            }
            out
        };
        let all: Vec<u32> = (0..nnz as u32).collect();
        let by_row = bucket(&|k| entries[k as usize].0, &all);
        let order = bucket(&|k| entries[k as usize].1, &by_row);
        let mut p_col_ptr = vec![0u32; n + 1];
        let mut p_row_idx = Vec::with_capacity(nnz);
        let mut map = vec![0u32; nnz];
        for (pos, &k) in order.iter().enumerate() {
            let (r, c) = entries[k as usize];
            p_col_ptr[c as usize + 1] += 1;
            p_row_idx.push(r);
            map[k as usize] = pos as u32;
        }
        for j in 0..n {
            p_col_ptr[j + 1] += p_col_ptr[j];
        }
        PermutedPattern {
            col_ptr: p_col_ptr,
            row_idx: p_row_idx,
            map,
        }
    }
}
