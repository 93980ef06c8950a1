//! Ring profiles of the energy ratio `E_R = E_stretch / E_bend` along the
//! long (LA) and short (SA) axes of a cell (`docs/model.md`).
//!
//! An element belongs to the LA sector when the polar angle of its reference
//! midpoint about the cell centre is within 45 degrees of the long axis
//! (either side), else to the SA sector. Rings are bins of width `w`
//! (default 2 um, the paper's `r +- 1 um`) of the distance from the centre,
//! starting at the cell surface along that axis (`r >= a` for LA, `r >= b`
//! for SA). Per ring: the ratio of sums (the default), the median and the
//! mean of per-element ratios (the paper's wording; measured to be dominated
//! by elements with almost no bending), and the element count. Shear energy
//! is in neither sum.
//!
//! Option ([`RingMode::Surface`]): rings by distance from
//! the ellipse surface, with the sector chosen by the normal at the nearest
//! surface point (LA: within 45 degrees of the long axis, the "tip cone"),
//! which isolates the material in front of the poles from the compressed
//! flanks. Ring bounds are then reported as `a + distance` (LA) and
//! `b + distance` (SA), so zones read the same way.

use serde::{Deserialize, Serialize};

use crate::data::{in_la_quadrant, polar, SceneData};

/// Which axis a profile runs along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// Long axis.
    La,
    /// Short axis.
    Sa,
}

/// How elements are assigned to rings and sectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum RingMode {
    /// Distance from the centre, sector by polar angle (the default).
    #[default]
    Polar,
    /// Distance from the surface, sector by the normal of the nearest surface point (tip cone).
    Surface,
}

/// How rings are cut.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RingSpec {
    /// Ring width, um.
    pub width_um: f64,
    /// Rings reach this far beyond the surface, um.
    pub reach_um: f64,
    /// Assignment of elements.
    pub mode: RingMode,
}

impl Default for RingSpec {
    fn default() -> Self {
        RingSpec {
            width_um: 2.0,
            reach_um: 60.0,
            mode: RingMode::Polar,
        }
    }
}

/// The nearest point of the ellipse `x^2/a^2 + y^2/b^2 = 1` to `(px, py)`
/// (ellipse frame, a point outside the ellipse): the root `t > -b^2` of
/// `(a px / (t + a^2))^2 + (b py / (t + b^2))^2 = 1` by bisection (Eberly,
/// "Distance from a point to an ellipse"), then
/// `q = (a^2 px / (t + a^2), b^2 py / (t + b^2))`.
pub fn nearest_on_ellipse(a: f64, b: f64, px: f64, py: f64) -> [f64; 2] {
    let (x, y) = (px.abs(), py.abs());
    let m = a.min(b);
    let f = |t: f64| (a * x / (t + a * a)).powi(2) + (b * y / (t + b * b)).powi(2) - 1.0;
    // f decreases on (-m^2, inf); outside the ellipse f(0) >= 0.
    let mut lo = -m * m * (1.0 - 1e-12);
    if f(lo) < 0.0 {
        lo = 0.0;
    }
    let mut hi = (a * x).hypot(b * y).max(1.0);
    while f(hi) > 0.0 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t = 0.5 * (lo + hi);
    let q = [a * a * x / (t + a * a), b * b * y / (t + b * b)];
    [q[0].copysign(px), q[1].copysign(py)]
}

/// One ring of a profile.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Ring {
    /// Inner distance from the centre, um.
    pub r_inner: f64,
    /// Outer distance from the centre, um.
    pub r_outer: f64,
    /// Sum of stretching energies, pN um.
    pub stretch: f64,
    /// Sum of bending energies, pN um.
    pub bend: f64,
    /// Sum of all energies (stretch, bend, shear), pN um.
    pub total: f64,
    /// Median of per-element `E_R` (elements with zero bending count as +inf).
    pub median: f64,
    /// Mean of per-element `E_R` (elements without bending left out).
    pub mean: f64,
    /// Elements in the ring.
    pub count: usize,
}

impl Ring {
    /// The ratio of sums `sum E_stretch / sum E_bend` (NaN for an empty ring).
    pub fn ratio(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.stretch / self.bend
        }
    }
}

