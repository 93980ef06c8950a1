//! Two-cell interaction: the critical contraction, the first step at which a
//! stretching-dominated tract joins the two cell surfaces (`docs/model.md`).
//!
//! The tract is the strip of width `w` (default 2 um) centred on the line
//! joining the cell centres, between the two surfaces (from `a` beyond the
//! first centre to `a` before the second). It is cut into bins of length
//! `w`. A bin with no element midpoint in it says nothing about the tract:
//! empty bins are skipped and counted ([`empty_bins`]). The cells interact
//! at a step when at least half the bins hold elements and every bin that
//! does has `sum E_stretch / sum E_bend > 1`. The same rule decides a single
//! network and an ensemble whose strip energies are pooled bin by bin.

use serde::{Deserialize, Serialize};

use crate::data::SceneData;

/// Strip bins of a two-cell scene.
#[derive(Debug, Clone)]
pub struct Strip {
    /// Per element: its bin, or None.
    pub of: Vec<Option<u32>>,
    /// Number of bins.
    pub bins: usize,
}

/// The strip energies of one step: per bin (stretch, bend, count).
pub type StripEnergy = Vec<(f64, f64, usize)>;

/// Strip options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StripSpec {
    /// Strip width and bin length, um.
    pub width_um: f64,
}

impl Default for StripSpec {
    fn default() -> Self {
        StripSpec { width_um: 2.0 }
    }
}

impl Strip {
    /// The strip of a scene with two cells; `None` for one cell or cells that touch.
    pub fn new(scene: &SceneData, spec: &StripSpec) -> Option<Self> {
        if scene.cells.len() != 2 {
            return None;
        }
        let (c0, c1) = (scene.cells[0], scene.cells[1]);
        let d = [c1.centre[0] - c0.centre[0], c1.centre[1] - c0.centre[1]];
        let len = d[0].hypot(d[1]);
        let u = [d[0] / len, d[1] / len];
        let (s0, s1) = (c0.a, len - c1.a);
        if s1 <= s0 {
            return None;
        }
        let bins = ((s1 - s0) / spec.width_um).ceil().max(1.0) as usize;
        let blen = (s1 - s0) / bins as f64;
        let of = (0..scene.elements.len())
            .map(|e| {
                let m = scene.midpoint(e);
                let q = [m[0] - c0.centre[0], m[1] - c0.centre[1]];
                let along = q[0] * u[0] + q[1] * u[1];
                let across = -q[0] * u[1] + q[1] * u[0];
                if across.abs() > spec.width_um / 2.0 || along < s0 || along >= s1 {
                    return None;
                }
                Some((((along - s0) / blen) as usize).min(bins - 1) as u32)
            })
            .collect();
        Some(Strip { of, bins })
    }

    /// Per-bin energies of one step.
    pub fn energies(&self, energy: &[[f64; 3]]) -> StripEnergy {
        let mut out = vec![(0.0, 0.0, 0usize); self.bins];
        for (e, b) in self.of.iter().enumerate() {
            if let Some(b) = b {
                let o = &mut out[*b as usize];
                o.0 += energy[e][0];
                o.1 += energy[e][1];
                o.2 += 1;
            }
        }
        out
    }
}

/// Bins that hold no element.
pub fn empty_bins(bins: &StripEnergy) -> usize {
    bins.iter().filter(|b| b.2 == 0).count()
}

/// True when at least half the bins hold elements and every bin that does
/// is stretching dominated.
pub fn joined(bins: &StripEnergy) -> bool {
    let filled = bins.len() - empty_bins(bins);
    filled > 0
        && 2 * filled >= bins.len()
        && bins.iter().filter(|b| b.2 > 0).all(|&(s, b, _)| s > b)
}

/// The critical contraction: the first `contraction[k]` whose strip is joined.
pub fn critical_contraction(contraction: &[f64], strips: &[StripEnergy]) -> Option<f64> {
    contraction
        .iter()
        .zip(strips)
        .find(|(_, s)| joined(s))
        .map(|(c, _)| *c)
}
