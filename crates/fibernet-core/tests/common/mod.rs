//! Helpers shared by the verification tests: structures and reference solutions.
#![allow(dead_code, missing_docs)]

use fibernet_core::frame::Frame;
use fibernet_core::loads::Loads;
use fibernet_core::model::FrameModel;
use fibernet_core::params::material::{BeamTheory, Material, Section};
use fibernet_core::solve::{solve_path, Minimizer, PathResult, StepOptions};

/// A material with the given radius and beam theory (E = 200 MPa, nu = 0.3).
pub fn material(radius_um: f64, beam: BeamTheory) -> Material {
    Material {
        young_modulus_pa: 2.0e8,
        poisson_ratio: 0.3,
        radius_um,
        beam,
    }
}

/// A straight line of `n_el` elements from (0, 0) to (L cos a, L sin a),
/// with optional lateral offsets `w(s)` (s in [0, 1]) normal to the line.
pub fn line(n_el: usize, length: f64, angle: f64, section: Section, w: impl Fn(f64) -> f64) -> Frame {
    let (c, s) = (angle.cos(), angle.sin());
    let nodes = (0..=n_el)
        .map(|k| {
            let t = k as f64 / n_el as f64;
            let (x, y) = (t * length, w(t));
            [c * x - s * y, s * x + c * y]
        })
        .collect();
    let elements = (0..n_el as u32).map(|k| [k, k + 1]).collect();
    Frame::uniform(nodes, elements, section)
}

/// Run a load path; panics with the failure message when it does not complete.
pub fn run(model: &mut FrameModel, steps: usize, primary: &mut dyn Minimizer, fallback: Option<&mut dyn Minimizer>) -> PathResult {
    let u0 = vec![0.0; fibernet_core::model::EnergyModel::n_free(model)];
    let res = solve_path(model, steps, &u0, primary, fallback, &StepOptions::default(), &mut |_| {});
    if let Some(f) = &res.failure {
        panic!("{f}");
    }
    res
}

/// Carlson's symmetric elliptic integral R_F (duplication; Carlson 1995).
pub fn carlson_rf(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    for _ in 0..100 {
        let l = (x * y).sqrt() + (y * z).sqrt() + (z * x).sqrt();
        x = 0.25 * (x + l);
        y = 0.25 * (y + l);
        z = 0.25 * (z + l);
        let m = (x + y + z) / 3.0;
        if ((x - m).abs().max((y - m).abs()).max((z - m).abs())) < 1e-12 * m {
            break;
        }
    }
    let m = (x + y + z) / 3.0;
    let (dx, dy, dz) = (1.0 - x / m, 1.0 - y / m, 1.0 - z / m);
    let e2 = dx * dy - dz * dz;
    let e3 = dx * dy * dz;
    (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / m.sqrt()
}

/// Carlson's R_D.
pub fn carlson_rd(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    let mut sum = 0.0;
    let mut fac = 1.0;
    for _ in 0..100 {
        let l = (x * y).sqrt() + (y * z).sqrt() + (z * x).sqrt();
        sum += fac / (z.sqrt() * (z + l));
        fac *= 0.25;
        x = 0.25 * (x + l);
        y = 0.25 * (y + l);
        z = 0.25 * (z + l);
        let m = (x + y + 3.0 * z) / 5.0;
        if ((x - m).abs().max((y - m).abs()).max((z - m).abs())) < 1e-12 * m {
            break;
        }
    }
    let m = (x + y + 3.0 * z) / 5.0;
    let (dx, dy, dz) = (1.0 - x / m, 1.0 - y / m, 1.0 - z / m);
    let ea = dx * dy;
    let eb = dz * dz;
    let ec = ea - eb;
    let ed = ea - 6.0 * eb;
    let ee = ed + ec + ec;
    3.0 * sum
        + fac * (1.0 + ed * (-3.0 / 14.0 + 9.0 / 88.0 * ed - 4.5 / 26.0 * dz * ee)
            + dz * (ee / 6.0 + dz * (-9.0 / 22.0 * ec + dz * 3.0 / 26.0 * ea)))
            / (m * m.sqrt())
}

/// Incomplete elliptic integral of the first kind F(phi, k).
pub fn ell_f(phi: f64, k: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    s * carlson_rf(c * c, 1.0 - k * k * s * s, 1.0)
}

/// Incomplete elliptic integral of the second kind E(phi, k).
pub fn ell_e(phi: f64, k: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    let q = 1.0 - k * k * s * s;
    s * carlson_rf(c * c, q, 1.0) - k * k * s * s * s * carlson_rd(c * c, q, 1.0) / 3.0
}

/// Elastica of a cantilever with a dead tip load perpendicular to its axis,
/// `alpha = P L^2 / (E I)` (Bisshopp and Drucker 1945). With
/// `k^2 = (1 + sin t0) / 2` and `sin phi1 = 1 / (k sqrt 2)`:
/// `sqrt(alpha) = K(k) - F(phi1, k)`; tip `x / L = sqrt(2 sin t0 / alpha)`,
/// `y / L = 1 - 2 (E(k) - E(phi1, k)) / sqrt(alpha)`. Returns `(x/L, y/L, t0)`.
pub fn elastica_tip(alpha: f64) -> (f64, f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    let g = |t0: f64| {
        let k = ((1.0 + t0.sin()) / 2.0).sqrt();
        let phi1 = (1.0 / (k * 2f64.sqrt())).asin();
        (ell_f(FRAC_PI_2, k) - ell_f(phi1, k), k, phi1)
    };
    let (mut lo, mut hi) = (1e-12, FRAC_PI_2 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid).0 < alpha.sqrt() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t0 = 0.5 * (lo + hi);
    let (_, k, phi1) = g(t0);
    let x = (2.0 * t0.sin() / alpha).sqrt();
    let y = 1.0 - 2.0 * (ell_e(FRAC_PI_2, k) - ell_e(phi1, k)) / alpha.sqrt();
    (x, y, t0)
}

/// Deterministic pseudo-random numbers in [0, 1) (SplitMix64).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A small random frame: a perturbed `nx x ny` grid with all horizontal and
/// vertical bars and a random half of the diagonals; bottom row clamped.
pub fn random_frame(nx: usize, ny: usize, spacing: f64, section: Section, seed: u64) -> (Frame, Loads) {
    let mut rng = Rng(seed);
    let id = |i: usize, j: usize| (j * nx + i) as u32;
    let mut nodes = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let jitter = if j == 0 || j == ny - 1 { 0.0 } else { 0.3 };
            nodes.push([
                spacing * (i as f64 + jitter * (rng.next() - 0.5)),
                spacing * (j as f64 + jitter * (rng.next() - 0.5)),
            ]);
        }
    }
    let mut elements = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx {
                elements.push([id(i, j), id(i + 1, j)]);
            }
            if j + 1 < ny {
                elements.push([id(i, j), id(i, j + 1)]);
                if i + 1 < nx && rng.next() < 0.5 {
                    elements.push([id(i, j), id(i + 1, j + 1)]);
                }
            }
        }
    }
    let mut loads = Loads::default();
    for i in 0..nx {
        loads.clamp(id(i, 0));
    }
    (Frame::uniform(nodes, elements, section), loads)
}
