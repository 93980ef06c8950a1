//! The sparse LDL^T: inertia against dense eigenvalues, solves with their
//! residual, the flipped-pivot factor `L |D| L^T`, and the plain Cholesky
//! refusing an indefinite matrix; on the node-block factorisation (the
//! default for frames, also with padded and tied nodes) and on both the
//! simplicial and the supernodal path of faer.

use crate::common;

use common::{material, random_frame, Rng};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;
use fibernet_core::solve::linear::{FactorPath, SparseSolver};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

fn tangent(nx: usize, seed: u64) -> (FrameModel, Vec<f64>) {
    tangent_with(nx, seed, false)
}

/// A random frame's tangent at a random state; with `odd`, nodes of the top
/// row keep one or two free DOFs (prescribed components) and two share a
/// DOF (a tie), so the node blocks are padded and one DOF couples to two
/// nodes' neighbours.
fn tangent_with(nx: usize, seed: u64, odd: bool) -> (FrameModel, Vec<f64>) {
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let (frame, mut loads) = random_frame(nx, nx, 1.0, sec, seed);
    if odd {
        let top = (nx * (nx - 1)) as u32;
        loads.prescribe(top, 0, 0.01).prescribe(top, 1, 0.0);
        loads.prescribe(top + 1, 1, -0.01);
        loads.tie(top + 3, 0, top + 2);
    }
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
    let (mut worst_inverse, mut worst_flipped) = (0.0f64, 0.0f64);
    for (nx, seed, path) in [
        (4, 1, FactorPath::Simplicial),
        (6, 2, FactorPath::Supernodal),
        (12, 3, FactorPath::Simplicial),
        (12, 4, FactorPath::Supernodal),
        (12, 5, FactorPath::Auto),
        (5, 6, FactorPath::Blocked),
        (12, 7, FactorPath::Blocked),
        (12, 8, FactorPath::Blocked),
    ] {
        let (model, h) = tangent_with(nx, seed, seed >= 7);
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
        // Frames (three DOFs per node) take the node-block factorisation.
        assert_eq!(
            solver.is_blocked(),
            matches!(path, FactorPath::Auto | FactorPath::Blocked)
        );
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
            // The unrefined inverse agrees with the refined solve (1e-8 of
            // the largest; measured 0: no refinement step was taken. Where
            // one is, the difference is the unrefined solve's error, cond x
            // eps of these shifted matrices, which the product below
            // measures at up to 8.9e-10).
            let mut y = b.clone();
            solver.apply_inverse(&mut y);
            let dev = y
                .iter()
                .zip(&x)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            let xmax = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            worst_inverse = worst_inverse.max(dev / xmax);
            assert!(
                dev <= 1e-8 * xmax,
                "apply_inverse off by {dev:e} of {xmax:e}"
            );
            // L |D| L^T: positive definite, and since K = L D L^T it obeys
            // K M^-1 K = M, so y = M^-1 K M^-1 b solves K y = b (1e-7;
            // measured up to 8.9e-10: two unrefined solves, cond x eps, the
            // shifts between eigenvalues making some nearly singular).
            assert_eq!(solver.flip_negative_pivots(0.0), want);
            let mut xm = vec![0.0; n];
            solver.solve_unrefined(&b, &mut xm);
            let bx: f64 = b.iter().zip(&xm).map(|(p, q)| p * q).sum();
            assert!(bx > 0.0, "b . M^-1 b = {bx:e} with {want} flipped pivots");
            let kx = &ad * DVector::from_column_slice(&xm);
            let mut y = vec![0.0; n];
            solver.solve_unrefined(kx.as_slice(), &mut y);
            let r = &ad * DVector::from_column_slice(&y) - DVector::from_column_slice(&b);
            worst_flipped = worst_flipped.max(r.norm() / bn);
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
    println!(
        "apply_inverse within {worst_inverse:.1e} of the refined solve, K M^-1 K M^-1 b within {worst_flipped:.1e} of b"
    );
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

/// The node-block factorisation and faer's simplicial one, two independent
/// implementations, agree on the same tangents (with padded and tied nodes,
/// shifted into indefiniteness): the same inertia, solutions within 1e-10
/// of each other, and both flipped-pivot solves positive.
#[test]
fn block_factor_agrees_with_faer() {
    for (nx, seed, odd) in [(9, 11, false), (14, 12, true), (20, 13, true)] {
        let (model, h) = tangent_with(nx, seed, odd);
        let p = model.pattern();
        let n = p.dim();
        let mut block = SparseSolver::with_path(p, FactorPath::Blocked).unwrap();
        let mut faer = SparseSolver::with_path(p, FactorPath::Simplicial).unwrap();
        assert!(block.is_blocked() && !faer.is_blocked());
        let diag_mean = p.diag_pos.iter().map(|&q| h[q as usize].abs()).sum::<f64>() / n as f64;
        for sigma in [0.0, 1e-3, 0.05] {
            let mut hs = h.clone();
            for &q in &p.diag_pos {
                hs[q as usize] -= sigma * diag_mean;
            }
            let ib = block.factor_ldlt(&hs, 0.0).unwrap();
            let if_ = faer.factor_ldlt(&hs, 0.0).unwrap();
            assert_eq!(ib, if_, "nx {nx}, shift {sigma}");
            if sigma > 0.01 {
                assert!(ib.negative > 0, "the largest shift makes it indefinite");
            }
            let b: Vec<f64> = (0..n).map(|i| (0.7 * i as f64).cos()).collect();
            let (mut xb, mut xf) = (vec![0.0; n], vec![0.0; n]);
            assert!(block.solve(&b, &mut xb) < 1e-10);
            assert!(faer.solve(&b, &mut xf) < 1e-10);
            let xmax = xf.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let dev = xb
                .iter()
                .zip(&xf)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            assert!(
                dev <= 1e-10 * xmax,
                "solutions differ by {dev:e} of {xmax:e}"
            );
            assert_eq!(block.flip_negative_pivots(1.0), ib.negative);
            block.solve_unrefined(&b, &mut xb);
            let bx: f64 = b.iter().zip(&xb).map(|(p, q)| p * q).sum();
            assert!(bx > 0.0, "b . M^-1 b = {bx:e}");
        }
        // The mu shift of the safeguard: the same inertia from both.
        let ib = block.factor_ldlt(&h, 0.1).unwrap();
        assert_eq!(ib, faer.factor_ldlt(&h, 0.1).unwrap());
    }
}

/// An exactly zero pivot (a DOF coupled to nothing, with a zero diagonal)
/// is reported by the node-block factorisation as faer reports it; a tiny
/// but normal one is not.
#[test]
fn block_factor_reports_a_zero_pivot() {
    let (model, mut h) = tangent(6, 21);
    let p = model.pattern();
    // Zero the row and column of one DOF.
    let k = 7u32;
    for j in 0..p.dim() {
        for e in p.col_ptr[j] as usize..p.col_ptr[j + 1] as usize {
            if j as u32 == k || p.row_idx[e] == k {
                h[e] = 0.0;
            }
        }
    }
    for path in [FactorPath::Blocked, FactorPath::Simplicial] {
        let mut s = SparseSolver::with_path(p, path).unwrap();
        assert!(
            matches!(
                s.factor_ldlt(&h, 0.0),
                Err(fibernet_core::solve::SingularCause::ZeroPivot { .. })
            ),
            "{path:?}"
        );
        assert!(!s.factor_llt(&h), "{path:?}");
        // The safeguard's zero-pivot shift (`mu max(|K_ii|, MIN_POSITIVE)`)
        // leaves a subnormal pivot, whose inverse overflows: still refused.
        assert!(s.factor_ldlt(&h, 1e-13).is_err(), "{path:?}");
        // A shift of a normal size makes it a small positive pivot.
        let mut hd = h.clone();
        hd[p.diag_pos[k as usize] as usize] = 1e-300;
        let i = s.factor_ldlt(&hd, 0.0).unwrap();
        let mut x = vec![0.0; p.dim()];
        let b = vec![1.0; p.dim()];
        s.solve(&b, &mut x);
        assert!(x.iter().all(|v| v.is_finite()), "{path:?}: {i:?}");
    }
}

/// The automatic choice: the node blocks for the sparse fill of small or
/// network-like frames, faer where the fill is dense (a large lattice, whose
/// block flop ratio passes the threshold measured in BENCHMARKS.md).
#[test]
fn auto_path_follows_the_fill() {
    use fibernet_core::solve::linear::BLOCKED_FLOP_RATIO_MAX;
    for nx in [12, 80] {
        let (model, _) = tangent(nx, 31);
        let p = model.pattern();
        let ratio = SparseSolver::with_path(p, FactorPath::Blocked)
            .unwrap()
            .flop_ratio()
            .unwrap();
        let auto = SparseSolver::new(p).unwrap();
        assert_eq!(
            auto.is_blocked(),
            ratio <= BLOCKED_FLOP_RATIO_MAX,
            "nx {nx}: ratio {ratio:.1}"
        );
        assert_eq!(auto.is_blocked(), nx == 12, "nx {nx}: ratio {ratio:.1}");
    }
}
