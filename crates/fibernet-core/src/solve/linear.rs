//! Sparse symmetric factorisations with the symbolic analysis done once.
//!
//! The tangent's pattern is fixed for a structure, so the AMD ordering and the
//! symbolic Cholesky analysis (faer 0.24, `sparse::linalg::cholesky`) are
//! computed once in [`SparseSolver::new`]; every Newton iteration refills the
//! values and runs only the numeric factorisation.
//!
//! Two numeric paths (both measured on fiber-network tangents):
//! - `LDL^T` without pivoting: costs what `LL^T` costs and its negative pivots
//!   count the negative eigenvalues (Sylvester's law of inertia), so it tells
//!   whether the tangent is positive definite. It fails only on an exact zero
//!   pivot; tiny pivots pass silently, hence [`SparseSolver::solve`] checks the
//!   linear residual and refines.
//! - `LL^T`: the plain Cholesky of a plain Newton method, which stops with a
//!   non-positive pivot where the tangent loses definiteness.
//!
//! A regularised factorisation of `K + mu D` with `D = diag(|K_ii|)` is
//! available for the safeguarded Newton method.
//!
//! The fill-reducing ordering is applied once, to the pattern: the solver
//! holds the permuted matrix `P K P^T` in the triangle faer's numeric
//! factorisation reads (upper for simplicial, lower for supernodal) with a
//! map from each stored entry of `K` to its place there, and analyses it with
//! the identity ordering. A factorisation then scatters the values through
//! the map (one pass) instead of faer permuting and re-sorting the matrix at
//! every call (measured: 11-13 % of the factorisation time, BENCHMARKS.md);
//! right-hand sides are permuted and solutions permuted back.
//!
//! [`SparseSolver::flip_negative_pivots`] turns a held `LDL^T` of an
//! indefinite matrix into `L |D| L^T`, positive definite, for Newton steps on
//! indefinite tangents without a second factorisation (the eigenvalue
//! modification of the `D` of a symmetric indefinite factorisation in Cheng
//! and Higham, SIAM J. Matrix Anal. Appl. 19 (1998) 1097, here with `1 x 1`
//! pivots and no pivoting).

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

use crate::assembly::{sym_mul_upper, Pattern};
use crate::error::CoreError;
use crate::solve::SingularCause;

/// Which numeric factor is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Held {
    None,
    Ldlt,
    Llt,
}

/// Which numeric factorisation faer uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FactorPath {
    /// faer's choice from the flop ratio (the default).
    #[default]
    Auto,
    /// Always simplicial (column by column).
    Simplicial,
    /// Always supernodal (dense blocks).
    Supernodal,
}

/// The inertia read off an `LDL^T` factorisation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Inertia {
    /// Number of negative pivots (= negative eigenvalues).
    pub negative: usize,
    /// Number of exactly zero pivots.
    pub zero: usize,
}

/// A sparse symmetric solver bound to one pattern.
pub struct SparseSolver {
    n: usize,
    /// The pattern of `K` this solver was built for (upper CSC).
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    /// The stored triangle of `P K P^T` (CSC, the side faer reads).
    /// (Checked once on construction; factorisations borrow it unchecked.)
    p_sym: SymbolicSparseColMat<u32>,
    /// Side of `P K P^T` stored.
    side: Side,
    /// Position in the permuted storage of each stored entry of `K`.
    to_permuted: Vec<u32>,
    /// Permuted index of each original row (`new = perm_inv[old]`).
    new_of: Vec<u32>,
    /// Position of the diagonal in the permuted storage, by permuted column
    /// (the order of the pivots).
    p_diag_of_col: Vec<u32>,
    symbolic: SymbolicCholesky<u32>,
    l_values: Vec<f64>,
    /// Values of the factored matrix in the permuted storage.
    matrix: Vec<f64>,
    mem: MemBuffer,
    held: Held,
    scratch: [Vec<f64>; 4],
}

impl std::fmt::Debug for SparseSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseSolver")
            .field("n", &self.n)
            .field("nnz", &self.row_idx.len())
            .field("factor_nnz", &self.l_values.len())
            .finish()
    }
}

