//! Random fiber networks: generation ([`mikado`]), crosslinks, cell cuts and
//! merging ([`graph`]), exact pruning ([`prune`]), and the split of segments
//! into beam elements ([`discretize`]).

pub mod graph;
pub mod mikado;
pub mod prune;

pub use graph::{Graph, NodeKind};
pub use mikado::Fiber;
pub use prune::PruneReport;

use crate::geometry::P2;

/// A network split into beam elements.
#[derive(Debug, Clone, Default)]
pub struct Discrete {
    /// Node positions, um (graph nodes first, then the inner nodes of segments).
    pub nodes: Vec<P2>,
    /// Node kinds; the inner nodes of segments are [`NodeKind::Crosslink`].
    pub kind: Vec<NodeKind>,
    /// Elements.
    pub elements: Vec<[u32; 2]>,
    /// Fiber of every element.
    pub fiber: Vec<u32>,
    /// Segment of every element.
    pub segment: Vec<u32>,
}

/// Split every segment of `g` into `n_el` equal elements.
pub fn discretize(g: &Graph, n_el: usize) -> Discrete {
    let mut d = Discrete {
        nodes: g.nodes.clone(),
        kind: g.kind.clone(),
        ..Default::default()
    };
    let cap = g.segments.len() * n_el;
    d.elements.reserve(cap);
    d.fiber.reserve(cap);
    d.segment.reserve(cap);
    for (s, &([a, b], f)) in g.segments.iter().enumerate() {
        let (pa, pb) = (g.nodes[a as usize], g.nodes[b as usize]);
        let mut prev = a;
        for k in 1..=n_el {
            let next = if k == n_el {
                b
            } else {
                let t = k as f64 / n_el as f64;
                d.nodes
                    .push([pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])]);
                d.kind.push(NodeKind::Crosslink);
                (d.nodes.len() - 1) as u32
            };
            d.elements.push([prev, next]);
            d.fiber.push(f);
            d.segment.push(s as u32);
            prev = next;
        }
    }
    d
}
