//! # fibernet-core
//!
//! The model and the solvers of fibernet: two-dimensional frames of corotational
//! beams with rigid joints (the discrete fiber networks of Nair et al.), their
//! energy, residual and tangent, and two independent minimisers (load-stepped
//! Newton with safeguards, and FIRE).
//!
//! Units throughout: lengths in um, forces in pN, moments in pN um, moduli and
//! stresses in Pa (1 Pa = 1e-12 pN/um^2, converted in [`params::Material`]),
//! so energies come out in pN um (1 pN um = 1e-18 J).
//!
//! Layers, each in its own module:
//! - [`beam`]: the pure element kernel (geometry and displacement in; force,
//!   tangent and energy split out);
//! - [`frame`]: nodes, elements and sections of a structure;
//! - [`loads`]: constrained degrees of freedom and nodal loads;
//! - [`assembly`]: DOF numbering, the sparse pattern built once, refilled values
//!   (any DOFs per node, any element arity);
//! - [`model`]: the energy-model interface a minimiser works on, the field
//!   interface a scene record needs, and the frame model;
//! - [`solve`]: the sparse `LDL^T` with inertia, Newton, FIRE and load stepping;
//! - [`params`]: serde input types with validation (network JSON, scene TOML);
//! - [`geometry`], [`network`]: Mikado networks, crosslinks, cell cuts, pruning;
//! - [`mesh`]: the mesh of any model (element type, flat connectivity);
//! - [`scene`]: scene kinds (cells, given networks, network boxes), each an
//!   energy model with a load path, measures and a description;
//! - [`record`]: the typed record of a solved scene.

pub mod assembly;
pub mod beam;
pub mod continuum;
pub mod error;
pub mod frame;
pub mod geometry;
pub mod loads;
pub mod mesh;
pub mod model;
pub mod network;
pub mod parallel;
pub mod params;
pub mod record;
pub mod reference;
pub mod scene;
pub mod solve;

pub use error::CoreError;
