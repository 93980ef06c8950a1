//! Solver choice and options, as given in input files.

use serde::{Deserialize, Serialize};

use crate::solve::{Fire, FireOptions, Minimizer, Newton, NewtonOptions, StepOptions};

/// The minimiser of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SolverMethod {
    /// Safeguarded Newton (line search, regularisation, saddle escape, step cuts).
    #[default]
    Newton,
    /// FIRE with diagonal masses.
    Fire,
    /// Newton without any safeguard (Cholesky, full steps, no cuts, no fallback):
    /// for demonstrating where it fails.
    PlainNewton,
}

/// The `solver` block of an input file; every field optional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// Which minimiser.
    /// Default: `"newton"`.
    pub method: SolverMethod,
    /// Newton options.
    pub newton: NewtonOptions,
    /// FIRE options.
    pub fire: FireOptions,
    /// Load stepping options.
    pub stepping: StepOptions,
    /// Try FIRE where Newton fails at the smallest increment (Newton only).
    /// Default: `true`.
    pub fallback: bool,
}

/// The smallest path tolerance accepted (the study measured 0.0625 as
/// converged to 2e-9 on the quick pair; far below, increments only shrink).
pub const MIN_PATH_TOLERANCE: f64 = 1e-3;

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            method: SolverMethod::default(),
            newton: NewtonOptions::default(),
            fire: FireOptions::default(),
            stepping: StepOptions::default(),
            fallback: true,
        }
    }
}

/// The minimisers a [`SolverSpec`] asks for: primary, optional fallback, stepping.
pub struct Solvers {
    /// Primary minimiser.
    pub primary: Box<dyn Minimizer>,
    /// Fallback minimiser.
    pub fallback: Option<Box<dyn Minimizer>>,
    /// Load stepping options.
    pub stepping: StepOptions,
}

impl SolverSpec {
    /// Check the numeric options.
    pub fn validate(&self, path: &str) -> Result<(), crate::CoreError> {
        let t = [
            (
                "newton.tolerances.residual_rel",
                self.newton.tolerances.residual_rel,
            ),
            (
                "newton.tolerances.energy_rel",
                self.newton.tolerances.energy_rel,
            ),
            (
                "fire.tolerances.residual_rel",
                self.fire.tolerances.residual_rel,
            ),
            (
                "fire.tolerances.energy_rel",
                self.fire.tolerances.energy_rel,
            ),
            ("fire.dt_start", self.fire.dt_start),
            ("fire.dt_max", self.fire.dt_max),
            ("fire.max_seconds", self.fire.max_seconds),
        ];
        for (name, v) in t {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::CoreError::invalid(
                    format!("{path}.{name}"),
                    format!("must be a positive finite number, got {v}"),
                ));
            }
        }
        for (name, v) in [
            ("newton.max_iterations", self.newton.max_iterations),
            ("fire.max_iterations", self.fire.max_iterations),
            ("fire.mass_refresh", self.fire.mass_refresh),
        ] {
            if v == 0 {
                return Err(crate::CoreError::invalid(
                    format!("{path}.{name}"),
                    "must be >= 1, got 0",
                ));
            }
        }
        self.validate_fire(path)?;
        let floor = self.newton.flip_floor;
        if !(floor.is_finite() && floor >= 0.0) {
            return Err(crate::CoreError::invalid(
                format!("{path}.newton.flip_floor"),
                format!("must be a finite number >= 0, got {floor}"),
            ));
        }
        let r = &self.newton.relax;
        let shares = [
            ("newton.relax.share", r.share),
            ("newton.relax.max_unknowns_share", r.max_unknowns_share),
        ];
        for (name, v) in shares {
            if !(v > 0.0 && v <= 1.0) {
                return Err(crate::CoreError::invalid(
                    format!("{path}.{name}"),
                    format!("must be in (0, 1], got {v}"),
                ));
            }
        }
        if !(r.above_rel.is_finite() && r.above_rel >= 0.0) {
            return Err(crate::CoreError::invalid(
                format!("{path}.newton.relax.above_rel"),
                format!("must be a finite number >= 0, got {}", r.above_rel),
            ));
        }
        for (name, v) in [
            ("newton.relax.max_seeds", r.max_seeds),
            ("newton.relax.max_iterations", r.max_iterations),
        ] {
            if v == 0 {
                return Err(crate::CoreError::invalid(
                    format!("{path}.{name}"),
                    "must be >= 1, got 0",
                ));
            }
        }
        let eta = self.stepping.path_tolerance;
        if !(eta >= MIN_PATH_TOLERANCE && (eta < 1.0 || eta == f64::INFINITY)) {
            return Err(crate::CoreError::invalid(
                format!("{path}.stepping.path_tolerance"),
                format!(
                    "must be in [{MIN_PATH_TOLERANCE}, 1) (below, every increment is cut to the floor and the path crawls), or inf for no path control, got {eta:e}"
                ),
            ));
        }
        if self.stepping.max_cuts > 60 {
            return Err(crate::CoreError::invalid(
                format!("{path}.stepping.max_cuts"),
                format!("must be <= 60, got {}", self.stepping.max_cuts),
            ));
        }
        Ok(())
    }

    /// FIRE's own rules (Bitzek et al., PRL 97, 2006): `dt` grows by
    /// `f_inc > 1` and shrinks by `f_dec` in (0, 1) up to `dt_max >=
    /// dt_start`; the mixing `alpha_start` in (0, 1] decays by `f_alpha` in
    /// (0, 1].
    fn validate_fire(&self, path: &str) -> Result<(), crate::CoreError> {
        let f = &self.fire;
        let bad = |name: &str, rule: &str, v: f64| {
            Err(crate::CoreError::invalid(
                format!("{path}.fire.{name}"),
                format!("{rule}, got {v}"),
            ))
        };
        if !(f.f_inc > 1.0 && f.f_inc.is_finite()) {
            return bad("f_inc", "must be a finite number > 1", f.f_inc);
        }
        if !(f.f_dec > 0.0 && f.f_dec < 1.0) {
            return bad("f_dec", "must be in (0, 1)", f.f_dec);
        }
        if !(f.alpha_start > 0.0 && f.alpha_start <= 1.0) {
            return bad("alpha_start", "must be in (0, 1]", f.alpha_start);
        }
        if !(f.f_alpha > 0.0 && f.f_alpha <= 1.0) {
            return bad("f_alpha", "must be in (0, 1]", f.f_alpha);
        }
        if f.dt_start > f.dt_max {
            return Err(crate::CoreError::invalid(
                format!("{path}.fire.dt_start"),
                format!("must be <= fire.dt_max ({}), got {}", f.dt_max, f.dt_start),
            ));
        }
        Ok(())
    }

    /// Build the minimisers.
    pub fn build(&self) -> Solvers {
        match self.method {
            SolverMethod::Newton => Solvers {
                primary: Box::new(Newton::new(self.newton)),
                fallback: self
                    .fallback
                    .then(|| Box::new(Fire::new(self.fire)) as Box<dyn Minimizer>),
                stepping: self.stepping,
            },
            SolverMethod::Fire => Solvers {
                primary: Box::new(Fire::new(self.fire)),
                fallback: None,
                stepping: self.stepping,
            },
            SolverMethod::PlainNewton => Solvers {
                primary: Box::new(Newton::new(NewtonOptions {
                    tolerances: self.newton.tolerances,
                    max_iterations: self.newton.max_iterations,
                    ..NewtonOptions::plain()
                })),
                fallback: None,
                stepping: StepOptions::no_cuts(),
            },
        }
    }
}
