//! The load path: load factor `lambda` from 0 to 1 in output steps, on one
//! defined quasi-static path.
//!
//! Output step `k` of `S` ends at `lambda_k = k / S` ([`solve_path`]) or at
//! a given increasing `lambda_k` ([`solve_path_at`], graded steps); every
//! converged output step is kept. [`PathFollower`] goes from one output step
//! to the next in sub-increments of the load factor.
//!
//! **The path** (docs/model.md, section 4). A gel loaded slowly stays on a
//! stable equilibrium that moves continuously with the load; where that
//! equilibrium ceases to exist (a limit point: a fiber snaps), it moves by
//! overdamped dynamics `D du/dt = -R(u)` at the new load to the next minimum
//! ([`super::flow`]). The path is the limit of small load increments each
//! followed by that relaxation. A sub-increment from the converged state `u_c`
//! (at `lambda_c`) to `lambda_t` is solved from a predicted start `u_p` by the
//! primary minimiser (Newton, FIRE) to a state `u`, and accepted as the next
//! state of the same branch when
//! - `u` is a minimum: no negative pivot left and no escape from a saddle
//!   on the way (Newton's inertia; FIRE has none to offer), and
//! - the path error `e = max_i |u_i - p_i| / (|u_i - c_i| + 0.1 l)` over
//!   the translations (`l` the model's length scale, [`PATH_FLOOR`]: each
//!   node's correction over its own move in the increment) is at most
//!   `path_tolerance`: the corrector stayed near the predicted branch. A
//!   jump into another basin of attraction moves a few nodes far from the
//!   prediction and gives `e` near 1 whatever the increment; on a smooth
//!   branch `e` falls with the increment (first order with the tangent
//!   predictor, second with the quadratic one).
//!
//! Otherwise the increment is cut (by the error controller
//! `0.9 sqrt(tol / e)`, at most halved, at least a tenth) and retried from
//! `u_c`. Where an increment of `path_tolerance / 8` of the output spacing
//! (the load tolerance of a limit point; at least `2^-max_cuts` of it) is
//! still rejected, a limit point lies within it: the state at `lambda_t` is
//! the end of the gradient flow from `u_c` ([`super::flow::Flow`]), recorded
//! as a [`LimitPoint`] with the energy it released (where a branch only
//! curves too sharply near its fold for the predictor within that load
//! tolerance, the flow runs there too and the point releases next to no
//! energy; the fold itself follows). The tangent predictor is
//! Newton's whatever the primary method (FIRE has none); a level without any
//! predictor is solved by the flow. After an accepted
//! increment the next one grows by the same controller, at most doubled and
//! never past the output spacing. `path_tolerance = inf` switches the control
//! off: every converged level is accepted, failed ones are halved down to
//! `2^-max_cuts` of the spacing, no flow is run and no limit point is
//! recorded (the fallback, where it converges, is taken as it is).
//!
//! **Predictors**: the tangent one where the minimiser offers it
//! ([`super::Minimizer::predict`]: `K(u_c) du = -R - (dR/dlambda) dlambda`
//! at `u_c`; computed once per converged state and scaled to each trial
//! increment), else a linear extrapolation from the last two converged
//! states of the same branch. Where the tangent predictor ran and a state
//! before the last is known, the parabola through it with the tangent's
//! slope at `u_c` (`u = u_c + u'_c dl + a dl^2`, `a` fitted to the state
//! before) replaces the tangent's start where its energy is lower
//! (`quadratic_predictor`; its start residual is third order in the
//! increment, tested). No predictor reaches across a limit point. Where the
//! primary method and the flow both fail, the fallback (FIRE, typically)
//! is tried from `u_c` before giving up.

use super::flow::{Flow, FlowOptions};
use super::{Cause, Counts, LevelError, LevelFailure, LevelStats, Minimizer, SolveFailure};
use crate::model::EnergyModel;

/// The path tolerance of [`StepOptions::default`] (docs/model.md: chosen by
/// the path-tolerance study in BENCHMARKS.md).
pub const DEFAULT_PATH_TOLERANCE: f64 = 0.25;

