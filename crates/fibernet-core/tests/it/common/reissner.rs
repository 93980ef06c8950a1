//! The extensible, shearable elastica (Reissner 1972) of a straight beam
//! clamped at `s = 0`, its end `s = L` moved to a given point with its
//! rotation held: an independent reference for a fiber, solved by shooting.
//!
//! With the tangent angle `phi(s)`, `t = (cos phi, sin phi)`,
//! `n = (-sin phi, cos phi)` and the internal force `F` (constant: no
//! distributed load) exerted by the part beyond `s` on the part before it:
//!
//! ```text
//! N = F.t,  V = F.n,  eps = N / EA,  g = V / GA_s
//! r' = (1 + eps) t + g n,   phi' = M / EI,   M' = -(r' x F)
//! ```
//!
//! The unknowns `(F_x, F_y, M(0))` are found by Newton on the end
//! conditions `r(L) = r_L`, `phi(L) = phi_0`, integrating with RK4; the
//! energy `int N^2/2EA + M^2/2EI + V^2/2GA_s ds` is integrated alongside.
//! A half turn about the middle of the chord maps the problem onto itself,
//! so the shooting runs over the first half only, to `r(L/2) = r_L / 2`
//! with `M(L/2) = 0` (the tension makes the shooting exponentially
//! sensitive in `sqrt(N / EI) s`: halving the length takes the root of it).

use fibernet_core::params::material::Section;

/// The reference solution at one end position.
#[derive(Debug, Clone, Copy)]
pub struct Elastica {
    /// Internal force `(F_x, F_y)` = the force the end support applies, pN.
    pub force: [f64; 2],
    /// Moment at the clamped base, pN um.
    pub base_moment: f64,
    /// Stretching, bending and shear energy, pN um.
    pub energy: [f64; 3],
}

/// State `(x, y, phi, M, U_stretch, U_bend, U_shear)`.
type State = [f64; 7];

fn rhs(s: &State, f: [f64; 2], sec: &Section) -> State {
    let (sn, cs) = s[2].sin_cos();
    let n = f[0] * cs + f[1] * sn;
    let v = -f[0] * sn + f[1] * cs;
    let eps = n / sec.ea;
    let g = if sec.ksga.is_finite() {
        v / sec.ksga
    } else {
        0.0
    };
    let rx = (1.0 + eps) * cs - g * sn;
    let ry = (1.0 + eps) * sn + g * cs;
    let m = s[3];
    let shear = if sec.ksga.is_finite() {
        v * v / (2.0 * sec.ksga)
    } else {
        0.0
    };
    [
        rx,
        ry,
        m / sec.ei,
        -(rx * f[1] - ry * f[0]),
        n * n / (2.0 * sec.ea),
        m * m / (2.0 * sec.ei),
        shear,
    ]
}

