//! The continuum twin of the networks: plane-stress, incompressible
//! neo-Hookean sheets on triangles (the paper's Figure 7 comparison).
//!
//! - [`neo_hookean`]: the material law, `W(F)`, `P = dW/dF` and `dP/dF`;
//! - [`triangle`]: linear and quadratic triangles (shape functions and
//!   quadrature) and the element kernel (reference nodes and displacements
//!   in; energy, nodal force and tangent out);
//! - [`mesher`]: graded constrained Delaunay meshes of a rectangle with
//!   elliptical holes (spade);
//! - [`sheet`]: a triangulated sheet with its boundary conditions as an
//!   energy model (assembly through the generic [`crate::assembly`]).

pub mod mesher;
pub mod neo_hookean;
pub mod sheet;
pub mod triangle;
