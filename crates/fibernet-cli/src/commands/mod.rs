//! One module per subcommand.

pub mod analyze;
pub mod export;
pub mod info;
pub mod load;
pub mod merge;
pub mod plot;
pub mod reproduce;
pub mod run;
pub mod sweep;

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