/// Options of the load stepping.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StepOptions {
    /// Halvings of the increment allowed below the output spacing (bounds the
    /// load tolerance of a limit point from below); default 10.
    pub max_cuts: u32,
    /// Extrapolate the start from the last two converged states (where the
    /// tangent predictor is off or unavailable); default true.
    pub extrapolate: bool,
    /// Predict with the tangent at the last converged state where the
    /// minimiser can (Newton: a positive definite factor of it), else
    /// extrapolate; default true.
    pub tangent_predictor: bool,
    /// Add to the tangent predictor the path's curvature through the state
    /// before the last (`u = u_c + u'_c dl + a dl^2`, `a` fitted to `u_p`),
    /// kept where its energy is below the tangent predictor's; default true.
    pub quadratic_predictor: bool,
    /// The largest path error `|u - u_p|_inf / |u - u_c|_inf` of an accepted
    /// increment (module docs); limit points are located to
    /// `path_tolerance / 8` of the output spacing and the flow past them
    /// follows its trajectory to `path_tolerance / 10` of the model's length
    /// scale per step. `inf` (or `"inf"`): no path control. Default
    /// [`DEFAULT_PATH_TOLERANCE`].
    #[serde(with = "inf_as_text")]
    pub path_tolerance: f64,
}

/// An `f64` that may be infinite in JSON too: written as the string
/// `"inf"` there (JSON has no infinity), read from a number or from
/// `"inf"`.
mod inf_as_text {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if *v == f64::INFINITY {
            s.serialize_str("inf")
        } else {
            s.serialize_f64(*v)
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum NumberOrText {
        Number(f64),
        Text(String),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match NumberOrText::deserialize(d)? {
            NumberOrText::Number(v) => Ok(v),
            NumberOrText::Text(t) if t == "inf" => Ok(f64::INFINITY),
            NumberOrText::Text(t) => Err(serde::de::Error::custom(format!(
                "expected a number or \"inf\", got {t:?}"
            ))),
        }
    }
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            max_cuts: 10,
            extrapolate: true,
            tangent_predictor: true,
            quadratic_predictor: true,
            path_tolerance: DEFAULT_PATH_TOLERANCE,
        }
    }
}

impl StepOptions {
    /// No step cutting, no path control and no retries: one attempt per
    /// output step.
    pub fn no_cuts() -> Self {
        StepOptions {
            max_cuts: 0,
            path_tolerance: f64::INFINITY,
            ..Default::default()
        }
    }

