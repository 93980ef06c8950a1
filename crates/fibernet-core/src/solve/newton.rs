//! Newton's method for one load level, with and without safeguards.
//!
//! Iteration: `K du = -R`, `u <- u + a du`. Safeguards (all on by default,
//! each can be switched off; with all off this is the plain method):
//! - the tangent is factored as `LDL^T`; where it has negative pivots the
//!   step `K du = -R` is no descent direction. Before the residual has
//!   converged the step is taken with the same factor, its negative pivots
//!   replaced: `L |D|_f L^T du = -R` with `d_j -> max(|d_j|, f |K_jj|)`,
//!   `f = flip_floor` (`indefinite_step = Flip`, the default; the modified
//!   factorisation of Cheng and Higham, SIAM J. Matrix Anal. Appl. 19,
//!   1998, with `1 x 1` pivots and no pivoting). That matrix is positive
//!   definite and differs from `K` by a term whose rank is the number of
//!   negative pivots (a few buckling fibers): the step is Newton's away from
//!   them and a diagonally scaled descent step along them, at no
//!   factorisation beyond the tangent's. The floor matters: with `f = 0`
//!   tiny pivots gave long steps along the unstable modes that reached
//!   other equilibrium branches (two AR 16 cells past 65 %: 0.9 % higher
//!   energy) and more iterations; with `f = 1` every step's energy equalled
//!   the shifted path's to 1e-14 with 364 factorisations instead of 533
//!   (docs/history/benchmarks-log.md). Where its line search stalls, always at a converged
//!   residual (saddles below), and for the rest of a level once it has left
//!   a saddle (floored steps along the tiny negative curvature of a limit
//!   point move too little, and a snap-through arch test crept back to its
//!   saddle for 45 iterations), `K + mu D` (`D = diag |K_ii|`) is
//!   factored instead with `mu` raised tenfold from `mu0` until no pivot is
//!   negative (a Levenberg-Marquardt / trust-region style shift;
//!   `indefinite_step = Shift` uses it at every indefinite iterate, one
//!   factorisation per `mu` tried);
//! - backtracking line search on the energy: `a` halves until the Armijo
//!   condition `U(u + a du) <= U(u) + c a R.du` holds (plus a round-off
//!   allowance of `1e-12 |U|`, without which the test fails at convergence
//!   from cancellation alone). It runs as a watchdog (non-monotone) search
//!   (Chamberlain, Powell, Lemarechal and Pedersen, Math. Prog. Study 16,
//!   1982): where the tangent is positive definite up to `watchdog` full
//!   steps may be taken without energy decrease; if the energy has not fallen
//!   below that of the last monotone point by then, the iteration returns
//!   there and backtracks. Slender beams need this: a full Newton step moves
//!   nodes along the rotation of their beams and overstretches them, so a
//!   strictly monotone search takes tiny steps (measured: 160 instead of 6
//!   iterations for an elastica load step), while the next full step removes
//!   the stretch;
//! - escape from saddles: a state with a converged residual whose tangent
//!   still has negative pivots is an unstable equilibrium (a perfect column
//!   past its buckling load); a direction `w` of negative curvature is found
//!   by inverse iteration with the shifted factor, `w <- (K + mu D)^-1 D w`,
//!   and the energy is decreased along it before Newton resumes;
//! - reuse of a held factorisation (off by default; measured slower on the
//!   networks of docs/history/benchmarks-log.md, where a triangular solve costs a fifth to a
//!   third of a factorisation and 7-16 Krylov iterations were needed): while the residual has not converged,
//!   the step `K du = -R` is first sought by conjugate gradients on the
//!   current tangent preconditioned with the last factor that had no negative
//!   pivot (`M = L D L^T` of an earlier tangent, of this level or the one
//!   before); it stops at `|K du + R| <= krylov_tolerance |R|`. Negative
//!   curvature (`p . K p <= 0`) or `krylov_max_iterations` without
//!   convergence fall back to a fresh factorisation. The iterate whose
//!   residual has converged is always factored afresh: its Newton decrement
//!   decides acceptance and its pivots give the inertia of the accepted
//!   state, so a smooth level costs one factorisation.
//!
//! - acceptance on the held factor: after a full step from an iterate whose
//!   tangent was positive definite and whose relative residual was already at
//!   most `inertia_residual` (1e-3), the next iterate is first evaluated
//!   without its tangent; if its residual has converged, the Newton
//!   decrement `|R . M^-1 R|` with the held factor `M` decides acceptance
//!   and the accepted state `u - M^-1 R` takes that factor's inertia (no
//!   negative pivot), saving the factorisation that would only confirm
//!   convergence. As with a fresh factor, the inertia belongs to a state a
//!   few corrections away (at most `2 + chord_steps`), the first of them of
//!   residual below `inertia_residual` of the force scale, each later one at
//!   least tenfold smaller. Otherwise the tangent is assembled and factored
//!   as usual;
//! - chord steps: where such an iterate has not converged yet but its
//!   residual fell at least tenfold over the last step (Newton's quadratic
//!   phase, where the tangent changes little from one iterate to the next),
//!   it is stepped with the held factor, `u <- u - M^-1 R` (the chord or
//!   simplified Newton method; Deuflhard, Newton Methods for Nonlinear
//!   Problems, Springer 2004, ch. 2.1.4), taken in full where it satisfies
//!   the Armijo condition, at most `chord_steps` (2) times per level; the
//!   iterate after it is again tried for acceptance on the held factor. A
//!   chord step converges linearly at the rate `|I - M^-1 K|`, which is small
//!   where the held factor belongs to an iterate of residual 1e-3 or below;
//!   where it is not (the tenfold drop fails), the tangent is factored.
//!
//! - local solves of a concentrated residual (nonlinear elimination,
//!   [`super::relax`]): at a watchdog point whose residual is above
//!   `relax.above_rel`, the few DOFs that carry most of `|R|^2` and the rings
//!   around them are first relaxed by a Newton solve of their own, the
//!   others held, and the tangent is assembled at the relaxed state.
//!
//! Plain Newton ([`NewtonOptions::plain`]) uses Cholesky `LL^T` and full
//! steps and fails on the first non-positive pivot.
//!
//! Convergence: `|R| <= residual_rel * force_scale` (or below the model's
//! force floor) and the Newton decrement `|R . du|` below `energy_rel * |U|`.

