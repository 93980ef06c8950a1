//! Serde input types with validation: the material of the fibers, the
//! JSON network format of `fibernet run --network`, the parts scene kinds
//! share (domain, network generation, load steps) and the solver options.

pub mod material;
pub mod network;
pub mod scene;
pub mod solver;

pub use material::{BeamTheory, Material};
pub use network::{ForceSpec, NetworkSpec, PrescribedSpec};
pub use scene::{ContractionSpec, DomainSpec, NetworkGenSpec, RefineSpec};
pub use solver::{SolverMethod, SolverSpec};