    /// The same options without path control (`path_tolerance = inf`).
    pub fn uncontrolled(self) -> Self {
        StepOptions {
            path_tolerance: f64::INFINITY,
            ..self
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
    /// The step's work, summed over its sub-increments (rejected ones and
    /// flows included): iterations, factorisations, sub-increments accepted
    /// (`levels`) and rejected (`cuts`), limit points crossed, flow steps.
    pub counts: Counts,
    /// Energy released by the snaps at the limit points crossed, pN um.
    pub snap_energy: f64,
    /// Largest path error of an accepted increment of the step (0 when every
    /// increment was a flow or the control is off).
    pub path_error: f64,
    /// Most negative pivots met in the step (> 0: an instability was passed).
    pub negative_pivots: usize,
    /// Negative pivots at the accepted state (> 0: an unstable equilibrium).
    pub final_negative_pivots: usize,
    /// Relative round-off floor of the residual at the accepted state.
    pub residual_floor: f64,
    /// Wall time of the step's minimisations by phase (failed attempts included).
    pub time: super::PhaseTimes,
    /// Method that solved the last sub-level (`newton`, `fire`, `flow`).
    pub method: &'static str,
    /// Relative residual history of the last sub-level.
    pub residual_history: Vec<f64>,
}

impl StepRecord {
    fn new(step: usize, load_factor: f64, method: &'static str) -> Self {
        StepRecord {
            step,
            load_factor,
            u: Vec::new(),
            energy: 0.0,
            residual: 0.0,
            energy_change: 0.0,
            counts: Counts::default(),
            snap_energy: 0.0,
            path_error: 0.0,
            negative_pivots: 0,
            final_negative_pivots: 0,
            residual_floor: 0.0,
            time: super::PhaseTimes::default(),
            method,
            residual_history: Vec::new(),
        }
    }

    /// Add the work of a minimisation (accepted or not).
    fn add_work(&mut self, st: &LevelStats, method: &str) {
        self.counts.add_work(&st.counts);
        self.negative_pivots = self.negative_pivots.max(st.negative_pivots);
        self.time.add(&st.time);
        if method == "flow" {
            self.counts.flow_steps += st.counts.iterations;
        }
    }

    /// Take the accepted level `st` as the step's current state.
    fn accept(&mut self, st: LevelStats, method: &'static str) {
        self.add_work(&st, method);
        self.counts.add_accepted(&st.counts);
        self.residual_floor = st.residual_floor;
        self.counts.levels += 1;
        self.final_negative_pivots = st.final_negative_pivots;
        self.energy = st.energy;
        self.residual = st.residual;
        self.energy_change = st.energy_change;
        self.method = method;
        self.residual_history = st.residual_history;
    }
}

/// A limit point crossed on the path: the last stable state before it and
/// the state the gradient flow reached after it.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitPoint {
    /// The output step in which it was crossed (1-based).
    pub step: usize,
    /// Load factor of the last stable state before it.
    pub load_factor_before: f64,
    /// Load factor at which the flow ran (the limit point lies between).
    pub load_factor: f64,
    /// Energy released by the snap: the branch before it extrapolated to
    /// `load_factor` to first order, less the energy after it, pN um.
    pub energy_released: f64,
    /// Largest nodal translation from the state before to the state after, um.
    pub largest_move_um: f64,
    /// Steps of the flow (or iterations of the fallback that replaced it).
    pub flow_steps: usize,
    /// Method that reached the state after (`flow`, or the fallback's).
    pub method: String,
}

/// The converged steps and, if the path was not completed, why.
#[derive(Debug, Clone)]
pub struct PathResult {
    /// Converged output steps, in order.
    pub steps: Vec<StepRecord>,
    /// The limit points crossed, in order.
    pub limit_points: Vec<LimitPoint>,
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
    let targets = equal_targets(n_steps);
    solve_path_at(model, &targets, u0, primary, fallback, options, on_step)
}

/// The load factors `k / n` of `n` equal output steps.
pub fn equal_targets(n: usize) -> Vec<f64> {
    (1..=n).map(|k| k as f64 / n as f64).collect()
}

/// [`solve_path`] through output load factors `targets` (increasing, in
/// `(0, 1]`, the last usually 1): graded steps, finer where the response
/// changes fast. A step's increments carry over from the step before and
/// never exceed its own spacing.
pub fn solve_path_at(
    model: &mut dyn EnergyModel,
    targets: &[f64],
    u0: &[f64],
    primary: &mut dyn Minimizer,
    mut fallback: Option<&mut dyn Minimizer>,
    options: &StepOptions,
    on_step: &mut dyn FnMut(&StepRecord),
) -> PathResult {
    let mut path = PathFollower::new(model, u0, targets, *options);
    let mut steps = Vec::with_capacity(targets.len());
    let mut failure = None;
    while !path.done() {
        let fb = fallback.as_mut().map(|f| &mut **f as &mut dyn Minimizer);
        match path.advance(model, primary, fb) {
            Ok(mut r) => {
                r.u = path.state().to_vec();
                on_step(&r);
                steps.push(r);
            }
            Err(f) => {
                failure = Some(f);
                break;
            }
        }
    }
    PathResult {
        steps,
        limit_points: path.limit_points,
        failure,
    }
}

/// The tangent of the branch at the converged state, per unit load factor.
enum Slope {
    /// Not computed yet for this state.
    Unknown,
    /// The minimiser offers none here.
    Unavailable,
    /// `du/dlambda`.
    Known(Vec<f64>),
}

/// Follows the quasi-static path of a model through its output load factors,
/// one output step per [`PathFollower::advance`] (module docs). Holds the
/// converged state, the branch it is on, and the flow.
pub struct PathFollower {
    options: StepOptions,
    targets: Vec<f64>,
    next: usize,
    u_c: Vec<f64>,
    lam_c: f64,
    /// The converged state before `u_c` on the same branch.
    prev: Option<(Vec<f64>, f64)>,
    slope: Slope,
    inc: f64,
    /// Half the increment whose rejection began the current cuts, the
    /// increment to go on with after the limit point they locate.
    cruise: Option<f64>,
    translation: Vec<bool>,
    /// The floor of the path error's denominator, um.
    floor: f64,
    flow: Option<Flow>,
    /// The tangent predictor of a path whose primary method has none
    /// (FIRE): the path is the same whichever method corrects it.
    tangent: Option<super::newton::Newton>,
    graph: Option<super::relax::Graph>,
    inside: Vec<bool>,
    u: Vec<f64>,
    /// The start of the last flow.
    start: Vec<f64>,
    u_pred: Vec<f64>,
    u_q: Vec<f64>,
    /// The limit points crossed so far.
    pub limit_points: Vec<LimitPoint>,
}

impl PathFollower {
    /// A follower from `u0` at `lambda = 0` through `targets` (increasing,
    /// in `(0, 1]`).
    pub fn new(model: &dyn EnergyModel, u0: &[f64], targets: &[f64], options: StepOptions) -> Self {
        let n = model.n_free();
        let mut translation = vec![true; n];
        model.translations(&mut translation);
        let first = targets.first().copied().unwrap_or(1.0);
        PathFollower {
            options,
            targets: targets.to_vec(),
            next: 0,
            u_c: u0.to_vec(),
            lam_c: 0.0,
            prev: None,
            slope: Slope::Unknown,
            inc: first,
            cruise: None,
            translation,
            floor: PATH_FLOOR * model.length_scale(),
            flow: None,
            tangent: None,
            graph: None,
            inside: Vec::new(),
            u: vec![0.0; n],
            start: Vec::new(),
            u_pred: vec![0.0; n],
            u_q: Vec::new(),
            limit_points: Vec::new(),
        }
    }

