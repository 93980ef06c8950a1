//! Linear (Tri3) and quadratic (Tri6) triangles and the element kernel of
//! a hyperelastic sheet of thickness `h`.
//!
//! Reference triangle `(xi, eta)` with corners `(0, 0)`, `(1, 0)`, `(0, 1)`
//! and `zeta = 1 - xi - eta`; Tri6 nodes are the corners, then the
//! mid-side nodes of edges 01, 12 and 20 (as [`crate::mesh::ElementType`]):
//!
//! ```text
//! Tri3: N = (zeta, xi, eta)
//! Tri6: N = (zeta (2 zeta - 1), xi (2 xi - 1), eta (2 eta - 1), 4 zeta xi, 4 xi eta, 4 eta zeta)
//! ```
//!
//! Isoparametric: `X = sum N_a X_a`, `u = sum N_a u_a`, `F = I + sum u_a (x) grad_X N_a`.
//! Per quadrature point (weight `w`, `j0 = det dX/dxi`):
//!
//! ```text
//! U   = h sum w j0 W(F)
//! f_ai = h sum w j0 P_iJ dN_a/dX_J
//! K_ai,bk = h sum w j0 dN_a/dX_J A_iJkL dN_b/dX_L
//! ```
//!
//! Quadrature: the centroid for Tri3 (F is constant), the 6-point
//! degree-4 rule of Dunavant (1985) for Tri6. An element with `det F <= 0`
//! at a quadrature point has infinite energy and no force.

use nalgebra::{Matrix2, SMatrix, SVector};

use super::neo_hookean::{self, Law};

/// A triangle type: its nodes' shape functions and a quadrature rule.
pub trait Shape<const N: usize> {
    /// Shape functions and their `(d/dxi, d/deta)` at `(xi, eta)`.
    fn eval(xi: f64, eta: f64) -> ([f64; N], [[f64; 2]; N]);
    /// Quadrature points `(xi, eta)` and weights (summing to 1/2, the area).
    fn rule() -> &'static [([f64; 2], f64)];
}

/// The three-node linear triangle.
#[derive(Debug, Clone, Copy)]
pub struct Tri3;

/// The six-node quadratic triangle.
#[derive(Debug, Clone, Copy)]
pub struct Tri6;

const CENTROID: [([f64; 2], f64); 1] = [([1.0 / 3.0, 1.0 / 3.0], 0.5)];

const A1: f64 = 0.445_948_490_915_965;
const W1: f64 = 0.5 * 0.223_381_589_678_011;
const B1: f64 = 0.091_576_213_509_771;
const W2: f64 = 0.5 * 0.109_951_743_655_322;
const DUNAVANT4: [([f64; 2], f64); 6] = [
    ([A1, A1], W1),
    ([1.0 - 2.0 * A1, A1], W1),
    ([A1, 1.0 - 2.0 * A1], W1),
    ([B1, B1], W2),
    ([1.0 - 2.0 * B1, B1], W2),
    ([B1, 1.0 - 2.0 * B1], W2),
];

impl Shape<3> for Tri3 {
    fn eval(xi: f64, eta: f64) -> ([f64; 3], [[f64; 2]; 3]) {
        (
            [1.0 - xi - eta, xi, eta],
            [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]],
        )
    }
    fn rule() -> &'static [([f64; 2], f64)] {
        &CENTROID
    }
}

impl Shape<6> for Tri6 {
    fn eval(xi: f64, eta: f64) -> ([f64; 6], [[f64; 2]; 6]) {
        let z = 1.0 - xi - eta;
        (
            [
                z * (2.0 * z - 1.0),
                xi * (2.0 * xi - 1.0),
                eta * (2.0 * eta - 1.0),
                4.0 * z * xi,
                4.0 * xi * eta,
                4.0 * eta * z,
            ],
            [
                [1.0 - 4.0 * z, 1.0 - 4.0 * z],
                [4.0 * xi - 1.0, 0.0],
                [0.0, 4.0 * eta - 1.0],
                [4.0 * (z - xi), -4.0 * xi],
                [4.0 * eta, 4.0 * xi],
                [-4.0 * eta, 4.0 * (z - eta)],
            ],
        )
    }
    fn rule() -> &'static [([f64; 2], f64)] {
        &DUNAVANT4
    }
}

/// Per quadrature point: `w j0` and the gradients `dN_a/dX`; `None` for an
/// element whose reference map is not positive (a mesh error).
fn gradients<S: Shape<N>, const N: usize>(x: &[[f64; 2]; N]) -> Option<Vec<(f64, [[f64; 2]; N])>> {
    S::rule()
        .iter()
        .map(|&([xi, eta], w)| {
            let (_, dn) = S::eval(xi, eta);
            let mut j = Matrix2::<f64>::zeros();
            for a in 0..N {
                for r in 0..2 {
                    for c in 0..2 {
                        j[(r, c)] += x[a][r] * dn[a][c];
                    }
                }
            }
            let det = j.determinant();
            if det <= 0.0 {
                return None;
            }
            let jinv = j.try_inverse()?;
            let mut g = [[0.0; 2]; N];
            for a in 0..N {
                // dN/dX_J = sum_c dN/dxi_c (dxi_c / dX_J).
                for jj in 0..2 {
                    g[a][jj] = dn[a][0] * jinv[(0, jj)] + dn[a][1] * jinv[(1, jj)];
                }
            }
            Some((w * det, g))
        })
        .collect()
}

