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
    /// Drawing the figures failed.
    #[error("drawing the figures into {dir}")]
    Figures {
        /// The folder of the figures.
        dir: String,
        /// Why.
        #[source]
        cause: fibernet_analysis::AnalysisError,
    },
    /// A sheet's modulus cannot be taken from this result file.
    #[error("{path}: {reason}")]
    MuFrom {
        /// The result file.
        path: String,
        /// Why.
        reason: String,
    },
    /// Another run's answers do not read as a `claims.json`.
    #[error("{path}: not a claims.json of fibernet reproduce")]
    Claims {
        /// The file.
        path: String,
        /// Why.
        #[source]
        cause: serde_json::Error,
    },
    /// The caller stopped a sweep (`RunOptions::stop`) before it ended.
    #[error(
        "stopped by the caller with {done} scenes complete and {left} not started; rerun to resume"
    )]
    Interrupted {
        /// Scenes complete in the file.
        done: usize,
        /// Scenes not started.
        left: usize,
    },
    /// The thread writing a scene's steps could not start or stopped
    /// abnormally (the steps it committed stay in the file).
    #[error("the writer thread of scene {scene}: {reason}")]
    Writer {
        /// The scene being written.
        scene: String,
        /// Why.
        reason: String,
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
