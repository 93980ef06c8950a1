//! Two-node corotational beam in the plane: the pure element kernel.
//!
//! Degrees of freedom per node: `(ux, uy, theta)`; element vector
//! `d = (u1, v1, theta1, u2, v2, theta2)`.
//!
//! Kinematics (Crisfield, *Non-linear Finite Element Analysis of Solids and
//! Structures*, vol. 1, ch. 7): reference chord `X2 - X1` of length `l0` and
//! direction `e0`; current chord `x2 - x1` of length `l` and direction
//! `e = (c, s)`. The rigid rotation of the chord is `alpha = angle(e0 -> e)`,
//! exact for any rotation in `(-pi, pi]`. Local deformations:
//!
//! ```text
//! u_l = l - l0,   tb1 = wrap(theta1 - alpha),   tb2 = wrap(theta2 - alpha)
//! ```
//!
//! Local element (linear, small local deformation): axial force
//! `N = EA u_l / l0`; end moments from the exact two-node Timoshenko beam with
//! `phi = 12 EI / (k_s G A l0^2)` (Przemieniecki 1968):
//!
//! ```text
//! M1 = EI / (l0 (1 + phi)) [(4 + phi) tb1 + (2 - phi) tb2]
//! M2 = EI / (l0 (1 + phi)) [(2 - phi) tb1 + (4 + phi) tb2]
//! ```
//!
//! (`phi = 0` is Euler-Bernoulli.) Energy split: stretching `N^2 l0 / (2 EA)`;
//! the moment varies linearly along the element, `m(0) = -M1`, `m(l0) = M2`,
//! and the shear force is constant `V = (M1 + M2) / l0`, so bending
//! `l0 (M1^2 - M1 M2 + M2^2) / (6 EI)` and shear `V^2 l0 / (2 k_s G A)`; they
//! add up to `(M1 tb1 + M2 tb2) / 2` (tested).
//!
//! Global internal force `f = B^T q` with `q = (N, M1, M2)` and
//! `B = d(u_l, tb1, tb2)/dd`; with `r = (-c, -s, 0, c, s, 0)` and
//! `z = (s, -c, 0, -s, c, 0)`: `du_l/dd = r`, `dalpha/dd = z / l`. The
//! consistent tangent is symmetric:
//!
//! ```text
//! K = B^T D B + (N / l) z z^T + ((M1 + M2) / l^2) (r z^T + z r^T)
//! ```

use nalgebra::{SMatrix, SVector};

use crate::params::material::Section;

/// 6-vector of element DOFs or forces.
pub type Vec6 = SVector<f64, 6>;
/// 6x6 element matrix.
pub type Mat6 = SMatrix<f64, 6, 6>;

/// Energy of one element, split by mode, pN um.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergySplit {
    /// Axial stretching energy `N^2 l0 / (2 EA)`.
    pub stretch: f64,
    /// Bending energy `int m^2 / (2 EI) ds`.
    pub bend: f64,
    /// Transverse shear energy `int V^2 / (2 k_s G A) ds` (zero for Euler-Bernoulli).
    pub shear: f64,
}

impl EnergySplit {
    /// Sum of the three parts.
    pub fn total(&self) -> f64 {
        self.stretch + self.bend + self.shear
    }
}

/// Wrap an angle to `(-pi, pi]`.
#[inline]
fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    if a > -PI && a <= PI {
        // The usual case, without the remainder's division.
        return a;
    }
    let mut a = a % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// Corotational state of one element: chord direction, length and local
/// deformations, with the local forces they give.
#[derive(Debug, Clone, Copy, Default)]
pub struct Corotated {
    /// Reference length `l0`, um.
    pub l0: f64,
    /// Current chord length `l`, um.
    pub l: f64,
    /// Current chord direction cosine.
    pub c: f64,
    /// Current chord direction sine.
    pub s: f64,
    /// Local deformations `(u_l, tb1, tb2)`.
    pub local: [f64; 3],
    /// Local forces `(N, M1, M2)`, pN and pN um.
    pub forces: [f64; 3],
    /// Local tangent `D` of `(u_l, tb1, tb2)`: `[EA/l0, k11, k12, k22]`.
    pub stiff: [f64; 4],
}

