//! Minimisers of an [`EnergyModel`](crate::model::EnergyModel) and the load stepping around them.
//!
//! - [`linear`]: sparse `LDL^T` (with inertia) and `LL^T`, symbolic analysis reused,
//!   over two implementations: `block_ldlt` (node blocks, this crate's) and
//!   `faer_ldlt` (faer's);
//! - [`newton`]: Newton's method with line search, regularisation and escape
//!   from saddles; also the plain method without safeguards;
//! - [`relax`]: local Newton solves where the residual is concentrated
//!   (nonlinear elimination);
//! - [`fire`]: FIRE, an independent first-order minimiser;
//! - [`flow`]: gradient flow to rest (pseudo-transient continuation), the
//!   path's rule past a limit point;
//! - [`stepping`]: load factor from 0 to 1 on one quasi-static path, with
//!   sub-increments by a path-error estimate, limit points and fallback;
//! - [`floppy`]: unrestrained rigid-body modes, found before any solve;
//! - [`timing`]: wall time per phase (assembly, factorisation, solves, line search);
//! - [`counts`]: the solver's work as counts, from a level to a run.

mod block_ldlt;
pub mod counts;
mod curvature;
mod faer_ldlt;
pub mod fire;
pub mod floppy;
pub mod flow;
pub mod linear;
pub mod newton;
pub mod relax;
pub mod stepping;
pub mod timing;

pub use counts::Counts;
pub use fire::{Fire, FireOptions};
pub use flow::{Flow, FlowOptions};
pub use linear::Inertia;
pub use newton::{IndefiniteStep, Newton, NewtonOptions};
pub use relax::RelaxOptions;
pub use stepping::{
    equal_targets, solve_path, solve_path_at, LimitPoint, PathFollower, PathResult, StepOptions,
    StepRecord,
};
pub use timing::PhaseTimes;

use crate::model::EnergyModel;

/// Convergence tolerances of one load level.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    /// Relative residual: `|R| <= residual_rel * force_scale` (force scale: the
    /// norm of all internal forces, reactions included, plus applied loads).
    /// Default: `1e-9`.
    pub residual_rel: f64,
    /// Energy change: `|dU| <= energy_rel * max(|U|, floor)` (Newton: the
    /// Newton decrement `|R . du|`; FIRE: the change over one iteration).
    /// Default: `1e-12`.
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
    /// The work of the level: iterations, factorisations, Krylov and local
    /// solves, acceptances on a held factor, flipped and chord steps,
    /// saddle escapes.
    pub counts: Counts,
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
    /// Relative round-off level of the residual at the last iterate
    /// (`force_noise / force_scale`): the floor the stopping test allows.
    pub residual_floor: f64,
    /// Wall time by phase.
    pub time: PhaseTimes,
}

/// Why a factorisation or a linear solve failed.
#[derive(Debug, Clone, PartialEq)]
pub enum SingularCause {
    /// The symbolic analysis of the pattern failed (faer's reason).
    Symbolic(String),
    /// `LDL^T` met an exactly zero pivot at this column of the ordered matrix.
    ZeroPivot {
        /// Column of the ordered matrix.
        index: usize,
    },
    /// The tangent kept negative pivots up to the largest shift tried
    /// (how many: the attempt's [`Cause::negative_pivots`]).
    Indefinite {
        /// Largest shift `mu` tried.
        mu_max: f64,
    },
    /// The relative linear residual after refinement is too large.
    LinearResidual {
        /// `|K du + R| / |R|`.
        relative: f64,
    },
}

impl std::fmt::Display for SingularCause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SingularCause::Symbolic(r) => write!(f, "symbolic analysis failed: {r}"),
            SingularCause::ZeroPivot { index } => {
                write!(
                    f,
                    "LDL^T met an exactly zero pivot (column {index} after ordering)"
                )
            }
            SingularCause::Indefinite { mu_max } => write!(
                f,
                "tangent stays indefinite up to the shift mu = {mu_max:.1e}"
            ),
            SingularCause::LinearResidual { relative } => {
                write!(f, "linear residual {relative:.1e} after refinement")
            }
        }
    }
}