use std::time::Instant;

use super::linear::{norm, SparseSolver};
use super::relax::{self, Graph, RelaxOptions};
use super::timing::lap;
use super::{
    converged_residual, dot, LevelError, LevelFailure, LevelStats, Minimizer, SingularCause,
    Tolerances,
};
use crate::error::CoreError;
use crate::model::EnergyModel;

/// Options of [`Newton`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NewtonOptions {
    /// Convergence tolerances.
    pub tolerances: Tolerances,
    /// Iteration limit per level.
    /// Default: `50`.
    pub max_iterations: usize,
    /// Backtracking line search on the energy.
    /// Default: `true`.
    pub line_search: bool,
    /// `LDL^T` with inertia and the `K + mu D` shift (else plain `LL^T`).
    /// Default: `true`.
    pub regularize: bool,
    /// Full steps allowed without energy decrease before backtracking (0: monotone).
    /// Default: `4`.
    pub watchdog: usize,
    /// Leave saddles along negative curvature.
    /// Default: `true`.
    pub escape_saddles: bool,
    /// First shift tried.
    /// Default: `1e-6`.
    pub mu0: f64,
    /// Largest shift before giving up.
    /// Default: `1e8`.
    pub mu_max: f64,
    /// Seek steps by Krylov iterations preconditioned with a held stable
    /// factor before factoring afresh.
    /// Default: `false`.
    pub reuse_factor: bool,
    /// Krylov iterations per Newton iteration before a fresh factorisation.
    /// Default: `20`.
    pub krylov_max_iterations: usize,
    /// Relative linear residual of a Krylov step, `|K du + R| / |R|`.
    /// Default: `1e-10`.
    pub krylov_tolerance: f64,
    /// An iterate whose residual has converged is accepted on the held
    /// factor, without a factorisation of its own, when that factor is
    /// positive definite, belongs to an iterate at most `1 + chord_steps`
    /// corrections before, and that iterate's relative residual was at most
    /// this (0: always factor the converged iterate afresh).
    /// Default: `1e-3`.
    pub inertia_residual: f64,
    /// Chord steps per level: an iterate after a full step from such a held
    /// factor, whose residual has not converged but fell at least tenfold
    /// over the last step, is stepped with the held factor instead of a
    /// fresh one (0: never).
    /// Default: `2`.
    pub chord_steps: usize,
    /// The step where the tangent has negative pivots and the residual has
    /// not converged.
    /// Default: `"flip"`.
    pub indefinite_step: IndefiniteStep,
    /// With [`IndefiniteStep::Flip`], a negative pivot `d_j` becomes
    /// `max(|d_j|, flip_floor |K_jj|)`: along the unstable modes the step is
    /// then no longer than a diagonally scaled gradient step (1: measured to
    /// follow the shifted steps' path; 0 flips only, and tiny pivots give
    /// long steps that reached other branches).
    /// Default: `1.0`.
    pub flip_floor: f64,
    /// Local solves of a concentrated residual before a global
    /// factorisation (nonlinear elimination, [`super::relax`]).
    pub relax: RelaxOptions,
}