    /// True when every output step has been reached.
    pub fn done(&self) -> bool {
        self.next >= self.targets.len()
    }

    /// The converged state of the last output step (or the start).
    pub fn state(&self) -> &[f64] {
        &self.u_c
    }

    /// The load factor of the last converged state.
    pub fn load_factor(&self) -> f64 {
        self.lam_c
    }

    fn controlled(&self) -> bool {
        self.options.path_tolerance.is_finite()
    }

    /// The path error of `self.u` against the prediction `self.u_pred` and
    /// the converged state `self.u_c` (module docs):
    /// `max_i |u_i - p_i| / (|u_i - c_i| + f l)` over the translations, `l`
    /// the model's length scale and `f` [`PATH_FLOOR`].
    fn path_error(&self) -> f64 {
        let floor = self.floor;
        (0..self.u.len())
            .filter(|&i| self.translation[i])
            .fold(0.0f64, |m, i| {
                let c = (self.u[i] - self.u_pred[i]).abs();
                let d = (self.u[i] - self.u_c[i]).abs();
                m.max(c / (d + floor))
            })
    }

    /// Largest nodal translation between `self.u` and `self.u_c`, um.
    fn largest_move(&self) -> f64 {
        self.largest_move_from(&self.u)
    }

    /// Largest nodal translation between `x` and `self.u_c`, um.
    fn largest_move_from(&self, x: &[f64]) -> f64 {
        (0..x.len())
            .filter(|&i| self.translation[i])
            .fold(0.0f64, |m, i| m.max((x[i] - self.u_c[i]).abs()))
    }

    /// The predicted start of the level `lam_c -> lam_t` into `self.u`
    /// (the model's load factor is `lam_t` on return); false where there is none.
    fn predict(
        &mut self,
        model: &mut dyn EnergyModel,
        primary: &mut dyn Minimizer,
        lam_t: f64,
        acc: &mut StepRecord,
    ) -> bool {
        let o = self.options;
        let dl = lam_t - self.lam_c;
        self.u.copy_from_slice(&self.u_c);
        if o.tangent_predictor && matches!(self.slope, Slope::Unknown) {
            let mut ps = LevelStats::default();
            let mut ok = primary.predict(model, &self.u_c, self.lam_c, lam_t, &mut self.u, &mut ps);
            if !ok && self.options.path_tolerance.is_finite() {
                let newton = self
                    .tangent
                    .get_or_insert_with(|| super::newton::Newton::new(Default::default()));
                ok = newton.predict(model, &self.u_c, self.lam_c, lam_t, &mut self.u, &mut ps);
            }
            acc.add_work(&ps, "");
            self.slope = if ok {
                Slope::Known(
                    self.u
                        .iter()
                        .zip(&self.u_c)
                        .map(|(a, b)| (a - b) / dl)
                        .collect(),
                )
            } else {
                Slope::Unavailable
            };
        }
        model.set_load_factor(lam_t);
        if let (true, Slope::Known(slope)) = (o.tangent_predictor, &self.slope) {
            for i in 0..self.u.len() {
                self.u[i] = self.u_c[i] + slope[i] * dl;
            }
            if let (true, Some((u_p, lam_p))) = (o.quadratic_predictor, self.prev.as_ref()) {
                let t = std::time::Instant::now();
                self.u_q.resize(self.u.len(), 0.0);
                quadratic(
                    &self.u,
                    &self.u_c,
                    u_p,
                    [*lam_p, self.lam_c, lam_t],
                    &mut self.u_q,
                );
                if model.energy(&self.u_q) < model.energy(&self.u) {
                    std::mem::swap(&mut self.u, &mut self.u_q);
                    acc.counts.quadratic_starts += 1;
                }
                acc.time.line_search_s += t.elapsed().as_secs_f64();
            }
            return true;
        }
        if let (true, Some((u_p, lam_p))) = (o.extrapolate, self.prev.as_ref()) {
            let s = dl / (self.lam_c - lam_p);
            for i in 0..self.u.len() {
                self.u[i] += s * (self.u_c[i] - u_p[i]);
            }
            return true;
        }
        false
    }

