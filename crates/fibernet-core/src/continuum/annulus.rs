//! Graded triangle meshes of the region between a closed polygon (the edge
//! of a network, its vertices the points where fibers cross it) and a
//! distant rectangle: the continuum far field around a network.
//!
//! Every polygon vertex becomes a mesh node, so each fiber that ends on the
//! polygon shares its end node with the sheet; the refinement may split a
//! polygon edge (a sheet node between two fiber ends, where the sheet's
//! inner edge is free), which keeps the angles bounded next to vertices
//! that lie close together. Sizing: the target edge
//! length at distance `d` outside the polygon's bounding box is `h(d) =
//! min(h_far, h_inner + g d)`. Points are laid on offset rectangles of the
//! bounding box at `d_{k+1} = d_k + h(d_k)` with spacing `h(d_k)` until `h`
//! reaches `h_far`, on a hexagonal lattice of spacing `h_far` beyond, and
//! along the outer rectangle at the local `h`; a point closer than `0.6 h`
//! to one already laid is dropped. The constrained Delaunay triangulation
//! (spade, as [`super::mesher`]) with both rings as constraints is refined
//! until every triangle has its smallest angle above `min_angle_deg` and an
//! area below that of the equilateral triangle of side `h_far`, the inside
//! of the polygon excluded. Quadratic meshes
//! get a mid-side node per edge at the chord's midpoint.

use std::collections::HashMap;

use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};

use super::mesher::{kept_triangles, min_angle, rectangle_outline, Spaced};
use crate::error::CoreError;
use crate::geometry::P2;
use crate::mesh::ElementType;

/// What to mesh and how finely.
#[derive(Debug, Clone, PartialEq)]
pub struct AnnulusSpec {
    /// The inner polygon, counter-clockwise, at least 3 vertices, inside
    /// the outer rectangle.
    pub inner: Vec<P2>,
    /// Half width and half height of the outer rectangle (centred on the
    /// origin), um.
    pub outer_half_um: [f64; 2],
    /// Edge length next to the polygon's bounding box, um.
    pub h_inner_um: f64,
    /// Edge length far from it, um.
    pub h_far_um: f64,
    /// Growth of the edge length per unit distance.
    pub grading: f64,
    /// Smallest angle the refinement enforces, degrees (at most 30).
    pub min_angle_deg: f64,
    /// Six-node triangles (else three-node).
    pub quadratic: bool,
}

/// `h(d) = min(h_far, h_inner + g d)` at distance `d` outside a box.
struct Sizing {
    bbox: [f64; 4],
    h_inner: f64,
    h_far: f64,
    grading: f64,
}

impl Sizing {
    /// Distance of `p` outside the inner bounding box (0 inside).
    fn gap(&self, p: P2) -> f64 {
        let b = self.bbox;
        let dx = (b[0] - p[0]).max(p[0] - b[2]).max(0.0);
        let dy = (b[1] - p[1]).max(p[1] - b[3]).max(0.0);
        dx.hypot(dy)
    }

    fn size_at(&self, p: P2) -> f64 {
        self.h_far.min(self.h_inner + self.grading * self.gap(p))
    }
}

/// A meshed annulus.
#[derive(Debug, Clone, PartialEq)]
pub struct AnnulusMesh {
    /// Node positions, um.
    pub nodes: Vec<P2>,
    /// Tri3 or Tri6.
    pub element_type: ElementType,
    /// Node ids, `arity` per element, corners counter-clockwise.
    pub connectivity: Vec<u32>,
    /// The node of each polygon vertex, in the polygon's order (further
    /// nodes on the polygon's edges belong to the sheet alone).
    pub inner_nodes: Vec<u32>,
    /// Nodes on the outer rectangle.
    pub outer_nodes: Vec<u32>,
    /// Smallest corner angle of the mesh, degrees.
    pub min_angle_deg: f64,
}

impl AnnulusSpec {
    fn bbox(&self) -> [f64; 4] {
        self.inner.iter().fold(
            [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ],
            |b, p| {
                [
                    b[0].min(p[0]),
                    b[1].min(p[1]),
                    b[2].max(p[0]),
                    b[3].max(p[1]),
                ]
            },
        )
    }

