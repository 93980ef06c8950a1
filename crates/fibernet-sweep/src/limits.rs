//! The limits on how a run is asked for, shared by the command line (`-j`,
//! `--max-memory-gb`) and the Python package (`jobs`, `max_memory_gb`):
//! each returns the message that names the option as its caller spells it.

/// The most scenes at once per core: more only shares the cores and
/// multiplies the memory.
pub const MAX_JOBS_PER_CORE: usize = 4;

/// Default limit of the estimated memory of one scene, GB.
pub const MAX_MEMORY_GB: f64 = 8.0;

/// The number of scenes to solve at once: `j` if given (>= 1, at most
/// [`MAX_JOBS_PER_CORE`] times the cores), else the cores; `field` names
/// the option in the message.
pub fn jobs(field: &str, j: Option<usize>) -> Result<usize, String> {
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    match j {
        Some(0) => Err(format!("{field} must be >= 1, got 0")),
        Some(j) if j > MAX_JOBS_PER_CORE * cores => Err(format!(
            "{field} must be at most {} ({MAX_JOBS_PER_CORE} per core on this machine's {cores}), got {j}",
            MAX_JOBS_PER_CORE * cores
        )),
        Some(j) => Ok(j),
        None => Ok(cores),
    }
}

/// A memory limit per scene, GB: positive and finite.
pub fn max_memory_gb(field: &str, gb: f64) -> Result<f64, String> {
    if gb.is_finite() && gb > 0.0 {
        Ok(gb)
    } else {
        Err(format!(
            "{field} must be a positive finite number, got {gb}"
        ))
    }
}

/// An output file `path` can be written: not a folder, in a folder that
/// exists and can be written (probed with a file created and removed
/// there), so a solve never ends in a failed write; `flag` names the option.
pub fn output(flag: &str, path: &std::path::Path) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!(
            "{flag} {}: is a folder, give a file name",
            path.display()
        ));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(format!(
            "{flag} {}: the folder {} does not exist",
            path.display(),
            dir.display()
        ));
    }
    let probe = dir.join(format!(".fibernet-write-probe-{}", std::process::id()));
    match std::fs::File::create(&probe) {
        Ok(_) => {
            std::fs::remove_file(&probe).ok();
            Ok(())
        }
        Err(e) => Err(format!(
            "{flag} {}: the folder {} cannot be written: {e}",
            path.display(),
            dir.display()
        )),
    }
}
