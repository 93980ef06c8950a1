//! Strain energy density (SED), J/m^3: energies (pN um) over volumes
//! (um^2 times the slab depth `h_ref`, um); 1 pN um / um^3 = 1 J/m^3.
//!
//! Profiles along LA and SA: the energy of each ring sector over its area
//! (the annular sector outside the cell, integrated over 720 angles). Maps:
//! element energies binned by reference midpoint on square pixels.

use crate::data::{in_la_quadrant, SceneData};
use crate::rings::{Axis, Ring};

/// Area of the part of the annulus `r1 <= r < r2` in the sector of `axis`
/// that lies outside the ellipse `(a, b)`, um^2.
pub fn sector_area(a: f64, b: f64, r1: f64, r2: f64, axis: Axis) -> f64 {
    let n = 720;
    let dphi = std::f64::consts::TAU / n as f64;
    let mut area = 0.0;
    for k in 0..n {
        let phi = (k as f64 + 0.5) * dphi;
        if in_la_quadrant(phi) != (axis == Axis::La) {
            continue;
        }
        let (s, c) = phi.sin_cos();
        let re = a * b / ((b * c).powi(2) + (a * s).powi(2)).sqrt();
        let lo = r1.max(re);
        if r2 > lo {
            area += 0.5 * (r2 * r2 - lo * lo) * dphi;
        }
    }
    area
}

/// SED of each ring of a profile, J/m^3.
pub fn profile(rings: &[Ring], a: f64, b: f64, axis: Axis, h_ref: f64) -> Vec<f64> {
    rings
        .iter()
        .map(|r| {
            let area = sector_area(a, b, r.r_inner, r.r_outer, axis);
            if area > 0.0 {
                r.total / (area * h_ref)
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// A square raster over `[x0, x0 + nx p] x [y0, y0 + ny p]`.
#[derive(Debug, Clone)]
pub struct Raster {
    /// Lower-left corner, um.
    pub origin: [f64; 2],
    /// Pixel size, um.
    pub pixel: f64,
    /// Pixels along x.
    pub nx: usize,
    /// Pixels along y.
    pub ny: usize,
    /// Values, row-major from the bottom row.
    pub values: Vec<f64>,
}

impl Raster {
    /// An empty raster of pixels of `pixel` um over half widths `half` around `centre`.
    pub fn around(centre: [f64; 2], pixel: f64, half: [f64; 2]) -> Self {
        let nx = ((2.0 * half[0]) / pixel).ceil() as usize;
        let ny = ((2.0 * half[1]) / pixel).ceil() as usize;
        Raster {
            origin: [centre[0] - half[0], centre[1] - half[1]],
            pixel,
            nx,
            ny,
            values: vec![0.0; nx * ny],
        }
    }

    /// The raster with each pixel without data given the mean of its
    /// neighbours that have data (one pass; for display: the mesh of a
    /// fiber network leaves pixels between fibers empty).
    pub fn filled(&self) -> Raster {
        let mut out = self.clone();
        for j in 0..self.ny {
            for i in 0..self.nx {
                if self.values[j * self.nx + i].is_finite() {
                    continue;
                }
                let (mut sum, mut n) = (0.0, 0);
                for dj in -1i64..=1 {
                    for di in -1i64..=1 {
                        let (a, b) = (i as i64 + di, j as i64 + dj);
                        if a < 0 || b < 0 || a as usize >= self.nx || b as usize >= self.ny {
                            continue;
                        }
                        let v = self.values[b as usize * self.nx + a as usize];
                        if v.is_finite() {
                            sum += v;
                            n += 1;
                        }
                    }
                }
                if n > 0 {
                    out.values[j * self.nx + i] = sum / n as f64;
                }
            }
        }
        out
    }

    /// Index of the pixel holding `p`, if inside.
    pub fn index(&self, p: [f64; 2]) -> Option<usize> {
        let (i, j) = (
            ((p[0] - self.origin[0]) / self.pixel).floor(),
            ((p[1] - self.origin[1]) / self.pixel).floor(),
        );
        (i >= 0.0 && j >= 0.0 && (i as usize) < self.nx && (j as usize) < self.ny)
            .then(|| j as usize * self.nx + i as usize)
    }
}

/// The SED map of one step (pixels without an element midpoint hold no
/// data, NaN) on pixels of `pixel` um over a window of half
/// widths `half` around the centre of the cells.
pub fn map(scene: &SceneData, energy: &[[f64; 3]], pixel: f64, half: [f64; 2]) -> Raster {
    let mut r = Raster::around(scene.cells_centre(), pixel, half);
    let mut filled = vec![false; r.values.len()];
    for e in 0..scene.elements.len() {
        if let Some(k) = r.index(scene.midpoint(e)) {
            let [s, b, sh] = energy[e];
            r.values[k] += s + b + sh;
            filled[k] = true;
        }
    }
    let vol = pixel * pixel * scene.h_ref_um;
    for (v, f) in r.values.iter_mut().zip(filled) {
        *v = if f { *v / vol } else { f64::NAN };
    }
    r
}