    /// Make `self.u` (at `lam_t`) the converged state.
    fn take(&mut self, lam_t: f64, same_branch: bool) {
        let old = std::mem::replace(&mut self.u_c, self.u.clone());
        self.prev = same_branch.then_some((old, self.lam_c));
        self.lam_c = lam_t;
        self.slope = Slope::Unknown;
    }

    /// The start of a flow at `lam_t` into `self.u`: `u_c` moved by the
    /// tangent of its branch over the increment where that is known (the
    /// stable modes relaxed to the new load, as a slowly loaded gel has them
    /// when it reaches the limit point; from `u_c` itself the flow would
    /// first spend tens of steps on the relaxation of the load jump, whose
    /// time scales span the network's whole spectrum).
    ///
    /// Near a limit point the tangent grows without bound along the mode
    /// that goes soft, and the tangent step with it, which could carry the
    /// start past the basin the flow would reach: the step is taken only
    /// where its largest nodal translation is at most twice the largest
    /// motion of the prescribed DOFs over the increment (plus the path
    /// error's floor; the elastic response to a moved boundary moves no node
    /// much farther than the boundary), else the flow starts from `u_c`
    /// (always, for a model loaded by forces only).
    fn flow_start(&mut self, model: &mut dyn EnergyModel, lam_t: f64) {
        model.set_load_factor(lam_t);
        self.u.copy_from_slice(&self.u_c);
        if let Slope::Known(slope) = &self.slope {
            let dl = lam_t - self.lam_c;
            let push = (0..slope.len())
                .filter(|&i| self.translation[i])
                .fold(0.0f64, |m, i| m.max((slope[i] * dl).abs()));
            let bound = 2.0 * model.prescribed_rate() * dl + self.floor;
            if push <= bound {
                for (x, s) in self.u.iter_mut().zip(slope) {
                    *x += s * dl;
                }
            }
        }
        self.start.clear();
        self.start.extend_from_slice(&self.u);
    }

    /// The energy of the branch that ends at the limit point, extrapolated
    /// to `lam_t` to first order: `U(u_c) + (dU/dlambda) (lam_t - lam_c)`,
    /// the load derivative at fixed free unknowns (the envelope theorem: at
    /// an equilibrium that is the branch's own), by a forward difference
    /// over a millionth of the increment. The energy a snap releases is this
    /// less the energy after it; its error is second order in the load
    /// tolerance. The model's load factor is `lam_t` on return.
    fn branch_energy(&mut self, model: &mut dyn EnergyModel, lam_t: f64) -> f64 {
        let dl = lam_t - self.lam_c;
        let h = 1e-6 * dl;
        model.set_load_factor(self.lam_c);
        let e_c = model.energy(&self.u_c);
        model.set_load_factor(self.lam_c + h);
        let e_h = model.energy(&self.u_c);
        model.set_load_factor(lam_t);
        e_c + (e_h - e_c) / h * dl
    }

    fn flow_options(&self, model: &dyn EnergyModel) -> FlowOptions {
        FlowOptions {
            local_error_um: self.options.path_tolerance.min(1.0) * 0.1 * model.length_scale(),
            ..FlowOptions::default()
        }
    }

    /// The gradient flow of the whole model from `self.u` (at the model's
    /// load factor), in place.
    fn global_flow(&mut self, model: &mut dyn EnergyModel) -> Result<LevelStats, LevelError> {
        let options = self.flow_options(model);
        let flow = self.flow.get_or_insert_with(|| Flow::new(options));
        flow.options = options;
        flow.minimize(model, &mut self.u)
    }

