//! FIRE: the Fast Inertial Relaxation Engine, an independent minimiser.
//!
//! Bitzek et al., PRL 97, 170201 (2006), with the corrections of FIRE 2.0
//! (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)): semi-implicit
//! Euler steps of `M dv/dt = F = -R`, velocity mixing
//! `v <- (1 - a) v + a |v| F / |F|`, and on `P = F . v <= 0` a half step
//! back, `v = 0`, `dt <- dt f_dec`, `a <- a_start`; after `n_delay` steps with
//! `P > 0`, `dt <- min(dt f_inc, dt_max)` and `a <- a f_a`.
//!
//! The masses are the diagonal of the tangent (`m_i = max(K_ii, 1e-3 mean)`),
//! refreshed every `mass_refresh` iterations: this diagonal preconditioning
//! is what makes a first-order method usable on beams, whose axial and
//! bending stiffnesses differ by `(l / r)^2`. Everything is done in the
//! scaled coordinates `y = sqrt(m) u`, where the masses are one.
//!
//! Budget: at most `max_iterations` iterations and `max_seconds` seconds per
//! level, after which the level fails with its cause; as a fallback at the
//! smallest increment that ends the path with the converged steps kept.
//!
//! Convergence: the same residual test as Newton, and the energy change over
//! one iteration below `energy_rel * |U|`. FIRE uses no factorisation and no
//! line search: it shares only the energy and residual with Newton, so the two
//! cross-check each other.

use super::linear::norm;
use super::{converged_residual, dot, LevelError, LevelFailure, LevelStats, Minimizer, Tolerances};
use crate::model::EnergyModel;

/// Options of [`Fire`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FireOptions {
    /// Convergence tolerances.
    pub tolerances: Tolerances,
    /// Iteration limit per level (a fallback that needs more is not converging).
    /// Default: `200000`.
    pub max_iterations: usize,
    /// Time budget per level, s: past it the level fails with
    /// [`LevelFailure::TimeLimit`] and what converged before it is kept.
    /// Default: `300.0`.
    pub max_seconds: f64,
    /// Initial time step (scaled units).
    /// Default: `0.05`.
    pub dt_start: f64,
    /// Largest time step.
    /// Default: `0.5`.
    pub dt_max: f64,
    /// Steps with `P > 0` before `dt` may grow.
    /// Default: `5`.
    pub n_delay: usize,
    /// Growth factor of `dt`.
    /// Default: `1.1`.
    pub f_inc: f64,
    /// Reduction factor of `dt`.
    /// Default: `0.5`.
    pub f_dec: f64,
    /// Initial mixing parameter.
    /// Default: `0.1`.
    pub alpha_start: f64,
    /// Decay of the mixing parameter.
    /// Default: `0.99`.
    pub f_alpha: f64,
    /// Iterations between recomputations of the masses.
    /// Default: `2000`.
    pub mass_refresh: usize,
}

impl Default for FireOptions {
    fn default() -> Self {
        FireOptions {
            tolerances: Tolerances::default(),
            max_iterations: 200_000,
            max_seconds: 300.0,
            dt_start: 0.05,
            dt_max: 0.5,
            n_delay: 5,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha_start: 0.1,
            f_alpha: 0.99,
            mass_refresh: 2000,
        }
    }
}

/// The FIRE minimiser.
#[derive(Debug)]
pub struct Fire {
    /// Options.
    pub options: FireOptions,
    g: Vec<f64>,
    h: Vec<f64>,
    inv_sqrt_m: Vec<f64>,
    v: Vec<f64>,
}

impl Fire {
    /// A FIRE minimiser with these options.
    pub fn new(options: FireOptions) -> Self {
        Fire {
            options,
            g: Vec::new(),
            h: Vec::new(),
            inv_sqrt_m: Vec::new(),
            v: Vec::new(),
        }
    }

