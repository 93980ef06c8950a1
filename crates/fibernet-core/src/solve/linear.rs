//! Sparse symmetric factorisations with the symbolic analysis done once.
//!
//! The tangent's pattern is fixed for a structure, so the ordering and the
//! symbolic analysis are computed once in [`SparseSolver::new`]; every Newton
//! iteration refills the values and runs only the numeric factorisation.
//!
//! Two implementations of the same factorisation (`LDL^T` of the ordered
//! matrix without pivoting), chosen by [`FactorPath`]:
//! - `block_ldlt`: this crate's node-block `LDL^T`, with the row patterns of
//!   `L` cached; the default where the DOFs come in node blocks of three and
//!   the fill is sparse (fiber networks: measured 2.4-4.8x faster than faer's
//!   best path on their tangents, BENCHMARKS.md);
//! - `faer_ldlt`: faer's simplicial or supernodal factorisation
//!   (faer 0.24), the default elsewhere (the sheet's two DOFs per node) and
//!   the independent check of the first in the tests.
//!
//! `LDL^T` without pivoting costs what `LL^T` costs and its negative pivots
//! count the negative eigenvalues (Sylvester's law of inertia), so it tells
//! whether the tangent is positive definite. It fails only on an exact zero
//! pivot; tiny pivots pass silently, hence [`SparseSolver::solve`] checks the
//! linear residual and refines. `LL^T`, the plain Cholesky of a plain Newton
//! method, stops with a non-positive pivot where the tangent loses
//! definiteness (the block path: `LDL^T` with every pivot positive, the
//! same factor scaled).
//!
//! A regularised factorisation of `K + mu D` with `D = diag(|K_ii|)` is
//! available for the safeguarded Newton method.
//!
//! Right-hand sides are permuted into the ordered space of the backend and
//! solutions permuted back.
//!
//! [`SparseSolver::flip_negative_pivots`] turns a held `LDL^T` of an
//! indefinite matrix into `L |D| L^T`, positive definite, for Newton steps on
//! indefinite tangents without a second factorisation (the eigenvalue
//! modification of the `D` of a symmetric indefinite factorisation in Cheng
//! and Higham, SIAM J. Matrix Anal. Appl. 19 (1998) 1097, here with `1 x 1`
//! pivots and no pivoting).

use faer::sparse::linalg::SupernodalThreshold;

use super::block_ldlt::{BlockLdlt, Blocks};
use super::faer_ldlt::{amd_order, FaerLdlt};
use crate::assembly::Pattern;
use crate::error::CoreError;
use crate::solve::SingularCause;

/// Which numeric factor is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Held {
    None,
    Ldlt,
    Llt,
}

/// Block flop ratio ([`SparseSolver::flop_ratio`]) above which
/// [`FactorPath::Auto`] takes faer's factorisation instead of the node
/// blocks. Measured on one machine (`cargo bench -p fibernet-core --bench
/// newton_iteration`, triangulated lattices): at ratio 18 the blocks factor
/// in 0.7 ms against faer's supernodal 1.2 ms, at 38 in 9.6 against 7.7 ms,
/// at 100 in 418 against 186 ms; fiber networks sit at 4-6 (3-5x faster
/// than faer's best path).
pub const BLOCKED_FLOP_RATIO_MAX: f64 = 30.0;

/// Which factorisation is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FactorPath {
    /// The node-block factorisation where the DOFs come in blocks of three
    /// and the fill is sparse ([`BLOCKED_FLOP_RATIO_MAX`]), faer's choice
    /// from its own flop ratio elsewhere (the default).
    #[default]
    Auto,
    /// faer, always simplicial (column by column).
    Simplicial,
    /// faer, always supernodal (dense blocks).
    Supernodal,
    /// This crate's node-block factorisation, whatever the block size.
    Blocked,
}

/// The inertia read off an `LDL^T` factorisation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Inertia {
    /// Number of negative pivots (= negative eigenvalues).
    pub negative: usize,
    /// Number of exactly zero pivots.
    pub zero: usize,
}

