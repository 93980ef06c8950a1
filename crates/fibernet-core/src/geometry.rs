//! Plane geometry of fiber networks: segments, their intersections,
//! ellipses, and a uniform grid of bins for finding neighbours.

/// A point or vector in the plane, um.
pub type P2 = [f64; 2];

/// Intersection of segments `a0-a1` and `b0-b1`: the parameters `(s, t)` in
/// `[0, 1]` along each, or `None` when they do not cross (parallel segments
/// never count as crossing).
pub fn segment_intersection(a0: P2, a1: P2, b0: P2, b1: P2) -> Option<(f64, f64)> {
    let r = [a1[0] - a0[0], a1[1] - a0[1]];
    let q = [b1[0] - b0[0], b1[1] - b0[1]];
    let denom = r[0] * q[1] - r[1] * q[0];
    let scale = (r[0] * r[0] + r[1] * r[1]).sqrt() * (q[0] * q[0] + q[1] * q[1]).sqrt();
    if denom.abs() <= 1e-14 * scale {
        return None;
    }
    let w = [b0[0] - a0[0], b0[1] - a0[1]];
    let s = (w[0] * q[1] - w[1] * q[0]) / denom;
    let t = (w[0] * r[1] - w[1] * r[0]) / denom;
    if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
        Some((s, t))
    } else {
        None
    }
}

