//! Scenes: a random network around contracting cells ([`cells`]) and the
//! boundary check of a solved state ([`boundary`]).

pub mod boundary;
pub mod cells;

pub use boundary::BoundaryCheck;
pub use cells::{CellScene, NetworkStats};
