//! Closed-form reference solutions for verification: elliptic integrals
//! (Carlson's symmetric forms, Carlson, Numer. Algorithms 10 (1995) 13-26) and
//! the large-deflection elastica of a cantilever with a dead tip load.

use std::f64::consts::FRAC_PI_2;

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
        + fac
            * (1.0
                + ed * (-3.0 / 14.0 + 9.0 / 88.0 * ed - 4.5 / 26.0 * dz * ee)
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
