//! The sparse LDL^T: inertia against dense eigenvalues, solves with their
//! residual, the flipped-pivot factor `L |D| L^T`, and the plain Cholesky
//! refusing an indefinite matrix; on both the simplicial and the supernodal
//! path of faer.

mod common;

use common::{material, random_frame, Rng};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;
use fibernet_core::solve::linear::{FactorPath, SparseSolver};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

fn tangent(nx: usize, seed: u64) -> (FrameModel, Vec<f64>) {
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let (frame, loads) = random_frame(nx, nx, 1.0, sec, seed);
    let mut model = FrameModel::new(frame, loads).unwrap();
    model.set_load_factor(0.0);
    let n = model.n_free();
    let mut rng = Rng(seed);
    let u: Vec<f64> = (0..n).map(|_| 0.05 * (rng.next() - 0.5)).collect();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; model.pattern().nnz()];
    model.hessian(&u, &mut g, &mut h);
    (model, h)
}

fn dense(model: &FrameModel, h: &[f64]) -> DMatrix<f64> {
    let p = model.pattern();
    let n = p.dim();
    let mut a = DMatrix::zeros(n, n);
    for j in 0..n {
        for k in p.col_ptr[j] as usize..p.col_ptr[j + 1] as usize {
            let i = p.row_idx[k] as usize;
            a[(i, j)] = h[k];
            a[(j, i)] = h[k];
        }
    }
    a
}

/// Shift the tangent down so that a known number of eigenvalues turn
/// negative: the negative pivots of LDL^T count them exactly, the solve has
/// a relative residual below 1e-10, and LL^T refuses the matrix.
#[test]
fn inertia_counts_negative_eigenvalues() {
    for (nx, seed, path) in [
        (4, 1, FactorPath::Simplicial),
        (6, 2, FactorPath::Supernodal),
        (12, 3, FactorPath::Simplicial),
        (12, 4, FactorPath::Supernodal),
        (12, 5, FactorPath::Auto),
    ] {
        let (model, h) = tangent(nx, seed);
        let a = dense(&model, &h);
        let mut eig: Vec<f64> = SymmetricEigen::new(a.clone())
            .eigenvalues
            .iter()
            .copied()
            .collect();
        eig.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let n = eig.len();
        let mut solver = SparseSolver::with_path(model.pattern(), path).unwrap();
        if path != FactorPath::Auto {
            assert_eq!(solver.is_supernodal(), path == FactorPath::Supernodal);
        }
        for want in [0usize, 1, 5, n / 3] {
            // A shift between eigenvalues `want - 1` and `want`.
            let sigma = if want == 0 {
                eig[0] - 0.5 * eig[0].abs()
            } else {
                0.5 * (eig[want - 1] + eig[want])
            };
            let mut hs = h.clone();
            for &p in &model.pattern().diag_pos {
                hs[p as usize] -= sigma;
            }
            let inertia = solver.factor_ldlt(&hs, 0.0).unwrap();
            assert_eq!(inertia.negative, want, "n = {n}, shift {sigma:e}");
            let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
            let mut x = vec![0.0; n];
            let rel = solver.solve(&b, &mut x);
            assert!(rel < 1e-10, "relative residual {rel:e}");
            // The solution in the caller's numbering (the solver works on
            // the permuted matrix): residual of the dense original.
            let mut ad = a.clone();
            for i in 0..n {
                ad[(i, i)] -= sigma;
            }
            let r = &ad * DVector::from_column_slice(&x) - DVector::from_column_slice(&b);
            let bn = DVector::from_column_slice(&b).norm();
            assert!(
                r.norm() < 1e-9 * bn,
                "original residual {:e}",
                r.norm() / bn
            );
            // The unrefined inverse agrees with the refined solve.
            let mut y = b.clone();
            solver.apply_inverse(&mut y);
            let dev = y
                .iter()
                .zip(&x)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            let xmax = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                dev <= 1e-8 * xmax,
                "apply_inverse off by {dev:e} of {xmax:e}"
            );
            // L |D| L^T: positive definite, and since K = L D L^T it obeys
            // K M^-1 K = M, so y = M^-1 K M^-1 b solves K y = b.
            assert_eq!(solver.flip_negative_pivots(0.0), want);
            let mut xm = vec![0.0; n];
            solver.solve_unrefined(&b, &mut xm);
            let bx: f64 = b.iter().zip(&xm).map(|(p, q)| p * q).sum();
            assert!(bx > 0.0, "b . M^-1 b = {bx:e} with {want} flipped pivots");
            let kx = &ad * DVector::from_column_slice(&xm);
            let mut y = vec![0.0; n];
            solver.solve_unrefined(kx.as_slice(), &mut y);
            let r = &ad * DVector::from_column_slice(&y) - DVector::from_column_slice(&b);
            assert!(r.norm() < 1e-7 * bn, "K M^-1 K != M: {:e}", r.norm() / bn);
            // With the floor of the default (negative pivots at least |K_jj|):
            // the same count, still positive definite.
            solver.factor_ldlt(&hs, 0.0).unwrap();
            assert_eq!(solver.flip_negative_pivots(1.0), want);
            solver.solve_unrefined(&b, &mut xm);
            let bx: f64 = b.iter().zip(&xm).map(|(p, q)| p * q).sum();
            assert!(bx > 0.0, "b . M^-1 b = {bx:e} with the floor");
            assert_eq!(
                solver.factor_llt(&hs),
                want == 0,
                "LL^T with {want} negative eigenvalues"
            );
        }
    }
}

/// The ordering is applied to the pattern once (the solver factors the
/// permuted matrix with faer's identity ordering): its factor has exactly
/// the fill of faer's own AMD analysis of the unpermuted pattern.
#[test]
fn prepermuted_factor_has_the_amd_fill() {
    use faer::sparse::linalg::cholesky::{
        factorize_symbolic_cholesky, CholeskySymbolicParams, SymmetricOrdering,
    };
    use faer::sparse::linalg::SupernodalThreshold;
    use faer::sparse::SymbolicSparseColMatRef;
    use faer::Side;
    for (nx, seed, path, threshold) in [
        (
            12,
            3,
            FactorPath::Simplicial,
            SupernodalThreshold::FORCE_SIMPLICIAL,
        ),
        (
            12,
            4,
            FactorPath::Supernodal,
            SupernodalThreshold::FORCE_SUPERNODAL,
        ),
    ] {
        let (model, _) = tangent(nx, seed);
        let p = model.pattern();
        let a =
            SymbolicSparseColMatRef::new_checked(p.dim(), p.dim(), &p.col_ptr, None, &p.row_idx);
        let amd = factorize_symbolic_cholesky(
            a,
            Side::Upper,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: threshold,
                ..Default::default()
            },
        )
        .unwrap();
        let solver = SparseSolver::with_path(p, path).unwrap();
        assert_eq!(solver.factor_nnz(), amd.len_val(), "{path:?}");
    }
}