/// Which ring of which axis each element falls in (precomputed per scene).
#[derive(Debug, Clone)]
pub struct RingIndex {
    /// Per element: (axis, ring) or None.
    pub of: Vec<Option<(Axis, u32)>>,
    /// Ring bounds along LA.
    pub la: Vec<(f64, f64)>,
    /// Ring bounds along SA.
    pub sa: Vec<(f64, f64)>,
}

impl RingIndex {
    /// Index the elements of `scene` around its first cell.
    pub fn new(scene: &SceneData, spec: &RingSpec) -> Self {
        let cell = scene.cells[0];
        let bounds = |s: f64| -> Vec<(f64, f64)> {
            let n = (spec.reach_um / spec.width_um).floor().max(1.0) as usize;
            (0..n)
                .map(|k| {
                    (
                        s + k as f64 * spec.width_um,
                        s + (k + 1) as f64 * spec.width_um,
                    )
                })
                .collect()
        };
        let la = bounds(cell.a);
        let sa = bounds(cell.b);
        let (la_b, sa_b) = (&la, &sa);
        let surface = spec.mode == RingMode::Surface;
        let of = (0..scene.elements.len())
            .map(|e| {
                if surface {
                    let p = scene.midpoint(e);
                    if cell.level(p) < 1.0 {
                        return None;
                    }
                    let l = cell.local(p);
                    let q = nearest_on_ellipse(cell.a, cell.b, l[0], l[1]);
                    let dist = (l[0] - q[0]).hypot(l[1] - q[1]);
                    let normal = [q[0] / (cell.a * cell.a), q[1] / (cell.b * cell.b)];
                    let la = normal[0].abs()
                        >= std::f64::consts::FRAC_1_SQRT_2 * normal[0].hypot(normal[1]);
                    let k = (dist / spec.width_um).floor() as usize;
                    let n = if la { la_b.len() } else { sa_b.len() };
                    return (k < n).then_some((if la { Axis::La } else { Axis::Sa }, k as u32));
                }
                let (r, phi) = polar(&cell, scene.midpoint(e));
                let (axis, s) = if in_la_quadrant(phi) {
                    (Axis::La, cell.a)
                } else {
                    (Axis::Sa, cell.b)
                };
                if r < s {
                    return None;
                }
                let k = ((r - s) / spec.width_um).floor() as usize;
                let n = if axis == Axis::La { la.len() } else { sa.len() };
                (k < n).then_some((axis, k as u32))
            })
            .collect();
        RingIndex { of, la, sa }
    }

    /// The profile along `axis` for per-element energies `energy`.
    pub fn profile(&self, energy: &[[f64; 3]], axis: Axis) -> Vec<Ring> {
        let bounds = if axis == Axis::La { &self.la } else { &self.sa };
        let mut rings: Vec<Ring> = bounds
            .iter()
            .map(|&(a, b)| Ring {
                r_inner: a,
                r_outer: b,
                ..Default::default()
            })
            .collect();
        let mut ratios: Vec<Vec<f64>> = vec![Vec::new(); bounds.len()];
        for (e, slot) in self.of.iter().enumerate() {
            let Some((ax, k)) = slot else { continue };
            if *ax != axis {
                continue;
            }
            let r = &mut rings[*k as usize];
            let [s, b, sh] = energy[e];
            r.stretch += s;
            r.bend += b;
            r.total += s + b + sh;
            r.count += 1;
            ratios[*k as usize].push(if b > 0.0 { s / b } else { f64::INFINITY });
        }
        for (r, mut v) in rings.iter_mut().zip(ratios) {
            if v.is_empty() {
                r.median = f64::NAN;
                r.mean = f64::NAN;
                continue;
            }
            v.sort_by(|a, b| a.total_cmp(b));
            let n = v.len();
            r.median = if n % 2 == 1 {
                v[n / 2]
            } else {
                0.5 * (v[n / 2 - 1] + v[n / 2])
            };
            let finite: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
            r.mean = if finite.is_empty() {
                f64::NAN
            } else {
                finite.iter().sum::<f64>() / finite.len() as f64
            };
        }
        rings
    }
}