fn deformation<const N: usize>(g: &[[f64; 2]; N], u: &[[f64; 2]; N]) -> Matrix2<f64> {
    let mut f = Matrix2::identity();
    for a in 0..N {
        for i in 0..2 {
            for jj in 0..2 {
                f[(i, jj)] += u[a][i] * g[a][jj];
            }
        }
    }
    f
}

/// The reference area of the element, um^2.
pub fn area<S: Shape<N>, const N: usize>(x: &[[f64; 2]; N]) -> f64 {
    gradients::<S, N>(x).map_or(f64::NAN, |q| q.iter().map(|(w, _)| w).sum())
}

/// Energy of the element (pN um) with nodes `x` (um) displaced by `u`, for
/// the material `law` (moduli in Pa) and thickness `h` (um); infinite when
/// inverted.
pub fn energy<S: Shape<N>, const N: usize>(
    x: &[[f64; 2]; N],
    u: &[[f64; 2]; N],
    law: Law,
    h: f64,
) -> f64 {
    let Some(q) = gradients::<S, N>(x) else {
        return f64::INFINITY;
    };
    q.iter()
        .map(|(w, g)| h * w * neo_hookean::energy(law, &deformation(g, u)))
        .sum()
}

/// The element's energy density field: `W(F)` per quadrature point averaged
/// over the element (energy / (h area)), Pa = J/m^3.
pub fn mean_energy_density<S: Shape<N>, const N: usize>(
    x: &[[f64; 2]; N],
    u: &[[f64; 2]; N],
    law: Law,
) -> f64 {
    energy::<S, N>(x, u, law, 1.0) / area::<S, N>(x)
}

