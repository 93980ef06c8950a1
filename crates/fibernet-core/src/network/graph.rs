//! From fibers and cells to a graph of nodes and segments.
//!
//! 1. Cells cut the fibers: the part of a fiber inside an ellipse is removed,
//!    and a node is placed where the fiber crosses the cell surface. A fiber
//!    becomes one or more *pieces*.
//! 2. Crosslinks: every crossing of two pieces of different fibers is a
//!    welded joint, one node shared by both. Pieces are binned on a uniform
//!    grid of bins about one fiber length wide; pairs are tested within each
//!    bin, and a crossing is kept only by the bin that contains it, so no
//!    pair is counted twice and no all-pairs loop is run.
//! 3. Merging: along each piece, points (ends and crossings) closer than the
//!    merge tolerance are merged into one node (union-find, so merges chain
//!    across fibers). A merged node takes the position of its constrained
//!    member (domain edge or cell surface) if it has one, else the mean.
//!    Without this, near-coincident crossings make segments of 1e-6 um and
//!    ruin the conditioning of the tangent (measured: every direct solver
//!    returned relative residuals near 0.1 with a shortest element of 2.7e-6 L).
//! 4. Segments join consecutive distinct nodes along each piece.

use std::collections::HashSet;

use super::mikado::Fiber;
use crate::geometry::{segment_intersection, Ellipse, Grid, P2};

/// What a graph node is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum NodeKind {
    /// A free fiber end inside the domain.
    FreeEnd,
    /// A crosslink (or a point inside a fiber after pruning).
    Crosslink,
    /// On the domain edge: clamped.
    Boundary,
    /// On the surface of cell `k`: moves with the cell.
    Cell(u8),
}

impl NodeKind {
    /// Constrained nodes (edge or cell) are never pruned.
    pub fn constrained(&self) -> bool {
        matches!(self, NodeKind::Boundary | NodeKind::Cell(_))
    }
}

/// Nodes and segments of a network.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    /// Node positions, um.
    pub nodes: Vec<P2>,
    /// Node kinds.
    pub kind: Vec<NodeKind>,
    /// Segments: node pair and the fiber they belong to.
    pub segments: Vec<([u32; 2], u32)>,
    /// Crossings found (before merging).
    pub crossings: usize,
    /// Points merged away by the merge tolerance.
    pub merged: usize,
}

impl Graph {
    /// Whether one connected part of the segments touches all four edges of
    /// the box `[-half[0], half[0]] x [-half[1], half[1]]` (within `tol`,
    /// um): a fiber path joins left to right and bottom to top. In a
    /// network whose crossings are nodes, two such paths of different parts
    /// would cross, so "both pairs of edges spanned" is this.
    pub fn spans_box(&self, half: [f64; 2], tol: f64) -> bool {
        let n = self.nodes.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        for (e, _) in &self.segments {
            let (a, b) = (find(&mut parent, e[0]), find(&mut parent, e[1]));
            if a != b {
                parent[a.max(b) as usize] = a.min(b);
            }
        }
        // Per part: a bit per edge touched (left, right, bottom, top).
        let mut touched = vec![0u8; n];
        for (e, _) in &self.segments {
            for &i in e {
                let p = self.nodes[i as usize];
                let bits = u8::from(p[0] <= -half[0] + tol)
                    | u8::from(p[0] >= half[0] - tol) << 1
                    | u8::from(p[1] <= -half[1] + tol) << 2
                    | u8::from(p[1] >= half[1] - tol) << 3;
                let r = find(&mut parent, i) as usize;
                touched[r] |= bits;
            }
        }
        touched.contains(&0b1111)
    }
}

struct Piece {
    p0: P2,
    p1: P2,
    fiber: u32,
    /// Points along the piece: parameter in [0, 1] and node id.
    points: Vec<(f64, u32)>,
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        parent[i as usize] = parent[parent[i as usize] as usize];
        i = parent[i as usize];
    }
    i
}

