//! The load path: load factor `lambda` from 0 to 1 in output steps.
//!
//! Output step `k` of `S` ends at `lambda_k = k / S` ([`solve_path`]) or at
//! a given increasing `lambda_k` ([`solve_path_at`], graded steps); every
//! converged output step is kept. Between outputs the increment adapts: a level that fails is
//! retried from the last converged state without a predictor, then with the
//! increment halved (up to `max_cuts` times); after a level that converged in
//! at most `easy_iterations` iterations the increment doubles again, up to the
//! output spacing. The predictor is the tangent one where the minimiser
//! offers it ([`super::Minimizer::predict`]: `K(u_c) du = -R - (dR/dlambda)
//! dlambda` at the last converged state `u_c`), else a linear extrapolation
//! from the last two converged states. Where the tangent predictor ran and a
//! state before the last is known, the parabola through it with the tangent's
//! slope at `u_c` (`u = u_c + u'_c dl + a dl^2`, `a` fitted to `u_p`, the
//! converged state before `u_c`) replaces the tangent's start where its energy is lower
//! (`quadratic_predictor`; its start residual is third order in the
//! increment, tested). Where the primary method fails at the smallest
//! increment, the fallback (FIRE, typically) is tried before giving up.

use super::{Cause, LevelError, LevelStats, Minimizer, SolveFailure};
use crate::model::EnergyModel;

/// Options of the load stepping.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StepOptions {
    /// Halvings of the increment allowed below the output spacing.
    pub max_cuts: u32,
    /// A level converged within this many iterations lets the increment grow.
    pub easy_iterations: usize,
    /// Extrapolate the start from the last two converged states (where the tangent predictor is off or unavailable).
    pub extrapolate: bool,
    /// Predict with the tangent at the last converged state where the
    /// minimiser can (Newton: a positive definite factor of it), else
    /// extrapolate.
    pub tangent_predictor: bool,
    /// Add to the tangent predictor the path's curvature through the state
    /// before the last (`u = u_c + u'_c dl + a dl^2`, `a` fitted to `u_p`),
    /// kept where its energy is below the tangent predictor's.
    pub quadratic_predictor: bool,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            max_cuts: 10,
            easy_iterations: 8,
            extrapolate: true,
            tangent_predictor: true,
            quadratic_predictor: true,
        }
    }
}

impl StepOptions {
    /// No step cutting and no retries: one attempt per output step.
    pub fn no_cuts() -> Self {
        StepOptions {
            max_cuts: 0,
            ..Default::default()
        }
    }
}

/// What is recorded of one converged output step.
#[derive(Debug, Clone)]
pub struct StepRecord {
    /// 1-based output step.
    pub step: usize,
    /// Load factor reached.
    pub load_factor: f64,
    /// Free unknowns at the converged state.
    pub u: Vec<f64>,
    /// Energy, pN um.
    pub energy: f64,
    /// Final relative residual.
    pub residual: f64,
    /// Final energy change measure (see `LevelStats::energy_change`), pN um.
    pub energy_change: f64,
    /// Iterations summed over the sub-levels of this step (Newton or FIRE).
    pub iterations: usize,
    /// Sub-levels solved to reach this step (1 without cuts).
    pub levels: usize,
    /// Halvings of the increment within this step.
    pub cuts: usize,
    /// Most negative pivots met in the step (> 0: an instability was passed).
    pub negative_pivots: usize,
    /// Negative pivots at the accepted state (> 0: an unstable equilibrium).
    pub final_negative_pivots: usize,
    /// Saddle escapes in the step.
    pub escapes: usize,
    /// Factorisations in the step (failed attempts included).
    pub factorizations: usize,
    /// Newton iterations solved by Krylov iterations with a held factor.
    pub reused: usize,
    /// Sub-levels accepted on the held factor of their last iterate but one.
    pub held_acceptances: usize,
    /// Newton iterations stepped with the flipped-pivot factor of an
    /// indefinite tangent.
    pub flipped_steps: usize,
    /// Newton iterations stepped with a held factor of an earlier iterate
    /// near convergence (chord steps).
    pub chord_steps: usize,
    /// Sub-levels started from the quadratic predictor (its energy below the
    /// tangent predictor's).
    pub quadratic_starts: usize,
    /// Krylov iterations in the step.
    pub krylov_iterations: usize,
    /// Local solves of a concentrated residual in the step (nonlinear elimination).
    pub local_solves: usize,
    /// Newton iterations of those local solves.
    pub local_iterations: usize,
    /// Factorisations of the local solves' small tangents.
    pub local_factorizations: usize,
    /// Relative round-off floor of the residual at the accepted state.
    pub residual_floor: f64,
    /// Wall time of the step's minimisations by phase (failed attempts included).
    pub time: super::PhaseTimes,
    /// Method that solved the last sub-level.
    pub method: &'static str,
    /// Relative residual history of the last sub-level.
    pub residual_history: Vec<f64>,
}

