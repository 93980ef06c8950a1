//! Plane-stress incompressible neo-Hookean material.
//!
//! With the in-plane deformation gradient `F` (2 x 2), `C = F^T F` and
//! `J = det F`, incompressibility fixes the out-of-plane stretch at
//! `lambda3 = 1 / J` (`lambda3^2 = 1 / det C`), and the plane-stress
//! condition is built in by eliminating it: the strain energy per unit
//! reference volume is
//!
//! ```text
//! W = mu / 2 (tr C + 1 / J^2 - 3)
//! ```
//!
//! (`mu` the small-strain shear modulus, Pa = pN/um^2). Its first
//! Piola-Kirchhoff stress and tangent (`F^-1` written `G`):
//!
//! ```text
//! P_iJ = mu (F_iJ - J^-2 G_Ji)
//! A_iJkL = dP_iJ / dF_kL = mu (d_ik d_JL + J^-2 (2 G_Ji G_Lk + G_Jk G_Li))
//! ```
//!
//! Homogeneous uniaxial stretch `lambda` with the transverse in-plane
//! edges free gives `lambda2 = lambda^-1/2` and the nominal stress
//! `mu (lambda - lambda^-2)`; with them held (`lambda2 = 1`),
//! `mu (lambda - lambda^-3)` (tested). At `J <= 0` the energy is infinite.

use nalgebra::{Matrix2, SMatrix};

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
pub fn energy(mu: f64, f: &Matrix2<f64>) -> f64 {
    let j = f.determinant();
    if j <= 0.0 {
        return f64::INFINITY;
    }
    0.5 * mu * (f.norm_squared() + 1.0 / (j * j) - 3.0)
}

/// Energy, stress and tangent at `F`; `None` when `det F <= 0`.
pub fn response(mu: f64, f: &Matrix2<f64>) -> Option<Response> {
    let j = f.determinant();
    if j <= 0.0 {
        return None;
    }
    let g = f.try_inverse()?;
    let j2 = 1.0 / (j * j);
    let stress = Matrix2::from_fn(|i, jj| mu * (f[(i, jj)] - j2 * g[(jj, i)]));
    let mut tangent = SMatrix::<f64, 4, 4>::zeros();
    for i in 0..2 {
        for jj in 0..2 {
            for k in 0..2 {
                for l in 0..2 {
                    let delta = f64::from(u8::from(i == k && jj == l));
                    tangent[(2 * i + jj, 2 * k + l)] =
                        mu * (delta + j2 * (2.0 * g[(jj, i)] * g[(l, k)] + g[(jj, k)] * g[(l, i)]));
                }
            }
        }
    }
    Some(Response {
        energy: 0.5 * mu * (f.norm_squared() + j2 - 3.0),
        stress,
        tangent,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 350.0;

    fn some_f() -> Matrix2<f64> {
        Matrix2::new(1.3, 0.2, -0.15, 0.8)
    }

    #[test]
    fn stress_and_tangent_are_derivatives() {
        let f = some_f();
        let r = response(MU, &f).unwrap();
        let h = 1e-6;
        for a in 0..4 {
            let mut fp = f;
            let mut fm = f;
            fp[(a / 2, a % 2)] += h;
            fm[(a / 2, a % 2)] -= h;
            let dw = (energy(MU, &fp) - energy(MU, &fm)) / (2.0 * h);
            let p = r.stress[(a / 2, a % 2)];
            assert!((dw - p).abs() < 1e-6 * MU, "P[{a}]: {p} against {dw}");
            let (rp, rm) = (response(MU, &fp).unwrap(), response(MU, &fm).unwrap());
            for b in 0..4 {
                let dp = (rp.stress[(b / 2, b % 2)] - rm.stress[(b / 2, b % 2)]) / (2.0 * h);
                let t = r.tangent[(b, a)];
                assert!((dp - t).abs() < 1e-6 * MU, "A[{b},{a}]: {t} against {dp}");
            }
        }
        // Major symmetry of a hyperelastic tangent.
        assert!((r.tangent - r.tangent.transpose()).norm() < 1e-12 * MU);
    }

    #[test]
    fn rest_state_is_stress_free_with_the_linear_moduli() {
        let r = response(MU, &Matrix2::identity()).unwrap();
        assert!(r.energy.abs() < 1e-14 && r.stress.norm() < 1e-12);
        // Small simple shear: tau = mu gamma.
        let g = 1e-6;
        let r = response(MU, &Matrix2::new(1.0, g, 0.0, 1.0)).unwrap();
        assert!((r.stress[(0, 1)] - MU * g).abs() < 1e-9 * MU * g);
    }

    #[test]
    fn objective_under_rotation() {
        let f = some_f();
        let (s, c) = 0.7f64.sin_cos();
        let q = Matrix2::new(c, -s, s, c);
        let (a, b) = (energy(MU, &f), energy(MU, &(q * f)));
        assert!((a - b).abs() < 1e-12 * a.abs());
        let (ra, rb) = (response(MU, &f).unwrap(), response(MU, &(q * f)).unwrap());
        assert!((q * ra.stress - rb.stress).norm() < 1e-10 * MU);
    }

    #[test]
    fn homogeneous_uniaxial_stretch_free_and_held() {
        for lambda in [1.5f64, 2.0] {
            // Free transverse edges: lambda2 = lambda^-1/2 makes P22 vanish.
            let l2 = lambda.powf(-0.5);
            let r = response(MU, &Matrix2::new(lambda, 0.0, 0.0, l2)).unwrap();
            assert!(r.stress[(1, 1)].abs() < 1e-12 * MU);
            let want = MU * (lambda - lambda.powi(-2));
            assert!((r.stress[(0, 0)] - want).abs() < 1e-12 * want);
            // Held: lambda2 = 1.
            let r = response(MU, &Matrix2::new(lambda, 0.0, 0.0, 1.0)).unwrap();
            let want = MU * (lambda - lambda.powi(-3));
            assert!((r.stress[(0, 0)] - want).abs() < 1e-12 * want);
        }
        assert!(response(MU, &Matrix2::new(1.0, 0.0, 0.0, -0.1)).is_none());
        assert_eq!(energy(MU, &Matrix2::new(1.0, 0.0, 0.0, 0.0)), f64::INFINITY);
    }
}
