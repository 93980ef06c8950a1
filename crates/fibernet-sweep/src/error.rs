//! The error type of `fibernet-sweep`.

use thiserror::Error;

/// Errors of planning and running sweeps.
#[derive(Debug, Error)]
pub enum SweepError {
    /// The model or its input is wrong.
    #[error(transparent)]
    Core(#[from] fibernet_core::CoreError),
    /// Writing or reading a result file failed.
    #[error(transparent)]
    Store(#[from] fibernet_store::StoreError),
    /// Analysing the scenes of a result file failed.
    #[error("analysing {path}")]
    Analysis {
        /// The result file.
        path: String,
        /// Why.
        #[source]
        cause: fibernet_analysis::AnalysisError,
    },
    /// Plain I/O failed.
    #[error("{path}: {cause}")]
    Io {
        /// File concerned.
        path: String,
        /// The cause (in the message, not a chained source: a chain would
        /// print it twice).
        cause: std::io::Error,
    },
}
