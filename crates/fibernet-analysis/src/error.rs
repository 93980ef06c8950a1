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
    /// Drawing or writing a figure failed.
    #[error("figure {name}: {reason}")]
    Figure {
        /// Figure file name.
        name: String,
        /// The cause.
        reason: String,
    },
    /// Reading results failed.
    #[error("{0}")]
    Source(String),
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
