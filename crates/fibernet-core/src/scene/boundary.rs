//! The boundary check: is the domain large enough?
//!
//! Per step, the share of the total strain energy held by elements whose
//! reference midpoint lies within one fiber length of the domain edge
//! (warning above 2 %), and the largest absolute axial strain there. The
//! strain alone is a poor criterion (it reached 1-4 % at 50 % contraction in
//! an adequate domain while the band held 1-3 % of the energy).

use serde::{Deserialize, Serialize};

use crate::geometry::P2;

/// Energy share above which the domain is reported as too small.
pub const BOUNDARY_ENERGY_WARNING: f64 = 0.02;

/// The boundary check of one state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BoundaryCheck {
    /// Share of the strain energy in the band within one fiber length of the edge.
    pub energy_share: f64,
    /// Largest |axial strain| in the band.
    pub max_strain: f64,
}

impl BoundaryCheck {
    /// True when the energy share exceeds [`BOUNDARY_ENERGY_WARNING`].
    pub fn warns(&self) -> bool {
        self.energy_share > BOUNDARY_ENERGY_WARNING
    }
}

/// Which elements lie in the band of width `band` inside the `wx x wy` domain edge.
pub fn band_elements(
    nodes: &[P2],
    elements: &[[u32; 2]],
    wx: f64,
    wy: f64,
    band: f64,
) -> Vec<bool> {
    elements
        .iter()
        .map(|&[i, j]| {
            let (a, b) = (nodes[i as usize], nodes[j as usize]);
            let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            (wx / 2.0 - m[0].abs()).min(wy / 2.0 - m[1].abs()) < band
        })
        .collect()
}

/// The check from per-element energies (`parts` values per element, summed)
/// and strains (empty: no strain reported) and the band membership.
pub fn check(
    in_band: &[bool],
    energy: &[f64],
    parts: usize,
    axial_strain: &[f64],
) -> BoundaryCheck {
    let mut total = 0.0;
    let mut band = 0.0;
    let mut max_strain = 0.0f64;
    for k in 0..in_band.len() {
        let e: f64 = energy[parts * k..parts * (k + 1)].iter().sum();
        total += e;
        if in_band[k] {
            band += e;
            if let Some(s) = axial_strain.get(k) {
                max_strain = max_strain.max(s.abs());
            }
        }
    }
    BoundaryCheck {
        energy_share: if total > 0.0 { band / total } else { 0.0 },
        max_strain,
    }
}