/// The Newton step on an indefinite tangent (before convergence).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IndefiniteStep {
    /// `L |D| L^T du = -R` with the tangent's own factor, its negative pivots
    /// flipped (one factorisation; the shift where its line search stalls).
    #[default]
    Flip,
    /// `(K + mu D) du = -R` with the smallest tried `mu` that leaves no
    /// negative pivot (a factorisation per `mu` tried).
    Shift,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tolerances: Tolerances::default(),
            max_iterations: 50,
            line_search: true,
            watchdog: 4,
            regularize: true,
            escape_saddles: true,
            mu0: 1e-6,
            mu_max: 1e8,
            reuse_factor: false,
            krylov_max_iterations: 20,
            krylov_tolerance: 1e-10,
            inertia_residual: 1e-3,
            chord_steps: 2,
            indefinite_step: IndefiniteStep::Flip,
            flip_floor: 1.0,
            relax: RelaxOptions::default(),
        }
    }
}

impl NewtonOptions {
    /// Newton without any safeguard: Cholesky, full steps, no escapes.
    pub fn plain() -> Self {
        NewtonOptions {
            line_search: false,
            regularize: false,
            escape_saddles: false,
            reuse_factor: false,
            inertia_residual: 0.0,
            chord_steps: 0,
            indefinite_step: IndefiniteStep::Shift,
            relax: RelaxOptions {
                enabled: false,
                ..RelaxOptions::default()
            },
            ..Default::default()
        }
    }
}

/// Newton's method; holds the symbolic factorisation of the model it first met.
#[derive(Debug)]
pub struct Newton {
    /// Options.
    pub options: NewtonOptions,
    solver: Option<SparseSolver>,
    g: Vec<f64>,
    h: Vec<f64>,
    du: Vec<f64>,
    rhs: Vec<f64>,
    trial: Vec<f64>,
    last_mu: f64,
    /// The held factor had no negative pivot (a valid preconditioner).
    stable_factor: bool,
    /// The held factor is the positive definite tangent of the state the
    /// last level accepted (within one or two Newton corrections).
    factor_at_solution: bool,
    cg: [Vec<f64>; 4],
    /// The tangent's graph (for the local solves), built on first use.
    graph: Option<Graph>,
    inside: Vec<bool>,
    /// The leash of [`Minimizer::set_leash`], um, the start it is measured
    /// from and which unknowns are translations.
    leash: Option<f64>,
    leash_start: Vec<f64>,
    translation: Vec<bool>,
}

impl Newton {
    /// A Newton minimiser with these options.
    pub fn new(options: NewtonOptions) -> Self {
        Newton {
            options,
            solver: None,
            g: Vec::new(),
            h: Vec::new(),
            du: Vec::new(),
            rhs: Vec::new(),
            trial: Vec::new(),
            last_mu: 0.0,
            stable_factor: false,
            factor_at_solution: false,
            cg: Default::default(),
            graph: None,
            inside: Vec::new(),
            leash: None,
            leash_start: Vec::new(),
            translation: Vec::new(),
        }
    }

    /// True when `u` is farther from the leash's start than it allows.
    fn off_leash(&self, u: &[f64]) -> Option<f64> {
        let radius = self.leash?;
        let far = u
            .iter()
            .zip(&self.leash_start)
            .zip(&self.translation)
            .any(|((a, b), &t)| t && (a - b).abs() > radius);
        far.then_some(radius)
    }

    fn prepare(&mut self, model: &dyn EnergyModel) -> Result<(), LevelFailure> {
        let n = model.n_free();
        let nnz = model.pattern().nnz();
        let fresh = match &self.solver {
            Some(s) => !s.matches(model.pattern()),
            None => true,
        };
        if fresh {
            self.stable_factor = false;
            self.graph = None;
            self.solver = Some(SparseSolver::new(model.pattern()).map_err(|e| match e {
                CoreError::Singular(c) => LevelFailure::Singular(c),
                other => LevelFailure::Singular(SingularCause::Symbolic(other.to_string())),
            })?);
        }
        self.g.resize(n, 0.0);
        self.h.resize(nnz, 0.0);
        self.du.resize(n, 0.0);
        self.rhs.resize(n, 0.0);
        self.trial.resize(n, 0.0);
        for v in &mut self.cg {
            v.resize(n, 0.0);
        }
        Ok(())
    }

