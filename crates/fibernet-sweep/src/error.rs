//! The error type of `fibernet-sweep`.

use thiserror::Error;

/// Errors of running scenes and writing or reading result files.
#[derive(Debug, Error)]
pub enum SweepError {
    /// The model or its input is wrong.
    #[error(transparent)]
    Core(#[from] fibernet_core::CoreError),
    /// The HDF5 layer failed.
    #[error("HDF5 file {path}: {message}")]
    Hdf5 {
        /// File concerned.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// Plain I/O failed.
    #[error("{path}: {source}")]
    Io {
        /// File concerned.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A result file does not have the fibernet layout.
    #[error("{path} is not a fibernet result file: {reason}")]
    NotAResultFile {
        /// File concerned.
        path: String,
        /// Why.
        reason: String,
    },
}