impl SingularCause {
    /// A short code for files (`symbolic`, `zero_pivot`, `indefinite`, `linear_residual`).
    pub fn code(&self) -> &'static str {
        match self {
            SingularCause::Symbolic(_) => "symbolic",
            SingularCause::ZeroPivot { .. } => "zero_pivot",
            SingularCause::Indefinite { .. } => "indefinite",
            SingularCause::LinearResidual { .. } => "linear_residual",
        }
    }

    /// The number that goes with the code: the pivot column, the largest
    /// shift or the linear residual (NaN for `symbolic`).
    pub fn detail(&self) -> f64 {
        match self {
            SingularCause::Symbolic(_) => f64::NAN,
            SingularCause::ZeroPivot { index } => *index as f64,
            SingularCause::Indefinite { mu_max } => *mu_max,
            SingularCause::LinearResidual { relative } => *relative,
        }
    }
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
    /// The time budget of the level (seconds) was used up (FIRE).
    TimeLimit {
        /// The budget, s.
        seconds: f64,
    },
    /// The iterate or the energy became non-finite, or the residual blew up.
    Diverged,
    /// The factorisation or the linear solve failed.
    Singular(SingularCause),
    /// An iterate moved farther from the start than the leash allows
    /// ([`Minimizer::set_leash`]: the corrector left the predicted branch).
    LeftBranch {
        /// The leash, um (largest nodal translation).
        radius_um: f64,
    },
    /// The level converged to a state the scene rejects as unphysical
    /// ([`crate::scene::Scene::check_state`]): why.
    Unphysical(String),
    /// The caller asked the path to stop after its last converged step
    /// (Ctrl-C in the Python package); not a failure of the solver.
    Interrupted,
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
            LevelFailure::TimeLimit { seconds } => {
                write!(f, "time budget of {seconds} s used up")
            }
            LevelFailure::Diverged => write!(f, "iteration diverged"),
            LevelFailure::Singular(s) => write!(f, "linear solve failed: {s}"),
            LevelFailure::LeftBranch { radius_um } => write!(
                f,
                "left the predicted branch (an iterate moved more than {radius_um:.3e} um from the prediction)"
            ),
            LevelFailure::Unphysical(why) => write!(f, "converged to an unphysical state: {why}"),
            LevelFailure::Interrupted => write!(f, "interrupted by the caller"),
        }
    }
}

impl LevelFailure {
    /// A short code for files (`non_positive_pivot`, `line_search_stalled`,
    /// `max_iterations`, `time_limit`, `diverged`, `left_branch`,
    /// `unphysical`, `interrupted`, or the code of the singular cause).
    pub fn code(&self) -> &'static str {
        match self {
            LevelFailure::NonPositivePivot => "non_positive_pivot",
            LevelFailure::LineSearchStalled => "line_search_stalled",
            LevelFailure::MaxIterations => "max_iterations",
            LevelFailure::TimeLimit { .. } => "time_limit",
            LevelFailure::Diverged => "diverged",
            LevelFailure::Unphysical(_) => "unphysical",
            LevelFailure::Singular(s) => s.code(),
            LevelFailure::LeftBranch { .. } => "left_branch",
            LevelFailure::Interrupted => "interrupted",
        }
    }
}

/// One failed attempt at a load level, as recorded in a [`SolveFailure`].
#[derive(Debug, Clone, PartialEq)]
pub struct Cause {
    /// Minimiser (`newton`, `fire`).
    pub method: String,
    /// What failed.
    pub failure: LevelFailure,
    /// Load factor the attempt aimed at.
    pub load_factor: f64,
    /// Whether the start was predicted (tangent or extrapolated) rather than the last state.
    pub extrapolated: bool,
    /// Iterations of the attempt.
    pub iterations: usize,
    /// Last relative residual of the attempt.
    pub residual: f64,
    /// Last energy change measure of the attempt (Newton decrement or FIRE's change), pN um.
    pub energy_change: f64,
    /// Most negative pivots met in the attempt.
    pub negative_pivots: usize,
}

impl std::fmt::Display for Cause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: {} (at load factor {:.6}{}, {} iterations, last residual {:.1e}",
            self.method,
            self.failure,
            self.load_factor,
            if self.extrapolated {
                ", predicted start"
            } else {
                ""
            },
            self.iterations,
            self.residual
        )?;
        if self.negative_pivots > 0 {
            write!(f, ", {} negative pivots", self.negative_pivots)?;
        }
        write!(f, ")")
    }
}

/// A failed load level with what was seen.
#[derive(Debug, Clone)]
pub struct LevelError {
    /// The cause.
    pub failure: LevelFailure,
    /// Statistics up to the failure (boxed: the error travels by value).
    pub stats: Box<LevelStats>,
}

impl LevelError {
    /// The failure `failure` with the statistics up to it.
    pub fn new(failure: LevelFailure, stats: LevelStats) -> Self {
        LevelError {
            failure,
            stats: Box::new(stats),
        }
    }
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