/// The converged steps and, if the path was not completed, why.
#[derive(Debug, Clone)]
pub struct PathResult {
    /// Converged output steps, in order.
    pub steps: Vec<StepRecord>,
    /// The failure that ended the path early.
    pub failure: Option<SolveFailure>,
}

impl PathResult {
    /// True when every requested step converged.
    pub fn complete(&self) -> bool {
        self.failure.is_none()
    }
}

/// Follow the load path of `model` in `n_steps` equal output steps from
/// `u0` (the state at `lambda = 0`, usually zeros), with `primary` and an
/// optional `fallback` minimiser. `on_step` sees every converged output
/// step as it comes (for progress or streaming output).
pub fn solve_path(
    model: &mut dyn EnergyModel,
    n_steps: usize,
    u0: &[f64],
    primary: &mut dyn Minimizer,
    fallback: Option<&mut dyn Minimizer>,
    options: &StepOptions,
    on_step: &mut dyn FnMut(&StepRecord),
) -> PathResult {
    let targets: Vec<f64> = (1..=n_steps).map(|k| k as f64 / n_steps as f64).collect();
    let spacing = 1.0 / n_steps as f64;
    follow(
        model,
        &targets,
        &|_| spacing,
        u0,
        primary,
        fallback,
        options,
        on_step,
    )
}

/// [`solve_path`] through output load factors `targets` (increasing, in
/// `(0, 1]`, the last usually 1): graded steps, finer where the response
/// changes fast. Each step's increment starts at, and grows back to, its
/// own spacing.
pub fn solve_path_at(
    model: &mut dyn EnergyModel,
    targets: &[f64],
    u0: &[f64],
    primary: &mut dyn Minimizer,
    fallback: Option<&mut dyn Minimizer>,
    options: &StepOptions,
    on_step: &mut dyn FnMut(&StepRecord),
) -> PathResult {
    let spacing = |k: usize| targets[k - 1] - if k > 1 { targets[k - 2] } else { 0.0 };
    follow(
        model, targets, &spacing, u0, primary, fallback, options, on_step,
    )
}

/// The quadratic predictor: the parabola through the last two converged
/// states `u_p` (at `lambda_p`) and `u_c` (at `lambda_c`) with the tangent
/// predictor's slope `(u_t - u_c) / (lambda_t - lambda_c)` at `u_c`,
/// evaluated at `lambda_t`, into `out`.
fn quadratic(
    u_t: &[f64],
    u_c: &[f64],
    u_p: &[f64],
    [lam_p, lam_c, lam_t]: [f64; 3],
    out: &mut [f64],
) {
    let dl = lam_t - lam_c;
    let dp = lam_c - lam_p;
    for i in 0..out.len() {
        let slope = (u_t[i] - u_c[i]) / dl;
        let a = (u_p[i] - u_c[i] + slope * dp) / (dp * dp);
        out[i] = u_t[i] + a * dl * dl;
    }
}

