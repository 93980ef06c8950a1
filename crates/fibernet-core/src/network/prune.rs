//! Exact pruning of a network graph: removing parts that carry no load.
//!
//! - Dangling ends: a segment with an unconstrained end of degree one is a
//!   cantilever with no load on it; in statics it stays stress free whatever
//!   the rest does. Removing it can leave its other end dangling, so this
//!   repeats until no such segment is left.
//! - Unloaded or unrestrained clusters: a connected part that contains no
//!   moving (cell) node stays exactly at rest when its only constraints are
//!   clamps; a part not held by a clamp, two cell nodes, or one cell node
//!   with clamped rotation can move rigidly (a rigid-body mode left free);
//!   nor, when the cell nodes carry forces (a traction cell), one held by
//!   cell nodes only.
//!   Both are removed.
//!
//! Neither changes any displacement or energy of what is kept (tested).

use serde::{Deserialize, Serialize};

use super::graph::{Graph, NodeKind};

/// What pruning removed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PruneReport {
    /// Fibers that lost every segment.
    pub fibers_removed: usize,
    /// Graph nodes removed.
    pub nodes_removed: usize,
    /// Segments removed as dangling ends.
    pub dangling_segments_removed: usize,
    /// Segments removed with clusters that are unloaded or unrestrained.
    pub cluster_segments_removed: usize,
    /// Clusters removed.
    pub clusters_removed: usize,
    /// Beam elements removed (segments times elements per segment).
    pub elements_removed: usize,
    /// Segments kept.
    pub segments_kept: usize,
    /// Nodes kept.
    pub nodes_kept: usize,
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        parent[i as usize] = parent[parent[i as usize] as usize];
        i = parent[i as usize];
    }
    i
}

/// What the cell-surface nodes hold of a cluster they belong to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Restraint {
    /// Nothing: the nodes are loaded by forces (a traction cell), so only a
    /// clamp restrains a cluster.
    None,
    /// Their positions (prescribed): two of them restrain a cluster.
    Position,
    /// Positions and rotations: one of them restrains a cluster.
    PositionAndRotation,
}

/// Prune `g` in place. `dangling`: remove dangling ends; `cells`: what the
/// cell nodes restrain. `n_el` only scales the element count of the report.
pub fn prune(g: &mut Graph, dangling: bool, cells: Restraint, n_el: usize) -> PruneReport {
    let n = g.nodes.len();
    let m = g.segments.len();
    let fibers_before: HashSetU32 = g.segments.iter().map(|s| s.1).collect();
    let mut alive = vec![true; m];
    let mut report = PruneReport::default();
    // Adjacency: segments per node.
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (k, (e, _)) in g.segments.iter().enumerate() {
        adj[e[0] as usize].push(k as u32);
        adj[e[1] as usize].push(k as u32);
    }
    let mut degree: Vec<usize> = adj.iter().map(|a| a.len()).collect();
    if dangling {
        let mut stack: Vec<u32> = (0..n as u32)
            .filter(|&i| degree[i as usize] == 1 && !g.kind[i as usize].constrained())
            .collect();
        while let Some(i) = stack.pop() {
            if degree[i as usize] != 1 {
                continue;
            }
            let Some(&k) = adj[i as usize].iter().find(|&&k| alive[k as usize]) else {
                continue;
            };
            alive[k as usize] = false;
            report.dangling_segments_removed += 1;
            let [a, b] = g.segments[k as usize].0;
            degree[a as usize] -= 1;
            degree[b as usize] -= 1;
            let other = if a == i { b } else { a };
            if degree[other as usize] == 1 && !g.kind[other as usize].constrained() {
                stack.push(other);
            }
        }
    }
    // Clusters of the remaining segments.
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for (k, (e, _)) in g.segments.iter().enumerate() {
        if alive[k] {
            let (a, b) = (find(&mut parent, e[0]), find(&mut parent, e[1]));
            if a != b {
                parent[a.max(b) as usize] = a.min(b);
            }
        }
    }
    let root: Vec<u32> = (0..n as u32).map(|i| find(&mut parent, i)).collect();
    let mut clamps = vec![0usize; n];
    let mut cell_nodes = vec![0usize; n];
    for i in 0..n {
        if degree[i] == 0 {
            continue;
        }
        match g.kind[i] {
            NodeKind::Boundary => clamps[root[i] as usize] += 1,
            NodeKind::Cell(_) => cell_nodes[root[i] as usize] += 1,
            _ => {}
        }
    }
    let keep_cluster = |r: usize| {
        let loaded = cell_nodes[r] > 0;
        let restrained = clamps[r] > 0
            || match cells {
                Restraint::None => false,
                Restraint::Position => cell_nodes[r] >= 2,
                Restraint::PositionAndRotation => cell_nodes[r] >= 1,
            };
        loaded && restrained
    };
    let mut dropped_roots = std::collections::HashSet::new();
    for k in 0..m {
        if alive[k] {
            let r = root[g.segments[k].0[0] as usize] as usize;
            if !keep_cluster(r) {
                alive[k] = false;
                report.cluster_segments_removed += 1;
                dropped_roots.insert(r);
            }
        }
    }
    report.clusters_removed = dropped_roots.len();
    // Renumber what is kept.
    let mut used = vec![false; n];
    for (k, (e, _)) in g.segments.iter().enumerate() {
        if alive[k] {
            used[e[0] as usize] = true;
            used[e[1] as usize] = true;
        }
    }
    let mut new_id = vec![u32::MAX; n];
    let mut nodes = Vec::new();
    let mut kind = Vec::new();
    for i in 0..n {
        if used[i] {
            new_id[i] = nodes.len() as u32;
            nodes.push(g.nodes[i]);
            // A crosslink left with one fiber is an inner fiber point; kinds stay.
            kind.push(g.kind[i]);
        }
    }
    let segments: Vec<([u32; 2], u32)> = g
        .segments
        .iter()
        .enumerate()
        .filter(|(k, _)| alive[*k])
        .map(|(_, (e, f))| ([new_id[e[0] as usize], new_id[e[1] as usize]], *f))
        .collect();
    let fibers_after: HashSetU32 = segments.iter().map(|s| s.1).collect();
    report.fibers_removed = fibers_before.len() - fibers_after.len();
    report.nodes_removed = n - nodes.len();
    report.nodes_kept = nodes.len();
    report.segments_kept = segments.len();
    report.elements_removed =
        (report.dangling_segments_removed + report.cluster_segments_removed) * n_el;
    g.nodes = nodes;
    g.kind = kind;
    g.segments = segments;
    report
}

type HashSetU32 = std::collections::HashSet<u32>;