    fn masses(&mut self, model: &mut dyn EnergyModel, u: &[f64]) {
        model.hessian(u, &mut self.g, &mut self.h);
        let pat = model.pattern();
        let diag: Vec<f64> = pat.diag_pos.iter().map(|&p| self.h[p as usize]).collect();
        let mean = diag.iter().map(|d| d.abs()).sum::<f64>() / diag.len().max(1) as f64;
        for (k, d) in diag.iter().enumerate() {
            self.inv_sqrt_m[k] = 1.0 / d.max(1e-3 * mean).max(f64::MIN_POSITIVE).sqrt();
        }
    }
}

impl Minimizer for Fire {
    fn name(&self) -> &'static str {
        "fire"
    }

    fn minimize(
        &mut self,
        model: &mut dyn EnergyModel,
        u: &mut [f64],
    ) -> Result<LevelStats, LevelError> {
        let o = self.options;
        let n = model.n_free();
        self.g.resize(n, 0.0);
        self.h.resize(model.pattern().nnz(), 0.0);
        self.inv_sqrt_m.resize(n, 0.0);
        self.v.clear();
        self.v.resize(n, 0.0);
        let mut stats = LevelStats::default();
        let floor = model.force_floor();
        let mut dt = o.dt_start;
        let mut alpha = o.alpha_start;
        let mut n_pos = 0usize;
        let mut e_prev = f64::NAN;
        let mut fy = vec![0.0; n];
        let start = std::time::Instant::now();
        for it in 0..=o.max_iterations {
            if it % 64 == 0 && it > 0 && start.elapsed().as_secs_f64() > o.max_seconds {
                return Err(LevelError::new(
                    LevelFailure::TimeLimit {
                        seconds: o.max_seconds,
                    },
                    stats,
                ));
            }
            let t = std::time::Instant::now();
            if it % o.mass_refresh.max(1) == 0 {
                self.masses(model, u);
            }
            let ev = model.gradient(u, &mut self.g);
            super::timing::lap(&mut stats.time.assembly_s, t);
            let rn = norm(&self.g);
            if !(rn.is_finite() && ev.energy.is_finite()) {
                return Err(LevelError::new(LevelFailure::Diverged, stats));
            }
            let scale = ev.force_scale.max(floor);
            stats.counts.iterations = it;
            stats.energy = ev.energy;
            stats.residual = rn / scale;
            stats.residual_floor = ev.force_noise / scale;
            if it % 100 == 0 {
                stats.residual_history.push(rn / scale);
            }
            let escale = ev.energy.abs().max(floor * model.length_scale());
            let de = (ev.energy - e_prev).abs();
            stats.energy_change = de;
            if converged_residual(rn, scale, floor.max(ev.force_noise), &o.tolerances)
                && de <= o.tolerances.energy_rel * escale
            {
                stats.residual_history.push(rn / scale);
                return Ok(stats);
            }
            if it == o.max_iterations {
                break;
            }
            e_prev = ev.energy;
            for k in 0..n {
                fy[k] = -self.g[k] * self.inv_sqrt_m[k];
            }
            let p = dot(&fy, &self.v);
            if p > 0.0 {
                n_pos += 1;
                if n_pos > o.n_delay {
                    dt = (dt * o.f_inc).min(o.dt_max);
                    alpha *= o.f_alpha;
                }
            } else {
                n_pos = 0;
                dt = (dt * o.f_dec).max(1e-6 * o.dt_max);
                alpha = o.alpha_start;
                for k in 0..n {
                    u[k] -= 0.5 * dt * self.v[k] * self.inv_sqrt_m[k];
                    self.v[k] = 0.0;
                }
            }
            for k in 0..n {
                self.v[k] += dt * fy[k];
            }
            let vn = norm(&self.v);
            let fnorm = norm(&fy);
            if fnorm > 0.0 {
                let c = alpha * vn / fnorm;
                for k in 0..n {
                    self.v[k] = (1.0 - alpha) * self.v[k] + c * fy[k];
                }
            }
            for k in 0..n {
                u[k] += dt * self.v[k] * self.inv_sqrt_m[k];
            }
        }
        Err(LevelError::new(LevelFailure::MaxIterations, stats))
    }
}
