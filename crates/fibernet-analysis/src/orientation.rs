//! Fiber orientation: `S = <2 cos^2 theta - 1>`, length weighted, per sector
//! (theta from the long axis in the LA sector, from the short axis in the SA
//! sector; sectors as in [`crate::rings`]), over elements whose reference
//! midpoint lies within `radius` of the cell centre; `dS = S - S_initial`
//! (paper Figures 10, 11). Also the length-weighted orientation histogram
//! (10 degree bins of theta in [0, 180)) and the fraction aligned with the
//! axis (|theta| <= 5 degrees).

use serde::{Deserialize, Serialize};

use crate::data::{in_la_quadrant, polar, SceneData};

/// Orientation of one sector at one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Orientation {
    /// `S`.
    pub s: f64,
    /// Length fraction within 5 degrees of the axis.
    pub aligned_fraction: f64,
    /// Length-weighted histogram of theta, 18 bins of 10 degrees over [0, 180).
    pub histogram: Vec<f64>,
}

/// Orientation of the LA and SA sectors of `scene` with node displacements
/// `disp` (None: the reference state) for elements within `radius` um.
pub fn orientation(
    scene: &SceneData,
    disp: Option<&[[f64; 3]]>,
    radius: f64,
) -> (Orientation, Orientation) {
    let mut acc = [
        (0.0, 0.0, 0.0, vec![0.0; 18]),
        (0.0, 0.0, 0.0, vec![0.0; 18]),
    ];
    for_each_element(scene, disp, radius, |k, theta, len| {
        let t = theta.rem_euclid(std::f64::consts::PI);
        let (ref mut wsum, ref mut ssum, ref mut aligned, ref mut hist) = acc[k];
        *wsum += len;
        *ssum += len * (2.0 * theta.cos().powi(2) - 1.0);
        let dev = t.min(std::f64::consts::PI - t);
        if dev <= 5f64.to_radians() {
            *aligned += len;
        }
        hist[((t.to_degrees() / 10.0) as usize).min(17)] += len;
    });
    let out = |(w, s, al, h): (f64, f64, f64, Vec<f64>)| Orientation {
        s: if w > 0.0 { s / w } else { f64::NAN },
        aligned_fraction: if w > 0.0 { al / w } else { f64::NAN },
        histogram: h
            .iter()
            .map(|x| if w > 0.0 { x / w } else { f64::NAN })
            .collect(),
    };
    let [la, sa] = acc;
    (out(la), out(sa))
}

/// Call `f(sector, theta, length)` for every element of `scene` whose
/// reference midpoint lies within `radius` of the cell centre: the sector
/// (0 LA, 1 SA), the element's direction `theta` (rad) from the sector's
/// axis (the long axis in LA, the short axis in SA) and its length, both in
/// the state displaced by `disp` (None: the reference state).
pub fn for_each_element(
    scene: &SceneData,
    disp: Option<&[[f64; 3]]>,
    radius: f64,
    mut f: impl FnMut(usize, f64, f64),
) {
    let cell = scene.cells[0];
    for (e, &[i, j]) in scene.elements.iter().enumerate() {
        let (r, phi) = polar(&cell, scene.midpoint(e));
        if r > radius {
            continue;
        }
        let mut a = scene.nodes[i as usize];
        let mut b = scene.nodes[j as usize];
        if let Some(d) = disp {
            a = [a[0] + d[i as usize][0], a[1] + d[i as usize][1]];
            b = [b[0] + d[j as usize][0], b[1] + d[j as usize][1]];
        }
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let la = in_la_quadrant(phi);
        // Direction relative to the cell's long axis, then to the sector's axis.
        let mut theta = dy.atan2(dx) - cell.angle;
        if !la {
            theta -= std::f64::consts::FRAC_PI_2;
        }
        f(usize::from(!la), theta, dx.hypot(dy));
    }
}