    /// Solve `K du = rhs` (`K`: the tangent in `self.h`) by conjugate
    /// gradients preconditioned with the held factor. `Some(iterations)` on
    /// convergence; `None` on negative curvature or at the iteration limit.
    fn krylov(&mut self, model: &dyn EnergyModel) -> Option<usize> {
        let pat = model.pattern();
        let Newton {
            options,
            solver,
            h,
            du,
            rhs,
            cg,
            ..
        } = self;
        let solver = solver.as_mut()?;
        if !solver.holds_factor() {
            return None;
        }
        let [r, z, p, kp] = cg;
        let bn = norm(rhs);
        du.iter_mut().for_each(|v| *v = 0.0);
        if bn == 0.0 {
            return Some(0);
        }
        r.copy_from_slice(rhs);
        z.copy_from_slice(r);
        solver.apply_inverse(z);
        p.copy_from_slice(z);
        let mut rz = dot(r, z);
        for k in 1..=options.krylov_max_iterations {
            pat.sym_mul(h, p, kp);
            let pkp = dot(p, kp);
            if !(pkp > 0.0 && rz > 0.0 && rz.is_finite()) {
                return None;
            }
            let a = rz / pkp;
            for i in 0..du.len() {
                du[i] += a * p[i];
                r[i] -= a * kp[i];
            }
            if norm(r) <= options.krylov_tolerance * bn {
                return Some(k);
            }
            z.copy_from_slice(r);
            solver.apply_inverse(z);
            let rz_new = dot(r, z);
            let beta = rz_new / rz;
            for i in 0..p.len() {
                p[i] = z[i] + beta * p[i];
            }
            rz = rz_new;
        }
        None
    }

    /// The step `du = M^-1 (-R)` into `self.du` with the held factor `M`
    /// (residual in `self.g`, its negative in `self.rhs`): the slope `R . du`
    /// where the solve's relative residual is below 1e-6, else `None`.
    fn held_step(&mut self, stats: &mut LevelStats) -> Option<f64> {
        let t = Instant::now();
        let solver = self.solver.as_mut().expect("a held factor");
        let lin = solver.solve(&self.rhs, &mut self.du);
        lap(&mut stats.time.solve_s, t);
        (lin < 1e-6).then(|| dot(&self.g, &self.du))
    }

    /// Accept `u` (residual in `self.g`, its negative in `self.rhs`) on the
    /// held positive definite factor `M`: `du = M^-1 (-R)`, accepted when
    /// the decrement `|R . du|` is within the energy tolerance.
    fn accept_on_held(&mut self, u: &mut [f64], escale: f64, stats: &mut LevelStats) -> bool {
        let tol = self.options.tolerances.energy_rel * escale;
        let Some(slope) = self
            .held_step(stats)
            .filter(|&slope| slope <= 0.0 && slope.abs() <= tol)
        else {
            return false;
        };
        for (ui, d) in u.iter_mut().zip(&self.du) {
            *ui += d;
        }
        stats.energy_change = slope.abs();
        stats.final_negative_pivots = 0;
        stats.counts.held_acceptances += 1;
        true
    }

    /// A chord step from `u` (energy `e`, residual in `self.g`, its negative
    /// in `self.rhs`) with the held positive definite factor `M`:
    /// `u <- u - M^-1 R`, taken when it satisfies the Armijo condition (the
    /// new energy returned; `u` is a watchdog point here, so the step is
    /// monotone); `None` and `u` unchanged otherwise.
    fn chord(
        &mut self,
        model: &mut dyn EnergyModel,
        u: &mut [f64],
        e: f64,
        stats: &mut LevelStats,
    ) -> Option<f64> {
        let slope = self.held_step(stats).filter(|&slope| slope < 0.0)?;
        let t = Instant::now();
        for (x, (ui, d)) in self.trial.iter_mut().zip(u.iter().zip(&self.du)) {
            *x = ui + d;
        }
        let e_full = model.energy(&self.trial);
        lap(&mut stats.time.line_search_s, t);
        if !armijo(e_full, e, slope) {
            return None;
        }
        u.copy_from_slice(&self.trial);
        stats.counts.chord_steps += 1;
        Some(e_full)
    }