    /// The sizing of the mesh (the bounding box computed once).
    fn sizing(&self) -> Sizing {
        Sizing {
            bbox: self.bbox(),
            h_inner: self.h_inner_um,
            h_far: self.h_far_um,
            grading: self.grading,
        }
    }

    /// Twice the signed area of the inner polygon (positive: counter-clockwise).
    fn twice_area(&self) -> f64 {
        let n = self.inner.len();
        (0..n)
            .map(|k| {
                let (a, b) = (self.inner[k], self.inner[(k + 1) % n]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum()
    }

    /// Check the spec; errors name the field and the rule.
    pub fn validate(&self) -> Result<(), CoreError> {
        if self.inner.len() < 3 {
            return Err(CoreError::invalid(
                "far_field",
                format!(
                    "the network's edge needs at least 3 vertices, got {}",
                    self.inner.len()
                ),
            ));
        }
        for (name, v) in [
            (
                "far_field (the edge length at the network)",
                self.h_inner_um,
            ),
            ("far_field.h_far_over_width", self.h_far_um),
            ("far_field.grading", self.grading),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::invalid(
                    name,
                    format!("must be positive, got {v}"),
                ));
            }
        }
        if self.h_far_um < self.h_inner_um {
            return Err(CoreError::invalid(
                "far_field.h_far_over_width",
                format!(
                    "must give an edge length far out >= the one at the network ({} um), got {} um",
                    self.h_inner_um, self.h_far_um
                ),
            ));
        }
        if !(self.min_angle_deg > 0.0 && self.min_angle_deg <= 30.0) {
            return Err(CoreError::invalid(
                "far_field.min_angle_deg",
                format!("must be in (0, 30], got {}", self.min_angle_deg),
            ));
        }
        if self.twice_area() <= 0.0 {
            return Err(CoreError::invalid(
                "far_field",
                "the network's edge must run counter-clockwise",
            ));
        }
        let b = self.bbox();
        let [wx, wy] = self.outer_half_um;
        if !(b[0] > -wx && b[2] < wx && b[1] > -wy && b[3] < wy) {
            return Err(CoreError::invalid(
                "far_field.size_factor",
                format!(
                    "the outer boundary (half size {wx} x {wy} um) must enclose the network (x {}..{}, y {}..{} um)",
                    b[0], b[2], b[1], b[3]
                ),
            ));
        }
        Ok(())
    }
}

/// Mesh the region between the polygon and the rectangle.
pub fn mesh(spec: &AnnulusSpec) -> Result<AnnulusMesh, CoreError> {
    spec.validate()?;
    let [wx, wy] = spec.outer_half_um;
    let sizing = spec.sizing();
    let b = sizing.bbox;
    let mut pts = Spaced::new(spec.h_far_um);
    // The polygon, every vertex kept.
    let inner: Vec<usize> = spec
        .inner
        .iter()
        .map(|&p| pts.add(p, 0.0, true).expect("forced"))
        .collect();
    // The outer rectangle at the local size.
    let corners = [[-wx, -wy], [wx, -wy], [wx, wy], [-wx, wy]];
    let outline = rectangle_outline(&mut pts, corners, |p| sizing.size_at(p));
    let inside_outer = |p: P2, margin: f64| p[0].abs() < wx - margin && p[1].abs() < wy - margin;
    // Offset rectangles of the bounding box.
    let mut d = 0.0;
    loop {
        d += sizing.size_at([b[2] + d, 0.5 * (b[1] + b[3])]);
        let h = spec.h_far_um.min(spec.h_inner_um + spec.grading * d);
        let (x0, y0, x1, y1) = (b[0] - d, b[1] - d, b[2] + d, b[3] + d);
        let ring = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        for k in 0..4 {
            let (a, c) = (ring[k], ring[(k + 1) % 4]);
            let len = (c[0] - a[0]).hypot(c[1] - a[1]);
            let n = ((len / h).round() as usize).max(1);
            for j in 0..n {
                let t = j as f64 / n as f64;
                let p = [a[0] + (c[0] - a[0]) * t, a[1] + (c[1] - a[1]) * t];
                let hp = sizing.size_at(p);
                if inside_outer(p, 0.5 * hp) {
                    pts.add(p, 0.6 * hp, false);
                }
            }
        }
        if h >= spec.h_far_um || (x0 < -wx && y0 < -wy) {
            break;
        }
    }
    // The far field: a hexagonal lattice outside the bounding box.
    let h = spec.h_far_um;
    let dy = h * 3f64.sqrt() / 2.0;
    let (nx, ny) = ((2.0 * wx / h).ceil() as i64, (2.0 * wy / dy).ceil() as i64);
    for j in 0..=ny {
        for i in 0..=nx {
            let x = -wx + h * (i as f64 + if j % 2 == 1 { 0.5 } else { 0.0 });
            let p = [x, -wy + dy * j as f64];
            if inside_outer(p, 0.5 * h) && sizing.gap(p) > 0.5 * sizing.size_at(p) {
                pts.add(p, 0.6 * sizing.size_at(p), false);
            }
        }
    }
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::new();
    let handles: Vec<_> = pts
        .points
        .iter()
        .map(|p| cdt.insert(Point2::new(p[0], p[1])))
        .collect::<Result<_, _>>()
        .map_err(|e| CoreError::invalid("far_field", format!("triangulation: {e:?}")))?;
    if let Some(k) =
        (0..inner.len()).find(|&k| handles[inner[k]] == handles[inner[(k + 1) % inner.len()]])
    {
        return Err(CoreError::invalid(
            "far_field",
            format!(
                "vertices {k} and {} of the network's edge coincide",
                (k + 1) % inner.len()
            ),
        ));
    }
    for ring in [&inner, &outline] {
        for k in 0..ring.len() {
            cdt.add_constraint(handles[ring[k]], handles[ring[(k + 1) % ring.len()]]);
        }
    }
    let far_area = 3f64.sqrt() / 4.0 * h * h;
    let result = cdt.refine(
        RefinementParameters::<f64>::new()
            .exclude_outer_faces(true)
            .with_angle_limit(AngleLimit::from_deg(spec.min_angle_deg))
            .with_max_allowed_area(1.3 * far_area)
            .with_max_additional_vertices(10 * pts.points.len() + 10_000),
    );
    if !result.refinement_complete {
        return Err(CoreError::invalid(
            "far_field",
            "refinement ran out of vertices (smaller min_angle_deg or larger sizes)",
        ));
    }
    let (mut nodes, corners_of, id_of) = kept_triangles(&cdt, result.excluded_faces);
    let inner_nodes = inner
        .iter()
        .map(|&k| {
            id_of.get(&handles[k].index()).copied().ok_or_else(|| {
                CoreError::invalid(
                    "far_field",
                    "a vertex of the network's edge is in no triangle",
                )
            })
        })
        .collect::<Result<Vec<u32>, _>>()?;
    let mut connectivity = Vec::new();
    let element_type = if spec.quadratic {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        for tri in &corners_of {
            let mut m = [0u32; 3];
            for k in 0..3 {
                let (i, j) = (tri[k], tri[(k + 1) % 3]);
                m[k] = *mid.entry((i.min(j), i.max(j))).or_insert_with(|| {
                    let (a, c) = (nodes[i as usize], nodes[j as usize]);
                    nodes.push([(a[0] + c[0]) / 2.0, (a[1] + c[1]) / 2.0]);
                    (nodes.len() - 1) as u32
                });
            }
            connectivity.extend([tri[0], tri[1], tri[2], m[0], m[1], m[2]]);
        }
        ElementType::Tri6
    } else {
        corners_of.iter().for_each(|t| connectivity.extend(t));
        ElementType::Tri3
    };
    let tol = 1e-9 * (wx + wy);
    let outer_nodes = (0..nodes.len() as u32)
        .filter(|&i| {
            let p = nodes[i as usize];
            (p[0].abs() - wx).abs() < tol || (p[1].abs() - wy).abs() < tol
        })
        .collect();
    let min_angle_deg = corners_of
        .iter()
        .map(|t| min_angle(t.map(|i| nodes[i as usize])))
        .fold(180.0, f64::min);
    Ok(AnnulusMesh {
        nodes,
        element_type,
        connectivity,
        inner_nodes,
        outer_nodes,
        min_angle_deg,
    })
}
