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
//!   energy model (assembly through the generic [`crate::assembly`]);
//! - [`attached`]: sheet elements on the nodes of a frame (the far field
//!   around a network), assembled into the frame's model;
//! - [`annulus`]: graded meshes between a given polygon (a network's edge,
//!   its vertices where the fibers cross it) and a distant rectangle;
//! - [`surround`]: that mesh around a rectangular network, in its numbering.

pub mod annulus;
pub mod attached;
pub mod mesher;
pub mod neo_hookean;
pub mod sheet;
pub mod surround;
pub mod triangle;
