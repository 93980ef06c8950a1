//! The integration tests of `fibernet-analysis` in one binary: one link for all of
//! them, and the test threads share the files' tests (`cargo test --test it
//! <file>::<test>` runs one).

mod measures;
mod report;