/// What a beam's corotational state needs of its reference configuration,
/// computed once per element: the reference chord `X2 - X1`, its length
/// `l0` and direction `(c0, s0)`, and the local stiffnesses `EA / l0`,
/// `k11` and `k12` ([`corotate_from`] computes with exactly these values,
/// so its state is the bit-identical [`corotate`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Chord {
    /// Reference chord `X2 - X1`, um.
    pub d0: [f64; 2],
    /// Reference length `l0`, um.
    pub l0: f64,
    /// Reference direction `(c0, s0)`.
    pub e0: [f64; 2],
    /// `EA / l0`, pN / um.
    pub ka: f64,
    /// `EI (4 + phi) / (l0 (1 + phi))`, pN um.
    pub k11: f64,
    /// `EI (2 - phi) / (l0 (1 + phi))`, pN um.
    pub k12: f64,
}

impl Chord {
    /// The reference chord of an element of `section` from `x1` to `x2` (um).
    #[inline]
    pub fn new(section: &Section, x1: [f64; 2], x2: [f64; 2]) -> Chord {
        let dx0 = x2[0] - x1[0];
        let dy0 = x2[1] - x1[1];
        let l0 = (dx0 * dx0 + dy0 * dy0).sqrt();
        let phi = section.shear_length_sq() / (l0 * l0);
        let kb = section.ei / (l0 * (1.0 + phi));
        Chord {
            d0: [dx0, dy0],
            l0,
            e0: [dx0 / l0, dy0 / l0],
            ka: section.ea / l0,
            k11: kb * (4.0 + phi),
            k12: kb * (2.0 - phi),
        }
    }
}

/// The corotational state of an element with reference end points `x1`, `x2`
/// (um) and element displacements `d`.
#[inline]
pub fn corotate(section: &Section, x1: [f64; 2], x2: [f64; 2], d: &[f64; 6]) -> Corotated {
    corotate_from(&Chord::new(section, x1, x2), d)
}

/// The corotational state of an element of reference chord `chord` under
/// element displacements `d`.
#[inline]
pub fn corotate_from(chord: &Chord, d: &[f64; 6]) -> Corotated {
    let [dx0, dy0] = chord.d0;
    let dx = dx0 + d[3] - d[0];
    let dy = dy0 + d[4] - d[1];
    let l = (dx * dx + dy * dy).sqrt();
    let (c, s) = (dx / l, dy / l);
    let [c0, s0] = chord.e0;
    // Rigid rotation of the chord, exact in (-pi, pi].
    let alpha = (c0 * s - s0 * c).atan2(c0 * c + s0 * s);
    let l0 = chord.l0;
    let ul = l - l0;
    let tb1 = wrap_angle(d[2] - alpha);
    let tb2 = wrap_angle(d[5] - alpha);
    let (ka, k11, k12) = (chord.ka, chord.k11, chord.k12);
    let n = ka * ul;
    let m1 = k11 * tb1 + k12 * tb2;
    let m2 = k12 * tb1 + k11 * tb2;
    Corotated {
        l0,
        l,
        c,
        s,
        local: [ul, tb1, tb2],
        forces: [n, m1, m2],
        stiff: [ka, k11, k12, k11],
    }
}

impl Corotated {
    /// The energy of the element split into stretching, bending and shear.
    #[inline]
    pub fn energy(&self, section: &Section) -> EnergySplit {
        let [n, m1, m2] = self.forces;
        let stretch = 0.5 * n * self.local[0];
        let bend = self.l0 * (m1 * m1 - m1 * m2 + m2 * m2) / (6.0 * section.ei);
        let shear = if section.ksga.is_finite() {
            let v = (m1 + m2) / self.l0;
            0.5 * v * v * self.l0 / section.ksga
        } else {
            0.0
        };
        EnergySplit {
            stretch,
            bend,
            shear,
        }
    }

