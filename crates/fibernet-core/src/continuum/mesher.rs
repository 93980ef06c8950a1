//! Graded triangle meshes of the domain rectangle with elliptical holes
//! (the cells), for the neo-Hookean twin.
//!
//! Sizing: the target edge length at distance `d` from the nearest hole is
//! `h(d) = min(h_far, h_hole + g d)` (`g` the grading, default 0.3). Points
//! are laid on each hole at spacing `h_hole` by arc length, on offset
//! curves of the holes at distances `d_{k+1} = d_k + h(d_k)` with spacing
//! `h(d_k)` until `h` reaches `h_far`, on a hexagonal lattice of spacing
//! `h_far` beyond, and along the rectangle at the local `h`; a point closer
//! than `0.6 h` to one already laid is dropped. The constrained Delaunay
//! triangulation of these points with the hole polygons and the rectangle
//! as constraint edges is then refined (spade's Ruppert-type refinement)
//! until every triangle has its smallest angle above `min_angle_deg` and
//! its area below that of the equilateral triangle of side `h_far`, the
//! holes excluded and the constraint edges kept, so every node on a hole
//! lies on its ellipse. Quadratic meshes get a mid-side node per edge, on
//! the ellipse (radially projected) for edges along a hole.
//!
//! The triangulation is spade's (`spade` 2.15, pinned): robust predicates,
//! constrained Delaunay with hole detection by winding number and Delaunay
//! refinement with an angle limit, which this crate would otherwise have to
//! write and verify itself.

use std::collections::{HashMap, HashSet};

use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};

use crate::error::CoreError;
use crate::geometry::{Ellipse, P2};
use crate::mesh::ElementType;

/// What to mesh and how finely.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSpec {
    /// Domain width (x), um; the domain is centred on the origin.
    pub width_um: f64,
    /// Domain height (y), um.
    pub height_um: f64,
    /// The holes (cells), inside the domain and apart.
    pub holes: Vec<Ellipse>,
    /// Edge length at the holes, um.
    pub h_hole_um: f64,
    /// Edge length far from the holes, um.
    pub h_far_um: f64,
    /// Growth of the edge length per unit distance from the holes.
    pub grading: f64,
    /// Smallest angle the refinement enforces, degrees (at most 30).
    pub min_angle_deg: f64,
    /// Six-node triangles (else three-node).
    pub quadratic: bool,
}

/// A meshed sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetMesh {
    /// Node positions, um.
    pub nodes: Vec<P2>,
    /// Tri3 or Tri6.
    pub element_type: ElementType,
    /// Node ids, counter-clockwise corners first.
    pub connectivity: Vec<u32>,
    /// Nodes on the holes and the hole of each.
    pub hole_nodes: Vec<(u32, u8)>,
    /// Nodes on the domain edge.
    pub edge_nodes: Vec<u32>,
    /// The smallest corner angle of any element, degrees.
    pub min_angle_deg: f64,
}

