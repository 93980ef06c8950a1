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
