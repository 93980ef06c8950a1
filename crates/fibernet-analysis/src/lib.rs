//! # fibernet-analysis
//!
//! The measures of the paper (Nair et al., made precise in `docs/model.md`)
//! on in-memory scene records (no files: results come through
//! [`file::Source`]): energy-ratio ring profiles and zones of influence
//! ([`rings`], [`zone`]), the two-cell critical contraction
//! ([`interaction`]), fiber orientation ([`orientation`]), strain energy
//! density ([`sed`]), displacement zones ([`displacement`]), ensembles over
//! seeds ([`ensemble`]) and phase diagrams ([`phase`]); the domain check of a scene against its clipped twin ([`domain_check`]); network boxes
//! ([`network_box`]), single fibers ([`fiber`]), shear ensembles
//! ([`rheology`], with the bilinear fit of a curve: [`bilinear`]) and the calibration map over them ([`calibration`]); the
//! discretisation indicator of a state ([`rotation`]); the analysis of a whole file ([`file`]); figures as
//! values drawn with plotters ([`figures`]) and the report ([`report`]).

pub mod analysis;
pub mod bilinear;
pub mod calibration;
pub mod data;
pub mod displacement;
pub mod domain_check;
pub mod ensemble;
pub mod error;
pub mod fiber;
pub mod figures;
pub mod file;
pub mod interaction;
pub mod network_box;
pub mod orientation;
pub mod phase;
pub mod report;
pub mod rheology;
pub mod rings;
pub mod rotation;
pub mod sed;
pub mod sheet;
pub mod study;
pub mod zone;

pub use data::SceneData;
pub use error::AnalysisError;
pub use file::{FileAnalysis, Source};
