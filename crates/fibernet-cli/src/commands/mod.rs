//! One module per subcommand.

pub mod analyze;
pub mod bench;
pub mod export;
pub mod info;
pub mod input;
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
pub const MAX_MEMORY_GB: f64 = fibernet_sweep::limits::MAX_MEMORY_GB;

/// The number of scenes to solve at once: `-j` if given
/// ([`fibernet_sweep::limits::jobs`]), else the cores.
pub fn jobs(j: Option<usize>) -> anyhow::Result<usize> {
    fibernet_sweep::limits::jobs("-j", j).map_err(anyhow::Error::msg)
}

/// Check `--max-memory-gb`: a positive finite number.
pub fn check_memory(gb: f64) -> anyhow::Result<f64> {
    fibernet_sweep::limits::max_memory_gb("--max-memory-gb", gb).map_err(anyhow::Error::msg)
}

/// Refuse an output that is one of the inputs (the same file by device and
/// inode, so also through a link or another spelling of the path): writing
/// it would destroy what is read.
pub fn check_not_input(output: &Path, inputs: &[&Path]) -> anyhow::Result<()> {
    let Ok(out) = std::fs::metadata(output) else {
        return Ok(());
    };
    for input in inputs {
        let Ok(inp) = std::fs::metadata(input) else {
            continue;
        };
        if same_file(&out, &inp) {
            anyhow::bail!(
                "-o {}: is the input {}; give another file name (nothing was written)",
                output.display(),
                input.display()
            );
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    a.len() == b.len() && a.modified().ok() == b.modified().ok()
}

/// Refuse an output path that cannot be written, before any work is done:
/// its folder must exist and it must not be a folder itself.
pub fn check_output(path: &Path) -> anyhow::Result<()> {
    check_output_of("-o", path)
}

/// [`check_output`] for the output given with `flag` (`-o`, `--json`): not
/// a folder, its folder exists and can be written (probed with a file
/// created and removed there), so a solve never ends in a failed write.
pub fn check_output_of(flag: &str, path: &Path) -> anyhow::Result<()> {
    fibernet_sweep::limits::output(flag, path).map_err(anyhow::Error::msg)
}