    /// The tangent predictor's step into `self.du`: `K(u_c) du = -(dR/dlambda) dl`,
    /// `dR/dlambda` by a forward difference over `1e-6 dl` (the residual is
    /// smooth in the prescribed displacements and linear in the loads; over
    /// `1e-3 dl` the difference's own error, first order in its step, raised
    /// the predicted residual of an AR 4 scene from 1.3e-2 to 1.8e-2). The
    /// factor is the held one where it belongs to `u_c` (the last level's
    /// accepted state), else `K(u_c)` is factored; false where that tangent
    /// is not positive definite.
    fn tangent_step(
        &mut self,
        model: &mut dyn EnergyModel,
        u_c: &[f64],
        lambda_c: f64,
        dl: f64,
        stats: &mut LevelStats,
    ) -> bool {
        let t = Instant::now();
        model.set_load_factor(lambda_c);
        let held = self.factor_at_solution
            && self.stable_factor
            && self.solver.as_ref().is_some_and(|s| s.holds_factor());
        if held {
            model.gradient(u_c, &mut self.g);
        } else {
            model.hessian(u_c, &mut self.g, &mut self.h);
        }
        let h = 1e-6 * dl;
        model.set_load_factor(lambda_c + h);
        model.gradient(u_c, &mut self.rhs);
        lap(&mut stats.time.assembly_s, t);
        for (r, g) in self.rhs.iter_mut().zip(&self.g) {
            *r = -g - (*r - g) / h * dl;
        }
        if !held {
            let t = Instant::now();
            let factored = self.factor_unshifted(stats);
            stats.counts.factorizations += 1;
            lap(&mut stats.time.factorization_s, t);
            match factored {
                Ok(0) => self.stable_factor = true,
                _ => {
                    self.stable_factor = false;
                    return false;
                }
            }
        }
        self.factor_at_solution = false;
        let lin = super::timing::timed_solve(
            self.solver.as_mut().expect("prepared"),
            &self.rhs,
            &mut self.du,
            &mut stats.time.solve_s,
        );
        lin < 1e-6 && self.du.iter().all(|v| v.is_finite())
    }

    /// A local solve where the residual in `self.g` (relative `rel`) is
    /// concentrated; true when `u` moved.
    fn relax_here(
        &mut self,
        model: &dyn EnergyModel,
        u: &mut [f64],
        rel: f64,
        stats: &mut LevelStats,
    ) -> bool {
        let o = self.options.relax;
        if !(rel > o.above_rel && rel.is_finite()) {
            return false;
        }
        let t = Instant::now();
        let Some(seeds) = relax::seeds(&self.g, o.share, o.max_seeds) else {
            stats.time.local_s += t.elapsed().as_secs_f64();
            return false;
        };
        let graph = self
            .graph
            .get_or_insert_with(|| Graph::new(model.pattern()));
        self.inside.resize(u.len(), false);
        let cap = ((o.max_unknowns_share * u.len() as f64) as usize).max(1);
        relax::grow(graph, &seeds, o.hops, cap, &mut self.inside);
        stats.time.local_s += t.elapsed().as_secs_f64();
        relax::relax(
            model,
            u,
            &self.inside,
            &self.options,
            o.max_iterations,
            stats,
        )
        .is_some()
    }

    /// Number of stored values of the Cholesky factor (after the first level).
    pub fn factor_nnz(&self) -> Option<usize> {
        self.solver.as_ref().map(|s| s.factor_nnz())
    }

    /// Factor the tangent in `self.h`; returns the unshifted number of
    /// negative pivots and whether the held factor is the flipped-pivot one
    /// (asked for by `flip`; otherwise an indefinite tangent leaves the
    /// shifted factor held). An exactly zero pivot (a singular
    /// tangent, whose inertia `LDL^T` cannot give) is met by refactoring
    /// `K + mu D` with `mu = 1e-13`: that shift turns zero eigenvalues
    /// positive and leaves every negative one negative, so its negative
    /// pivots are those of `K`.
    fn factor(
        &mut self,
        stats: &mut LevelStats,
        flip: bool,
    ) -> Result<(usize, bool), LevelFailure> {
        let solver = self.solver.as_mut().expect("prepared");
        if !self.options.regularize {
            stats.counts.factorizations += 1;
            return if solver.factor_llt(&self.h) {
                Ok((0, false))
            } else {
                Err(LevelFailure::NonPositivePivot)
            };
        }
        stats.counts.factorizations += 1;
        let negative = self.factor_unshifted(stats)?;
        if negative == 0 {
            self.last_mu = 0.0;
            return Ok((0, false));
        }
        stats.negative_pivots = stats.negative_pivots.max(negative);
        let solver = self.solver.as_mut().expect("prepared");
        if flip {
            solver.flip_negative_pivots(self.options.flip_floor);
            stats.counts.flipped_steps += 1;
            return Ok((negative, true));
        }
        let mut mu = if self.last_mu > 0.0 {
            (self.last_mu * 0.1).max(self.options.mu0)
        } else {
            self.options.mu0
        };
        loop {
            stats.counts.factorizations += 1;
            let ok = solver
                .factor_ldlt(&self.h, mu)
                .map(|i| i.negative == 0 && i.zero == 0)
                .unwrap_or(false);
            if ok {
                self.last_mu = mu;
                return Ok((negative, false));
            }
            mu *= 10.0;
            if mu > self.options.mu_max {
                return Err(LevelFailure::Singular(SingularCause::Indefinite {
                    mu_max: self.options.mu_max,
                }));
            }
        }
    }

