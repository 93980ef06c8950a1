//! The integration tests of `fibernet-cli` in one binary: one link for all of
//! them, and the test threads share the files' tests (`cargo test --test it
//! <file>::<test>` runs one).

mod bench;
mod common;
mod docs;
mod figures;
mod fuzz;
mod h5py;
mod kinds;
mod refusals;
mod reproduce;
mod run_network;
mod run_scene;
mod study;
mod sweep;
