//! One module per subcommand.

pub mod export;
pub mod info;
pub mod merge;
pub mod run;
pub mod sweep;