impl MeshSpec {
    fn validate(&self) -> Result<(), CoreError> {
        for (field, v) in [
            ("width_um", self.width_um),
            ("height_um", self.height_um),
            ("h_hole_um", self.h_hole_um),
            ("h_far_um", self.h_far_um),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::invalid(
                    field,
                    format!("must be a positive finite number, got {v}"),
                ));
            }
        }
        if self.h_far_um < self.h_hole_um {
            return Err(CoreError::invalid(
                "h_far_um",
                format!(
                    "must be at least h_hole_um = {}, got {}",
                    self.h_hole_um, self.h_far_um
                ),
            ));
        }
        if !(self.grading.is_finite() && self.grading > 0.0 && self.grading <= 1.0) {
            return Err(CoreError::invalid(
                "grading",
                format!("must lie in (0, 1], got {}", self.grading),
            ));
        }
        if !(self.min_angle_deg >= 0.0 && self.min_angle_deg <= 30.0) {
            return Err(CoreError::invalid(
                "min_angle_deg",
                format!(
                    "must lie in [0, 30] (refinement terminates up to about 33 degrees), got {}",
                    self.min_angle_deg
                ),
            ));
        }
        let (wx, wy) = (self.width_um / 2.0, self.height_um / 2.0);
        for (k, e) in self.holes.iter().enumerate() {
            let (s, c) = e.angle.sin_cos();
            let ex = ((e.a * c).powi(2) + (e.b * s).powi(2)).sqrt();
            let ey = ((e.a * s).powi(2) + (e.b * c).powi(2)).sqrt();
            if e.centre[0].abs() + ex + self.h_hole_um > wx
                || e.centre[1].abs() + ey + self.h_hole_um > wy
            {
                return Err(CoreError::invalid(
                    "holes",
                    format!("hole {k} does not lie inside the domain"),
                ));
            }
        }
        Ok(())
    }

    /// The expected number of triangles, before any is made: the domain
    /// tiled by equilateral triangles of the target size,
    /// `N = int 4 / (sqrt 3 h^2) dA`. Around each hole of perimeter `P` the
    /// band where `h = h_hole + g d` grows to `h_far` (`d* = (h_far -
    /// h_hole) / g`, area element `(P + 2 pi d) dd`) gives in closed form
    /// `(1/g) [(P - 2 pi h_hole / g)(1/h_hole - 1/h_far) + (2 pi / g)
    /// ln(h_far / h_hole)]` times `4 / sqrt 3`; the whole domain at `h_far`
    /// is added on top (an upper bound for the rest). 1.04-1.47 times the
    /// mesher's counts (tests/it/mesher.rs); what `--max-memory-gb` is
    /// compared with before meshing.
    pub fn expected_triangles(&self) -> f64 {
        let per_area = 4.0 / 3f64.sqrt();
        let (h0, h1, g) = (self.h_hole_um, self.h_far_um, self.grading);
        let two_pi = 2.0 * std::f64::consts::PI;
        let band: f64 = self
            .holes
            .iter()
            .map(|e| {
                let p = e.perimeter();
                ((p - two_pi * h0 / g) * (1.0 / h0 - 1.0 / h1) + two_pi / g * (h1 / h0).ln()) / g
            })
            .sum();
        per_area * (band + self.width_um * self.height_um / (h1 * h1))
    }

    /// The target edge length at `p`.
    fn size_at(&self, p: P2) -> f64 {
        let d = self
            .holes
            .iter()
            .map(|e| e.radial_gap(p).max(0.0))
            .fold(f64::INFINITY, f64::min);
        if d.is_finite() {
            self.h_far_um.min(self.h_hole_um + self.grading * d)
        } else {
            self.h_far_um
        }
    }
}

/// Points of the closed curve `f(t)`, `t` in `[0, 2 pi)`, spaced `h` by arc
/// length (at least 8), from 2048 samples.
fn along(f: impl Fn(f64) -> P2, h: f64) -> Vec<P2> {
    let m = 2048;
    let tau = 2.0 * std::f64::consts::PI;
    let pts: Vec<P2> = (0..=m).map(|k| f(tau * k as f64 / m as f64)).collect();
    let mut cum = vec![0.0];
    for w in pts.windows(2) {
        let l = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        cum.push(cum.last().unwrap() + l);
    }
    let total = *cum.last().unwrap();
    let n = ((total / h).round() as usize).max(8);
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    for k in 0..n {
        let s = total * k as f64 / n as f64;
        while cum[j + 1] < s {
            j += 1;
        }
        let (t0, t1) = (tau * j as f64 / m as f64, tau * (j + 1) as f64 / m as f64);
        let w = (s - cum[j]) / (cum[j + 1] - cum[j]).max(f64::MIN_POSITIVE);
        out.push(f(t0 + w * (t1 - t0)));
    }
    out
}

/// The point of `e` at parameter `t` offset outward by `d`.
fn offset_point(e: &Ellipse, t: f64, d: f64) -> P2 {
    let (s, c) = e.angle.sin_cos();
    let (x, y) = (e.a * t.cos(), e.b * t.sin());
    let n = e.inward_normal(t);
    [
        e.centre[0] + c * x - s * y - d * n[0],
        e.centre[1] + s * x + c * y - d * n[1],
    ]
}

/// Points kept apart by at least `0.6 h(p)`, on a hash grid.
pub(crate) struct Spaced {
    cell: f64,
    bins: HashMap<(i64, i64), Vec<usize>>,
    pub(crate) points: Vec<P2>,
}

impl Spaced {
    pub(crate) fn new(cell: f64) -> Self {
        Spaced {
            cell,
            bins: HashMap::new(),
            points: Vec::new(),
        }
    }
    fn key(&self, p: P2) -> (i64, i64) {
        (
            (p[0] / self.cell).floor() as i64,
            (p[1] / self.cell).floor() as i64,
        )
    }
    /// Add `p` unless a point lies within `r` (`r <= cell`); forced points are always added.
    pub(crate) fn add(&mut self, p: P2, r: f64, force: bool) -> Option<usize> {
        let (i, j) = self.key(p);
        if !force {
            for di in -1..=1 {
                for dj in -1..=1 {
                    if let Some(v) = self.bins.get(&(i + di, j + dj)) {
                        if v.iter().any(|&k| {
                            let q = self.points[k];
                            (q[0] - p[0]).hypot(q[1] - p[1]) < r
                        }) {
                            return None;
                        }
                    }
                }
            }
        }
        let k = self.points.len();
        self.points.push(p);
        self.bins.entry((i, j)).or_default().push(k);
        Some(k)
    }
}

