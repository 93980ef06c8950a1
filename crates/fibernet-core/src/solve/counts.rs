//! The solver's work as counts: one struct from a minimisation's level
//! ([`super::LevelStats::counts`]) through an output step
//! ([`super::stepping::StepRecord::counts`]) to a whole run (`fibernet
//! bench` sums the steps' counts).

use std::ops::AddAssign;

/// Counts of the solver's work, summed over a level, a step or a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Iterations (Newton, FIRE or flow steps), failed attempts included.
    pub iterations: usize,
    /// Factorisations of the tangent, failed attempts included.
    pub factorizations: usize,
    /// Factorisations that met an exactly zero pivot (a singular tangent).
    pub zero_pivots: usize,
    /// Newton iterations whose step came from Krylov iterations
    /// preconditioned with a held factor instead of a fresh factorisation.
    pub reused: usize,
    /// Krylov (preconditioned conjugate gradient) iterations.
    pub krylov_iterations: usize,
    /// Converged iterates accepted on the held factor of the iterate before
    /// (no factorisation of their own).
    pub held_acceptances: usize,
    /// Newton iterations on an indefinite tangent stepped with its own
    /// factor, negative pivots flipped (`L |D| L^T`).
    pub flipped_steps: usize,
    /// Newton iterations near convergence stepped with the held positive
    /// definite factor of an earlier iterate (chord steps).
    pub chord_steps: usize,
    /// Steps along a direction of negative curvature to leave a saddle.
    pub escapes: usize,
    /// Local solves of a concentrated residual (nonlinear elimination).
    pub local_solves: usize,
    /// Newton iterations of the local solves.
    pub local_iterations: usize,
    /// Factorisations of the local solves' small tangents.
    pub local_factorizations: usize,
    /// Sub-increments accepted (the stepping's levels; 0 within a level).
    pub levels: usize,
    /// Increments rejected and retried smaller.
    pub cuts: usize,
    /// Limit points crossed (each followed by a gradient flow).
    pub limit_points: usize,
    /// Steps of the gradient flows (limit points and unpredicted levels).
    pub flow_steps: usize,
    /// Sub-increments started from the quadratic predictor.
    pub quadratic_starts: usize,
    /// Evaluations of the whole model, by what they computed (a step's:
    /// every evaluation from its start to its end; local solves' restricted
    /// models are not counted).
    pub evaluations: crate::model::Evaluations,
}

impl Counts {
    /// Add the work of a minimisation, accepted or not: its iterations and
    /// factorisations (zero pivots included), its Krylov and local solves.
    pub fn add_work(&mut self, o: &Counts) {
        self.iterations += o.iterations;
        self.factorizations += o.factorizations;
        self.zero_pivots += o.zero_pivots;
        self.reused += o.reused;
        self.krylov_iterations += o.krylov_iterations;
        self.local_solves += o.local_solves;
        self.local_iterations += o.local_iterations;
        self.local_factorizations += o.local_factorizations;
    }

    /// Add what only an accepted level contributes: its acceptances on a
    /// held factor, flipped and chord steps and saddle escapes.
    pub fn add_accepted(&mut self, o: &Counts) {
        self.held_acceptances += o.held_acceptances;
        self.flipped_steps += o.flipped_steps;
        self.chord_steps += o.chord_steps;
        self.escapes += o.escapes;
    }
}

impl AddAssign<&Counts> for Counts {
    /// Every count summed (the steps of a run).
    fn add_assign(&mut self, o: &Counts) {
        self.add_work(o);
        self.add_accepted(o);
        self.levels += o.levels;
        self.cuts += o.cuts;
        self.limit_points += o.limit_points;
        self.flow_steps += o.flow_steps;
        self.quadratic_starts += o.quadratic_starts;
        self.evaluations += o.evaluations;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn work_and_acceptance_add_their_own_counts() {
        let level = Counts {
            iterations: 3,
            factorizations: 2,
            chord_steps: 1,
            escapes: 1,
            levels: 7,
            ..Counts::default()
        };
        let mut rejected = Counts::default();
        rejected.add_work(&level);
        assert_eq!((rejected.iterations, rejected.factorizations), (3, 2));
        assert_eq!(
            (rejected.chord_steps, rejected.escapes, rejected.levels),
            (0, 0, 0)
        );
        let mut accepted = rejected;
        accepted.add_accepted(&level);
        assert_eq!((accepted.chord_steps, accepted.escapes), (1, 1));
        let mut run = Counts::default();
        run += &level;
        run += &level;
        assert_eq!((run.iterations, run.levels, run.escapes), (6, 14, 2));
    }
}
