//! Gradient flow to rest: where the quasi-static path goes past a limit point.
//!
//! A gel loaded slowly is at rest on a stable equilibrium; where that
//! equilibrium ceases to exist (a fiber snaps or buckles through), it moves
//! by overdamped dynamics at the new load until it comes to rest again:
//!
//! ```text
//! D du/dt = -R(u),    u(0) = the last stable state
//! ```
//!
//! with `D` the model's drag ([`crate::model::EnergyModel::drag`]: a uniform
//! drag per unit fiber length, lumped; a far field's triangles add one of
//! their size `sqrt(A)`). The energy falls along the flow, and
//! its end is the minimum whose basin of attraction holds the start: that
//! minimum, not whichever one a long Newton step reaches, is the state the
//! path continues from (docs/model.md, section 4).
//!
//! The flow is integrated by pseudo-transient continuation (Kelley and Keyes,
//! SIAM J. Numer. Anal. 35, 508 (1998)), which is the linearly implicit Euler
//! method for it (Hairer and Wanner, Solving ODEs II, IV.7):
//!
//! ```text
//! (K(u_k) + D / tau_k) du_k = -R(u_k),    u_{k+1} = u_k + du_k
//! ```
//!
//! with the pseudo time step `tau_k` chosen so that the iterates follow the
//! flow's *trajectory* (its end depends on the path the state takes, not on
//! when it gets there) to `local_error_um` per step, largest nodal
//! translation. Two local errors are estimated per step, and the larger
//! counts:
//! - the trajectory's bend: the step against the straight continuation of
//!   the step before, scaled to the same length in the drag metric,
//!   `(du_k - (|du_k|_D / |du_{k-1}|_D) du_{k-1}) / 2` (the curvature of the
//!   path times the step squared, halved as Euler's local error; the first
//!   step is measured against the explicit direction `-D^-1 R`). Measured
//!   along the path rather than in time, it lets the slow passage past a
//!   limit point (the flow creeping, then accelerating along one soft mode:
//!   a straight path) be crossed in few steps, where a time-accurate
//!   estimate needs several per e-folding of the speed;
//! - the step's nonlinearity: `R(u + du) - R(u) - K(u) du` as a
//!   displacement through the same factor, large where a step crossed what
//!   the tangent at its start does not see (a well and the ridge beyond it,
//!   which a straight step could otherwise jump whole: then the bend is zero
//!   and only this estimate stops it).
//!
//! The bend is filtered by `(K + D/tau)^-1 D/tau` (Shampine's estimate for
//! stiff problems, Hairer and Wanner IV.8), so that stiff modes, which the
//! method damps whatever `tau`, do not limit the step; the nonlinearity,
//! a force, becomes a displacement through `(K + D/tau)^-1` alone. A step with an error above
//! the tolerance or with a rising energy is redone with a smaller `tau`
//! (`0.9 sqrt(tol / le)`, at most tenfold less); after an accepted step `tau`
//! grows by the same factor, at most fourfold (tenfold once the relative
//! residual is below 1e-3), and not at all right after a step was redone. A
//! `tau` for which `K + D / tau` has a negative pivot is quartered (the fast
//! unstable directions of a snap need short steps). As the flow comes to
//! rest the steps shorten, `tau` grows without bound and
//! the steps become Newton's. The rest state is accepted when the residual
//! has converged (the tolerances of Newton) and the unshifted tangent
//! factors without a negative pivot with a Newton decrement within the
//! energy tolerance; at rest on a saddle (a perfect column past its buckling
//! load, where the flow from an exactly symmetric state stays symmetric) the
//! state is moved by `local_error_um` along a direction of negative curvature
//! ([`super::curvature`]) and the flow goes on.

use std::time::Instant;

