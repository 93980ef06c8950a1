//! The HDF5 result file: layout, writing and reading (hdf5-pure, pinned).
//!
//! Layout (also tabled in the README; `S` steps, `N` nodes, `M` elements):
//!
//! ```text
//! /                         attrs: format = "fibernet", format_version, fibernet_version,
//!                                  created (UTC, ISO 8601), command
//! /config                   attr json: the whole input of the run
//! /scenes/<id>/             attrs: kind, status (complete | failed), error, params (JSON),
//!                                  steps_requested, steps_completed, n_free_dofs, wall_time_s
//!   network/nodes           (N, 2) f64, um: reference positions
//!   network/elements        (M, 2) u32: node ids
//!   network/prescribed      (P, 2) u32: (node, component 0 ux | 1 uy | 2 theta)
//!   steps/load_factor       (S) f64
//!   steps/displacement      (S, N, 3) f64: ux, uy (um), theta (rad); chunked per step, deflate
//!   steps/energy            (S, M, 3) f64, pN um: stretch, bend, shear
//!   steps/axial_strain      (S, M) f64: chord strain (l - l0) / l0
//!   steps/reaction          (S, N, 3) f64: fx, fy (pN), moment (pN um) at prescribed DOFs, else 0
//!   steps/converged         (S) u8: 1 for every stored step (only converged steps are stored)
//!   steps/newton_iterations (S) u32: iterations of the step (FIRE iterations where FIRE solved it)
//!   steps/residual          (S) f64: final relative residual |R| / force scale
//!   steps/energy_change     (S) f64, pN um: final Newton decrement |R . du| (FIRE: last dU)
//!   steps/cuts              (S) u32: load-increment halvings within the step
//!   steps/negative_pivots   (S) u32: most negative pivots met (> 0: an instability was passed)
//!   steps/method            (S) str: minimiser that solved the step
//! ```
//!
//! Files are written whole to `<name>.tmp` and renamed, so a killed run never
//! leaves a truncated file under the final name. Strings are variable-length
//! UTF-8, so h5py reads them as `str`.

pub mod read;
pub mod sweepfile;
pub mod tree;
pub mod write;

/// Value of the root attribute `format`.
pub const FORMAT: &str = "fibernet";
/// Version of this layout.
pub const FORMAT_VERSION: i64 = 1;