    /// The larger end rotation relative to the chord, `max(|tb1|, |tb2|)`,
    /// rad: the corotational discretisation indicator. The element's local
    /// theory is linear in `(u_l, tb1, tb2)`, so the element is accurate
    /// while they are small; a circular arc of curvature `kappa` discretised
    /// by chords of length `l0` gives `kappa l0 / 2` (halving the elements
    /// halves it), and a segment whose elements bend far more than their
    /// chords rotate (a buckled fiber) shows it first.
    #[inline]
    pub fn local_rotation(&self) -> f64 {
        self.local[1].abs().max(self.local[2].abs())
    }

    /// Total element energy `N u_l / 2 + (M1 tb1 + M2 tb2) / 2`, pN um.
    #[inline]
    pub fn energy_total(&self) -> f64 {
        let [n, m1, m2] = self.forces;
        let [ul, t1, t2] = self.local;
        0.5 * (n * ul + m1 * t1 + m2 * t2)
    }

    #[inline]
    fn rz(&self) -> (Vec6, Vec6) {
        let (c, s) = (self.c, self.s);
        (
            Vec6::new(-c, -s, 0.0, c, s, 0.0),
            Vec6::new(s, -c, 0.0, -s, c, 0.0),
        )
    }

    /// Round-off weights of the element's end forces, `[translation, rotation]`
    /// (pN and pN um), for a displacement difference of magnitude `dmag` (um
    /// or rad, the largest entry of `d`). The chord `X2 - X1 + d2 - d1` is
    /// rounded by about `eps (2 dmag + l0)`; that error moves the axial force by
    /// `EA / l0` times it and turns the chord by it over `l0`, which moves the
    /// end moments by `(k11 + k12)` times the turn and the transverse end forces
    /// by `(k11 + k12) / l0` times that. For a short Euler-Bernoulli element the
    /// transverse term `12 EI / l0^3` is far above `EA / l0` (by `(l0 / r)^-2`),
    /// so a floor from the axial stiffness alone is too low: Newton then stalls
    /// near `1e-6` relative on networks with 2.5 nm elements. The caller
    /// multiplies the sums by a few `eps`.
    #[inline]
    pub fn round_off(&self, dmag: f64) -> [f64; 2] {
        let [ka, k11, k12, _] = self.stiff;
        let kb = (k11 + k12).abs();
        let chord = 2.0 * dmag + self.l0;
        let turn = chord / self.l0;
        [ka * chord + 2.0 * kb * turn / self.l0, kb * turn]
    }

    /// Global internal force vector `f = B^T q` (pN, pN um).
    #[inline]
    pub fn force(&self) -> Vec6 {
        let (r, z) = self.rz();
        let [n, m1, m2] = self.forces;
        let mut f = r * n - z * ((m1 + m2) / self.l);
        f[2] += m1;
        f[5] += m2;
        f
    }