use super::curvature::negative_curvature;
use super::linear::{norm, SparseSolver};
use super::timing::lap;
use super::{
    converged_residual, dot, LevelError, LevelFailure, LevelStats, Minimizer, SingularCause,
    Tolerances,
};
use crate::error::CoreError;
use crate::model::EnergyModel;

/// Options of [`Flow`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowOptions {
    /// Convergence tolerances of the rest state (as Newton's).
    pub tolerances: Tolerances,
    /// Local error of the trajectory per step, um (largest nodal translation).
    pub local_error_um: f64,
    /// Flow steps before the level fails (accepted and redone).
    pub max_steps: usize,
    /// Time budget, s.
    pub max_seconds: f64,
}

impl Default for FlowOptions {
    fn default() -> Self {
        FlowOptions {
            tolerances: Tolerances::default(),
            local_error_um: 1e-3,
            max_steps: 5000,
            max_seconds: 300.0,
        }
    }
}

/// The gradient-flow minimiser; holds the symbolic factorisation of the
/// model it first met.
#[derive(Debug)]
pub struct Flow {
    /// Options.
    pub options: FlowOptions,
    solver: Option<SparseSolver>,
    g: Vec<f64>,
    h: Vec<f64>,
    hs: Vec<f64>,
    du: Vec<f64>,
    rhs: Vec<f64>,
    v_prev: Vec<f64>,
    drag: Vec<f64>,
    translation: Vec<bool>,
    trial: Vec<f64>,
    hs_scratch: Vec<f64>,
    est: Vec<f64>,
    kdu: Vec<f64>,
    tau_inv: f64,
    g_t: Vec<f64>,
    h_t: Vec<f64>,
}

impl Flow {
    /// `du` from the held factorisation and `rhs`, timed into `stats`;
    /// the relative residual of the linear solve.
    fn solve_du(&mut self, stats: &mut LevelStats) -> f64 {
        super::timing::timed_solve(
            self.solver.as_mut().expect("prepared"),
            &self.rhs,
            &mut self.du,
            &mut stats.time.solve_s,
        )
    }

    /// A flow with these options.
    pub fn new(options: FlowOptions) -> Self {
        Flow {
            options,
            solver: None,
            g: Vec::new(),
            h: Vec::new(),
            hs: Vec::new(),
            du: Vec::new(),
            rhs: Vec::new(),
            v_prev: Vec::new(),
            drag: Vec::new(),
            translation: Vec::new(),
            trial: Vec::new(),
            hs_scratch: Vec::new(),
            est: Vec::new(),
            kdu: Vec::new(),
            tau_inv: 0.0,
            g_t: Vec::new(),
            h_t: Vec::new(),
        }
    }

    fn prepare(&mut self, model: &dyn EnergyModel) -> Result<(), LevelFailure> {
        let n = model.n_free();
        let fresh = match &self.solver {
            Some(s) => !s.matches(model.pattern()),
            None => true,
        };
        if fresh {
            self.solver = Some(SparseSolver::new(model.pattern()).map_err(|e| match e {
                CoreError::Singular(c) => LevelFailure::Singular(c),
                other => LevelFailure::Singular(SingularCause::Symbolic(other.to_string())),
            })?);
        }
        let nnz = model.pattern().nnz();
        for v in [
            &mut self.g,
            &mut self.du,
            &mut self.rhs,
            &mut self.v_prev,
            &mut self.drag,
            &mut self.trial,
            &mut self.hs_scratch,
            &mut self.est,
            &mut self.kdu,
            &mut self.g_t,
        ] {
            v.resize(n, 0.0);
        }
        self.h.resize(nnz, 0.0);
        self.hs.resize(nnz, 0.0);
        self.h_t.resize(nnz, 0.0);
        self.translation.resize(n, true);
        model.drag(&mut self.drag);
        model.translations(&mut self.translation);
        Ok(())
    }