impl SparseSolver {
    /// Symbolic analysis (AMD ordering) of the upper-triangular pattern.
    pub fn new(pattern: &Pattern) -> Result<Self, CoreError> {
        Self::with_path(pattern, FactorPath::Auto)
    }

    /// As [`SparseSolver::new`], with the factorisation path chosen.
    pub fn with_path(pattern: &Pattern, path: FactorPath) -> Result<Self, CoreError> {
        let threshold = match path {
            FactorPath::Auto => SupernodalThreshold::AUTO,
            FactorPath::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
            FactorPath::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
        };
        let symbolic_err = |e: faer::sparse::FaerError| {
            CoreError::Singular(SingularCause::Symbolic(format!("{e:?}")))
        };
        let n = pattern.dim();
        let col_ptr = pattern.col_ptr.clone();
        let row_idx = pattern.row_idx.clone();
        // The AMD ordering and faer's choice of path, from the analysis of K.
        let (new_of, supernodal) = {
            let a = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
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
            (
                new_of,
                matches!(amd.raw(), SymbolicCholeskyRaw::Supernodal(_)),
            )
        };
        let side = if supernodal { Side::Lower } else { Side::Upper };
        // faer's analysis with the identity ordering reads its input as the
        // upper triangle whatever the side; the numeric one reads `side`.
        let upper = PermutedPattern::new(&col_ptr, &row_idx, &new_of, Side::Upper);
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
            Side::Lower => PermutedPattern::new(&col_ptr, &row_idx, &new_of, Side::Lower),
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
        for (i, &p) in pattern.diag_pos.iter().enumerate() {
            p_diag_of_col[new_of[i] as usize] = to_permuted[p as usize];
        }
        Ok(SparseSolver {
            n,
            col_ptr,
            row_idx,
            p_sym,
            side,
            to_permuted,
            new_of,
            p_diag_of_col,
            symbolic,
            l_values,
            matrix: vec![0.0; pattern.nnz()],
            mem: MemBuffer::new(req),
            held: Held::None,
            scratch: std::array::from_fn(|_| vec![0.0; n]),
        })
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// True when this solver's symbolic analysis belongs to `pattern`
    /// (same structure, compared entry by entry).
    pub fn matches(&self, pattern: &Pattern) -> bool {
        self.col_ptr == pattern.col_ptr && self.row_idx == pattern.row_idx
    }

    /// True when faer chose the supernodal factorisation (large or dense
    /// factors), false for the simplicial one.
    pub fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// Number of stored values of the factor.
    pub fn factor_nnz(&self) -> usize {
        self.l_values.len()
    }

    /// `LDL^T` of `K + mu D` (`D = diag(|K_ii|)`, `mu >= 0`) with `values` the
    /// upper triangle of `K`; returns the inertia. An exact zero pivot is an error.
    pub fn factor_ldlt(&mut self, values: &[f64], mu: f64) -> Result<Inertia, SingularCause> {
        self.load(values);
        if mu != 0.0 {
            for &p in &self.p_diag_of_col {
                let d = self.matrix[p as usize];
                self.matrix[p as usize] = d + mu * d.abs().max(f64::MIN_POSITIVE);
            }
        }
        self.held = Held::None;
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
            return Err(SingularCause::ZeroPivot { index });
        }
        self.held = Held::Ldlt;
        Ok(self.inertia())
    }

