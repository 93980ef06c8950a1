//! The bilinear fit of a stress-strain curve: the paper's Figure 9 draws
//! its curves' "bi-linear response with a change in slope at the knee"
//! (Nair et al., Sec. 3.5) as dashed lines. Here it is a least-squares
//! fit, continuous and through the origin:
//!
//! `tau(gamma) = k1 min(gamma, gamma_b) + k2 max(gamma - gamma_b, 0)`
//!
//! over every stored step. For a fixed break `gamma_b` the slopes solve the
//! 2 x 2 normal equations of the two basis functions; the break minimises
//! the residual sum of squares, searched by golden section within each
//! interval between samples (at least two samples on each side). Its knee
//! `gamma_b` is a third knee beside the energy and modulus knees
//! ([`crate::rheology`]), and depends on the range of strains fitted.

use serde::{Deserialize, Serialize};

/// A bilinear fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bilinear {
    /// The break, a strain.
    pub knee_strain: f64,
    /// Slope below the break (stress unit per unit strain).
    pub slope_initial: f64,
    /// Slope above the break.
    pub slope_late: f64,
    /// Root-mean-square residual over the samples (stress unit).
    pub rms_residual: f64,
}

impl Bilinear {
    /// The fitted stress at strain `g`.
    pub fn at(&self, g: f64) -> f64 {
        self.slope_initial * g.min(self.knee_strain)
            + self.slope_late * (g - self.knee_strain).max(0.0)
    }
}

/// Slopes and residual sum of squares for the break `b`.
fn slopes(x: &[f64], y: &[f64], b: f64) -> Option<(f64, f64, f64)> {
    let (mut a11, mut a12, mut a22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&g, &t) in x.iter().zip(y) {
        let (f1, f2) = (g.min(b), (g - b).max(0.0));
        a11 += f1 * f1;
        a12 += f1 * f2;
        a22 += f2 * f2;
        r1 += f1 * t;
        r2 += f2 * t;
    }
    let det = a11 * a22 - a12 * a12;
    // Singular (a break with fewer than two samples on a side) or NaN.
    if det.is_nan() || det <= 1e-12 * a11 * a22 {
        return None;
    }
    let k1 = (r1 * a22 - r2 * a12) / det;
    let k2 = (a11 * r2 - a12 * r1) / det;
    let sse = x
        .iter()
        .zip(y)
        .map(|(&g, &t)| (t - k1 * g.min(b) - k2 * (g - b).max(0.0)).powi(2))
        .sum();
    Some((k1, k2, sse))
}

/// The bilinear fit of `y(x)` (`x` increasing, positive); none with fewer
/// than four finite samples.
pub fn fit(x: &[f64], y: &[f64]) -> Option<Bilinear> {
    let (x, y): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(g, t)| g.is_finite() && t.is_finite() && **g > 0.0)
        .map(|(&g, &t)| (g, t))
        .unzip();
    let n = x.len();
    if n < 4 {
        return None;
    }
    let sse = |b: f64| slopes(&x, &y, b).map_or(f64::INFINITY, |s| s.2);
    let mut best: Option<(f64, f64)> = None;
    // Breaks between x[1] and x[n-2]: two samples at least on each side.
    for i in 1..n - 2 {
        let (mut lo, mut hi) = (x[i], x[i + 1]);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        let (mut fc, mut fd) = (sse(c), sse(d));
        for _ in 0..80 {
            if fc < fd {
                hi = d;
                d = c;
                fd = fc;
                c = hi - phi * (hi - lo);
                fc = sse(c);
            } else {
                lo = c;
                c = d;
                fc = fd;
                d = lo + phi * (hi - lo);
                fd = sse(d);
            }
            if hi - lo <= 1e-14 * hi {
                break;
            }
        }
        for b in [x[i], 0.5 * (lo + hi), x[i + 1]] {
            let s = sse(b);
            if best.is_none_or(|(_, e)| s < e) {
                best = Some((b, s));
            }
        }
    }
    let (b, _) = best?;
    let (k1, k2, sse) = slopes(&x, &y, b)?;
    Some(Bilinear {
        knee_strain: b,
        slope_initial: k1,
        slope_late: k2,
        rms_residual: (sse / n as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Graded strains as the shear sweeps store them: 0.2 % to 20 %.
    fn strains() -> Vec<f64> {
        (0..25)
            .map(|k| 0.002 * 100f64.powf(k as f64 / 24.0))
            .collect()
    }

    #[test]
    fn an_exact_bilinear_curve_is_recovered() {
        let x = strains();
        for knee in [0.1, 0.0371, 0.01] {
            let y: Vec<f64> = x
                .iter()
                .map(|&g| 2.0 * g.min(knee) + 20.0 * (g - knee).max(0.0))
                .collect();
            let f = fit(&x, &y).unwrap();
            assert!((f.knee_strain - knee).abs() < 1e-9 * knee, "{f:?}");
            assert!(
                (f.slope_initial - 2.0).abs() < 1e-8 && (f.slope_late - 20.0).abs() < 1e-7,
                "{f:?}"
            );
            assert!(f.rms_residual < 1e-10, "{f:?}");
            assert!((f.at(0.5 * knee) - knee).abs() < 1e-9);
        }
    }

    /// A smooth hardening curve `tau = g + 100 g^3`: the fit hardens (late
    /// slope above the initial), its knee lies inside the range, and no
    /// break gives a smaller residual (checked on a fine grid of breaks).
    #[test]
    fn a_smooth_hardening_curve_gets_its_least_squares_break() {
        let x = strains();
        let y: Vec<f64> = x.iter().map(|&g| g + 100.0 * g.powi(3)).collect();
        let f = fit(&x, &y).unwrap();
        assert!(f.slope_late > 3.0 * f.slope_initial, "{f:?}");
        assert!(
            f.knee_strain > x[1] && f.knee_strain < x[x.len() - 2],
            "{f:?}"
        );
        let sse = f.rms_residual.powi(2) * x.len() as f64;
        for k in 0..2000 {
            let b = x[1] + (x[x.len() - 2] - x[1]) * k as f64 / 1999.0;
            let (_, _, s) = slopes(&x, &y, b).unwrap();
            assert!(s >= sse * (1.0 - 1e-9), "break {b}: {s} < {sse}");
        }
    }

    #[test]
    fn too_few_samples_give_none() {
        assert!(fit(&[0.1, 0.2, 0.3], &[1.0, 2.0, 4.0]).is_none());
        assert!(fit(&[0.1, 0.2, f64::NAN, 0.3], &[1.0, 2.0, 3.0, 4.0]).is_none());
    }
}
