//! The `|u| > 1 um` zone per step (`displacement_<column>`), of cell
//! analyses and sheets alike.

use fibernet_analysis::displacement::DisplacementZone;

use serde::{Deserialize, Serialize};

use crate::codec::columns::Note;
use crate::codec::Error;
use crate::keys::DEFINITION;
use crate::tree::Tree;

use super::{nth, put, take};

/// The `|u| > 1 um` zone per step.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Displacement {
    zone_r_over_r0: Vec<f64>,
    la_extent_r_over_r0: Vec<f64>,
    sa_extent_r_over_r0: Vec<f64>,
    connected_la_r_over_r0: Vec<f64>,
    connected_sa_r_over_r0: Vec<f64>,
    joins_cells: Vec<u32>,
}

pub const DISPLACEMENT_NOTES: [Note; 3] = [
    (
        "zone_r_over_r0",
        DEFINITION,
        "sqrt(area with |u| > 1 um, cell excluded / pi) / r0",
    ),
    (
        "connected_la_r_over_r0",
        DEFINITION,
        "extent along LA of the connected |u| > 1 um region touching the cell: farthest pixel centre from the centre over r0",
    ),
    (
        "joins_cells",
        DEFINITION,
        "two cells: 1 when the connected |u| > 1 um region of the first cell reaches the second",
    ),
];

fn displacement(dz: &[DisplacementZone]) -> Displacement {
    let col = |f: fn(&DisplacementZone) -> f64| dz.iter().map(f).collect();
    Displacement {
        zone_r_over_r0: col(|z| z.equivalent_radius_over_r0),
        la_extent_r_over_r0: col(|z| z.la_extent_over_r0),
        sa_extent_r_over_r0: col(|z| z.sa_extent_over_r0),
        connected_la_r_over_r0: col(|z| z.connected_la_over_r0),
        connected_sa_r_over_r0: col(|z| z.connected_sa_over_r0),
        joins_cells: dz.iter().map(|z| u32::from(z.joins_cells)).collect(),
    }
}

/// The displacement zone of `s` steps .
pub fn read_displacement(d: &Tree, s: usize) -> Result<Vec<DisplacementZone>, Error> {
    let Some(d) = take::<Displacement>(d, "displacement_")? else {
        return Ok(Vec::new());
    };
    let c = |v: &[f64], name: &str, k: usize| nth(v, &format!("displacement_{name}"), k);
    (0..s)
        .map(|k| {
            Ok(DisplacementZone {
                equivalent_radius_over_r0: c(&d.zone_r_over_r0, "zone_r_over_r0", k)?,
                la_extent_over_r0: c(&d.la_extent_r_over_r0, "la_extent_r_over_r0", k)?,
                sa_extent_over_r0: c(&d.sa_extent_r_over_r0, "sa_extent_r_over_r0", k)?,
                connected_la_over_r0: c(&d.connected_la_r_over_r0, "connected_la_r_over_r0", k)?,
                connected_sa_over_r0: c(&d.connected_sa_r_over_r0, "connected_sa_r_over_r0", k)?,
                joins_cells: nth(&d.joins_cells, "displacement_joins_cells", k)? != 0,
            })
        })
        .collect()
}

/// Hoist the displacement zone of `dz` into `t`.
pub fn put_displacement(t: &mut Tree, dz: &[DisplacementZone]) -> Result<(), Error> {
    put(t, "displacement_", &displacement(dz), &DISPLACEMENT_NOTES)
}