/// Integrate from the clamped base with unknowns `p = (F_x, F_y, M0)`.
fn shoot(p: [f64; 3], length: f64, phi0: f64, sec: &Section, n: usize) -> State {
    let f = [p[0], p[1]];
    let mut s: State = [0.0, 0.0, phi0, p[2], 0.0, 0.0, 0.0];
    let h = length / n as f64;
    let add = |a: &State, b: &State, c: f64| -> State {
        let mut o = *a;
        for i in 0..7 {
            o[i] += c * b[i];
        }
        o
    };
    for _ in 0..n {
        let k1 = rhs(&s, f, sec);
        let k2 = rhs(&add(&s, &k1, h / 2.0), f, sec);
        let k3 = rhs(&add(&s, &k2, h / 2.0), f, sec);
        let k4 = rhs(&add(&s, &k3, h), f, sec);
        for i in 0..7 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    s
}

/// Solve for the end at `target` (rotation held at `phi0`) from the guess
/// `p` (`(F_x, F_y, M0)`, a previous solution along a path): Newton with a
/// finite-difference Jacobian, to end errors below `1e-9 L` (near the round-off of the shooting).
pub fn solve(target: [f64; 2], length: f64, phi0: f64, sec: &Section, guess: [f64; 3]) -> Elastica {
    // The solution is point-symmetric about the middle of the chord (a
    // half turn maps the clamped base onto the held top): shoot over the
    // first half, to the middle of the chord with no moment there.
    let n = 2000;
    let half = length / 2.0;
    let res = |p: [f64; 3]| {
        let s = shoot(p, half, phi0, sec, n);
        [
            s[0] - target[0] / 2.0,
            s[1] - target[1] / 2.0,
            s[3] * length * length / sec.ei,
        ]
    };
    let mut p = guess;
    let mut history = Vec::new();
    let scale = [
        sec.ei / (length * length),
        sec.ei / (length * length),
        sec.ei / length,
    ];
    for _ in 0..100 {
        let r = res(p);
        history.push(r.iter().map(|x| x.abs()).fold(0.0, f64::max));
        if r.iter().map(|x| x.abs()).fold(0.0, f64::max) < 1e-9 * length {
            let s = shoot(p, half, phi0, sec, n);
            return Elastica {
                force: [p[0], p[1]],
                base_moment: p[2],
                energy: [2.0 * s[4], 2.0 * s[5], 2.0 * s[6]],
            };
        }
        let mut j = [[0.0; 3]; 3];
        for c in 0..3 {
            let h = 1e-6 * (p[c].abs() + scale[c]);
            let mut q = p;
            q[c] += h;
            let rp = res(q);
            q[c] -= 2.0 * h;
            let rm = res(q);
            for r_ in 0..3 {
                j[r_][c] = (rp[r_] - rm[r_]) / (2.0 * h);
            }
        }
        let dp = solve3(j, [-r[0], -r[1], -r[2]]);
        // Damped: halve the step until the end error decreases.
        let norm = |r: [f64; 3]| r.iter().map(|x| x * x).sum::<f64>();
        let mut t = 1.0;
        loop {
            let q = [p[0] + t * dp[0], p[1] + t * dp[1], p[2] + t * dp[2]];
            if norm(res(q)) < norm(r) || t < 1e-6 {
                p = q;
                break;
            }
            t *= 0.5;
        }
    }
    panic!("shooting did not converge for target {target:?}: end errors {history:?}");
}

/// Solve a 3x3 system by Cramer's rule.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let mut x = [0.0; 3];
    for c in 0..3 {
        let mut m = a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        x[c] = det(m) / d;
    }
    x
}

/// The reference at every sideways strain of `strains` (increasing) of a
/// fiber of `length` at angle `phi0`, its top moved by `(gamma L, 0)`:
/// continued from the straight fiber in substeps of at most `0.002`
/// strain, each guess extrapolated from the two before.
pub fn sweep(length: f64, phi0: f64, sec: &Section, strains: &[f64]) -> Vec<Elastica> {
    let (sn, cs) = phi0.sin_cos();
    let at = |g: f64| [length * cs + g * length, length * sn];
    let (mut g0, mut p0) = (0.0, [0.0; 3]);
    let (mut g1, mut p1) = (0.0, [0.0; 3]);
    let mut out = Vec::with_capacity(strains.len());
    for &target in strains {
        let n = ((target - g1) / 0.002).ceil().max(1.0) as usize;
        let start = g1;
        let mut last = None;
        for k in 1..=n {
            let g = start + (target - start) * k as f64 / n as f64;
            let guess = if g1 > g0 {
                let t = (g - g1) / (g1 - g0);
                [
                    p1[0] + t * (p1[0] - p0[0]),
                    p1[1] + t * (p1[1] - p0[1]),
                    p1[2] + t * (p1[2] - p0[2]),
                ]
            } else {
                p1
            };
            let e = solve(at(g), length, phi0, sec, guess);
            (g0, p0) = (g1, p1);
            (g1, p1) = (g, [e.force[0], e.force[1], e.base_moment]);
            last = Some(e);
        }
        out.push(last.expect("at least one substep"));
    }
    out
}
