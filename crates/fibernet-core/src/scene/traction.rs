//! The cell surface as seen by its attachment nodes: tributary arcs, inward
//! normals, a uniform pressure as nodal forces, and the two measures every
//! cell scene reports (the cell's mean contraction and the pressure it
//! exerts).
//!
//! The fibers meet a cell's surface at discrete nodes `p_i` with parametric
//! angles `t_i` (`p = c + R (a cos t, b sin t)`). Sorted by `t`, node `i`
//! owns the arc from the midpoint parameter between it and its predecessor
//! to the midpoint between it and its successor (cyclically), of length
//! `s_i`; the `s_i` of a cell sum to its perimeter `P`. A uniform inward
//! pressure `p` (Pa = pN/um^2) on a slab of depth `h_ref` is the line load
//! `p h_ref` (pN/um), lumped as the dead nodal forces
//! `f_i = p h_ref s_i n_i` with `n_i` the unit inward normal at `p_i`, so
//! `sum |f_i| = p h_ref P`.
//!
//! Measures from a solved state (displacement `u_i`, internal force `r_i`
//! at the node, the force the node must be held with):
//! - mean contraction `eps = mean_i ( -u_i . (p_i - c) / |p_i - c|^2 )`,
//!   equal to the prescribed `eps` of a displacement-controlled cell;
//! - mean pressure `p = sum_i r_i . n_i / (h_ref sum_cells P)`, the applied
//!   pressure of a traction-controlled cell at equilibrium.

use crate::geometry::{Ellipse, P2};

/// The attachment nodes of the cells with their tributary arcs and normals.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Surface {
    /// Tributary arc length of each node, um (same order as the nodes given).
    pub arc_um: Vec<f64>,
    /// Unit inward normal at each node.
    pub normal: Vec<P2>,
    /// Sum of the perimeters of the cells that have nodes, um.
    pub perimeter_um: f64,
}

impl Surface {
    /// The surface of `cells` seen by the nodes at `points` (reference
    /// positions, on the surfaces), `cell_of[i]` the cell of node `i`.
    pub fn new(cells: &[Ellipse], points: &[P2], cell_of: &[u8]) -> Self {
        let tau = 2.0 * std::f64::consts::PI;
        let mut arc_um = vec![0.0; points.len()];
        let mut normal = vec![[0.0; 2]; points.len()];
        let mut perimeter_um = 0.0;
        for (c, cell) in cells.iter().enumerate() {
            let mut own: Vec<(f64, usize)> = (0..points.len())
                .filter(|&i| cell_of[i] as usize == c)
                .map(|i| (cell.parameter(points[i]), i))
                .collect();
            if own.is_empty() {
                continue;
            }
            own.sort_by(|x, y| x.0.total_cmp(&y.0));
            let n = own.len();
            let perimeter = cell.perimeter();
            perimeter_um += perimeter;
            for k in 0..n {
                let (t, i) = own[k];
                normal[i] = cell.inward_normal(t);
                if n == 1 {
                    arc_um[i] = perimeter;
                    continue;
                }
                let prev = if k == 0 {
                    own[n - 1].0 - tau
                } else {
                    own[k - 1].0
                };
                let next = if k + 1 == n {
                    own[0].0 + tau
                } else {
                    own[k + 1].0
                };
                let from = 0.5 * (prev + t);
                let to = 0.5 * (t + next);
                arc_um[i] = cell.arc_length(from, t) + cell.arc_length(t, to);
            }
        }
        Surface {
            arc_um,
            normal,
            perimeter_um,
        }
    }

    /// Nodal forces of a uniform inward pressure `pressure_pa` on a slab of
    /// depth `h_ref_um`, pN per node (`p h_ref s_i n_i`).
    pub fn pressure_forces(&self, pressure_pa: f64, h_ref_um: f64) -> Vec<P2> {
        self.arc_um
            .iter()
            .zip(&self.normal)
            .map(|(&s, n)| {
                let f = pressure_pa * h_ref_um * s;
                [f * n[0], f * n[1]]
            })
            .collect()
    }

    /// The mean pressure the nodes exert from their internal forces
    /// `force[i]` (pN), Pa: `sum_i r_i . n_i / (h_ref P)`.
    pub fn mean_pressure_pa(&self, force: &[P2], h_ref_um: f64) -> f64 {
        let push: f64 = force
            .iter()
            .zip(&self.normal)
            .map(|(r, n)| r[0] * n[0] + r[1] * n[1])
            .sum();
        if self.perimeter_um > 0.0 {
            push / (h_ref_um * self.perimeter_um)
        } else {
            0.0
        }
    }
}

/// The radial contraction `-u . (p - c) / |p - c|^2` of each node at
/// `points` (reference) displaced by `u`, about its own cell's centre,
/// with that cell.
fn radial_contractions<'a>(
    cells: &'a [Ellipse],
    points: &'a [P2],
    cell_of: &'a [u8],
    u: &'a [P2],
) -> impl Iterator<Item = (f64, u8)> + 'a {
    points.iter().zip(cell_of).zip(u).map(|((p, &c), u)| {
        let cc = cells[c as usize].centre;
        let d = [p[0] - cc[0], p[1] - cc[1]];
        (
            -(u[0] * d[0] + u[1] * d[1]) / (d[0] * d[0] + d[1] * d[1]),
            c,
        )
    })
}