    /// The error vector in `self.est` filtered by `(K + D/tau)^-1 D/tau`
    /// (Shampine's estimate for stiff problems: stiff modes, which the
    /// method damps whatever `tau`, do not limit the step; the held factor
    /// is that of `K + D/tau`), as its largest translation.
    fn filtered(&mut self, stats: &mut LevelStats) -> f64 {
        let tau_inv = self.tau_inv;
        for i in 0..self.est.len() {
            self.est[i] *= self.drag[i] * tau_inv;
        }
        let t = Instant::now();
        let solver = self.solver.as_mut().expect("prepared");
        solver.solve(&self.est, &mut self.hs_scratch);
        lap(&mut stats.time.solve_s, t);
        self.max_translation(self.hs_scratch.iter().copied())
    }

    /// The length of `x` in the drag metric, `sqrt(sum D_i x_i^2)`.
    fn drag_norm(&self, x: &[f64]) -> f64 {
        x.iter()
            .zip(&self.drag)
            .map(|(v, d)| d * v * v)
            .sum::<f64>()
            .sqrt()
    }

    /// Largest `|x_i|` over the translations.
    fn max_translation(&self, x: impl Iterator<Item = f64>) -> f64 {
        x.zip(&self.translation)
            .filter(|(_, &t)| t)
            .fold(0.0f64, |m, (v, _)| m.max(v.abs()))
    }

    /// `LDL^T` of `K + D / tau`; true when positive definite.
    fn factor_shifted(&mut self, model: &dyn EnergyModel, tau: f64) -> bool {
        self.tau_inv = 1.0 / tau;
        self.hs.copy_from_slice(&self.h);
        for (i, &p) in model.pattern().diag_pos.iter().enumerate() {
            self.hs[p as usize] += self.drag[i] / tau;
        }
        let solver = self.solver.as_mut().expect("prepared");
        matches!(solver.factor_ldlt(&self.hs, 0.0), Ok(i) if i.negative == 0)
    }

    /// The negative pivots of the unshifted tangent (an exact zero pivot
    /// met with the shift `1e-13 diag|K|`, as Newton does).
    fn factor_unshifted(&mut self, stats: &mut LevelStats) -> Result<usize, LevelFailure> {
        let solver = self.solver.as_mut().expect("prepared");
        stats.counts.factorizations += 1;
        match solver.factor_ldlt(&self.h, 0.0) {
            Ok(i) => Ok(i.negative),
            Err(SingularCause::ZeroPivot { .. }) => {
                stats.counts.factorizations += 1;
                stats.counts.zero_pivots += 1;
                solver
                    .factor_ldlt(&self.h, 1e-13)
                    .map(|i| i.negative)
                    .map_err(LevelFailure::Singular)
            }
            Err(c) => Err(LevelFailure::Singular(c)),
        }
    }

    /// At rest on a saddle: a direction of negative curvature from a
    /// positive definite shift of the tangent, or `None`.
    fn saddle_direction(
        &mut self,
        model: &dyn EnergyModel,
        stats: &mut LevelStats,
    ) -> Option<Vec<f64>> {
        let solver = self.solver.as_mut().expect("prepared");
        let mut mu = 1e-6;
        while mu <= 1e8 {
            stats.counts.factorizations += 1;
            if matches!(solver.factor_ldlt(&self.h, mu), Ok(i) if i.negative == 0) {
                return negative_curvature(solver, model.pattern(), &self.h);
            }
            mu *= 10.0;
        }
        None
    }
}