/// Clip the segment `p0-p1` to the rectangle `[-wx/2, wx/2] x [-wy/2, wy/2]`
/// (Liang-Barsky); `None` when nothing of it lies inside.
pub fn clip_to_box(p0: P2, p1: P2, wx: f64, wy: f64) -> Option<(P2, P2)> {
    let d = [p1[0] - p0[0], p1[1] - p0[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let checks = [
        (-d[0], p0[0] + wx / 2.0),
        (d[0], wx / 2.0 - p0[0]),
        (-d[1], p0[1] + wy / 2.0),
        (d[1], wy / 2.0 - p0[1]),
    ];
    for (p, q) in checks {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 >= t1 {
        return None;
    }
    let at = |t: f64| [p0[0] + t * d[0], p0[1] + t * d[1]];
    Some((at(t0), at(t1)))
}

/// An ellipse with centre `c`, semi-axes `a` (along the direction `angle`)
/// and `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Centre, um.
    pub centre: P2,
    /// Semi-axis along the long axis, um.
    pub a: f64,
    /// Semi-axis along the short axis, um.
    pub b: f64,
    /// Direction of the long axis from x, rad.
    pub angle: f64,
}

impl Ellipse {
    /// Coordinates of `p` in the ellipse frame (long axis along x).
    pub fn local(&self, p: P2) -> P2 {
        let (s, c) = self.angle.sin_cos();
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        [c * dx + s * dy, -s * dx + c * dy]
    }

    /// `(x/a)^2 + (y/b)^2` in the ellipse frame: < 1 inside.
    pub fn level(&self, p: P2) -> f64 {
        let q = self.local(p);
        (q[0] / self.a).powi(2) + (q[1] / self.b).powi(2)
    }

    /// The parameters `t1 < t2` where the line `p0 + t (p1 - p0)` crosses the
    /// ellipse, if it does (a tangent line does not count).
    pub fn line_crossings(&self, p0: P2, p1: P2) -> Option<(f64, f64)> {
        let q0 = self.local(p0);
        let q1 = self.local(p1);
        let d = [q1[0] - q0[0], q1[1] - q0[1]];
        let (ia, ib) = (1.0 / (self.a * self.a), 1.0 / (self.b * self.b));
        let qa = d[0] * d[0] * ia + d[1] * d[1] * ib;
        let qb = 2.0 * (q0[0] * d[0] * ia + q0[1] * d[1] * ib);
        let qc = q0[0] * q0[0] * ia + q0[1] * q0[1] * ib - 1.0;
        let disc = qb * qb - 4.0 * qa * qc;
        if qa == 0.0 || disc <= 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        // Numerically stable roots.
        let k = -0.5 * (qb + qb.signum() * sq);
        let (r1, r2) = if k != 0.0 {
            (k / qa, qc / k)
        } else {
            (-0.5 * sq / qa, 0.5 * sq / qa)
        };
        Some((r1.min(r2), r1.max(r2)))
    }

    /// The parametric angle `t` of `p` (`p = c + R (a cos t, b sin t)` on the
    /// surface), in `(-pi, pi]`.
    pub fn parameter(&self, p: P2) -> f64 {
        let q = self.local(p);
        (q[1] / self.b).atan2(q[0] / self.a)
    }

    /// The unit inward normal of the surface at parameter `t`, global frame.
    pub fn inward_normal(&self, t: f64) -> P2 {
        let (st, ct) = t.sin_cos();
        // Outward normal in the ellipse frame: (cos t / a, sin t / b).
        let (nx, ny) = (ct / self.a, st / self.b);
        let n = nx.hypot(ny);
        let (s, c) = self.angle.sin_cos();
        [-(c * nx - s * ny) / n, -(s * nx + c * ny) / n]
    }

    /// Arc length of the surface from parameter `t0` to `t1 >= t0`, um:
    /// `int sqrt(a^2 sin^2 t + b^2 cos^2 t) dt` by composite Gauss-Legendre
    /// (5 points on panels of at most pi/256: relative error below 1e-12 up
    /// to aspect ratio 16).
    pub fn arc_length(&self, t0: f64, t1: f64) -> f64 {
        const X: [f64; 5] = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let span = t1 - t0;
        if span <= 0.0 {
            return 0.0;
        }
        let panels = ((span / (std::f64::consts::PI / 256.0)).ceil() as usize).max(1);
        let h = span / panels as f64;
        let mut sum = 0.0;
        for k in 0..panels {
            let mid = t0 + (k as f64 + 0.5) * h;
            for (x, w) in X.iter().zip(&W) {
                let t = mid + 0.5 * h * x;
                sum += w * (self.a * t.sin()).hypot(self.b * t.cos());
            }
        }
        0.5 * h * sum
    }

    /// Perimeter of the surface, um.
    pub fn perimeter(&self) -> f64 {
        self.arc_length(0.0, 2.0 * std::f64::consts::PI)
    }

    /// Distance-like measure of `p` from the surface along the ray from the
    /// centre: `|p - c| (1 - 1 / sqrt(level))`, um (zero on the surface).
    pub fn radial_gap(&self, p: P2) -> f64 {
        let r = (p[0] - self.centre[0]).hypot(p[1] - self.centre[1]);
        r * (1.0 - 1.0 / self.level(p).sqrt())
    }
}

/// A uniform grid of square bins over a rectangle, for neighbour search.
#[derive(Debug, Clone)]
pub struct Grid {
    /// Lower-left corner, um.
    pub origin: P2,
    /// Bin size, um.
    pub size: f64,
    /// Bins along x.
    pub nx: usize,
    /// Bins along y.
    pub ny: usize,
}

impl Grid {
    /// A grid of bins of about `size` covering `[-wx/2, wx/2] x [-wy/2, wy/2]`.
    pub fn new(wx: f64, wy: f64, size: f64) -> Self {
        let nx = ((wx / size).ceil() as usize).max(1);
        let ny = ((wy / size).ceil() as usize).max(1);
        Grid {
            origin: [-wx / 2.0, -wy / 2.0],
            size: (wx / nx as f64).max(wy / ny as f64),
            nx,
            ny,
        }
    }

    /// Bin coordinates of a point, clamped to the grid.
    pub fn cell(&self, p: P2) -> (usize, usize) {
        let i = ((p[0] - self.origin[0]) / self.size).floor();
        let j = ((p[1] - self.origin[1]) / self.size).floor();
        (
            (i.max(0.0) as usize).min(self.nx - 1),
            (j.max(0.0) as usize).min(self.ny - 1),
        )
    }

    /// Linear index of bin `(i, j)`.
    pub fn index(&self, i: usize, j: usize) -> usize {
        j * self.nx + i
    }

    /// Every bin the segment `p0-p1` touches (a superset: the bins of its
    /// bounding box, which for segments no longer than a bin is at most 4).
    pub fn bins_of_segment(&self, p0: P2, p1: P2, out: &mut Vec<usize>) {
        out.clear();
        let (i0, j0) = self.cell([p0[0].min(p1[0]), p0[1].min(p1[1])]);
        let (i1, j1) = self.cell([p0[0].max(p1[0]), p0[1].max(p1[1])]);
        for j in j0..=j1 {
            for i in i0..=i1 {
                out.push(self.index(i, j));
            }
        }
    }
}
