//! Minimisers of an [`EnergyModel`](crate::model::EnergyModel) and the load stepping around them.
//!
//! - [`linear`]: sparse `LDL^T` (with inertia) and `LL^T`, symbolic analysis reused;
//! - [`newton`]: Newton's method with line search, regularisation and escape
//!   from saddles; also the plain method without safeguards;
//! - [`fire`]: FIRE, an independent first-order minimiser;
//! - [`stepping`]: load factor from 0 to 1 in steps, with step cutting and fallback;
//! - [`floppy`]: unrestrained rigid-body modes, found before any solve.

pub mod fire;
pub mod floppy;
pub mod linear;
pub mod newton;
pub mod stepping;

pub use fire::{Fire, FireOptions};
pub use newton::{Newton, NewtonOptions};
pub use stepping::{solve_path, PathResult, StepOptions, StepRecord};

use crate::model::EnergyModel;

/// Convergence tolerances of one load level.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    /// Relative residual: `|R| <= residual_rel * force_scale` (force scale: the
    /// norm of all internal forces, reactions included, plus applied loads).
    pub residual_rel: f64,
    /// Energy change: `|dU| <= energy_rel * max(|U|, floor)` (Newton: the
    /// Newton decrement `|R . du|`; FIRE: the change over one iteration).
    pub energy_rel: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            residual_rel: 1e-9,
            energy_rel: 1e-12,
        }
    }
}

/// Statistics of one solved load level.
#[derive(Debug, Clone, Default)]
pub struct LevelStats {
    /// Iterations taken.
    pub iterations: usize,
    /// Relative residual `|R| / force_scale` at every iterate.
    pub residual_history: Vec<f64>,
    /// Final energy, pN um.
    pub energy: f64,
    /// Final relative residual.
    pub residual: f64,
    /// Final energy change measure, pN um: the Newton decrement `|R . du|`
    /// (Newton) or the energy change of the last iteration (FIRE).
    pub energy_change: f64,
    /// Largest number of negative pivots met in the tangent during the level
    /// (an instability was passed when > 0).
    pub negative_pivots: usize,
    /// Negative pivots of the tangent at the accepted state (> 0: the state is
    /// an unstable equilibrium, a saddle).
    pub final_negative_pivots: usize,
    /// Steps taken along a direction of negative curvature to leave a saddle.
    pub escapes: usize,
    /// Factorisations performed.
    pub factorizations: usize,
}

/// Why a load level failed.
#[derive(Debug, Clone, PartialEq)]
pub enum LevelFailure {
    /// Plain Cholesky met a non-positive pivot: the tangent is not positive definite.
    NonPositivePivot,
    /// No energy decrease along the search direction.
    LineSearchStalled,
    /// The iteration limit was reached.
    MaxIterations,
    /// The iterate or the energy became non-finite, or the residual blew up.
    Diverged,
    /// The linear solve failed (zero pivot or residual too large).
    Singular(String),
}

impl std::fmt::Display for LevelFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LevelFailure::NonPositivePivot => {
                write!(
                    f,
                    "Cholesky met a non-positive pivot (tangent not positive definite)"
                )
            }
            LevelFailure::LineSearchStalled => write!(f, "line search stalled"),
            LevelFailure::MaxIterations => write!(f, "iteration limit reached"),
            LevelFailure::Diverged => write!(f, "iteration diverged"),
            LevelFailure::Singular(s) => write!(f, "linear solve failed: {s}"),
        }
    }
}

/// A failed load level with what was seen.
#[derive(Debug, Clone)]
pub struct LevelError {
    /// The cause.
    pub failure: LevelFailure,
    /// Statistics up to the failure.
    pub stats: LevelStats,
}

/// A method that minimises a model's energy at its current load factor,
/// starting from and overwriting `u`.
pub trait Minimizer {
    /// Short name, recorded with results (`"newton"`, `"fire"`).
    fn name(&self) -> &'static str;
    /// Minimise; on error `u` holds the last iterate.
    fn minimize(
        &mut self,
        model: &mut dyn EnergyModel,
        u: &mut [f64],
    ) -> Result<LevelStats, LevelError>;
}

/// The load path could not be completed; the converged steps are in the
/// [`PathResult`] it came with.
#[derive(Debug, Clone)]
pub struct SolveFailure {
    /// The 1-based output step that failed.
    pub step: usize,
    /// Number of output steps requested.
    pub steps: usize,
    /// Load factor the step aimed at.
    pub load_factor: f64,
    /// Last converged load factor.
    pub converged_load_factor: f64,
    /// Smallest load increment tried.
    pub smallest_increment: f64,
    /// What failed last, per method tried.
    pub causes: Vec<String>,
    /// Relative residual history of the last attempt.
    pub residual_history: Vec<f64>,
}

impl std::fmt::Display for SolveFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "solver failed at step {} of {} (load factor {:.6}; last converged {:.6}; smallest increment {:.3e}): {}; residual history [",
            self.step,
            self.steps,
            self.load_factor,
            self.converged_load_factor,
            self.smallest_increment,
            self.causes.join("; "),
        )?;
        for (k, r) in self.residual_history.iter().enumerate() {
            if k > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{r:.3e}")?;
        }
        write!(f, "]")
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(crate) fn converged_residual(rn: f64, scale: f64, floor: f64, tol: &Tolerances) -> bool {
    rn <= tol.residual_rel * scale || rn <= floor
}
