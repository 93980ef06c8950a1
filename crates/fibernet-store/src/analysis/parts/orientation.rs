//! Fiber orientation along LA and SA, before loading and per step, of a
//! cell analysis (stored without a prefix: `s_la`, `histogram_la`, ...).

use fibernet_analysis::analysis::SceneAnalysis;
use fibernet_analysis::orientation::Orientation;

use serde::{Deserialize, Serialize};

use crate::codec::columns::Note;
use crate::codec::Error;

use super::nth;

/// Fiber orientation along LA and SA, before loading and per step.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Orientations {
    s_la_initial: f64,
    s_sa_initial: f64,
    aligned_la_initial: f64,
    aligned_sa_initial: f64,
    s_la: Vec<f64>,
    s_sa: Vec<f64>,
    ds_la: Vec<f64>,
    ds_sa: Vec<f64>,
    aligned_la: Vec<f64>,
    aligned_sa: Vec<f64>,
    histogram_la: Vec<Vec<f64>>,
    histogram_sa: Vec<Vec<f64>>,
    histogram_la_initial: Vec<f64>,
    histogram_sa_initial: Vec<f64>,
}

pub const ORIENTATION_NOTES: [Note; 1] = [(
    "histogram_la",
    "bins",
    "theta from the long axis, 10 degree bins over [0, 180)",
)];

/// The stored columns of the orientation of `a`.
pub fn orientations(a: &SceneAnalysis) -> Orientations {
    let (li, si) = &a.orientation_initial;
    let o = &a.orientation;
    let la = |f: fn(&Orientation) -> f64| o.iter().map(|(l, _)| f(l)).collect();
    let sa = |f: fn(&Orientation) -> f64| o.iter().map(|(_, x)| f(x)).collect();
    Orientations {
        s_la_initial: li.s,
        s_sa_initial: si.s,
        aligned_la_initial: li.aligned_fraction,
        aligned_sa_initial: si.aligned_fraction,
        s_la: la(|x| x.s),
        s_sa: sa(|x| x.s),
        ds_la: o.iter().map(|(l, _)| l.s - li.s).collect(),
        ds_sa: o.iter().map(|(_, x)| x.s - si.s).collect(),
        aligned_la: la(|x| x.aligned_fraction),
        aligned_sa: sa(|x| x.aligned_fraction),
        histogram_la: o.iter().map(|(l, _)| l.histogram.clone()).collect(),
        histogram_sa: o.iter().map(|(_, x)| x.histogram.clone()).collect(),
        histogram_la_initial: li.histogram.clone(),
        histogram_sa_initial: si.histogram.clone(),
    }
}

/// Along LA and along SA.
pub type Pair = (Orientation, Orientation);

/// The orientation before loading and at each of `s` steps.
pub fn read_orientations(o: &Orientations, s: usize) -> Result<(Pair, Vec<Pair>), Error> {
    let initial = (
        Orientation {
            s: o.s_la_initial,
            aligned_fraction: o.aligned_la_initial,
            histogram: o.histogram_la_initial.clone(),
        },
        Orientation {
            s: o.s_sa_initial,
            aligned_fraction: o.aligned_sa_initial,
            histogram: o.histogram_sa_initial.clone(),
        },
    );
    let row = |h: &[Vec<f64>], name: &str, k: usize| {
        h.get(k)
            .cloned()
            .ok_or_else(|| Error(format!("`{name}` has no step {k}")))
    };
    let steps = (0..s)
        .map(|k| {
            Ok((
                Orientation {
                    s: nth(&o.s_la, "s_la", k)?,
                    aligned_fraction: nth(&o.aligned_la, "aligned_la", k)?,
                    histogram: row(&o.histogram_la, "histogram_la", k)?,
                },
                Orientation {
                    s: nth(&o.s_sa, "s_sa", k)?,
                    aligned_fraction: nth(&o.aligned_sa, "aligned_sa", k)?,
                    histogram: row(&o.histogram_sa, "histogram_sa", k)?,
                },
            ))
        })
        .collect::<Result<_, Error>>()?;
    Ok((initial, steps))
}

/// No orientation measured (NaN, no histogram).
pub fn empty_pair() -> Pair {
    let empty = || Orientation {
        s: f64::NAN,
        aligned_fraction: f64::NAN,
        histogram: Vec::new(),
    };
    (empty(), empty())
}
