//! The integration tests of `fibernet-sweep` in one binary: one link for all of
//! them, and the test threads share the files' tests (`cargo test --test it
//! <file>::<test>` runs one).

mod domain_check;
mod path_independence;
mod presets;
mod record_codec;
mod refinement;
mod sheet_zone;
mod stop;
mod stream;