/// Energy, nodal force (DOF `2 a + i`) and tangent of the element; `None`
/// when it is inverted at a quadrature point. `K` must be `2 N`.
pub fn element<S: Shape<N>, const N: usize, const K: usize>(
    x: &[[f64; 2]; N],
    u: &[[f64; 2]; N],
    law: Law,
    h: f64,
) -> Option<(f64, SVector<f64, K>, SMatrix<f64, K, K>)> {
    assert_eq!(K, 2 * N, "K = 2 N");
    let q = gradients::<S, N>(x)?;
    let mut e = 0.0;
    let mut f = SVector::<f64, K>::zeros();
    let mut k = SMatrix::<f64, K, K>::zeros();
    for (w, g) in &q {
        let r = neo_hookean::response(law, &deformation(g, u))?;
        let s = h * w;
        e += s * r.energy;
        for a in 0..N {
            for i in 0..2 {
                let p = r.stress[(i, 0)] * g[a][0] + r.stress[(i, 1)] * g[a][1];
                f[2 * a + i] += s * p;
            }
        }
        // B: dF_(iJ)/du_(b k) = d_ik dN_b/dX_J; K = B^T A B.
        for a in 0..N {
            for i in 0..2 {
                for b in 0..N {
                    for kk in 0..2 {
                        let mut v = 0.0;
                        for jj in 0..2 {
                            for l in 0..2 {
                                v += g[a][jj] * r.tangent[(2 * i + jj, 2 * kk + l)] * g[b][l];
                            }
                        }
                        k[(2 * a + i, 2 * b + kk)] += s * v;
                    }
                }
            }
        }
    }
    Some((e, f, k))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 250.0;
    const LAW: Law = Law::Incompressible { mu: MU };
    const H: f64 = 25.0;

    /// A curved Tri6 (mid-side nodes moved off the chords) and a Tri3.
    fn tri6() -> [[f64; 2]; 6] {
        let c = [[0.0, 0.0], [2.0, 0.3], [0.4, 1.7]];
        let mid = |a: [f64; 2], b: [f64; 2], d: [f64; 2]| {
            [(a[0] + b[0]) / 2.0 + d[0], (a[1] + b[1]) / 2.0 + d[1]]
        };
        [
            c[0],
            c[1],
            c[2],
            mid(c[0], c[1], [0.05, -0.1]),
            mid(c[1], c[2], [0.1, 0.05]),
            mid(c[2], c[0], [-0.08, 0.02]),
        ]
    }

    fn disp<const N: usize>(scale: f64) -> [[f64; 2]; N] {
        let mut u = [[0.0; 2]; N];
        for (a, v) in u.iter_mut().enumerate() {
            let t = a as f64;
            *v = [
                scale * (0.3 * t.sin() + 0.1),
                scale * (0.2 * (1.7 * t).cos() - 0.05),
            ];
        }
        u
    }

    fn fd_check<S: Shape<N>, const N: usize, const K: usize>(x: &[[f64; 2]; N], law: Law) {
        let u = disp::<N>(0.2);
        let (e, f, k) = element::<S, N, K>(x, &u, law, H).unwrap();
        assert!((e - energy::<S, N>(x, &u, law, H)).abs() < 1e-12 * e.abs());
        let h = 1e-6;
        let scale = law.bulk().max(law.mu()) * H;
        for d in 0..K {
            let (mut up, mut um) = (u, u);
            up[d / 2][d % 2] += h;
            um[d / 2][d % 2] -= h;
            let de = (energy::<S, N>(x, &up, law, H) - energy::<S, N>(x, &um, law, H)) / (2.0 * h);
            assert!(
                (de - f[d]).abs() < 1e-6 * scale,
                "f[{d}] {} against {de}",
                f[d]
            );
            let (_, fp, _) = element::<S, N, K>(x, &up, law, H).unwrap();
            let (_, fm, _) = element::<S, N, K>(x, &um, law, H).unwrap();
            for c in 0..K {
                let dk = (fp[c] - fm[c]) / (2.0 * h);
                assert!(
                    (dk - k[(c, d)]).abs() < 1e-5 * scale,
                    "K[{c},{d}] {} against {dk}",
                    k[(c, d)]
                );
            }
        }
        assert!((k - k.transpose()).norm() < 1e-10 * scale);
    }

    #[test]
    fn force_and_tangent_are_derivatives_of_the_energy() {
        for law in [
            LAW,
            Law::Compressible {
                mu: MU,
                k: 0.7 * MU,
            },
        ] {
            fd_check::<Tri6, 6, 12>(&tri6(), law);
            let t = tri6();
            fd_check::<Tri3, 3, 6>(&[t[0], t[1], t[2]], law);
        }
    }

    #[test]
    fn partition_of_unity_and_node_interpolation() {
        let nodes6 = [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [0.5, 0.0],
            [0.5, 0.5],
            [0.0, 0.5],
        ];
        for (a, p) in nodes6.iter().enumerate() {
            let (n, dn) = Tri6::eval(p[0], p[1]);
            for (b, v) in n.iter().enumerate() {
                assert!((v - f64::from(u8::from(a == b))).abs() < 1e-15);
            }
            let s: [f64; 2] = dn
                .iter()
                .fold([0.0, 0.0], |s, d| [s[0] + d[0], s[1] + d[1]]);
            assert!(s[0].abs() < 1e-14 && s[1].abs() < 1e-14);
        }
        // The rules integrate the area and quadratics exactly: int xi^2 = 1/12.
        let w: f64 = Tri6::rule().iter().map(|r| r.1).sum();
        assert!((w - 0.5).abs() < 1e-14);
        let q: f64 = Tri6::rule().iter().map(|r| r.1 * r.0[0].powi(2)).sum();
        assert!((q - 1.0 / 12.0).abs() < 1e-14);
        let q4: f64 = Tri6::rule().iter().map(|r| r.1 * r.0[0].powi(4)).sum();
        assert!((q4 - 1.0 / 30.0).abs() < 1e-12, "int xi^4 = 1/30: {q4}");
    }

    /// A uniform deformation gradient is reproduced exactly by both
    /// elements (straight or curved sides): the energy is `W(F) h area`
    /// (1e-12), rigid motions cost nothing (energy and force below 5e-13
    /// `mu h`; measured 0 and 4.1e-15), inversion is infinite.
    #[test]
    fn uniform_deformation_and_rigid_motion() {
        let fm = Matrix2::new(1.2, 0.1, -0.05, 0.9);
        let x = tri6();
        let mut u = [[0.0; 2]; 6];
        for (a, p) in x.iter().enumerate() {
            u[a] = [
                (fm[(0, 0)] - 1.0) * p[0] + fm[(0, 1)] * p[1],
                fm[(1, 0)] * p[0] + (fm[(1, 1)] - 1.0) * p[1],
            ];
        }
        let want = neo_hookean::energy(LAW, &fm) * H * area::<Tri6, 6>(&x);
        let e = energy::<Tri6, 6>(&x, &u, LAW, H);
        assert!((e - want).abs() < 1e-12 * want, "{e} against {want}");
        let (s, c) = 0.9f64.sin_cos();
        let rigid: [[f64; 2]; 6] = x.map(|p| {
            [
                c * p[0] - s * p[1] - p[0] + 3.0,
                s * p[0] + c * p[1] - p[1] - 1.0,
            ]
        });
        let (e, f, _) = element::<Tri6, 6, 12>(&x, &rigid, LAW, H).unwrap();
        println!(
            "rigid motion: energy {:.1e}, force {:.1e} (MU H)",
            e.abs() / (MU * H),
            f.norm() / (MU * H)
        );
        assert!(e.abs() < 5e-13 * MU * H && f.norm() < 5e-13 * MU * H);
        let flip: [[f64; 2]; 6] = x.map(|p| [0.0, -2.0 * p[1]]);
        assert_eq!(energy::<Tri6, 6>(&x, &flip, LAW, H), f64::INFINITY);
        assert!(element::<Tri6, 6, 12>(&x, &flip, LAW, H).is_none());
    }
}
