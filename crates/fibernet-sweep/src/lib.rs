//! # fibernet-sweep
//!
//! Running scenes and writing them to HDF5 files that h5py opens as they are.
//! This crate holds the result file layout ([`store`]) and the scene
//! runner ([`scene`]); grids, scheduling, resume and shards build on them.

pub mod cell;
pub mod error;
pub mod scene;
pub mod store;

pub use error::SweepError;
