//! What the random-network kinds (`cell`, `stretch`, `shear`) share beyond
//! their frame: the pruned graph cut into elements (with a refinement's
//! counts where given), the translation ties of pinned crosslinks, the
//! element maps (fiber and segment of every element), what pruning removed
//! and the facts of the network, and how the result file records them.

use super::{IdSet, Meta, FIBER, NETWORK_STATS, PRUNE_REPORT, SEED};
use crate::loads::{Loads, UX, UY};
use crate::network::{discretize, Discrete, Graph, NetworkStats, PruneReport, Refinement};
use crate::params::scene::NetworkGenSpec;

/// The generated network of a scene, as its element maps and its facts.
#[derive(Debug, Clone)]
pub struct RandomNetwork {
    /// Fiber of every element.
    pub fiber: Vec<u32>,
    /// Segment of every element (index into the pruned network's segments).
    pub segment: Vec<u32>,
    /// What pruning removed.
    pub prune: PruneReport,
    /// Network facts.
    pub stats: NetworkStats,
}

/// Cut the pruned graph `g` of network `net` (fibers of radius `radius_um`)
/// into elements: stubs (no longer than `pi r`) one element, the others as
/// `net` says, the segments of `refinement` with its count.
pub(crate) fn elements(
    g: &Graph,
    net: &NetworkGenSpec,
    radius_um: f64,
    refinement: Option<&Refinement>,
) -> Discrete {
    let rule = Refinement::rule(refinement, NetworkGenSpec::stub_length_um(radius_um), |l| {
        net.elements_per_segment(l, radius_um)
    });
    discretize(g, &rule, net.crosslinks)
}

/// Tie the translations of every pinned copy to its crossing's node.
pub(crate) fn tie_translations(loads: &mut Loads, ties: &[(u32, u32)]) {
    for &(node, master) in ties {
        loads.tie(node, UX, master).tie(node, UY, master);
    }
}

/// An id set of the result file.
pub(crate) fn id_set(name: &str, doc: &str, values: Vec<u32>) -> IdSet {
    IdSet {
        name: name.to_string(),
        doc: doc.to_string(),
        values,
        width: 1,
    }
}

impl RandomNetwork {
    /// The maps of the elements `d` and the facts of the network.
    pub(crate) fn new(d: &mut Discrete, prune: PruneReport, stats: NetworkStats) -> Self {
        RandomNetwork {
            fiber: std::mem::take(&mut d.fiber),
            segment: std::mem::take(&mut d.segment),
            prune,
            stats,
        }
    }

    /// The attribute of the network's seed.
    pub(crate) fn seed_attr(seed: u64) -> (String, Meta) {
        (SEED.to_string(), Meta::I64(seed as i64))
    }

    /// What pruning removed and the network's facts, as attributes (JSON).
    pub(crate) fn attrs(&self) -> [(String, Meta); 2] {
        [
            (
                PRUNE_REPORT.to_string(),
                Meta::Str(serde_json::to_string(&self.prune).expect("serialises")),
            ),
            (
                NETWORK_STATS.to_string(),
                Meta::Str(serde_json::to_string(&self.stats).expect("serialises")),
            ),
        ]
    }

    /// The id set of the fiber of every element.
    pub(crate) fn fiber_set(&self) -> IdSet {
        id_set(FIBER, "fiber of each element", self.fiber.clone())
    }
}
