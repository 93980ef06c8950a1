//! A direction of negative curvature of the tangent, for leaving a saddle.
//!
//! Inverse iteration `w <- (K + mu D)^-1 D w` (`D = diag |K_ii|`) with a held
//! positive definite factor of the shifted tangent `K + mu D`: its dominant
//! eigenvector belongs to the most negative eigenvalue of the pencil
//! `(K, D)`, reached after 30 iterations from a fixed pseudo-random start (so
//! runs repeat exactly). Used by Newton at a converged saddle and by the
//! gradient flow ([`super::flow`]) when it comes to rest on one.

use super::dot;
use super::linear::{norm, SparseSolver};
use crate::assembly::Pattern;

/// A unit vector `w` with `w . K w < 0` (`K`: upper-triangle values `h` in
/// `pattern`), by inverse iteration with the held shifted factor in
/// `solver`; `None` when the curvature found is not negative.
pub(crate) fn negative_curvature(
    solver: &mut SparseSolver,
    pattern: &Pattern,
    h: &[f64],
) -> Option<Vec<f64>> {
    let n = pattern.dim();
    let dscale: Vec<f64> = pattern
        .diag_pos
        .iter()
        .map(|&p| h[p as usize].abs().max(f64::MIN_POSITIVE))
        .collect();
    // Deterministic pseudo-random start (a fixed LCG), so runs repeat exactly.
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut w: Vec<f64> = (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
        .collect();
    let mut b = vec![0.0; n];
    let mut x = vec![0.0; n];
    for _ in 0..30 {
        for i in 0..n {
            b[i] = dscale[i] * w[i];
        }
        solver.solve(&b, &mut x);
        let nx = norm(&x);
        if !(nx.is_finite() && nx > 0.0) {
            return None;
        }
        for i in 0..n {
            w[i] = x[i] / nx;
        }
    }
    let mut kw = vec![0.0; n];
    pattern.sym_mul(h, &w, &mut kw);
    if dot(&w, &kw) < 0.0 {
        Some(w)
    } else {
        None
    }
}