    /// The flow past a limit point where the snap is local: the unknowns
    /// that the rejected corrector moved most (`seeds`), grown by
    /// [`LOCAL_FLOW_HOPS`] rings of the tangent's graph (at most
    /// [`LOCAL_FLOW_SHARE`] of the unknowns), flow from `self.u` with the
    /// others held ([`EnergyModel::restrict`]); then the primary minimiser
    /// relaxes the whole model from there on a leash of `path_tolerance`
    /// times the flow's own largest move (plus the path error's floor): an
    /// elastic response of the rest to the snap moves less than the snap.
    /// Where the relaxation strays farther (the snap reaches beyond the
    /// region, or sets off another), the unknowns it moved most join the
    /// seeds and the flow goes on from where it stopped over a region of
    /// twice the rings and twice the share, up to [`LOCAL_FLOW_ROUNDS`]
    /// times. The relaxed state is kept
    /// (in `self.u`) when it is a minimum; `None` (and `self.u`
    /// unspecified) otherwise.
    fn local_flow(
        &mut self,
        model: &mut dyn EnergyModel,
        primary: &mut dyn Minimizer,
        seeds: &[u32],
        acc: &mut StepRecord,
    ) -> Option<LevelStats> {
        let n = self.u.len();
        let mut seeds = seeds.to_vec();
        for round in 0..LOCAL_FLOW_ROUNDS {
            let widen = 1usize << round;
            let cap = ((LOCAL_FLOW_SHARE * widen as f64 * n as f64) as usize).clamp(1, n);
            let graph = self
                .graph
                .get_or_insert_with(|| super::relax::Graph::new(model.pattern()));
            self.inside.resize(n, false);
            super::relax::grow(
                graph,
                &seeds,
                LOCAL_FLOW_HOPS * widen,
                cap,
                &mut self.inside,
            );
            let mut r = model.restrict(&self.u, &self.inside)?;
            let mut local: Vec<f64> = r.free.iter().map(|&f| self.u[f as usize]).collect();
            let mut flow = Flow::new(self.flow_options(model));
            let st = match flow.minimize(r.model.as_mut(), &mut local) {
                Ok(st) => st,
                Err(e) => {
                    acc.counts.flow_steps += e.stats.counts.iterations;
                    acc.counts.local_factorizations += e.stats.counts.factorizations;
                    return None;
                }
            };
            acc.counts.flow_steps += st.counts.iterations;
            acc.counts.local_factorizations += st.counts.factorizations;
            acc.time.local_s += st.time.total();
            for (&f, &v) in r.free.iter().zip(&local) {
                self.u[f as usize] = v;
            }
            let flowed = self.largest_between(&self.u, &self.start);
            self.u_pred.copy_from_slice(&self.u);
            let leash = self.options.path_tolerance * flowed + self.floor;
            primary.set_leash(Some(leash));
            let mut outcome = primary.minimize(model, &mut self.u);
            primary.set_leash(None);
            // A method that ignores the leash (FIRE) is held to it here.
            if outcome.is_ok() {
                let moved = self.largest_between(&self.u, &self.u_pred);
                if moved > leash {
                    outcome = Err(LevelError::new(
                        LevelFailure::LeftBranch { radius_um: leash },
                        outcome.unwrap_or_default(),
                    ));
                }
            }
            match outcome {
                Ok(polish) if polish.final_negative_pivots == 0 && polish.counts.escapes == 0 => {
                    return Some(polish);
                }
                Ok(polish) => {
                    acc.add_work(&polish, primary.name());
                    return None;
                }
                Err(e) => {
                    acc.add_work(&e.stats, primary.name());
                    if !matches!(e.failure, LevelFailure::LeftBranch { .. }) {
                        return None;
                    }
                    // Where the relaxation strayed: more seeds, and on from
                    // the flow's state.
                    seeds.extend(self.moved_most());
                    self.u.copy_from_slice(&self.u_pred);
                }
            }
        }
        None
    }

    /// Largest translation between `a` and `b`, um.
    fn largest_between(&self, a: &[f64], b: &[f64]) -> f64 {
        (0..a.len())
            .filter(|&i| self.translation[i])
            .fold(0.0f64, |m, i| m.max((a[i] - b[i]).abs()))
    }