    /// `LDL^T` of the tangent without a shift (or with the zero-pivot
    /// shift): the negative pivots.
    fn factor_unshifted(&mut self, stats: &mut LevelStats) -> Result<usize, LevelFailure> {
        const ZERO_PIVOT_SHIFT: f64 = 1e-13;
        let solver = self.solver.as_mut().expect("prepared");
        match solver.factor_ldlt(&self.h, 0.0) {
            Ok(i) => Ok(i.negative),
            Err(SingularCause::ZeroPivot { .. }) => {
                stats.counts.factorizations += 1;
                stats.counts.zero_pivots += 1;
                let i = solver
                    .factor_ldlt(&self.h, ZERO_PIVOT_SHIFT)
                    .map_err(LevelFailure::Singular)?;
                Ok(i.negative)
            }
            Err(c) => Err(LevelFailure::Singular(c)),
        }
    }

    /// Decrease the energy along `w` (either sign) from `u`; true on success.
    fn escape(&mut self, model: &mut dyn EnergyModel, u: &mut [f64], e0: f64, w: &[f64]) -> bool {
        let n = u.len();
        let wmax = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if wmax == 0.0 {
            return false;
        }
        let sign = if dot(&self.g, w) > 0.0 { -1.0 } else { 1.0 };
        let base = sign * 1e-3 * model.length_scale() / wmax;
        let mut best = (0.0, e0);
        let mut a = base;
        for _ in 0..40 {
            for i in 0..n {
                self.trial[i] = u[i] + a * w[i];
            }
            let e = model.energy(&self.trial);
            if e.is_finite() && e < best.1 {
                best = (a, e);
                a *= 2.0;
            } else if best.0 != 0.0 {
                break;
            } else {
                a *= 0.25;
            }
        }
        if best.0 == 0.0 {
            return false;
        }
        for i in 0..n {
            u[i] += best.0 * w[i];
        }
        true
    }
}