    /// `LL^T` of `K`: `Ok(false)` when a non-positive pivot stops it.
    pub fn factor_llt(&mut self, values: &[f64]) -> bool {
        self.load(values);
        self.held = Held::None;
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
            self.held = Held::Llt;
            true
        } else {
            false
        }
    }

    /// Scatter the upper triangle of `K` (pattern order) into the permuted storage.
    fn load(&mut self, values: &[f64]) {
        for (&p, &v) in self.to_permuted.iter().zip(values) {
            self.matrix[p as usize] = v;
        }
    }

    fn inertia(&self) -> Inertia {
        let mut inertia = Inertia::default();
        let mut count = |d: f64| {
            if d < 0.0 {
                inertia.negative += 1;
            } else if d == 0.0 {
                inertia.zero += 1;
            }
        };
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                let cp = s.col_ptr();
                for j in 0..self.n {
                    count(self.l_values[cp[j] as usize]);
                }
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                let f = SupernodalLdltRef::new(s, &self.l_values);
                for k in 0..s.n_supernodes() {
                    let v = f.supernode(k).val();
                    for i in 0..v.ncols() {
                        count(v[(i, i)]);
                    }
                }
            }
        }
        inertia
    }

    /// Turn the held `LDL^T` into `L |D| L^T`: every negative pivot `d_j`
    /// becomes `max(|d_j|, floor |A_jj|)`. The result is positive definite and
    /// differs from the factored matrix by a term of the rank of the number
    /// of negative pivots. Returns that number. Solves with the modified factor
    /// go through [`SparseSolver::solve_unrefined`] (refinement against the
    /// unmodified matrix would undo the modification).
    pub fn flip_negative_pivots(&mut self, floor: f64) -> usize {
        assert_eq!(self.held, Held::Ldlt, "flip needs a held LDL^T");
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

    /// Solve with the held (possibly modified) factor, without refinement.
    pub fn solve_unrefined(&mut self, b: &[f64], x: &mut [f64]) {
        x.copy_from_slice(b);
        self.apply_inverse(x);
    }

    /// Solve with the held factor in place.
    fn solve_raw(&mut self, rhs: &mut [f64]) {
        let stack = MemStack::new(&mut self.mem);
        let b = MatMut::from_column_major_slice_mut(rhs, self.n, 1);
        match self.held {
            Held::Ldlt => LdltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
                Conj::No,
                b,
                Par::Seq,
                stack,
            ),
            Held::Llt => LltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
                Conj::No,
                b,
                Par::Seq,
                stack,
            ),
            Held::None => panic!("solve without a factorisation"),
        }
    }

    /// True when a numeric factor is held (a solve may use it).
    pub fn holds_factor(&self) -> bool {
        self.held != Held::None
    }

    /// Apply the inverse of the held factor in place, `x <- (L D L^T)^-1 x`,
    /// without refinement: a preconditioner for Krylov iterations on a
    /// nearby matrix. Panics when no factor is held.
    pub fn apply_inverse(&mut self, x: &mut [f64]) {
        let mut px = std::mem::take(&mut self.scratch[0]);
        for (i, &v) in x.iter().enumerate() {
            px[self.new_of[i] as usize] = v;
        }
        self.solve_raw(&mut px);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = px[self.new_of[i] as usize];
        }
        self.scratch[0] = px;
    }

    /// Solve `A x = b` with the factored matrix `A` (the shifted one, if
    /// shifted), with up to two steps of iterative refinement, taken while
    /// the relative residual `|A x - b| / |b|` exceeds [`REFINE_BELOW`] and
    /// the last step at least halved it. Returns that residual of the final `x`.
    pub fn solve(&mut self, b: &[f64], x: &mut [f64]) -> f64 {
        let [mut pb, mut px, mut r, mut ax] = std::mem::take(&mut self.scratch);
        for (i, &v) in b.iter().enumerate() {
            pb[self.new_of[i] as usize] = v;
        }
        px.copy_from_slice(&pb);
        self.solve_raw(&mut px);
        let bn = norm(b).max(f64::MIN_POSITIVE);
        let mut rel = f64::INFINITY;
        for pass in 0..3 {
            let before = rel;
            sym_mul_upper(
                self.p_sym.col_ptr(),
                self.p_sym.row_idx(),
                &self.matrix,
                &px,
                &mut ax,
            );
            for i in 0..self.n {
                r[i] = pb[i] - ax[i];
            }
            rel = norm(&r) / bn;
            if rel < REFINE_BELOW || pass == 2 || !rel.is_finite() || rel > 0.5 * before {
                break;
            }
            self.solve_raw(&mut r);
            for i in 0..self.n {
                px[i] += r[i];
            }
        }
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = px[self.new_of[i] as usize];
        }
        self.scratch = [pb, px, r, ax];
        rel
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

/// Relative linear residual below which a solve is not refined: far below
/// what a Newton step needs (its error enters the next residual scaled by
/// this), and above the round-off level (near `1e-12` on the larger
/// networks), where refinement stagnates and each pass costs a triangular
/// solve pair.
pub const REFINE_BELOW: f64 = 1e-10;

/// Euclidean norm.
pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
