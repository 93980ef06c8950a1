//! The sparse LDL^T: inertia against dense eigenvalues, solves with their
//! residual, and the plain Cholesky refusing an indefinite matrix; on both
//! the simplicial and the supernodal path of faer.

mod common;

use common::{material, random_frame, Rng};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;
use fibernet_core::solve::linear::{FactorPath, SparseSolver};
use nalgebra::{DMatrix, SymmetricEigen};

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
            assert_eq!(
                solver.factor_llt(&hs),
                want == 0,
                "LL^T with {want} negative eigenvalues"
            );
        }
    }
}