/// The factorisation behind a [`SparseSolver`].
enum Backend {
    Faer(FaerLdlt),
    Block1(BlockLdlt<1>),
    Block2(BlockLdlt<2>),
    Block3(BlockLdlt<3>),
}

/// Call the same method on whichever backend is held.
macro_rules! each {
    ($b:expr, $f:ident => $e:expr) => {
        match $b {
            Backend::Faer($f) => $e,
            Backend::Block1($f) => $e,
            Backend::Block2($f) => $e,
            Backend::Block3($f) => $e,
        }
    };
}

/// A sparse symmetric solver bound to one pattern.
pub struct SparseSolver {
    n: usize,
    /// The pattern of `K` this solver was built for (upper CSC).
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    /// Index in the backend's ordered space of every DOF.
    new_of: Vec<u32>,
    /// Dimension of the ordered space (`n`, or more with the block
    /// path's padding, whose entries stay zero in every vector).
    inner: usize,
    backend: Backend,
    held: Held,
    scratch: [Vec<f64>; 4],
}

impl std::fmt::Debug for SparseSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseSolver")
            .field("n", &self.n)
            .field("nnz", &self.row_idx.len())
            .field("factor_nnz", &self.factor_nnz())
            .field("blocked", &self.is_blocked())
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
        let n = pattern.dim();
        let col_ptr = pattern.col_ptr.clone();
        let row_idx = pattern.row_idx.clone();
        let blocks = match path {
            FactorPath::Auto | FactorPath::Blocked => {
                let b = Blocks::detect(&col_ptr, &row_idx, 3);
                let size = b.max_size();
                (path == FactorPath::Blocked || size == 3).then_some((b, size))
            }
            _ => None,
        };
        let mut blocked = None;
        if let Some((blocks, size)) = blocks {
            let (bp, br) = blocks.pattern(&col_ptr, &row_idx);
            let (order, _) = amd_order(&bp, &br, SupernodalThreshold::FORCE_SIMPLICIAL)?;
            blocked = Some(match size {
                0 | 1 => {
                    let (f, m) = BlockLdlt::<1>::new(&col_ptr, &row_idx, &blocks, &order);
                    (Backend::Block1(f), m)
                }
                2 => {
                    let (f, m) = BlockLdlt::<2>::new(&col_ptr, &row_idx, &blocks, &order);
                    (Backend::Block2(f), m)
                }
                _ => {
                    let (f, m) = BlockLdlt::<3>::new(&col_ptr, &row_idx, &blocks, &order);
                    (Backend::Block3(f), m)
                }
            });
        }
        // Auto: dense fill goes to faer's supernodal kernels.
        if path == FactorPath::Auto {
            if let Some((Backend::Block3(f), _)) = &blocked {
                if f.flop_ratio() > BLOCKED_FLOP_RATIO_MAX {
                    blocked = None;
                }
            }
        }
        let (backend, new_of) = match blocked {
            Some(b) => b,
            None => {
                let threshold = match path {
                    FactorPath::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
                    FactorPath::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
                    _ => SupernodalThreshold::AUTO,
                };
                let (f, m) = FaerLdlt::new(&col_ptr, &row_idx, &pattern.diag_pos, threshold)?;
                (Backend::Faer(f), m)
            }
        };
        let inner = each!(&backend, f => f.dim());
        Ok(SparseSolver {
            n,
            col_ptr,
            row_idx,
            new_of,
            inner,
            backend,
            held: Held::None,
            scratch: std::array::from_fn(|_| vec![0.0; inner]),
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

    /// True when faer's supernodal factorisation is used.
    pub fn is_supernodal(&self) -> bool {
        matches!(&self.backend, Backend::Faer(f) if f.is_supernodal())
    }

    /// True when the node-block factorisation is used.
    pub fn is_blocked(&self) -> bool {
        !matches!(self.backend, Backend::Faer(_))
    }

    /// The node-block factor's multiply-adds per stored block
    /// (`sum_j c_j^2 / sum_j c_j` over its block column counts), `None` on
    /// faer's path. [`FactorPath::Auto`] leaves the blocks above
    /// [`BLOCKED_FLOP_RATIO_MAX`].
    pub fn flop_ratio(&self) -> Option<f64> {
        match &self.backend {
            Backend::Faer(_) => None,
            Backend::Block1(f) => Some(f.flop_ratio()),
            Backend::Block2(f) => Some(f.flop_ratio()),
            Backend::Block3(f) => Some(f.flop_ratio()),
        }
    }

    /// Number of stored values of the factor.
    pub fn factor_nnz(&self) -> usize {
        each!(&self.backend, f => f.factor_nnz())
    }

    /// `LDL^T` of `K + mu D` (`D = diag(|K_ii|)`, `mu >= 0`) with `values` the
    /// upper triangle of `K`; returns the inertia. An exact zero pivot is an
    /// error (its column in the ordered matrix).
    pub fn factor_ldlt(&mut self, values: &[f64], mu: f64) -> Result<Inertia, SingularCause> {
        self.held = Held::None;
        each!(&mut self.backend, f => f.load(values));
        if mu != 0.0 {
            each!(&mut self.backend, f => f.shift_diagonal(mu));
        }
        let res = each!(&mut self.backend, f => f.factor_ldlt());
        res.map_err(|index| SingularCause::ZeroPivot { index })?;
        self.held = Held::Ldlt;
        let negative = each!(&self.backend, f => f.count_pivots(|d| d < 0.0));
        Ok(Inertia { negative, zero: 0 })
    }

    /// `LL^T` of `K`: `false` when a non-positive pivot stops it.
    pub fn factor_llt(&mut self, values: &[f64]) -> bool {
        self.held = Held::None;
        each!(&mut self.backend, f => f.load(values));
        let ok = each!(&mut self.backend, f => f.factor_llt());
        if ok {
            self.held = Held::Llt;
        }
        ok
    }

    /// Turn the held `LDL^T` into `L |D| L^T`: every negative pivot `d_j`
    /// becomes `max(|d_j|, floor |A_jj|)`. The result is positive definite and
    /// differs from the factored matrix by a term of the rank of the number
    /// of negative pivots. Returns that number. Solves with the modified factor
    /// go through [`SparseSolver::solve_unrefined`] (refinement against the
    /// unmodified matrix would undo the modification).
    pub fn flip_negative_pivots(&mut self, floor: f64) -> usize {
        assert_eq!(self.held, Held::Ldlt, "flip needs a held LDL^T");
        each!(&mut self.backend, f => f.flip_negative_pivots(floor))
    }

    /// Solve with the held (possibly modified) factor, without refinement.
    pub fn solve_unrefined(&mut self, b: &[f64], x: &mut [f64]) {
        x.copy_from_slice(b);
        self.apply_inverse(x);
    }

    /// Solve with the held factor in place, ordered space.
    fn solve_raw(&mut self, rhs: &mut [f64]) {
        assert!(self.held != Held::None, "solve without a factorisation");
        each!(&mut self.backend, f => f.solve_in_place(rhs));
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
        px.fill(0.0);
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
        pb.fill(0.0);
        for (i, &v) in b.iter().enumerate() {
            pb[self.new_of[i] as usize] = v;
        }
        px.copy_from_slice(&pb);
        self.solve_raw(&mut px);
        let bn = norm(b).max(f64::MIN_POSITIVE);
        let mut rel = f64::INFINITY;
        for pass in 0..3 {
            let before = rel;
            each!(&self.backend, f => f.mul(&px, &mut ax));
            for i in 0..self.inner {
                r[i] = pb[i] - ax[i];
            }
            rel = norm(&r) / bn;
            if rel < REFINE_BELOW || pass == 2 || !rel.is_finite() || rel > 0.5 * before {
                break;
            }
            self.solve_raw(&mut r);
            for i in 0..self.inner {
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
