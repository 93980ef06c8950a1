//! Random fiber networks: generation ([`mikado`]), crosslinks, cell cuts and
//! merging ([`graph`]), exact pruning ([`prune`]), and the split of segments
//! into beam elements ([`discretize`]).

pub mod graph;
pub mod mikado;
pub mod prune;

pub use graph::{Graph, NodeKind};
pub use mikado::Fiber;
pub use prune::{PruneReport, Restraint};

use serde::{Deserialize, Serialize};

use crate::geometry::{Ellipse, P2};
use crate::params::scene::{Crosslink, DomainSpec, NetworkGenSpec};

/// Facts about a generated network.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct NetworkStats {
    /// Line density asked for, 1/um.
    pub line_density_per_um: f64,
    /// Mean crosslink spacing `pi / (2 rho)`, um.
    pub crosslink_spacing_um: f64,
    /// `L / l_c` (the rigidity threshold of 2D Mikado networks is near 3.6).
    pub length_over_spacing: f64,
    /// Fibers generated (before clipping).
    pub fibers_generated: usize,
    /// Fibers that reach into the domain.
    pub fibers_in_domain: usize,
    /// Crossings found.
    pub crossings: usize,
    /// Points merged by the merge tolerance.
    pub merged_points: usize,
}

/// The graph of a Mikado network in `domain` (fiber radius `radius_um` for
/// the concentration mapping), cut by `cells`, with its facts; not yet pruned.
pub fn generate(
    domain: &DomainSpec,
    net: &NetworkGenSpec,
    radius_um: f64,
    cells: &[Ellipse],
) -> (Graph, NetworkStats) {
    let (wx, wy) = (domain.width_um, domain.height_um);
    let l = net.fiber_length_um;
    let rho = net.line_density(radius_um);
    let l_c = std::f64::consts::PI / (2.0 * rho);
    let gen = net.generation_box_um.unwrap_or([wx, wy]);
    let fibers = mikado::generate_in(wx, wy, gen, l, rho, net.seed);
    let g = graph::build(&fibers, cells, wx, wy, l, net.merge_tolerance * l);
    let stats = NetworkStats {
        line_density_per_um: rho,
        crosslink_spacing_um: l_c,
        length_over_spacing: l / l_c,
        fibers_generated: mikado::fiber_count(gen[0].max(wx), gen[1].max(wy), l, rho),
        fibers_in_domain: fibers.len(),
        crossings: g.crossings,
        merged_points: g.merged,
    };
    (g, stats)
}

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
    /// Pinned crosslinks: `(node, master)` pairs of nodes at one crossing,
    /// one per fiber, that share their translations (empty when welded).
    pub ties: Vec<(u32, u32)>,
}

/// Segments that get more elements than the rule of their length: those a
/// first pass flagged by the discretisation indicator.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Refinement {
    /// Segment ids (the index into the pruned graph's segments), sorted.
    pub segments: Vec<u32>,
    /// Elements of each of them.
    pub n_el: usize,
}

impl Refinement {
    /// The refined element count of segment `s`, if it is refined.
    pub fn elements(&self, s: usize) -> Option<usize> {
        self.segments
            .binary_search(&(s as u32))
            .ok()
            .map(|_| self.n_el)
    }

    /// The element count rule of a scene: one element for a stub no longer
    /// than `stub_um` (refined or not: [`crate::params::NetworkGenSpec::elements_per_segment`]),
    /// the refined count for other flagged segments (if any), else
    /// `base(length)`.
    pub fn rule<'a>(
        refinement: Option<&'a Refinement>,
        stub_um: f64,
        base: impl Fn(f64) -> usize + 'a,
    ) -> impl Fn(usize, f64) -> usize + 'a {
        move |s, l| {
            if l <= stub_um {
                return 1;
            }
            refinement
                .and_then(|r| r.elements(s))
                .unwrap_or_else(|| base(l))
        }
    }
}

/// Split every segment `s` of `g` into equal elements, `per_segment(s, length)`
/// of them (at least one; [`crate::params::NetworkGenSpec::elements_per_segment`]
/// and a [`Refinement`]). With pinned
/// crosslinks every fiber through a crossing gets its own node there (the
/// first fiber keeps the graph's node), tied to it in translation.
pub fn discretize(
    g: &Graph,
    per_segment: &dyn Fn(usize, f64) -> usize,
    crosslinks: Crosslink,
) -> Discrete {
    let mut d = Discrete {
        nodes: g.nodes.clone(),
        kind: g.kind.clone(),
        ..Default::default()
    };
    // The node of (graph node, fiber): the graph node for its first fiber.
    let mut owner: Vec<Option<u32>> = vec![None; g.nodes.len()];
    let mut copies: std::collections::HashMap<(u32, u32), u32> = Default::default();
    let mut node_of = |d: &mut Discrete, n: u32, fiber: u32| -> u32 {
        if crosslinks == Crosslink::Welded || g.kind[n as usize] != NodeKind::Crosslink {
            return n;
        }
        match owner[n as usize] {
            None => {
                owner[n as usize] = Some(fiber);
                n
            }
            Some(f) if f == fiber => n,
            Some(_) => *copies.entry((n, fiber)).or_insert_with(|| {
                d.nodes.push(g.nodes[n as usize]);
                d.kind.push(NodeKind::Crosslink);
                let id = (d.nodes.len() - 1) as u32;
                d.ties.push((id, n));
                id
            }),
        }
    };
    for (s, &([a, b], f)) in g.segments.iter().enumerate() {
        let (pa, pb) = (g.nodes[a as usize], g.nodes[b as usize]);
        let n_el = per_segment(
            s,
            ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2)).sqrt(),
        )
        .max(1);
        let (a, b) = (node_of(&mut d, a, f), node_of(&mut d, b, f));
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
