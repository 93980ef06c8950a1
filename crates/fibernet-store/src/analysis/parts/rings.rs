//! Ring profiles (`<p>_<column>`, rings `R` per step `S`) and zones of
//! influence (`zone_<p>_<column>`) of a cell analysis.

use fibernet_analysis::rings::Ring;
use fibernet_analysis::zone::Zone;

use serde::{Deserialize, Serialize};

use crate::codec::columns::Note;
use crate::codec::Error;
use crate::keys::{DEFINITION, UNITS};

use super::{at, nan, nth};

/// A ring profile: rings `R` per step `S`.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Profile {
    r_inner: Vec<f64>,
    r_outer: Vec<f64>,
    er: Vec<Vec<f64>>,
    er_median: Vec<Vec<f64>>,
    er_mean: Vec<Vec<f64>>,
    stretch: Vec<Vec<f64>>,
    bend: Vec<Vec<f64>>,
    total: Vec<Vec<f64>>,
    count: Vec<Vec<u32>>,
    sed: Vec<Vec<f64>>,
}

pub const PROFILE_NOTES: [Note; 9] = [
    ("r_inner", UNITS, "um"),
    ("r_outer", UNITS, "um"),
    (
        "er",
        DEFINITION,
        "sum E_stretch / sum E_bend per ring; NaN: a ring without elements",
    ),
    (
        "er_median",
        DEFINITION,
        "median of per-element ratios; NaN: a ring without elements",
    ),
    (
        "er_mean",
        DEFINITION,
        "mean of per-element ratios (the paper's wording); NaN: a ring without elements",
    ),
    ("stretch", UNITS, "pN um"),
    ("bend", UNITS, "pN um"),
    ("total", UNITS, "pN um"),
    (
        "total",
        DEFINITION,
        "stretch + bend + shear energy of the ring",
    ),
];

/// The SED note comes after the others (the order of version 2).
pub const SED_NOTES: [Note; 2] = [
    ("sed", UNITS, "J/m^3"),
    (
        "sed",
        DEFINITION,
        "ring energy / (sector area outside the cell x h_ref); NaN: no area, or not computed (la_cone)",
    ),
];

/// The zone of influence per step.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Zones {
    /// NaN: none.
    r_over_r0: Vec<f64>,
    /// NaN: none.
    from_surface_um: Vec<f64>,
    /// 0: none.
    rings: Vec<u32>,
}

const NO_ZONE: &str = "NaN: the first ring is not stretching dominated";
pub const ZONE_NOTES: [Note; 3] = [
    ("r_over_r0", "none", NO_ZONE),
    ("from_surface_um", UNITS, "um"),
    ("from_surface_um", "none", NO_ZONE),
];

/// Ring profiles per step and the SED of their rings per step.
pub type Rings = (Vec<Vec<Ring>>, Vec<Vec<f64>>);

/// The stored columns of a profile and its SED.
pub fn profile(steps: &[Vec<Ring>], sed: &[Vec<f64>]) -> Profile {
    let first = steps.first().cloned().unwrap_or_default();
    let per = |f: fn(&Ring) -> f64| -> Vec<Vec<f64>> {
        steps.iter().map(|p| p.iter().map(f).collect()).collect()
    };
    Profile {
        r_inner: first.iter().map(|x| x.r_inner).collect(),
        r_outer: first.iter().map(|x| x.r_outer).collect(),
        er: per(Ring::ratio),
        er_median: per(|x| x.median),
        er_mean: per(|x| x.mean),
        stretch: per(|x| x.stretch),
        bend: per(|x| x.bend),
        total: per(|x| x.total),
        count: steps
            .iter()
            .map(|p| p.iter().map(|x| x.count as u32).collect())
            .collect(),
        sed: sed.to_vec(),
    }
}

/// The ring profiles (`s` steps) and their SED per step.
pub fn rings(p: &Profile, s: usize, name: &str) -> Result<Rings, Error> {
    let col = |c: &str| format!("{name}_{c}");
    let mut steps = Vec::with_capacity(s);
    let mut sed = Vec::with_capacity(s);
    for k in 0..s {
        let mut rings = Vec::with_capacity(p.r_inner.len());
        let mut row = Vec::with_capacity(p.r_inner.len());
        for j in 0..p.r_inner.len() {
            rings.push(Ring {
                r_inner: p.r_inner[j],
                r_outer: nth(&p.r_outer, &col("r_outer"), j)?,
                stretch: at(&p.stretch, &col("stretch"), k, j)?,
                bend: at(&p.bend, &col("bend"), k, j)?,
                total: at(&p.total, &col("total"), k, j)?,
                median: at(&p.er_median, &col("er_median"), k, j)?,
                mean: at(&p.er_mean, &col("er_mean"), k, j)?,
                count: at(&p.count, &col("count"), k, j)? as usize,
            });
            row.push(at(&p.sed, &col("sed"), k, j)?);
        }
        steps.push(rings);
        sed.push(row);
    }
    Ok((steps, sed))
}

/// The stored columns of the zones.
pub fn zones(z: &[Option<Zone>]) -> Zones {
    Zones {
        r_over_r0: z.iter().map(|z| nan(z.map(|z| z.r_over_r0))).collect(),
        from_surface_um: z
            .iter()
            .map(|z| nan(z.map(|z| z.from_surface_um)))
            .collect(),
        rings: z.iter().map(|z| z.map_or(0, |z| z.rings as u32)).collect(),
    }
}

/// The zones of `s` steps.
pub fn read_zones(z: &Zones, s: usize, name: &str) -> Result<Vec<Option<Zone>>, Error> {
    (0..s)
        .map(|k| {
            let rings = nth(&z.rings, &format!("zone_{name}_rings"), k)?;
            Ok((rings > 0).then_some(Zone {
                from_surface_um: nth(
                    &z.from_surface_um,
                    &format!("zone_{name}_from_surface_um"),
                    k,
                )?,
                r_over_r0: nth(&z.r_over_r0, &format!("zone_{name}_r_over_r0"), k)?,
                rings: rings as usize,
            }))
        })
        .collect()
}