/// The rectangle `corners` (counter-clockwise) as forced points of `pts`
/// at the local size, corners first: the indices in order around it.
pub(crate) fn rectangle_outline(
    pts: &mut Spaced,
    corners: [P2; 4],
    size_at: impl Fn(P2) -> f64,
) -> Vec<usize> {
    let mut outline: Vec<usize> = Vec::new();
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let mut s = 0.0;
        while s < len - 1e-9 * len {
            let p = [
                a[0] + (b[0] - a[0]) * s / len,
                a[1] + (b[1] - a[1]) * s / len,
            ];
            outline.push(pts.add(p, 0.0, true).expect("forced"));
            let step = size_at(p).min(len - s);
            // Keep the last step on the edge from being a sliver.
            s += if len - s - step < 0.5 * step {
                len - s
            } else {
                step
            };
        }
    }
    outline
}

/// The triangles of `cdt` not in `excluded`: the nodes (every vertex of a
/// kept face, numbered as first met), the corners of each triangle
/// counter-clockwise, and the node of each spade vertex index.
pub(crate) fn kept_triangles(
    cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>,
    excluded: Vec<spade::handles::FixedFaceHandle<spade::handles::InnerTag>>,
) -> (Vec<P2>, Vec<[u32; 3]>, HashMap<usize, u32>) {
    let excluded: HashSet<_> = excluded.into_iter().collect();
    let mut id_of: HashMap<usize, u32> = HashMap::new();
    let mut nodes: Vec<P2> = Vec::new();
    let mut corners_of: Vec<[u32; 3]> = Vec::new();
    for f in cdt.inner_faces() {
        if excluded.contains(&f.fix()) {
            continue;
        }
        let mut tri = [0u32; 3];
        for (k, v) in f.vertices().iter().enumerate() {
            tri[k] = *id_of.entry(v.fix().index()).or_insert_with(|| {
                let p = v.position();
                nodes.push([p.x, p.y]);
                (nodes.len() - 1) as u32
            });
        }
        let [a, b, c] = tri.map(|i| nodes[i as usize]);
        if (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]) < 0.0 {
            tri.swap(1, 2);
        }
        corners_of.push(tri);
    }
    (nodes, corners_of, id_of)
}

