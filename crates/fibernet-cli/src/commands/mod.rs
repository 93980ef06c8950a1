//! One module per subcommand.

pub mod analyze;
pub mod bench;
pub mod export;
pub mod info;
pub mod input;
pub mod local_rotation;
pub mod merge;
pub mod plot;
pub mod reproduce;
pub mod run;
pub mod study;
pub mod sweep;

use std::path::Path;

/// Exit codes: 0 success; 1 bad input or a file that cannot be read or
/// written (the message names the field or the file); 2 a usage error (an
/// unknown option, a missing argument: clap's code); 3 a solver failure in a
/// run or a sweep (the converged steps are written, the message names the
/// scene, the step and the residual history).
pub const EXIT_INPUT: u8 = 1;
/// See [`EXIT_INPUT`].
pub const EXIT_SOLVER: u8 = 3;

/// Default limit of the estimated memory of one scene, GB.
pub const MAX_MEMORY_GB: f64 = 8.0;

/// The number of scenes to solve at once: `-j` if given (>= 1), else the cores.
pub fn jobs(j: Option<usize>) -> anyhow::Result<usize> {
    match j {
        Some(0) => anyhow::bail!("-j must be >= 1, got 0"),
        Some(j) => Ok(j),
        None => Ok(std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)),
    }
}

/// Refuse an output path that cannot be written, before any work is done:
/// its folder must exist and it must not be a folder itself.
pub fn check_output(path: &Path) -> anyhow::Result<()> {
    if path.is_dir() {
        anyhow::bail!("-o {}: is a folder, give a file name", path.display());
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(dir) = parent {
        if !dir.is_dir() {
            anyhow::bail!(
                "-o {}: the folder {} does not exist",
                path.display(),
                dir.display()
            );
        }
    }
    Ok(())
}