    /// Consistent (symmetric) tangent `df/dd`.
    ///
    /// With `r = (-c, -s, 0, c, s, 0)`, `z = (s, -c, 0, -s, c, 0)` and
    /// `b_k = -z / l + e_(3k)`, the tangent is
    /// `ka r r^T + sum_kl k_kl b_k b_l^T + (N / l) z z^T + (M1 + M2) / l^2 (r z^T + z r^T)`.
    /// It is assembled here from its blocks: the translations of node 2 are
    /// minus those of node 1 in `r` and `z`, so the `4 x 4` translational part
    /// is `[[T, -T], [-T, T]]` with the `2 x 2`
    /// `T = ka r' r'^T + (sum k_kl / l^2 + N / l) z' z'^T + (M1 + M2) / l^2 (r' z'^T + z' r'^T)`
    /// (`r' = (-c, -s)`, `z' = (s, -c)`), the rotation columns couple through
    /// `-(k11 + k12) / l z` and `-(k12 + k22) / l z`, and the rotations
    /// through `[[k11, k12], [k12, k22]]` (about 40 flops instead of seven
    /// `6 x 6` outer products).
    #[inline]
    pub fn tangent(&self) -> Mat6 {
        let (c, s, l) = (self.c, self.s, self.l);
        let [n, m1, m2] = self.forces;
        let [ka, k11, k12, k22] = self.stiff;
        let (r1, r2) = (-c, -s);
        let (z1, z2) = (s, -c);
        let bzz = (k11 + 2.0 * k12 + k22) / (l * l) + n / l;
        let q = (m1 + m2) / (l * l);
        let t11 = ka * r1 * r1 + bzz * z1 * z1 + 2.0 * q * r1 * z1;
        let t12 = ka * r1 * r2 + bzz * z1 * z2 + q * (r1 * z2 + z1 * r2);
        let t22 = ka * r2 * r2 + bzz * z2 * z2 + 2.0 * q * r2 * z2;
        let (g1, g2) = (-(k11 + k12) / l, -(k12 + k22) / l);
        // Rotation columns: translations of node 1 take `z'`, node 2 `-z'`.
        let (a1, a2) = (g1 * z1, g1 * z2);
        let (b1, b2) = (g2 * z1, g2 * z2);
        Mat6::new(
            t11, t12, a1, -t11, -t12, b1, //
            t12, t22, a2, -t12, -t22, b2, //
            a1, a2, k11, -a1, -a2, k12, //
            -t11, -t12, -a1, t11, t12, -b1, //
            -t12, -t22, -a2, t12, t22, -b2, //
            b1, b2, k12, -b1, -b2, k22,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::{corotate, wrap_angle, Mat6};
    use crate::params::material::Material;
    use std::f64::consts::PI;

    /// The block-assembled tangent equals the sum of outer products it
    /// stands for, to 1e-14 of its norm, over states of every orientation
    /// and of both signs of axial force and end moments.
    #[test]
    fn tangent_blocks_equal_the_outer_products() {
        let sec = Material::default().section();
        let mut state: u64 = 99;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..500 {
            let x1 = [rnd(), rnd()];
            let x2 = [x1[0] + 2.0 * rnd(), x1[1] + 2.0 * rnd()];
            let d = [
                0.3 * rnd(),
                0.3 * rnd(),
                2.0 * rnd(),
                0.3 * rnd(),
                0.3 * rnd(),
                2.0 * rnd(),
            ];
            let st = corotate(&sec, x1, x2, &d);
            let (r, z) = st.rz();
            let [n, m1, m2] = st.forces;
            let [ka, k11, k12, k22] = st.stiff;
            let zl = z / st.l;
            let mut b1 = -zl;
            b1[2] += 1.0;
            let mut b2 = -zl;
            b2[5] += 1.0;
            let mut k: Mat6 = r * r.transpose() * ka;
            k += (b1 * b1.transpose()) * k11;
            k += (b1 * b2.transpose() + b2 * b1.transpose()) * k12;
            k += (b2 * b2.transpose()) * k22;
            k += (z * z.transpose()) * (n / st.l);
            k += (r * z.transpose() + z * r.transpose()) * ((m1 + m2) / (st.l * st.l));
            let err = (st.tangent() - k).norm();
            assert!(err <= 1e-14 * k.norm(), "error {err:e} of {:e}", k.norm());
        }
    }

    /// The fast path and the remainder agree: every result lies in
    /// `(-pi, pi]` and differs from the input by a multiple of `2 pi`
    /// (to round-off), including both ends of the interval.
    #[test]
    fn wrap_angle_lands_in_the_principal_interval() {
        let mut a = -20.0;
        while a <= 20.0 {
            for x in [a, PI, -PI, PI + 1e-12, -PI - 1e-12, 3.0 * PI, -3.0 * PI] {
                let w = wrap_angle(x);
                assert!(w > -PI && w <= PI, "{x} -> {w}");
                let turns = (x - w) / (2.0 * PI);
                assert!((turns - turns.round()).abs() < 1e-12, "{x} -> {w}");
                if x > -PI && x <= PI {
                    assert_eq!(w, x);
                }
            }
            a += 0.0137;
        }
    }
}
