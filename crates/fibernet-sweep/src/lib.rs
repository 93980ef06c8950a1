//! # fibernet-sweep
//!
//! Running scenes of any kind and grids of scenes into result files
//! (written by `fibernet-store`), and analysing them ([`analyze`]): one scene ([`runner`]), one scene into a
//! file of its own ([`single`]) by a writer thread ([`stream`]), sweep files and
//! their plans ([`plan`]: cell grids in [`grid`], parameter axes of any
//! kind in [`axes`], studies of model choices in [`study`]), parallel runs with resume ([`schedule`]), shards and
//! merging ([`merge`]), Slurm job arrays ([`slurm`]) and progress
//! ([`progress`]); analysing a file and drawing its figures ([`analyze`]),
//! the report of `reproduce` ([`report`]) and a study's chapter
//! ([`chapter`]), timing one scene ([`bench`]), the compiled-in presets
//! ([`presets`]) and a sheet's modulus from a file ([`mu_from`]).

pub mod analyze;
pub mod axes;
pub mod bench;
pub mod chapter;
pub mod error;
pub mod grid;
pub mod limits;
pub mod merge;
pub mod mu_from;
pub mod plan;
pub mod presets;
pub mod progress;
pub mod report;
pub mod reproduce;
pub mod runner;
pub mod schedule;
pub mod single;
pub mod slurm;
pub mod stream;
pub mod study;

pub use error::SweepError;