/// Mesh the rectangle minus the holes.
pub fn mesh(spec: &MeshSpec) -> Result<SheetMesh, CoreError> {
    spec.validate()?;
    let (wx, wy) = (spec.width_um / 2.0, spec.height_um / 2.0);
    let mut pts = Spaced::new(spec.h_far_um);
    let inside = |p: P2, margin: f64| p[0].abs() < wx - margin && p[1].abs() < wy - margin;
    let clear_of_holes = |p: P2, margin: f64| spec.holes.iter().all(|e| e.radial_gap(p) > margin);
    // The rectangle, corners first, then each edge at the local size.
    let corners = [[-wx, -wy], [wx, -wy], [wx, wy], [-wx, wy]];
    let outline = rectangle_outline(&mut pts, corners, |p| spec.size_at(p));
    // The holes and their offset layers.
    let mut hole_polys: Vec<Vec<usize>> = Vec::new();
    for e in &spec.holes {
        let poly = along(|t| offset_point(e, t, 0.0), spec.h_hole_um);
        hole_polys.push(
            poly.iter()
                .map(|&p| pts.add(p, 0.0, true).expect("forced"))
                .collect(),
        );
    }
    for e in &spec.holes {
        let mut d = 0.0;
        loop {
            let h = spec.h_far_um.min(spec.h_hole_um + spec.grading * d);
            d += h;
            let h = spec.h_far_um.min(spec.h_hole_um + spec.grading * d);
            for p in along(|t| offset_point(e, t, d), h) {
                let hp = spec.size_at(p);
                if inside(p, 0.5 * hp) && clear_of_holes(p, 0.5 * hp) {
                    pts.add(p, 0.6 * hp, false);
                }
            }
            if h >= spec.h_far_um {
                break;
            }
        }
    }
    // The far field: a hexagonal lattice.
    let h = spec.h_far_um;
    let dy = h * 3f64.sqrt() / 2.0;
    let (nx, ny) = (
        (spec.width_um / h).ceil() as i64,
        (spec.height_um / dy).ceil() as i64,
    );
    for j in 0..=ny {
        for i in 0..=nx {
            let x = -wx + h * (i as f64 + if j % 2 == 1 { 0.5 } else { 0.0 });
            let p = [x, -wy + dy * j as f64];
            if inside(p, 0.5 * h) && clear_of_holes(p, 0.5 * h) {
                pts.add(p, 0.6 * spec.size_at(p), false);
            }
        }
    }
    // The constrained Delaunay triangulation, refined.
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::new();
    let handles: Vec<_> = pts
        .points
        .iter()
        .map(|p| cdt.insert(Point2::new(p[0], p[1])))
        .collect::<Result<_, _>>()
        .map_err(|e| CoreError::invalid("mesh", format!("triangulation: {e:?}")))?;
    let mut constrain = |ring: &[usize]| {
        for k in 0..ring.len() {
            cdt.add_constraint(handles[ring[k]], handles[ring[(k + 1) % ring.len()]]);
        }
    };
    constrain(&outline);
    for poly in &hole_polys {
        constrain(poly);
    }
    let far_area = 3f64.sqrt() / 4.0 * h * h;
    let result = cdt.refine(
        RefinementParameters::<f64>::new()
            .exclude_outer_faces(true)
            .keep_constraint_edges()
            .with_angle_limit(AngleLimit::from_deg(spec.min_angle_deg))
            .with_max_allowed_area(1.3 * far_area)
            .with_max_additional_vertices(4 * pts.points.len() + 1000),
    );
    if !result.refinement_complete {
        return Err(CoreError::invalid(
            "mesh",
            "refinement ran out of vertices (smaller min_angle_deg or larger sizes)",
        ));
    }
    let (mut nodes, corners_of, _) = kept_triangles(&cdt, result.excluded_faces);
    // Which nodes lie on which hole, and on the edge.
    let on_hole = |p: P2| {
        spec.holes
            .iter()
            .position(|e| (e.level(p) - 1.0).abs() < 1e-9)
    };
    let mut hole_of: Vec<Option<u8>> = nodes.iter().map(|&p| on_hole(p).map(|k| k as u8)).collect();
    let on_edge = |p: P2| {
        let tol = 1e-9 * (wx + wy);
        (p[0].abs() - wx).abs() < tol || (p[1].abs() - wy).abs() < tol
    };
    let mut connectivity = Vec::new();
    let element_type = if spec.quadratic {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        for tri in &corners_of {
            let mut m = [0u32; 3];
            for k in 0..3 {
                let (i, j) = (tri[k], tri[(k + 1) % 3]);
                let key = (i.min(j), i.max(j));
                m[k] = *mid.entry(key).or_insert_with(|| {
                    let (a, b) = (nodes[i as usize], nodes[j as usize]);
                    let mut p = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                    let hole = match (hole_of[i as usize], hole_of[j as usize]) {
                        (Some(x), Some(y)) if x == y => {
                            // An edge along the hole (not a chord across it:
                            // its midpoint lies inside the ellipse only then).
                            let e = &spec.holes[x as usize];
                            let l = e.level(p);
                            if l < 1.0 && (a[0] - b[0]).hypot(a[1] - b[1]) < 2.0 * spec.h_hole_um {
                                let s = 1.0 / l.sqrt();
                                p = [
                                    e.centre[0] + s * (p[0] - e.centre[0]),
                                    e.centre[1] + s * (p[1] - e.centre[1]),
                                ];
                                Some(x)
                            } else {
                                None
                            }
                        }
                        _ => None,
                    };
                    nodes.push(p);
                    hole_of.push(hole);
                    (nodes.len() - 1) as u32
                });
            }
            connectivity.extend([tri[0], tri[1], tri[2], m[0], m[1], m[2]]);
        }
        ElementType::Tri6
    } else {
        for tri in &corners_of {
            connectivity.extend(tri);
        }
        ElementType::Tri3
    };
    let min_angle_deg = corners_of
        .iter()
        .map(|t| min_angle(t.map(|i| nodes[i as usize])))
        .fold(180.0, f64::min);
    let hole_nodes = hole_of
        .iter()
        .enumerate()
        .filter_map(|(i, h)| h.map(|h| (i as u32, h)))
        .collect();
    let edge_nodes = (0..nodes.len() as u32)
        .filter(|&i| on_edge(nodes[i as usize]))
        .collect();
    Ok(SheetMesh {
        nodes,
        element_type,
        connectivity,
        hole_nodes,
        edge_nodes,
        min_angle_deg,
    })
}

/// The smallest corner angle of a triangle, degrees.
pub fn min_angle(t: [P2; 3]) -> f64 {
    let mut best = 180.0f64;
    for k in 0..3 {
        let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
        let cos = (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]));
        best = best.min(cos.clamp(-1.0, 1.0).acos().to_degrees());
    }
    best
}
