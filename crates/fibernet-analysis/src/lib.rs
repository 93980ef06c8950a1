//! # fibernet-analysis
//!
//! The measures of the paper, made precise in DESIGN section 3, on in-memory
//! scene data (no files): energy-ratio ring profiles and zones of influence
//! ([`rings`], [`zone`]), the two-cell critical contraction
//! ([`interaction`]), fiber orientation ([`orientation`]), strain energy
//! density ([`sed`]), displacement zones ([`displacement`]), ensembles over
//! seeds ([`ensemble`]) and phase diagrams ([`phase`]); figures with
//! plotters ([`figures`]) and the report ([`report`]).

pub mod analysis;
pub mod data;
pub mod displacement;
pub mod ensemble;
pub mod error;
pub mod figures;
pub mod interaction;
pub mod orientation;
pub mod phase;
pub mod report;
pub mod rings;
pub mod sed;
pub mod zone;

pub use data::SceneData;
pub use error::AnalysisError;
