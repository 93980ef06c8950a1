//! Neo-Hookean sheet materials: plane-stress incompressible (the default) and
//! compressible with its own in-plane bulk modulus.
//!
//! With the in-plane deformation gradient `F` (2 x 2), `C = F^T F`,
//! `J = det F` and `G = F^-1`:
//!
//! **Plane-stress incompressible** ([`Law::Incompressible`]).
//! Incompressibility fixes the out-of-plane stretch at `lambda3 = 1 / J`,
//! and the plane-stress condition is built in by eliminating it: the strain
//! energy per unit reference volume is
//!
//! ```text
//! W = mu / 2 (tr C + 1 / J^2 - 3)
//! P_iJ = mu (F_iJ - J^-2 G_Ji)
//! A_iJkL = dP_iJ / dF_kL = mu (d_ik d_JL + J^-2 (2 G_Ji G_Lk + G_Jk G_Li))
//! ```
//!
//! (`mu` the small-strain shear modulus, Pa = pN/um^2). Homogeneous
//! uniaxial stretch `lambda` with the transverse in-plane edges free gives
//! `lambda2 = lambda^-1/2` and the nominal stress `mu (lambda - lambda^-2)`;
//! with them held (`lambda2 = 1`), `mu (lambda - lambda^-3)` (tested). Its
//! small-strain in-plane bulk modulus is `K = 3 mu`: under the equibiaxial
//! strain `eps` the mean in-plane stress is `2 K eps` (the sheet thins).
//!
//! **Compressible** ([`Law::Compressible`]), the two-dimensional
//! neo-Hookean law with the in-plane bulk modulus `K` as a second modulus
//! (`lambda = K - mu`, the 2-D Lame constant; Ogden, *Non-linear elastic
//! deformations*, 1984, sec. 7.2, written for two dimensions):
//!
//! ```text
//! W = mu / 2 (tr C - 2 - 2 ln J) + lambda / 2 (ln J)^2
//! P_iJ = mu F_iJ + (lambda ln J - mu) G_Ji
//! A_iJkL = mu d_ik d_JL + lambda G_Ji G_Lk + (mu - lambda ln J) G_Jk G_Li
//! ```
//!
//! At small strain it is linear isotropic in the plane with shear modulus
//! `mu` and bulk modulus `K`: `W = mu eps:eps + lambda / 2 (tr eps)^2`
//! (tested). With `K < mu` (`lambda < 0`) the energy has no lower bound as
//! `J -> 0`, so sheets require `K >= mu` (a 2-D Poisson ratio `>= 0`). At
//! `J <= 0` either energy is infinite.

use nalgebra::{Matrix2, SMatrix};

/// The strain-energy law of a sheet, with its moduli in Pa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// Plane-stress incompressible: shear modulus `mu`, bulk modulus `3 mu`.
    Incompressible {
        /// Small-strain shear modulus, Pa.
        mu: f64,
    },
    /// Compressible 2-D neo-Hookean: shear modulus `mu`, in-plane bulk
    /// modulus `k` (`lambda = k - mu`).
    Compressible {
        /// Small-strain shear modulus, Pa.
        mu: f64,
        /// Small-strain in-plane bulk modulus, Pa.
        k: f64,
    },
}

impl Law {
    /// The small-strain shear modulus, Pa.
    pub fn mu(&self) -> f64 {
        match *self {
            Law::Incompressible { mu } | Law::Compressible { mu, .. } => mu,
        }
    }

    /// The small-strain in-plane bulk modulus, Pa (`3 mu` for the
    /// incompressible sheet).
    pub fn bulk(&self) -> f64 {
        match *self {
            Law::Incompressible { mu } => 3.0 * mu,
            Law::Compressible { k, .. } => k,
        }
    }
}

