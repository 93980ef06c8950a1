//! # fibernet-sweep
//!
//! Running scenes and grids of scenes, and writing them to HDF5 files that
//! h5py opens as they are: the result layout ([`store`]), one scene
//! ([`scene`], [`cell`]), sweep files ([`grid`]), parallel runs with resume
//! ([`schedule`]), shards and merging ([`merge`]), Slurm job arrays
//! ([`slurm`]) and progress ([`progress`]).

pub mod cell;
pub mod error;
pub mod grid;
pub mod merge;
pub mod progress;
pub mod scene;
pub mod schedule;
pub mod slurm;
pub mod store;

pub use error::SweepError;