impl Minimizer for Newton {
    fn name(&self) -> &'static str {
        "newton"
    }

    fn minimize(
        &mut self,
        model: &mut dyn EnergyModel,
        u: &mut [f64],
    ) -> Result<LevelStats, LevelError> {
        let mut stats = LevelStats::default();
        let fail = |failure: LevelFailure, stats: LevelStats| Err(LevelError::new(failure, stats));
        self.factor_at_solution = false;
        if let Err(f) = self.prepare(model) {
            return fail(f, stats);
        }
        let opts = self.options;
        let tol = opts.tolerances;
        let floor = model.force_floor();
        let n = u.len();
        let mut first_rn = None;
        if self.leash.is_some() {
            self.leash_start.clear();
            self.leash_start.extend_from_slice(u);
            self.translation.resize(n, true);
            model.translations(&mut self.translation);
        }
        // Watchdog: the last point reached by a monotone (Armijo) step.
        let mut watch_u = u.to_vec();
        let mut watch_e = f64::INFINITY;
        let mut relaxed = 0usize;
        let mut must_backtrack = false;
        // The held factor may accept this iterate (see the module docs).
        let mut held_accepts = false;
        // The last fresh factor qualifies once a full step is taken from it.
        let mut held_qualifies = false;
        // Chord steps taken with the held factor, and the last residual.
        let mut chords = 0usize;
        let mut last_rn = f64::INFINITY;
        // A flipped-pivot step whose line search stalled: this iterate is
        // stepped with the shifted factor instead.
        let mut shift_here = false;
        for it in 0..=opts.max_iterations {
            // At a watchdog point, a concentrated residual is first
            // eliminated locally (the relaxed state's energy is lower); the
            // gradient decides, the tangent is assembled after.
            let may_relax = opts.relax.enabled
                && model.can_restrict()
                && !held_accepts
                && relaxed == 0
                && !must_backtrack
                && stats.counts.local_solves < opts.relax.max_per_level;
            let t = Instant::now();
            let mut ev = if held_accepts || may_relax {
                model.gradient(u, &mut self.g)
            } else {
                model.hessian(u, &mut self.g, &mut self.h)
            };
            lap(&mut stats.time.assembly_s, t);
            if may_relax {
                let rel = norm(&self.g) / ev.force_scale.max(floor);
                let moved = self.relax_here(model, u, rel, &mut stats);
                let t = Instant::now();
                ev = model.hessian(u, &mut self.g, &mut self.h);
                lap(&mut stats.time.assembly_s, t);
                if moved {
                    watch_u.copy_from_slice(u);
                    watch_e = f64::INFINITY;
                }
            }
            let rn = norm(&self.g);
            if !(rn.is_finite() && ev.energy.is_finite()) {
                return fail(LevelFailure::Diverged, stats);
            }
            let scale = ev.force_scale.max(floor);
            stats.residual_history.push(rn / scale);
            stats.energy = ev.energy;
            stats.residual = rn / scale;
            stats.residual_floor = ev.force_noise / scale;
            stats.counts.iterations = it;
            let r0 = *first_rn.get_or_insert(rn);
            if rn > 1e8 * r0.max(floor) {
                return fail(LevelFailure::Diverged, stats);
            }
            if it == opts.max_iterations {
                return fail(LevelFailure::MaxIterations, stats);
            }
            if let Some(radius_um) = self.off_leash(u) {
                return fail(LevelFailure::LeftBranch { radius_um }, stats);
            }
            let res_ok = converged_residual(rn, scale, floor.max(ev.force_noise), &tol);
            if rn == 0.0 {
                return Ok(stats);
            }
            for i in 0..n {
                self.rhs[i] = -self.g[i];
            }
            let escale = ev.energy.abs().max(floor * model.length_scale());
            let rn_before = std::mem::replace(&mut last_rn, rn);
            if std::mem::take(&mut held_accepts) {
                if res_ok && self.accept_on_held(u, escale, &mut stats) {
                    self.factor_at_solution = true;
                    return Ok(stats);
                }
                if !res_ok && chords < opts.chord_steps && rn <= 0.1 * rn_before {
                    if let Some(e) = self.chord(model, u, ev.energy, &mut stats) {
                        chords += 1;
                        held_accepts = true;
                        watch_e = e;
                        watch_u.copy_from_slice(u);
                        continue;
                    }
                }
                let t = Instant::now();
                model.hessian(u, &mut self.g, &mut self.h);
                lap(&mut stats.time.assembly_s, t);
            }
            // A converged residual is factored afresh (decrement and inertia).
            let mut reused = false;
            let mut flipped = false;
            if opts.reuse_factor && opts.regularize && self.stable_factor && !res_ok {
                let t = Instant::now();
                if let Some(k) = self.krylov(model) {
                    reused = true;
                    stats.counts.reused += 1;
                    stats.counts.krylov_iterations += k;
                }
                lap(&mut stats.time.solve_s, t);
            }
            let negative = if reused {
                0
            } else {
                let t = Instant::now();
                let shift_asked = std::mem::take(&mut shift_here);
                let flip = !res_ok
                    && !shift_asked
                    && opts.indefinite_step == IndefiniteStep::Flip
                    && stats.counts.escapes == 0;
                let factored = self.factor(&mut stats, flip);
                lap(&mut stats.time.factorization_s, t);
                let negative = match factored {
                    Ok((negative, f)) => {
                        flipped = f;
                        negative
                    }
                    Err(f) => return fail(f, stats),
                };
                self.stable_factor = negative == 0;
                held_qualifies =
                    negative == 0 && opts.regularize && rn <= opts.inertia_residual * scale;
                stats.negative_pivots = stats.negative_pivots.max(negative);
                let t = Instant::now();
                let solver = self.solver.as_mut().expect("prepared");
                if flipped {
                    solver.solve_unrefined(&self.rhs, &mut self.du);
                    lap(&mut stats.time.solve_s, t);
                    if !self.du.iter().all(|v| v.is_finite()) {
                        // No usable flipped step: this iterate is shifted instead.
                        shift_here = true;
                        continue;
                    }
                    negative
                } else {
                    let lin = solver.solve(&self.rhs, &mut self.du);
                    lap(&mut stats.time.solve_s, t);
                    if lin.is_nan() || lin >= 1e-6 {
                        return fail(
                            LevelFailure::Singular(SingularCause::LinearResidual { relative: lin }),
                            stats,
                        );
                    }
                    negative
                }
            };
            let slope = dot(&self.g, &self.du);
            stats.energy_change = slope.abs();
            if res_ok && !reused && slope.abs() <= tol.energy_rel * escale {
                if negative > 0 && opts.escape_saddles && stats.counts.escapes < 8 {
                    // Converged onto a saddle: leave it along negative curvature.
                    let t = Instant::now();
                    let w = super::curvature::negative_curvature(
                        self.solver.as_mut().expect("prepared"),
                        model.pattern(),
                        &self.h,
                    );
                    lap(&mut stats.time.solve_s, t);
                    if let Some(w) = w {
                        let t = Instant::now();
                        let left = self.escape(model, u, ev.energy, &w);
                        lap(&mut stats.time.line_search_s, t);
                        if left {
                            self.stable_factor = false;
                            stats.counts.escapes += 1;
                            continue;
                        }
                    }
                }
                for i in 0..n {
                    u[i] += self.du[i];
                }
                stats.final_negative_pivots = negative;
                self.factor_at_solution = negative == 0;
                return Ok(stats);
            }
            if slope >= 0.0 && reused {
                // Not a descent step after all: factor this tangent afresh.
                self.stable_factor = false;
                continue;
            }
            if slope >= 0.0 && flipped {
                shift_here = true;
                continue;
            }
            if slope >= 0.0 && opts.line_search {
                return fail(LevelFailure::LineSearchStalled, stats);
            }
            let mut a = 1.0;
            let t_search = Instant::now();
            if opts.line_search {
                if !watch_e.is_finite() {
                    watch_e = ev.energy;
                }
                let noise = 1e-12 * ev.energy.abs();
                for i in 0..n {
                    self.trial[i] = u[i] + self.du[i];
                }
                let e_full = model.energy(&self.trial);
                let armijo = |e: f64, a: f64| armijo(e, ev.energy, a * slope);
                if armijo(e_full, 1.0) && e_full <= watch_e + noise {
                    // Monotone full step: a new watchdog point after it.
                    relaxed = 0;
                    must_backtrack = false;
                    watch_e = e_full;
                    held_accepts = !reused && std::mem::take(&mut held_qualifies);
                    u.copy_from_slice(&self.trial);
                    watch_u.copy_from_slice(u);
                    lap(&mut stats.time.line_search_s, t_search);
                    continue;
                }
                if !must_backtrack && negative == 0 && e_full.is_finite() && relaxed < opts.watchdog
                {
                    relaxed += 1;
                    u.copy_from_slice(&self.trial);
                    lap(&mut stats.time.line_search_s, t_search);
                    continue;
                }
                if relaxed > 0 && !must_backtrack {
                    // The relaxed steps did not pay off: back to the watchdog point.
                    u.copy_from_slice(&watch_u);
                    relaxed = 0;
                    must_backtrack = true;
                    lap(&mut stats.time.line_search_s, t_search);
                    continue;
                }
                a = 0.5;
                let found = loop {
                    for i in 0..n {
                        self.trial[i] = u[i] + a * self.du[i];
                    }
                    let e = model.energy(&self.trial);
                    if armijo(e, a) {
                        watch_e = e;
                        break true;
                    }
                    a *= 0.5;
                    if a < 1e-8 {
                        break false;
                    }
                };
                if !found {
                    lap(&mut stats.time.line_search_s, t_search);
                    if flipped {
                        shift_here = true;
                        continue;
                    }
                    return fail(LevelFailure::LineSearchStalled, stats);
                }
                must_backtrack = false;
                for i in 0..n {
                    u[i] += a * self.du[i];
                }
                watch_u.copy_from_slice(u);
                lap(&mut stats.time.line_search_s, t_search);
                continue;
            }
            for i in 0..n {
                u[i] += a * self.du[i];
            }
        }
        unreachable!("the loop returns at max_iterations")
    }

    fn set_leash(&mut self, radius_um: Option<f64>) {
        self.leash = radius_um;
    }

    fn forget_state(&mut self) {
        self.factor_at_solution = false;
    }

    fn predict(
        &mut self,
        model: &mut dyn EnergyModel,
        u_c: &[f64],
        lambda_c: f64,
        lambda_t: f64,
        u: &mut [f64],
        stats: &mut LevelStats,
    ) -> bool {
        let dl = lambda_t - lambda_c;
        let ok = self.options.regularize
            && dl != 0.0
            && self.prepare(model).is_ok()
            && self.tangent_step(model, u_c, lambda_c, dl, stats);
        model.set_load_factor(lambda_t);
        if ok {
            for i in 0..u.len() {
                u[i] = u_c[i] + self.du[i];
            }
        }
        ok
    }
}

/// The Armijo condition of the line search, `e <= e0 + 1e-4 a R.du` with
/// `a_slope = a R.du`, plus the round-off allowance `1e-12 |e0|` (module doc).
fn armijo(e: f64, e0: f64, a_slope: f64) -> bool {
    e.is_finite() && e <= e0 + 1e-4 * a_slope + 1e-12 * e0.abs()
}