#[allow(clippy::too_many_arguments)]
fn follow(
    model: &mut dyn EnergyModel,
    targets: &[f64],
    spacing_of: &dyn Fn(usize) -> f64,
    u0: &[f64],
    primary: &mut dyn Minimizer,
    mut fallback: Option<&mut dyn Minimizer>,
    options: &StepOptions,
    on_step: &mut dyn FnMut(&StepRecord),
) -> PathResult {
    let n = model.n_free();
    let n_steps = targets.len();
    let mut steps = Vec::with_capacity(n_steps);
    let mut u_c = u0.to_vec();
    let mut lam_c = 0.0;
    let mut prev: Option<(Vec<f64>, f64)> = None;
    let mut inc = spacing_of(1);
    let mut u = vec![0.0; n];
    let mut u_q = if options.quadratic_predictor {
        vec![0.0; n]
    } else {
        Vec::new()
    };
    for k in 1..=n_steps {
        let target = targets[k - 1];
        let spacing = spacing_of(k);
        inc = inc.min(spacing);
        let mut acc = StepRecord {
            step: k,
            load_factor: target,
            u: Vec::new(),
            energy: 0.0,
            residual: 0.0,
            energy_change: 0.0,
            iterations: 0,
            levels: 0,
            cuts: 0,
            negative_pivots: 0,
            final_negative_pivots: 0,
            escapes: 0,
            factorizations: 0,
            reused: 0,
            held_acceptances: 0,
            flipped_steps: 0,
            chord_steps: 0,
            quadratic_starts: 0,
            krylov_iterations: 0,
            local_solves: 0,
            local_iterations: 0,
            local_factorizations: 0,
            residual_floor: 0.0,
            time: super::PhaseTimes::default(),
            method: primary.name(),
            residual_history: Vec::new(),
        };
        while lam_c < target - 1e-14 {
            let lam_t = if target - lam_c <= inc * (1.0 + 1e-9) {
                target
            } else {
                lam_c + inc
            };
            model.set_load_factor(lam_t);
            let mut causes: Vec<Cause> = Vec::new();
            let cause = |method: &str, e: &LevelError, extrapolated: bool| Cause {
                method: method.to_string(),
                failure: e.failure.clone(),
                load_factor: lam_t,
                extrapolated,
                iterations: e.stats.iterations,
                residual: e.stats.residual,
                energy_change: e.stats.energy_change,
                negative_pivots: e.stats.negative_pivots,
            };
            let mut last_hist = Vec::new();
            let mut solved: Option<(LevelStats, &'static str)> = None;
            // Attempt 1: predicted start; attempt 2: the last state.
            let can_predict = (options.extrapolate && prev.is_some()) || options.tangent_predictor;
            let attempts: &[bool] = if can_predict {
                if options.max_cuts > 0 {
                    &[true, false]
                } else {
                    &[true]
                }
            } else {
                &[false]
            };
            // The last state was already tried unpredicted (no predictor was available).
            let mut plain_tried = false;
            for &extrapolate in attempts {
                u.copy_from_slice(&u_c);
                let mut predicted = false;
                if extrapolate && options.tangent_predictor {
                    let mut ps = LevelStats::default();
                    predicted = primary.predict(model, &u_c, lam_c, lam_t, &mut u, &mut ps);
                    acc.factorizations += ps.factorizations;
                    acc.time.add(&ps.time);
                    if !predicted {
                        u.copy_from_slice(&u_c);
                    } else if let (true, Some((u_p, lam_p))) =
                        (options.quadratic_predictor, prev.as_ref())
                    {
                        let t = std::time::Instant::now();
                        quadratic(&u, &u_c, u_p, [*lam_p, lam_c, lam_t], &mut u_q);
                        if model.energy(&u_q) < model.energy(&u) {
                            std::mem::swap(&mut u, &mut u_q);
                            acc.quadratic_starts += 1;
                        }
                        acc.time.line_search_s += t.elapsed().as_secs_f64();
                    }
                }
                if extrapolate && !predicted && options.extrapolate {
                    if let Some((u_p, lam_p)) = prev.as_ref() {
                        let s = (lam_t - lam_c) / (lam_c - lam_p);
                        for i in 0..n {
                            u[i] += s * (u_c[i] - u_p[i]);
                        }
                        predicted = true;
                    }
                }
                if !predicted && std::mem::replace(&mut plain_tried, true) {
                    break;
                }
                match primary.minimize(model, &mut u) {
                    Ok(st) => {
                        solved = Some((st, primary.name()));
                        break;
                    }
                    Err(e) => {
                        acc.iterations += e.stats.iterations;
                        acc.factorizations += e.stats.factorizations;
                        acc.reused += e.stats.reused;
                        acc.krylov_iterations += e.stats.krylov_iterations;
                        acc.local_solves += e.stats.local_solves;
                        acc.local_iterations += e.stats.local_iterations;
                        acc.local_factorizations += e.stats.local_factorizations;
                        acc.time.add(&e.stats.time);
                        causes.push(cause(primary.name(), &e, predicted));
                        last_hist = e.stats.residual_history;
                    }
                }
            }
            let smallest = spacing / 2f64.powi(options.max_cuts as i32);
            let at_limit = inc <= smallest * (1.0 + 1e-9);
            if solved.is_none() && at_limit {
                if let Some(fb) = fallback.as_deref_mut() {
                    u.copy_from_slice(&u_c);
                    match fb.minimize(model, &mut u) {
                        Ok(st) => solved = Some((st, fb.name())),
                        Err(e) => {
                            acc.iterations += e.stats.iterations;
                            acc.factorizations += e.stats.factorizations;
                            acc.reused += e.stats.reused;
                            acc.krylov_iterations += e.stats.krylov_iterations;
                            acc.local_solves += e.stats.local_solves;
                            acc.local_iterations += e.stats.local_iterations;
                            acc.local_factorizations += e.stats.local_factorizations;
                            acc.time.add(&e.stats.time);
                            causes.push(cause(fb.name(), &e, false));
                            last_hist = e.stats.residual_history;
                        }
                    }
                }
            }
            match solved {
                Some((st, method)) => {
                    acc.iterations += st.iterations;
                    acc.factorizations += st.factorizations;
                    acc.reused += st.reused;
                    acc.held_acceptances += st.held_acceptances;
                    acc.flipped_steps += st.flipped_steps;
                    acc.chord_steps += st.chord_steps;
                    acc.krylov_iterations += st.krylov_iterations;
                    acc.local_solves += st.local_solves;
                    acc.local_iterations += st.local_iterations;
                    acc.local_factorizations += st.local_factorizations;
                    acc.residual_floor = st.residual_floor;
                    acc.time.add(&st.time);
                    acc.levels += 1;
                    acc.negative_pivots = acc.negative_pivots.max(st.negative_pivots);
                    acc.final_negative_pivots = st.final_negative_pivots;
                    acc.escapes += st.escapes;
                    acc.energy = st.energy;
                    acc.residual = st.residual;
                    acc.energy_change = st.energy_change;
                    acc.method = method;
                    acc.residual_history = st.residual_history;
                    let easy = st.iterations <= options.easy_iterations;
                    prev = Some((std::mem::replace(&mut u_c, u.clone()), lam_c));
                    lam_c = lam_t;
                    if easy {
                        inc = (inc * 2.0).min(spacing);
                    }
                }
                None if !at_limit => {
                    inc *= 0.5;
                    acc.cuts += 1;
                }
                None => {
                    model.set_load_factor(lam_c);
                    return PathResult {
                        steps,
                        failure: Some(SolveFailure {
                            step: k,
                            steps: n_steps,
                            load_factor: target,
                            converged_load_factor: lam_c,
                            smallest_increment: inc,
                            causes,
                            residual_history: last_hist,
                        }),
                    };
                }
            }
        }
        lam_c = target;
        acc.load_factor = target;
        acc.u = u_c.clone();
        on_step(&acc);
        steps.push(acc);
    }
    PathResult {
        steps,
        failure: None,
    }
}
