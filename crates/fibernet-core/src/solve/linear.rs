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

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::linalg::cholesky::llt::factor::{LltParams, LltRegularization};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalLdltRef, CholeskySymbolicParams, LdltRef,
    LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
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
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    diag_pos: Vec<u32>,
    symbolic: SymbolicCholesky<u32>,
    l_values: Vec<f64>,
    matrix: Vec<f64>,
    mem: MemBuffer,
    held: Held,
    scratch: Vec<f64>,
    scratch2: Vec<f64>,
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
        let n = pattern.dim();
        let col_ptr = pattern.col_ptr.clone();
        let row_idx = pattern.row_idx.clone();
        let symbolic = {
            let a = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
            factorize_symbolic_cholesky(
                a,
                Side::Upper,
                SymmetricOrdering::Amd,
                CholeskySymbolicParams {
                    supernodal_flop_ratio_threshold: threshold,
                    ..Default::default()
                },
            )
            .map_err(|e| CoreError::Singular(SingularCause::Symbolic(format!("{e:?}"))))?
        };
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
        Ok(SparseSolver {
            n,
            diag_pos: pattern.diag_pos.clone(),
            col_ptr,
            row_idx,
            symbolic,
            l_values,
            matrix: vec![0.0; pattern.nnz()],
            mem: MemBuffer::new(req),
            held: Held::None,
            scratch: vec![0.0; n],
            scratch2: vec![0.0; n],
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
        self.matrix.copy_from_slice(values);
        if mu != 0.0 {
            for &p in &self.diag_pos {
                let d = self.matrix[p as usize];
                self.matrix[p as usize] = d + mu * d.abs().max(f64::MIN_POSITIVE);
            }
        }
        self.held = Held::None;
        let sym = SymbolicSparseColMatRef::new_checked(
            self.n,
            self.n,
            &self.col_ptr,
            None,
            &self.row_idx,
        );
        let a = SparseColMatRef::new(sym, &self.matrix);
        let stack = MemStack::new(&mut self.mem);
        let res = self.symbolic.factorize_numeric_ldlt(
            &mut self.l_values,
            a,
            Side::Upper,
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
        self.matrix.copy_from_slice(values);
        self.held = Held::None;
        let sym = SymbolicSparseColMatRef::new_checked(
            self.n,
            self.n,
            &self.col_ptr,
            None,
            &self.row_idx,
        );
        let a = SparseColMatRef::new(sym, &self.matrix);
        let stack = MemStack::new(&mut self.mem);
        let res = self.symbolic.factorize_numeric_llt(
            &mut self.l_values,
            a,
            Side::Upper,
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
        self.solve_raw(x);
    }

    /// Solve `A x = b` with the factored matrix `A` (the shifted one, if
    /// shifted), with up to two steps of iterative refinement, taken while
    /// the relative residual `|A x - b| / |b|` exceeds [`REFINE_BELOW`] and
    /// the last step at least halved it. Returns that residual of the final `x`.
    pub fn solve(&mut self, b: &[f64], x: &mut [f64]) -> f64 {
        x.copy_from_slice(b);
        self.solve_raw(x);
        let bn = norm(b).max(f64::MIN_POSITIVE);
        let mut rel = f64::INFINITY;
        for pass in 0..3 {
            let before = rel;
            let mut r = std::mem::take(&mut self.scratch);
            let mut ax = std::mem::take(&mut self.scratch2);
            sym_mul_upper(&self.col_ptr, &self.row_idx, &self.matrix, x, &mut ax);
            for i in 0..self.n {
                r[i] = b[i] - ax[i];
            }
            rel = norm(&r) / bn;
            if rel < REFINE_BELOW || pass == 2 || !rel.is_finite() || rel > 0.5 * before {
                self.scratch = r;
                self.scratch2 = ax;
                break;
            }
            self.solve_raw(&mut r);
            for i in 0..self.n {
                x[i] += r[i];
            }
            self.scratch = r;
            self.scratch2 = ax;
        }
        rel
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
