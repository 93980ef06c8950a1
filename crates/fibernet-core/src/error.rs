//! The error type of `fibernet-core`.

use thiserror::Error;

/// Everything that can go wrong in the core: bad input (named by field and
/// rule), structural problems, and solver failures with their history.
#[derive(Debug, Error)]
pub enum CoreError {
    /// An input field breaks a rule; `field` is a path such as `material.radius_um`.
    #[error("{field}: {rule}")]
    Invalid {
        /// Path of the offending field.
        field: String,
        /// The rule it breaks, with the value found.
        rule: String,
    },
    /// The structure has an unrestrained rigid-body mode (or a free unattached node).
    #[error("floppy structure: {0}")]
    Floppy(String),
    /// The linear solver met a singular matrix.
    #[error("singular tangent: {0}")]
    Singular(crate::solve::SingularCause),
}

impl CoreError {
    /// Shorthand for [`CoreError::Invalid`].
    pub fn invalid(field: impl Into<String>, rule: impl Into<String>) -> Self {
        CoreError::Invalid {
            field: field.into(),
            rule: rule.into(),
        }
    }
}

/// A number for a message: plain with up to three decimals in
/// `[1e-3, 1e7)`, else in scientific notation (never 300 digits).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-3..1e7).contains(&x.abs()) {
        let s = format!("{x:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.3e}")
    }
}
