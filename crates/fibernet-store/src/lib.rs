//! # fibernet-store
//!
//! The one codec of fibernet result files (HDF5, written with the pinned
//! pure-Rust `hdf5-pure`, read by h5py as they are): scene records, the
//! stored analysis of every scene, the phase diagrams, and an XDMF
//! description beside every file for ParaView and meshio.
//!
//! Layout version 3 (tabled in docs/file-layout.md; `S` stored steps, `N` nodes, `M`
//! elements of `k` nodes, `D` DOFs per node, `P` energy parts):
//!
//! ```text
//! /                       attrs format = "fibernet", format_version = 3, fibernet_version,
//!                               created (UTC, ISO 8601), command
//! /config                 attr json: the whole input of the run
//! /sweep                  (sweeps) attrs name, config_hash, total_scenes
//! /scenes/<id>/           attrs kind, status (complete | failed; running while its steps are
//!                               being written), error, params (JSON of the typed scene),
//!                               warnings, steps_requested, steps_completed, n_free_dofs,
//!                               wall_time_s, iterations_total, cuts_total, factorizations_total,
//!                               saddle_steps, limit_points_total, element_type, dof_names,
//!                               energy_parts, load_name, and the kind's own attributes
//!   mesh/nodes            (N, 2) f64, um
//!   mesh/elements         (M, k) u32, attr element_type (beam2 | tri3 | tri6)
//!   mesh/prescribed       (P, 2) u32: node, component
//!   mesh/<set>            the kind's id sets (fiber, fixed, cell_nodes, ...)
//!   steps/<series>        (S): load_factor, the load quantity (contraction, strain, ...),
//!                         total_energy, residual, energy_change, iterations, levels, cuts,
//!                         limit_points, snap_energy, path_error, flow_steps,
//!                         factorizations, negative_pivots, final_negative_pivots, escapes,
//!                         method (str), and the kind's measures (with units)
//!   limit_points/         one row per limit point of the path: step, load_factor_before,
//!                         load_factor, energy_released (pN um), largest_move (um),
//!                         flow_steps, method (str); absent in files before the path control
//!   fields/<kkkk>/        stored step k (0-based): displacement (N, 2) um; one (N) dataset
//!                         per further DOF (theta, rad); reaction (N, D); energy (M, P) pN um;
//!                         the element fields (axial_strain (M), ...); chunked and deflated
//!   failure/              (failed scenes) attrs stage, error, step, load_factor, ...;
//!                         residual_history, cause_* columns (one row per failed attempt)
//!   analysis/             what `fibernet analyze` stores (see [`analysis`])
//! /phase_diagrams/        the assembled diagrams, axes as datasets
//! ```
//!
//! A run's file is written to `<name>.h5.tmp` and renamed when done; a
//! sweep's file is edited in place. Either way every step's fields are
//! committed as the step converges (all or nothing per commit, so a killed
//! run leaves every committed step intact and never a truncated file under
//! the final name), and only one step's fields are in memory at a time. Strings are variable-length UTF-8, so h5py reads them as
//! `str`.

pub mod analysis;
pub mod attrs;
pub mod codec;
pub mod error;
pub mod file;
pub mod keys;
pub mod record;
pub mod study;
pub mod sweepfile;
pub mod tree;
pub mod write;
pub mod xdmf;

pub use error::StoreError;
pub use file::ResultFile;
pub use record::{attr_str, FieldPrecision};

/// Value of the root attribute `format`.
pub const FORMAT: &str = "fibernet";
/// Version of this layout (1: before scene kinds, per-step fields in (S, N,
/// 3) arrays; 2: a sheet's analysis also as one JSON attribute; 3: a sheet's
/// analysis as its columns, like a cell scene's).
pub const FORMAT_VERSION: i64 = 3;
/// The oldest layout this version reads (2 differs from 3 only in the
/// stored analysis of sheets, which is read either way).
pub const OLDEST_FORMAT_VERSION: i64 = 2;
