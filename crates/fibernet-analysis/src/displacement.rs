//! Displacement magnitude maps and the zone where `|u| > 1 um` (paper
//! Figure 7): the equivalent radius `sqrt(A / pi)` of the pixels whose mean
//! nodal displacement exceeds the threshold, and the farthest node above it
//! along LA and SA.

use serde::{Deserialize, Serialize};

use crate::data::{in_la_quadrant, polar, SceneData};
use crate::sed::Raster;

/// The `|u| > threshold` zone of one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DisplacementZone {
    /// Equivalent radius of the area above the threshold (cell excluded) over `r0`.
    pub equivalent_radius_over_r0: f64,
    /// Farthest node above the threshold in the LA sector, distance from the centre over `r0`.
    pub la_extent_over_r0: f64,
    /// The same in the SA sector.
    pub sa_extent_over_r0: f64,
}

/// Mean `|u|` per pixel (pixels without nodes are 0).
pub fn magnitude_map(scene: &SceneData, disp: &[[f64; 3]], pixel: f64, half: [f64; 2]) -> Raster {
    let mut r = Raster::around(scene.cells[0].centre, pixel, half);
    let mut n = vec![0u32; r.values.len()];
    for (k, p) in scene.nodes.iter().enumerate() {
        if let Some(idx) = r.index(*p) {
            r.values[idx] += disp[k][0].hypot(disp[k][1]);
            n[idx] += 1;
        }
    }
    for (v, &c) in r.values.iter_mut().zip(&n) {
        if c > 0 {
            *v /= c as f64;
        }
    }
    r
}

/// The zone above `threshold_um` on a map of pixel size `pixel`.
pub fn zone(
    scene: &SceneData,
    disp: &[[f64; 3]],
    map: &Raster,
    threshold_um: f64,
) -> DisplacementZone {
    let cell = scene.cells[0];
    let px_area = map.pixel * map.pixel;
    let mut area = 0.0;
    for j in 0..map.ny {
        for i in 0..map.nx {
            let p = [
                map.origin[0] + (i as f64 + 0.5) * map.pixel,
                map.origin[1] + (j as f64 + 0.5) * map.pixel,
            ];
            if map.values[j * map.nx + i] > threshold_um && cell.level(p) >= 1.0 {
                area += px_area;
            }
        }
    }
    let (mut la, mut sa) = (0.0f64, 0.0f64);
    for (k, p) in scene.nodes.iter().enumerate() {
        if disp[k][0].hypot(disp[k][1]) > threshold_um {
            let (r, phi) = polar(&cell, *p);
            if in_la_quadrant(phi) {
                la = la.max(r);
            } else {
                sa = sa.max(r);
            }
        }
    }
    let r0 = scene.r0_um;
    DisplacementZone {
        equivalent_radius_over_r0: (area / std::f64::consts::PI).sqrt() / r0,
        la_extent_over_r0: la / r0,
        sa_extent_over_r0: sa / r0,
    }
}
