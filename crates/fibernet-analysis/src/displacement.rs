//! Displacement magnitude maps and the zone where `|u| > 1 um` (paper
//! Figure 7): the connected region of pixels above the threshold that
//! touches the cell (8-neighbour flood fill from the pixels next to the
//! cell surface; a pixel's value is the mean `|u|` of its nodes, pixels
//! without nodes are below any threshold) and its extent along LA and SA
//! (the farthest pixel centre in each sector, over `r0`): the paper's
//! measure. Beside it, the equivalent radius `sqrt(A / pi)` of all pixels
//! above the threshold and the farthest single node above it per sector.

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
    /// Extent of the connected region above the threshold touching the
    /// cell, in the LA sector: farthest pixel centre from the cell centre over `r0`.
    pub connected_la_over_r0: f64,
    /// The same in the SA sector.
    pub connected_sa_over_r0: f64,
    /// Two cells: the connected region of the first cell reaches the second.
    pub joins_cells: bool,
}

/// Mean `|u|` per pixel; pixels without nodes hold no data (NaN), so they
/// are below any threshold and drawn blank.
pub fn magnitude_map(scene: &SceneData, disp: &[[f64; 3]], pixel: f64, half: [f64; 2]) -> Raster {
    let mut r = Raster::around(scene.cells_centre(), pixel, half);
    let mut n = vec![0u32; r.values.len()];
    for (k, p) in scene.nodes.iter().enumerate() {
        if let Some(idx) = r.index(*p) {
            r.values[idx] += disp[k][0].hypot(disp[k][1]);
            n[idx] += 1;
        }
    }
    for (v, &c) in r.values.iter_mut().zip(&n) {
        *v = if c > 0 { *v / c as f64 } else { f64::NAN };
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
    let (cla, csa, joins) = connected_extent(scene, map, threshold_um);
    DisplacementZone {
        equivalent_radius_over_r0: (area / std::f64::consts::PI).sqrt() / r0,
        la_extent_over_r0: la / r0,
        sa_extent_over_r0: sa / r0,
        connected_la_over_r0: cla / r0,
        connected_sa_over_r0: csa / r0,
        joins_cells: joins,
    }
}

/// The extents (um from the centre, LA and SA sectors) of the connected
/// region of pixels above `threshold` that touches the first cell, and
/// whether it reaches the second cell (if any): seeds are the pixels
/// outside the cell with a neighbour whose centre is inside it; the region
/// grows through the 8 neighbours of its pixels.
pub fn connected_extent(scene: &SceneData, map: &Raster, threshold: f64) -> (f64, f64, bool) {
    let cell = scene.cells[0];
    let other = scene.cells.get(1).copied();
    let (nx, ny) = (map.nx, map.ny);
    let centre = |i: usize, j: usize| {
        [
            map.origin[0] + (i as f64 + 0.5) * map.pixel,
            map.origin[1] + (j as f64 + 0.5) * map.pixel,
        ]
    };
    let inside = |i: usize, j: usize| cell.level(centre(i, j)) < 1.0;
    let in_other = |i: usize, j: usize| other.is_some_and(|c| c.level(centre(i, j)) < 1.0);
    let above =
        |i: usize, j: usize| !inside(i, j) && !in_other(i, j) && map.values[j * nx + i] > threshold;
    let neighbours = |i: usize, j: usize| {
        let mut out = Vec::with_capacity(8);
        for dj in -1i64..=1 {
            for di in -1i64..=1 {
                let (a, b) = (i as i64 + di, j as i64 + dj);
                if (di, dj) != (0, 0) && a >= 0 && b >= 0 && (a as usize) < nx && (b as usize) < ny
                {
                    out.push((a as usize, b as usize));
                }
            }
        }
        out
    };
    let mut seen = vec![false; nx * ny];
    let mut stack = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if above(i, j) && neighbours(i, j).iter().any(|&(a, b)| inside(a, b)) {
                seen[j * nx + i] = true;
                stack.push((i, j));
            }
        }
    }
    let (mut la, mut sa, mut joins) = (0.0f64, 0.0f64, false);
    while let Some((i, j)) = stack.pop() {
        let (r, phi) = polar(&cell, centre(i, j));
        if in_la_quadrant(phi) {
            la = la.max(r);
        } else {
            sa = sa.max(r);
        }
        for (a, b) in neighbours(i, j) {
            joins |= in_other(a, b);
            if !seen[b * nx + a] && above(a, b) {
                seen[b * nx + a] = true;
                stack.push((a, b));
            }
        }
    }
    (la, sa, joins)
}