/// Mean contraction of the nodes at `points` (reference) displaced by `u`
/// about their cells' centres: `mean_i -u_i . (p_i - c) / |p_i - c|^2`.
pub fn mean_contraction(cells: &[Ellipse], points: &[P2], cell_of: &[u8], u: &[P2]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let sum: f64 = radial_contractions(cells, points, cell_of, u)
        .map(|(x, _)| x)
        .sum();
    sum / points.len() as f64
}

/// The largest radial contraction over the surface points and the cell it
/// belongs to; 1 means a point has reached its centre.
pub fn largest_contraction(
    cells: &[Ellipse],
    points: &[P2],
    cell_of: &[u8],
    u: &[P2],
) -> (f64, u8) {
    radial_contractions(cells, points, cell_of, u).fold((f64::NEG_INFINITY, 0), |a, b| {
        if b.0 > a.0 {
            b
        } else {
            a
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ellipse(ar: f64, angle: f64) -> Ellipse {
        let r0 = (50.0 / std::f64::consts::PI).sqrt();
        Ellipse {
            centre: [1.0, -2.0],
            a: r0 * ar.sqrt(),
            b: r0 / ar.sqrt(),
            angle,
        }
    }

    fn on_surface(e: &Ellipse, t: f64) -> P2 {
        let (s, c) = e.angle.sin_cos();
        let (x, y) = (e.a * t.cos(), e.b * t.sin());
        [e.centre[0] + c * x - s * y, e.centre[1] + s * x + c * y]
    }

    #[test]
    fn circle_perimeter_and_even_arcs() {
        let e = ellipse(1.0, 0.3);
        let r = e.a;
        assert!((e.perimeter() - 2.0 * std::f64::consts::PI * r).abs() < 1e-12 * r);
        let pts: Vec<P2> = (0..8).map(|k| on_surface(&e, 0.7 * k as f64)).collect();
        let s = Surface::new(&[e], &pts, &[0; 8]);
        let total: f64 = s.arc_um.iter().sum();
        assert!((total - e.perimeter()).abs() < 1e-10 * total);
        // On a circle the inward normal points to the centre.
        for (p, n) in pts.iter().zip(&s.normal) {
            let d = [e.centre[0] - p[0], e.centre[1] - p[1]];
            let l = d[0].hypot(d[1]);
            assert!((n[0] - d[0] / l).abs() < 1e-12 && (n[1] - d[1] / l).abs() < 1e-12);
        }
    }

    #[test]
    fn ellipse_perimeter_against_the_gauss_kummer_series_and_normals_against_the_gradient() {
        for ar in [1.0, 4.0, 16.0] {
            let e = ellipse(ar, 0.4);
            let (a, b) = (e.a, e.b);
            let h = ((a - b) / (a + b)).powi(2);
            // P = pi (a + b) sum_n binom(1/2, n)^2 h^n (converges for h < 1).
            let (mut c, mut sum, mut hn) = (1.0f64, 1.0f64, 1.0f64);
            for n in 1..2000 {
                c *= (0.5 - (n - 1) as f64) / n as f64;
                hn *= h;
                sum += c * c * hn;
            }
            let series = std::f64::consts::PI * (a + b) * sum;
            assert!(
                (e.perimeter() - series).abs() < 1e-12 * series,
                "AR {ar}: {} against {series}",
                e.perimeter()
            );
            // The normal is minus the normalised gradient of the level function.
            for t in [0.0, 0.5, 2.0, -2.5] {
                let p = on_surface(&e, t);
                let d = 1e-6;
                let gx = (e.level([p[0] + d, p[1]]) - e.level([p[0] - d, p[1]])) / (2.0 * d);
                let gy = (e.level([p[0], p[1] + d]) - e.level([p[0], p[1] - d])) / (2.0 * d);
                let g = gx.hypot(gy);
                let n = e.inward_normal(e.parameter(p));
                assert!((n[0] + gx / g).abs() < 1e-7 && (n[1] + gy / g).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn pressure_forces_sum_to_pressure_times_perimeter_and_balance() {
        let e = ellipse(4.0, 0.2);
        let pts: Vec<P2> = [0.1, 1.3, 1.9, 3.0, 4.4, 5.9]
            .iter()
            .map(|&t| on_surface(&e, t))
            .collect();
        let s = Surface::new(&[e], &pts, &[0; 6]);
        let f = s.pressure_forces(200.0, 25.0);
        let total: f64 = f.iter().map(|f| f[0].hypot(f[1])).sum();
        let want = 200.0 * 25.0 * e.perimeter();
        assert!((total - want).abs() < 1e-10 * want);
        // Held by exactly these forces, the nodes exert the applied pressure.
        assert!((s.mean_pressure_pa(&f, 25.0) - 200.0).abs() < 1e-10 * 200.0);
        // One node takes the whole perimeter.
        let one = Surface::new(&[e], &pts[..1], &[0]);
        assert!((one.arc_um[0] - e.perimeter()).abs() < 1e-12 * e.perimeter());
    }

    #[test]
    fn mean_contraction_of_a_prescribed_contraction() {
        let e = ellipse(16.0, 1.0);
        let pts: Vec<P2> = (0..5).map(|k| on_surface(&e, 1.1 * k as f64)).collect();
        let eps = 0.37;
        let u: Vec<P2> = pts
            .iter()
            .map(|p| [-eps * (p[0] - e.centre[0]), -eps * (p[1] - e.centre[1])])
            .collect();
        assert!((mean_contraction(&[e], &pts, &[0; 5], &u) - eps).abs() < 1e-14);
    }
}
