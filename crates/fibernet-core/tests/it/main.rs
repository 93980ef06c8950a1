//! The integration tests of `fibernet-core` in one binary: one link for all of
//! them, and the test threads share the files' tests (`cargo test --test it
//! <file>::<test>` runs one).

mod affine_lattice;
mod assembly_generic;
mod beam_kernel;
mod closed_form;
mod common;
mod crosslinks;
mod far_field;
mod fiber;
mod fixture;
mod linear_solver;
mod mesher;
mod neo_hookean_scene;
mod network_box;
mod networks;
mod newton_criteria;
mod parallel;
mod path;
mod predictor;
mod recovery;
mod relax;
mod shear;
mod sheet;
mod solver_paths;
mod stopping;
mod traction;
