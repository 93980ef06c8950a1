//! The error type of `fibernet-store`.

use thiserror::Error;

/// Errors of writing and reading result files.
#[derive(Debug, Error)]
pub enum StoreError {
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
    #[error("{path}: {cause}")]
    Io {
        /// File concerned.
        path: String,
        /// The cause (in the message, not a chained source: a chain would
        /// print it twice).
        cause: std::io::Error,
    },
    /// A file does not have the fibernet layout (or another version of it).
    #[error("{path} is not a fibernet result file: {reason}")]
    NotAResultFile {
        /// File concerned.
        path: String,
        /// Why.
        reason: String,
    },
    /// A scene group lacks something the layout requires.
    #[error("{}: {}{}", .path, scene_part(.scene), .reason)]
    Layout {
        /// File concerned.
        path: String,
        /// Scene id.
        scene: String,
        /// What is missing or wrong.
        reason: String,
    },
}

/// An HDF5 error in words for people: the file lock held by another
/// process gets its own message (the library's names its own API).
pub fn hdf5_message(e: &hdf5_pure::Error) -> String {
    match e {
        hdf5_pure::Error::FileLocked(_) => {
            "the file is in use by another process (a sweep or an analysis still writing it): \
             wait for it to finish, or write to another file"
                .to_string()
        }
        other => other.to_string(),
    }
}

/// "it is truncated ..." where hdf5-pure's `unexpected EOF: need N bytes`
/// asks for more bytes than the file of `file_bytes` holds (a file cut
/// short by an interrupted copy or write); None otherwise (the same error
/// of a short buffer inside an intact file is corruption, not truncation).
pub fn truncation(message: &str, file_bytes: u64) -> Option<String> {
    let rest = message.split("unexpected EOF: need ").nth(1)?;
    let need: u64 = rest.split_once(" bytes")?.0.trim().parse().ok()?;
    (need > file_bytes).then(|| {
        format!(
            "it is truncated ({file_bytes} bytes; its superblock asks for at least {need}): an interrupted copy, \
             download or write; copy it again, or rerun the command that wrote it (sweeps resume)"
        )
    })
}

/// `scene <id>: ` for a scene's group, nothing for the file's own groups.
fn scene_part(scene: &str) -> String {
    if scene.is_empty() {
        String::new()
    } else {
        format!("scene {scene}: ")
    }
}
