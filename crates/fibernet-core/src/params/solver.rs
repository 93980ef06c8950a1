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
    pub method: SolverMethod,
    /// Newton options.
    pub newton: NewtonOptions,
    /// FIRE options.
    pub fire: FireOptions,
    /// Load stepping options.
    pub stepping: StepOptions,
    /// Try FIRE where Newton fails at the smallest increment (Newton only).
    pub fallback: bool,
}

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
        if self.newton.max_iterations == 0 {
            return Err(crate::CoreError::invalid(
                format!("{path}.newton.max_iterations"),
                "must be >= 1, got 0",
            ));
        }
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
        if !(eta > 0.0 && (eta < 1.0 || eta == f64::INFINITY)) {
            return Err(crate::CoreError::invalid(
                format!("{path}.stepping.path_tolerance"),
                format!("must be in (0, 1), or inf for no path control, got {eta}"),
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