/// `W`, `P` and `A` (as a 4 x 4 matrix over `F` flattened row-major:
/// index `2 i + J`) at `F`; `None` when `det F <= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    /// Strain energy per unit reference volume, pN/um^2 (= Pa = J/m^3).
    pub energy: f64,
    /// First Piola-Kirchhoff stress, Pa.
    pub stress: Matrix2<f64>,
    /// `dP / dF`, Pa, over flattened `F` (`2 i + J`).
    pub tangent: SMatrix<f64, 4, 4>,
}

/// The energy alone at `F` (infinite when `det F <= 0`).
pub fn energy(law: Law, f: &Matrix2<f64>) -> f64 {
    let j = f.determinant();
    if j <= 0.0 {
        return f64::INFINITY;
    }
    match law {
        Law::Incompressible { mu } => 0.5 * mu * (f.norm_squared() + 1.0 / (j * j) - 3.0),
        Law::Compressible { mu, k } => {
            let ln_j = j.ln();
            0.5 * mu * (f.norm_squared() - 2.0 - 2.0 * ln_j) + 0.5 * (k - mu) * ln_j * ln_j
        }
    }
}

/// Energy, stress and tangent at `F`; `None` when `det F <= 0`.
pub fn response(law: Law, f: &Matrix2<f64>) -> Option<Response> {
    let j = f.determinant();
    if j <= 0.0 {
        return None;
    }
    let g = f.try_inverse()?;
    // P = mu F + a G^T, A = mu I + b G_Ji G_Lk + c G_Jk G_Li.
    let (mu, a, b, c) = match law {
        Law::Incompressible { mu } => {
            let j2 = 1.0 / (j * j);
            (mu, -mu * j2, 2.0 * mu * j2, mu * j2)
        }
        Law::Compressible { mu, k } => {
            let lambda = k - mu;
            let ln_j = j.ln();
            (mu, lambda * ln_j - mu, lambda, mu - lambda * ln_j)
        }
    };
    let stress = Matrix2::from_fn(|i, jj| mu * f[(i, jj)] + a * g[(jj, i)]);
    let mut tangent = SMatrix::<f64, 4, 4>::zeros();
    for i in 0..2 {
        for jj in 0..2 {
            for kk in 0..2 {
                for l in 0..2 {
                    let delta = f64::from(u8::from(i == kk && jj == l));
                    tangent[(2 * i + jj, 2 * kk + l)] =
                        mu * delta + b * g[(jj, i)] * g[(l, kk)] + c * g[(jj, kk)] * g[(l, i)];
                }
            }
        }
    }
    Some(Response {
        energy: energy(law, f),
        stress,
        tangent,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 350.0;
    const LAW: Law = Law::Incompressible { mu: MU };
    /// A compressible law with a bulk modulus below `mu` (`lambda < 0`).
    const SOFT: Law = Law::Compressible {
        mu: MU,
        k: 0.6 * MU,
    };

    fn some_f() -> Matrix2<f64> {
        Matrix2::new(1.3, 0.2, -0.15, 0.8)
    }

    #[test]
    fn stress_and_tangent_are_derivatives() {
        for law in [
            LAW,
            SOFT,
            Law::Compressible {
                mu: MU,
                k: 20.0 * MU,
            },
        ] {
            let f = some_f();
            let r = response(law, &f).unwrap();
            let scale = law.bulk().max(MU);
            let h = 1e-6;
            for a in 0..4 {
                let mut fp = f;
                let mut fm = f;
                fp[(a / 2, a % 2)] += h;
                fm[(a / 2, a % 2)] -= h;
                let dw = (energy(law, &fp) - energy(law, &fm)) / (2.0 * h);
                let p = r.stress[(a / 2, a % 2)];
                assert!(
                    (dw - p).abs() < 1e-6 * scale,
                    "{law:?} P[{a}]: {p} against {dw}"
                );
                let (rp, rm) = (response(law, &fp).unwrap(), response(law, &fm).unwrap());
                for b in 0..4 {
                    let dp = (rp.stress[(b / 2, b % 2)] - rm.stress[(b / 2, b % 2)]) / (2.0 * h);
                    let t = r.tangent[(b, a)];
                    assert!(
                        (dp - t).abs() < 1e-6 * scale,
                        "{law:?} A[{b},{a}]: {t} against {dp}"
                    );
                }
            }
            // Major symmetry of a hyperelastic tangent.
            assert!((r.tangent - r.tangent.transpose()).norm() < 1e-12 * scale);
        }
    }

    #[test]
    fn rest_state_is_stress_free_with_the_linear_moduli() {
        for law in [
            LAW,
            SOFT,
            Law::Compressible {
                mu: MU,
                k: 4.0 * MU,
            },
        ] {
            let r = response(law, &Matrix2::identity()).unwrap();
            assert!(r.energy.abs() < 1e-14 && r.stress.norm() < 1e-12);
            let e = 1e-6;
            // Small simple shear: tau = mu gamma.
            let r = response(law, &Matrix2::new(1.0, e, 0.0, 1.0)).unwrap();
            assert!((r.stress[(0, 1)] - MU * e).abs() < 1e-5 * MU * e, "{law:?}");
            // Small equibiaxial strain: mean in-plane stress 2 K eps, energy 2 K eps^2.
            let (k, fe) = (law.bulk(), Matrix2::identity() * (1.0 + e));
            let r = response(law, &fe).unwrap();
            assert!(
                (r.stress[(0, 0)] - 2.0 * k * e).abs() < 1e-5 * k * e,
                "{law:?}"
            );
            assert!(
                (r.stress[(1, 1)] - 2.0 * k * e).abs() < 1e-5 * k * e,
                "{law:?}"
            );
            // The energy (at a strain large enough against the round-off of
            // its O(1) terms, so to O(eps) relative).
            let ea = 1e-4;
            let w = energy(law, &(Matrix2::identity() * (1.0 + ea)));
            assert!(
                (w - 2.0 * k * ea * ea).abs() < 1e-3 * k * ea * ea,
                "{law:?}"
            );
            // Small uniaxial strain, transverse held: (K + mu) eps.
            let r = response(law, &Matrix2::new(1.0 + e, 0.0, 0.0, 1.0)).unwrap();
            let want = (k + MU) * e;
            assert!((r.stress[(0, 0)] - want).abs() < 1e-5 * want, "{law:?}");
        }
    }

    #[test]
    fn objective_under_rotation() {
        for law in [LAW, SOFT] {
            let f = some_f();
            let (s, c) = 0.7f64.sin_cos();
            let q = Matrix2::new(c, -s, s, c);
            let (a, b) = (energy(law, &f), energy(law, &(q * f)));
            assert!((a - b).abs() < 1e-12 * a.abs());
            let (ra, rb) = (response(law, &f).unwrap(), response(law, &(q * f)).unwrap());
            assert!((q * ra.stress - rb.stress).norm() < 1e-10 * MU);
        }
    }

    #[test]
    fn homogeneous_uniaxial_stretch_free_and_held() {
        for lambda in [1.5f64, 2.0] {
            // Free transverse edges: lambda2 = lambda^-1/2 makes P22 vanish.
            let l2 = lambda.powf(-0.5);
            let r = response(LAW, &Matrix2::new(lambda, 0.0, 0.0, l2)).unwrap();
            assert!(r.stress[(1, 1)].abs() < 1e-12 * MU);
            let want = MU * (lambda - lambda.powi(-2));
            assert!((r.stress[(0, 0)] - want).abs() < 1e-12 * want);
            // Held: lambda2 = 1.
            let r = response(LAW, &Matrix2::new(lambda, 0.0, 0.0, 1.0)).unwrap();
            let want = MU * (lambda - lambda.powi(-3));
            assert!((r.stress[(0, 0)] - want).abs() < 1e-12 * want);
        }
        for law in [LAW, SOFT] {
            assert!(response(law, &Matrix2::new(1.0, 0.0, 0.0, -0.1)).is_none());
            assert_eq!(
                energy(law, &Matrix2::new(1.0, 0.0, 0.0, 0.0)),
                f64::INFINITY
            );
        }
    }
}
