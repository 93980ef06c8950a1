//! Wall time of a solve split by phase, for benchmarks.
//!
//! Each minimiser adds the time it spends in each phase of an iteration:
//! assembling the residual and tangent, numeric factorisations (shifted
//! retries included), linear solves (triangular solves, refinement and the
//! Krylov iterations with a held factor), and energy evaluations of the line
//! search and saddle escapes, and local solves of a concentrated residual. Timing costs two clock reads per phase; it
//! never changes what is computed.

use std::time::Instant;

/// Seconds spent per phase.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    /// Residual and tangent assembly (FIRE: residual evaluations), s.
    pub assembly_s: f64,
    /// Numeric factorisations, s.
    pub factorization_s: f64,
    /// Linear solves with a factor, refinement and Krylov iterations, s.
    pub solve_s: f64,
    /// Energy evaluations of the line search and of saddle escapes, s.
    pub line_search_s: f64,
    /// Local solves of a concentrated residual (nonlinear elimination), s.
    pub local_s: f64,
}

impl PhaseTimes {
    /// Add another record to this one.
    pub fn add(&mut self, other: &PhaseTimes) {
        self.assembly_s += other.assembly_s;
        self.factorization_s += other.factorization_s;
        self.solve_s += other.solve_s;
        self.line_search_s += other.line_search_s;
        self.local_s += other.local_s;
    }

    /// The sum of all phases, s.
    pub fn total(&self) -> f64 {
        self.assembly_s + self.factorization_s + self.solve_s + self.line_search_s + self.local_s
    }
}

/// Seconds since `t` added to `slot`.
#[inline]
pub(crate) fn lap(slot: &mut f64, t: Instant) {
    *slot += t.elapsed().as_secs_f64();
}

/// `x` from the held factorisation of `solver` and `b`, its time added to
/// `solve_s`; the relative residual of the linear solve.
pub(crate) fn timed_solve(
    solver: &mut super::linear::SparseSolver,
    b: &[f64],
    x: &mut [f64],
    solve_s: &mut f64,
) -> f64 {
    let t = Instant::now();
    let lin = solver.solve(b, x);
    lap(solve_s, t);
    lin
}