/// Build the graph of `fibers` (already clipped to the `wx x wy` domain) cut
/// by `cells`, merging points closer than `merge_um` along a fiber.
pub fn build(
    fibers: &[Fiber],
    cells: &[Ellipse],
    wx: f64,
    wy: f64,
    l: f64,
    merge_um: f64,
) -> Graph {
    let mut nodes: Vec<P2> = Vec::new();
    let mut kind: Vec<NodeKind> = Vec::new();
    let edge_tol = 1e-9 * (wx + wy);
    let on_edge = |p: P2| p[0].abs() >= wx / 2.0 - edge_tol || p[1].abs() >= wy / 2.0 - edge_tol;
    let add = |p: P2, k: NodeKind, nodes: &mut Vec<P2>, kind: &mut Vec<NodeKind>| -> u32 {
        nodes.push(p);
        kind.push(k);
        (nodes.len() - 1) as u32
    };
    // 1. Pieces outside every cell.
    let mut pieces: Vec<Piece> = Vec::new();
    for f in fibers {
        let d = [f.p1[0] - f.p0[0], f.p1[1] - f.p0[1]];
        let at = |t: f64| [f.p0[0] + t * d[0], f.p0[1] + t * d[1]];
        // Intervals of t outside all cells, with the kind of each end.
        let mut intervals: Vec<(f64, NodeKind, f64, NodeKind)> = Vec::new();
        let end_kind = |p: P2| {
            if on_edge(p) {
                NodeKind::Boundary
            } else {
                NodeKind::FreeEnd
            }
        };
        intervals.push((0.0, end_kind(f.p0), 1.0, end_kind(f.p1)));
        for (ci, cell) in cells.iter().enumerate() {
            let Some((t1, t2)) = cell.line_crossings(f.p0, f.p1) else {
                continue;
            };
            let ck = NodeKind::Cell(ci as u8);
            let mut next = Vec::with_capacity(intervals.len() + 1);
            for &(a, ka, b, kb) in &intervals {
                if t2 <= a || t1 >= b {
                    next.push((a, ka, b, kb));
                    continue;
                }
                if t1 > a {
                    next.push((a, ka, t1, ck));
                }
                if t2 < b {
                    next.push((t2, ck, b, kb));
                }
            }
            intervals = next;
        }
        for (a, ka, b, kb) in intervals {
            if (b - a) * f.length() <= 1e-9 * l {
                continue;
            }
            let (q0, q1) = (at(a), at(b));
            let n0 = add(q0, ka, &mut nodes, &mut kind);
            let n1 = add(q1, kb, &mut nodes, &mut kind);
            pieces.push(Piece {
                p0: q0,
                p1: q1,
                fiber: f.id,
                points: vec![(0.0, n0), (1.0, n1)],
            });
        }
    }
    // 2. Crossings, bin by bin.
    let grid = Grid::new(wx, wy, l);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); grid.nx * grid.ny];
    let mut scratch = Vec::new();
    for (k, p) in pieces.iter().enumerate() {
        grid.bins_of_segment(p.p0, p.p1, &mut scratch);
        for &b in &scratch {
            bins[b].push(k as u32);
        }
    }
    let mut crossings = 0;
    for (b, list) in bins.iter().enumerate() {
        for x in 0..list.len() {
            for y in x + 1..list.len() {
                let (i, j) = (list[x] as usize, list[y] as usize);
                if pieces[i].fiber == pieces[j].fiber {
                    continue;
                }
                let Some((s, t)) =
                    segment_intersection(pieces[i].p0, pieces[i].p1, pieces[j].p0, pieces[j].p1)
                else {
                    continue;
                };
                let q = [
                    pieces[i].p0[0] + s * (pieces[i].p1[0] - pieces[i].p0[0]),
                    pieces[i].p0[1] + s * (pieces[i].p1[1] - pieces[i].p0[1]),
                ];
                let (ci, cj) = grid.cell(q);
                if grid.index(ci, cj) != b {
                    continue;
                }
                let id = add(q, NodeKind::Crosslink, &mut nodes, &mut kind);
                pieces[i].points.push((s, id));
                pieces[j].points.push((t, id));
                crossings += 1;
            }
        }
    }
    // 3. Merge points closer than the tolerance along each piece.
    let mut parent: Vec<u32> = (0..nodes.len() as u32).collect();
    let mut merged = 0;
    for p in &mut pieces {
        p.points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let len = (p.p1[0] - p.p0[0]).hypot(p.p1[1] - p.p0[1]);
        for w in 1..p.points.len() {
            if (p.points[w].0 - p.points[w - 1].0) * len < merge_um {
                let (a, b) = (
                    find(&mut parent, p.points[w].1),
                    find(&mut parent, p.points[w - 1].1),
                );
                if a != b {
                    parent[a.max(b) as usize] = a.min(b);
                    merged += 1;
                }
            }
        }
    }
    // Representatives: constrained members fix the position, else the mean.
    let n = nodes.len();
    let mut root_of: Vec<u32> = (0..n as u32).map(|i| find(&mut parent, i)).collect();
    let mut rep_kind: Vec<Option<NodeKind>> = vec![None; n];
    let mut rep_pos: Vec<[f64; 3]> = vec![[0.0; 3]; n];
    let mut rep_fixed: Vec<Option<P2>> = vec![None; n];
    for i in 0..n {
        let r = root_of[i] as usize;
        let k = kind[i];
        rep_kind[r] = Some(rep_kind[r].map_or(k, |old| old.max(k)));
        rep_pos[r][0] += nodes[i][0];
        rep_pos[r][1] += nodes[i][1];
        rep_pos[r][2] += 1.0;
        if k.constrained() && rep_fixed[r].is_none() {
            rep_fixed[r] = Some(nodes[i]);
        }
    }
    let mut new_id = vec![u32::MAX; n];
    let mut g = Graph {
        crossings,
        merged,
        ..Default::default()
    };
    for r in 0..n {
        if let Some(k) = rep_kind[r] {
            new_id[r] = g.nodes.len() as u32;
            let p = rep_fixed[r]
                .unwrap_or([rep_pos[r][0] / rep_pos[r][2], rep_pos[r][1] / rep_pos[r][2]]);
            g.nodes.push(p);
            g.kind.push(k);
        }
    }
    for r in root_of.iter_mut() {
        *r = new_id[*r as usize];
    }
    // 4. Segments along each piece.
    let mut seen = HashSet::new();
    for p in &pieces {
        let mut prev: Option<u32> = None;
        for &(_, id) in &p.points {
            let node = root_of[id as usize];
            if let Some(a) = prev {
                if a != node && seen.insert((a.min(node), a.max(node))) {
                    g.segments.push(([a, node], p.fiber));
                }
            }
            prev = Some(node);
        }
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph(nodes: Vec<P2>, segments: &[[u32; 2]]) -> Graph {
        Graph {
            kind: vec![NodeKind::Crosslink; nodes.len()],
            nodes,
            segments: segments.iter().map(|&e| (e, 0)).collect(),
            ..Graph::default()
        }
    }

    /// A cross whose arms meet at a shared node spans the unit box both
    /// ways; the same arms without the shared node (two parts, one each
    /// way) do not, nor does a horizontal fiber alone.
    #[test]
    fn a_box_is_spanned_only_by_one_part_touching_every_edge() {
        let half = [1.0, 2.0];
        let joined = graph(
            vec![[-1.0, 0.0], [1.0, 0.0], [0.0, -2.0], [0.0, 2.0], [0.0, 0.0]],
            &[[0, 4], [4, 1], [2, 4], [4, 3]],
        );
        assert!(joined.spans_box(half, 1e-9));
        let apart = graph(
            vec![[-1.0, 0.0], [1.0, 0.0], [0.0, -2.0], [0.0, 2.0]],
            &[[0, 1], [2, 3]],
        );
        assert!(!apart.spans_box(half, 1e-9));
        let one_way = graph(vec![[-1.0, 0.5], [1.0, 0.5]], &[[0, 1]]);
        assert!(!one_way.spans_box(half, 1e-9));
        // Short of the top edge by more than the tolerance.
        let short = graph(
            vec![[-1.0, 0.0], [1.0, 0.0], [0.0, -2.0], [0.0, 1.9], [0.0, 0.0]],
            &[[0, 4], [4, 1], [2, 4], [4, 3]],
        );
        assert!(!short.spans_box(half, 1e-9));
    }
}
