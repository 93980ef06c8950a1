//! Serde input types with validation: the material of the fibers and the
//! JSON network format of `fibernet run --network`.

pub mod material;
pub mod network;
pub mod scene;
pub mod solver;

pub use material::{BeamTheory, Material};
pub use network::{ForceSpec, NetworkSpec, PrescribedSpec};
pub use scene::SceneSpec;
pub use solver::{SolverMethod, SolverSpec};