    /// The unknowns the last corrector moved most from its prediction
    /// (`self.u` against `self.u_pred`): every translation within a tenth
    /// of the largest.
    fn moved_most(&self) -> Vec<u32> {
        let d = |i: usize| (self.u[i] - self.u_pred[i]).abs();
        let max = (0..self.u.len())
            .filter(|&i| self.translation[i])
            .fold(0.0f64, |m, i| m.max(d(i)));
        if !(max > 0.0 && max.is_finite()) {
            return Vec::new();
        }
        (0..self.u.len())
            .filter(|&i| self.translation[i] && d(i) >= 0.1 * max)
            .map(|i| i as u32)
            .collect()
    }

    /// Solve the next output step; on failure the converged state stays
    /// the last one reached and the model's load factor its own.
    pub fn advance(
        &mut self,
        model: &mut dyn EnergyModel,
        primary: &mut dyn Minimizer,
        mut fallback: Option<&mut dyn Minimizer>,
    ) -> Result<StepRecord, SolveFailure> {
        let k = self.next + 1;
        let n_steps = self.targets.len();
        let target = self.targets[self.next];
        let spacing = target - if k > 1 { self.targets[k - 2] } else { 0.0 };
        let o = self.options;
        let eta = o.path_tolerance;
        let control = self.controlled();
        // Never below 1e-12 of the spacing: the load factor must move.
        let smallest = (spacing / 2f64.powi(o.max_cuts as i32)).max(1e-12 * spacing);
        let fold_inc = if control {
            (eta / 8.0 * spacing).clamp(smallest, spacing)
        } else {
            smallest
        };
        self.inc = self.inc.min(spacing);
        let mut acc = StepRecord::new(k, target, primary.name());
        let evaluations_before = model.evaluations();
        let mut causes: Vec<Cause> = Vec::new();
        let mut last_hist = Vec::new();
        while self.lam_c < target - 1e-14 {
            let lam_t = if target - self.lam_c <= self.inc * (1.0 + 1e-9) {
                target
            } else {
                self.lam_c + self.inc
            };
            let dl = lam_t - self.lam_c;
            let cause = |method: &str, e: &LevelError, predicted: bool| Cause {
                method: method.to_string(),
                failure: e.failure.clone(),
                load_factor: lam_t,
                extrapolated: predicted,
                iterations: e.stats.counts.iterations,
                residual: e.stats.residual,
                energy_change: e.stats.energy_change,
                negative_pivots: e.stats.negative_pivots,
            };
            let predicted = self.predict(model, primary, lam_t, &mut acc);
            if !predicted && control {
                // No predictor: the level is the flow's.
                self.flow_start(model, lam_t);
                match self.global_flow(model) {
                    Ok(st) => {
                        acc.accept(st, "flow");
                        // The next level extrapolates from here.
                        self.take(lam_t, true);
                        continue;
                    }
                    Err(e) => {
                        acc.add_work(&e.stats, "flow");
                        causes.push(cause("flow", &e, false));
                        last_hist = e.stats.residual_history.clone();
                        self.u.copy_from_slice(&self.u_c);
                    }
                }
            }
            self.u_pred.copy_from_slice(&self.u);
            if control && predicted && eta < 1.0 {
                let step = self.largest_move_from(&self.u_pred);
                primary.set_leash(Some(2.0 * eta / (1.0 - eta) * (step + self.floor)));
            }
            let outcome = primary.minimize(model, &mut self.u);
            primary.set_leash(None);
            // The factor of the next cut: from the error where it is known.
            let shrink = match outcome {
                Ok(st) => {
                    let e = if predicted { self.path_error() } else { 0.0 };
                    let stable = st.final_negative_pivots == 0 && st.counts.escapes == 0;
                    if !control || (stable && e <= eta) {
                        let grow = if e > 0.0 {
                            (0.9 * (eta / e).sqrt()).clamp(0.5, 2.0)
                        } else {
                            2.0
                        };
                        acc.accept(st, primary.name());
                        if control {
                            acc.path_error = acc.path_error.max(e);
                        }
                        self.take(lam_t, true);
                        self.inc = (dl * grow).clamp(fold_inc, spacing);
                        if self.cruise.is_some_and(|c| dl >= c) {
                            self.cruise = None;
                        }
                        causes.clear();
                        continue;
                    }
                    acc.add_work(&st, primary.name());
                    primary.forget_state();
                    if stable {
                        (0.9 * (eta / e).sqrt()).clamp(0.1, 0.5)
                    } else {
                        0.5
                    }
                }
                Err(e) => {
                    acc.add_work(&e.stats, primary.name());
                    primary.forget_state();
                    if !matches!(e.failure, LevelFailure::LeftBranch { .. }) {
                        causes.push(cause(primary.name(), &e, predicted));
                        last_hist = e.stats.residual_history.clone();
                    }
                    0.5
                }
            };
            self.cruise.get_or_insert(0.5 * dl);
            if dl > fold_inc * (1.0 + 1e-9) {
                self.inc = (dl * shrink).max(fold_inc);
                acc.counts.cuts += 1;
                continue;
            }
            // A limit point within the smallest increment: the flow from
            // the last stable state (local where the snap is), else the
            // fallback.
            let seeds = self.moved_most();
            let e_before = self.branch_energy(model, lam_t);
            let flow_steps_before = acc.counts.flow_steps;
            // (stats, the method of the last level, the method past the point)
            let mut reached: Option<(LevelStats, &'static str, &'static str)> = None;
            if control {
                self.flow_start(model, lam_t);
                if !seeds.is_empty() {
                    if let Some(st) = self.local_flow(model, primary, &seeds, &mut acc) {
                        // The polish is the primary's work.
                        reached = Some((st, primary.name(), "flow"));
                    }
                }
                if reached.is_none() {
                    self.flow_start(model, lam_t);
                    match self.global_flow(model) {
                        Ok(st) => reached = Some((st, "flow", "flow")),
                        Err(e) => {
                            acc.add_work(&e.stats, "flow");
                            causes.push(cause("flow", &e, false));
                            last_hist = e.stats.residual_history.clone();
                        }
                    }
                }
            }
            if reached.is_none() {
                if let Some(fb) = fallback.as_deref_mut() {
                    model.set_load_factor(lam_t);
                    self.u.copy_from_slice(&self.u_c);
                    match fb.minimize(model, &mut self.u) {
                        Ok(st) => reached = Some((st, fb.name(), fb.name())),
                        Err(e) => {
                            acc.add_work(&e.stats, fb.name());
                            causes.push(cause(fb.name(), &e, false));
                            last_hist = e.stats.residual_history.clone();
                        }
                    }
                }
            }
            let Some((st, method, via)) = reached else {
                model.set_load_factor(self.lam_c);
                // This step is not stored: neither are its limit points.
                self.limit_points.retain(|p| p.step != k);
                return Err(SolveFailure {
                    step: k,
                    steps: n_steps,
                    load_factor: target,
                    converged_load_factor: self.lam_c,
                    smallest_increment: dl,
                    causes,
                    residual_history: last_hist,
                });
            };
            let released = e_before - st.energy;
            let largest_move = self.largest_move();
            acc.accept(st, method);
            let flow_steps = acc.counts.flow_steps - flow_steps_before;
            if control {
                acc.counts.limit_points += 1;
                acc.snap_energy += released;
                self.limit_points.push(LimitPoint {
                    step: k,
                    load_factor_before: self.lam_c,
                    load_factor: lam_t,
                    energy_released: released,
                    largest_move_um: largest_move,
                    flow_steps,
                    method: via.to_string(),
                });
            }
            self.take(lam_t, false);
            // The snap is behind: go on with half the increment whose
            // rejection began the cuts that located it.
            self.inc = self.cruise.take().unwrap_or(dl).max(dl);
            causes.clear();
        }
        self.lam_c = target;
        self.next += 1;
        acc.load_factor = target;
        acc.counts.evaluations = model.evaluations() - evaluations_before;
        Ok(acc)
    }
}

/// The floor of the path error's denominator, in units of the model's
/// length scale (the mean element length of a frame): a correction of at
/// most `path_tolerance` times this is accepted at a node the increment did
/// not move, so a snap is seen down to about `path_tolerance / (1 -
/// path_tolerance)` times it.
pub const PATH_FLOOR: f64 = 0.1;

/// Rings of the tangent's graph around the unknowns a snap moves that its
/// local flow includes.
pub const LOCAL_FLOW_HOPS: usize = 60;
/// The local flow holds at most this share of the free unknowns.
pub const LOCAL_FLOW_SHARE: f64 = 0.1;
/// Rounds of a local flow, its region grown where the relaxation after it
/// strayed.
pub const LOCAL_FLOW_ROUNDS: usize = 3;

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