    /// Tangent predictor from the converged state `u_c` at load factor
    /// `lambda_c` to `lambda_t`: `u = u_c + du` with
    /// `K(u_c) du = -(dR/dlambda) (lambda_t - lambda_c)`, where this method
    /// holds or can make a positive definite factor of `K(u_c)`. Returns
    /// false (and leaves `u` unspecified) where it cannot; the model's load
    /// factor is `lambda_t` on return. Work done is added to `stats`.
    fn predict(
        &mut self,
        model: &mut dyn EnergyModel,
        u_c: &[f64],
        lambda_c: f64,
        lambda_t: f64,
        u: &mut [f64],
        stats: &mut LevelStats,
    ) -> bool {
        let _ = (u_c, lambda_c, u, stats);
        model.set_load_factor(lambda_t);
        false
    }

    /// Leash the next minimisations: where the method can check it cheaply,
    /// it stops with [`LevelFailure::LeftBranch`] once an iterate is farther
    /// than `radius_um` (largest nodal translation) from its start. The
    /// load stepping sets it to the path error a corrector may reach and
    /// still be accepted, so that a corrector jumping to another branch
    /// stops early. `None`: no leash (the default; FIRE ignores it).
    fn set_leash(&mut self, radius_um: Option<f64>) {
        let _ = radius_um;
    }

    /// The state of the last minimisation was not taken (the load stepping
    /// rejected it): drop whatever is held from it (Newton's factor at it,
    /// which a tangent predictor would otherwise reuse at another state).
    fn forget_state(&mut self) {}
}

/// The load path could not be completed; the converged steps are in the
/// [`PathResult`] it came with.
#[derive(Debug, Clone, PartialEq)]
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
    /// The failed attempts at the last load level, in order.
    pub causes: Vec<Cause>,
    /// Relative residual history of the last attempt.
    pub residual_history: Vec<f64>,
}

/// Entries of a residual history shown at each end in a failure's message.
const HISTORY_SHOWN: usize = 10;

impl std::fmt::Display for SolveFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self
            .causes
            .iter()
            .any(|c| c.failure == LevelFailure::Interrupted)
        {
            return write!(
                f,
                "interrupted by the caller before step {} of {} (load factor {:.6}; last converged {:.6})",
                self.step, self.steps, self.load_factor, self.converged_load_factor
            );
        }
        let smallest = if self.smallest_increment.is_finite() {
            format!("; smallest increment {:.3e}", self.smallest_increment)
        } else {
            String::new()
        };
        write!(
            f,
            "solver failed at step {} of {} (load factor {:.6}; last converged {:.6}{smallest}): {}; residual history [",
            self.step,
            self.steps,
            self.load_factor,
            self.converged_load_factor,
            self.causes
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join("; "),
        )?;
        // A long history (a flow's thousands of iterations) is shown by its
        // first and last entries; the result file's failure group keeps it
        // whole.
        let h = &self.residual_history;
        let shown: Vec<String> = if h.len() > 2 * HISTORY_SHOWN {
            h[..HISTORY_SHOWN]
                .iter()
                .map(|r| format!("{r:.3e}"))
                .chain(std::iter::once(format!(
                    "... {} more ...",
                    h.len() - 2 * HISTORY_SHOWN
                )))
                .chain(
                    h[h.len() - HISTORY_SHOWN..]
                        .iter()
                        .map(|r| format!("{r:.3e}")),
                )
                .collect()
        } else {
            h.iter().map(|r| format!("{r:.3e}")).collect()
        };
        write!(f, "{}]", shown.join(", "))
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(crate) fn converged_residual(rn: f64, scale: f64, floor: f64, tol: &Tolerances) -> bool {
    rn <= tol.residual_rel * scale || rn <= floor
}

#[cfg(test)]
mod tests {
    use super::*;

    fn failure(n: usize) -> SolveFailure {
        SolveFailure {
            step: 2,
            steps: 4,
            load_factor: 0.5,
            converged_load_factor: 0.25,
            smallest_increment: f64::INFINITY,
            causes: Vec::new(),
            residual_history: (0..n).map(|k| k as f64).collect(),
        }
    }

    #[test]
    fn a_long_residual_history_is_shown_by_its_ends() {
        let short = failure(20).to_string();
        assert!(
            short.contains("1.900e1]") && !short.contains("more"),
            "{short}"
        );
        let long = failure(5000).to_string();
        assert!(
            long.contains("9.000e0, ... 4980 more ..., 4.990e3"),
            "{long}"
        );
        assert!(long.ends_with("4.999e3]") && long.len() < 400, "{long}");
    }
}
