//! The zone of influence: the largest distance `r` such that every ring from
//! the cell surface out to `r` has `E_R > 1` (`docs/model.md`). Reported as
//! the distance from the surface and as `r / r0` from the centre; "none"
//! (`None`) where the first ring is already at or below 1, never 0.

use serde::{Deserialize, Serialize};

use crate::rings::Ring;

/// A zone of influence along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Zone {
    /// Outer edge of the last stretching-dominated ring minus the surface distance, um.
    pub from_surface_um: f64,
    /// Outer edge of the last stretching-dominated ring over `r0`.
    pub r_over_r0: f64,
    /// Number of stretching-dominated rings.
    pub rings: usize,
}

/// The zone of a profile (rings in order from the surface), or `None`.
pub fn zone(rings: &[Ring], r0: f64) -> Option<Zone> {
    let n = rings
        .iter()
        .take_while(|r| r.count > 0 && r.ratio() > 1.0)
        .count();
    if n == 0 {
        return None;
    }
    let surface = rings[0].r_inner;
    let outer = rings[n - 1].r_outer;
    Some(Zone {
        from_surface_um: outer - surface,
        r_over_r0: outer / r0,
        rings: n,
    })
}