impl Minimizer for Flow {
    fn name(&self) -> &'static str {
        "flow"
    }

    fn minimize(
        &mut self,
        model: &mut dyn EnergyModel,
        u: &mut [f64],
    ) -> Result<LevelStats, LevelError> {
        let mut stats = LevelStats::default();
        let fail = |failure: LevelFailure, stats: LevelStats| Err(LevelError::new(failure, stats));
        if let Err(f) = self.prepare(model) {
            return fail(f, stats);
        }
        let o = self.options;
        let tol_le = o.local_error_um;
        let floor = model.force_floor();
        let n = u.len();
        let start = Instant::now();
        let mut tau = 0.0f64;
        let mut have_prev = false;
        let mut escapes = 0usize;
        let mut steps = 0usize;
        let t = Instant::now();
        let mut ev = model.hessian(u, &mut self.g, &mut self.h);
        lap(&mut stats.time.assembly_s, t);
        let mut first_rn = None;
        loop {
            let rn = norm(&self.g);
            if !(rn.is_finite() && ev.energy.is_finite()) {
                return fail(LevelFailure::Diverged, stats);
            }
            let scale = ev.force_scale.max(floor);
            stats.residual_history.push(rn / scale);
            stats.energy = ev.energy;
            stats.residual = rn / scale;
            stats.residual_floor = ev.force_noise / scale;
            stats.counts.iterations = steps;
            let r0 = *first_rn.get_or_insert(rn);
            if rn > 1e8 * r0.max(floor) {
                return fail(LevelFailure::Diverged, stats);
            }
            if steps >= o.max_steps {
                return fail(LevelFailure::MaxIterations, stats);
            }
            if start.elapsed().as_secs_f64() > o.max_seconds {
                return fail(
                    LevelFailure::TimeLimit {
                        seconds: o.max_seconds,
                    },
                    stats,
                );
            }
            let res_ok = rn == 0.0
                || converged_residual(rn, scale, floor.max(ev.force_noise), &o.tolerances);
            if res_ok {
                // At rest: a minimum, or a saddle to leave.
                let t = Instant::now();
                let negative = match self.factor_unshifted(&mut stats) {
                    Ok(k) => k,
                    Err(f) => return fail(f, stats),
                };
                lap(&mut stats.time.factorization_s, t);
                stats.negative_pivots = stats.negative_pivots.max(negative);
                if negative == 0 {
                    for i in 0..n {
                        self.rhs[i] = -self.g[i];
                    }
                    let lin = self.solve_du(&mut stats);
                    let slope = dot(&self.g, &self.du);
                    let escale = ev.energy.abs().max(floor * model.length_scale());
                    stats.energy_change = slope.abs();
                    if lin < 1e-6 && slope.abs() <= o.tolerances.energy_rel * escale {
                        for i in 0..n {
                            u[i] += self.du[i];
                        }
                        stats.final_negative_pivots = 0;
                        return Ok(stats);
                    }
                } else if escapes < 8 {
                    let t = Instant::now();
                    let w = self.saddle_direction(model, &mut stats);
                    lap(&mut stats.time.solve_s, t);
                    let Some(w) = w else {
                        // At rest on a saddle with no descent direction
                        // found: not a minimum.
                        stats.final_negative_pivots = negative;
                        return fail(LevelFailure::NonPositivePivot, stats);
                    };
                    let wmax = self.max_translation(w.iter().copied());
                    let wmax = if wmax > 0.0 {
                        wmax
                    } else {
                        w.iter().fold(0.0f64, |m, v| m.max(v.abs()))
                    };
                    let sign = if dot(&self.g, &w) > 0.0 { -1.0 } else { 1.0 };
                    for i in 0..n {
                        u[i] += sign * tol_le / wmax * w[i];
                    }
                    escapes += 1;
                    stats.counts.escapes += 1;
                    tau = 0.0;
                    have_prev = false;
                    let t = Instant::now();
                    ev = model.hessian(u, &mut self.g, &mut self.h);
                    lap(&mut stats.time.assembly_s, t);
                    continue;
                } else {
                    stats.final_negative_pivots = negative;
                    return fail(LevelFailure::NonPositivePivot, stats);
                }
            }
            // Without a step before: the explicit (gradient) direction.
            if !have_prev || tau == 0.0 {
                for i in 0..n {
                    self.v_prev[i] = -self.g[i] / self.drag[i];
                }
                let vmax = self.max_translation(self.v_prev.iter().copied());
                if tau == 0.0 {
                    tau = if vmax > 0.0 { tol_le / vmax } else { 1.0 };
                }
            }
            let prev_len = self.drag_norm(&self.v_prev);
            for i in 0..n {
                self.rhs[i] = -self.g[i];
            }
            let mut redone = false;
            // Find a step the error estimates and the energy accept.
            let (ev_new, grow) = loop {
                if steps >= o.max_steps || !(tau > 0.0 && tau.is_finite()) {
                    return fail(LevelFailure::MaxIterations, stats);
                }
                steps += 1;
                let t = Instant::now();
                stats.counts.factorizations += 1;
                let pd = self.factor_shifted(model, tau);
                lap(&mut stats.time.factorization_s, t);
                if !pd {
                    tau *= 0.25;
                    redone = true;
                    continue;
                }
                let lin = self.solve_du(&mut stats);
                if !(lin < 1e-6 && self.du.iter().all(|v| v.is_finite())) {
                    tau *= 0.25;
                    redone = true;
                    continue;
                }
                // (1) The deviation of the step from the straight
                // continuation of the one before (scaled to its length in
                // the drag metric): the trajectory's curvature times the
                // step squared, halved as the local error of Euler's method.
                let scale = if prev_len > 0.0 {
                    self.drag_norm(&self.du) / prev_len
                } else {
                    0.0
                };
                for i in 0..n {
                    self.est[i] = 0.5 * (self.du[i] - scale * self.v_prev[i]);
                }
                let le_geo = self.filtered(&mut stats);
                // (2) The step's endpoint against the linear model it was
                // taken on: R(u + du) - R(u) - K(u) du, as a displacement
                // through the same factor. Large where the step passed over
                // features the tangent at u does not see (a well and the
                // ridge beyond it, which a straight step can jump whole).
                model.pattern().sym_mul(&self.h, &self.du, &mut self.kdu);
                for i in 0..n {
                    self.trial[i] = u[i] + self.du[i];
                }
                let t = Instant::now();
                let ev_t = model.hessian(&self.trial, &mut self.g_t, &mut self.h_t);
                lap(&mut stats.time.assembly_s, t);
                if !(ev_t.energy.is_finite() && ev_t.energy <= ev.energy + 1e-12 * ev.energy.abs())
                {
                    tau *= 0.25;
                    redone = true;
                    continue;
                }
                for i in 0..n {
                    self.est[i] = self.g_t[i] - self.g[i] - self.kdu[i];
                }
                let t = Instant::now();
                let solver = self.solver.as_mut().expect("prepared");
                solver.solve(&self.est, &mut self.hs_scratch);
                lap(&mut stats.time.solve_s, t);
                let le_nl = self.max_translation(self.hs_scratch.iter().copied());
                let le = le_geo.max(le_nl);
                if le > tol_le {
                    tau *= (0.9 * (tol_le / le).sqrt()).clamp(0.1, 0.9);
                    redone = true;
                    continue;
                }
                // Up to tenfold growth once at rest (the residual converging),
                // fourfold on the way.
                let cap = if stats.residual < 1e-3 { 10.0 } else { 4.0 };
                let grow = if le > 0.0 {
                    (0.9 * (tol_le / le).sqrt()).clamp(0.5, cap)
                } else {
                    cap
                };
                // No growth right after a step was redone.
                break (ev_t, if redone { grow.min(1.0) } else { grow });
            };
            self.v_prev.copy_from_slice(&self.du);
            have_prev = true;
            // Capped: past 1e30 the shift is far below round-off of K.
            tau = (tau * grow).min(1e30);
            u.copy_from_slice(&self.trial);
            std::mem::swap(&mut self.g, &mut self.g_t);
            std::mem::swap(&mut self.h, &mut self.h_t);
            ev = ev_new;
        }
    }
}
