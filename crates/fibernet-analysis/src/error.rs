//! The error type of `fibernet-analysis`.

use thiserror::Error;

/// Errors of analysis and plotting.
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// The scene data lack what a measure needs.
    #[error("scene {scene}: {reason}")]
    Data {
        /// Scene id.
        scene: String,
        /// What is missing or wrong.
        reason: String,
    },
    /// A backend could not draw or write a figure.
    #[error("figure {name}")]
    Figure {
        /// Figure file name.
        name: String,
        /// The backend's error.
        #[source]
        cause: crate::figures::DrawError,
    },
    /// The source of the records could not give one (its own error, which
    /// names the file).
    #[error(transparent)]
    Source(Box<dyn std::error::Error + Send + Sync>),
    /// An analysis option or zone rule is out of its range.
    #[error("{field} {rule}")]
    Option {
        /// The option, by its dotted name (`rings.width_um`).
        field: String,
        /// The rule and the value given (`must be > 0, got 0`).
        rule: String,
    },
    /// Writing a report failed.
    #[error("{path}: {cause}")]
    Io {
        /// File concerned.
        path: String,
        /// The cause (in the message, not a chained source: a chain would
        /// print it twice).
        cause: std::io::Error,
    },
}
