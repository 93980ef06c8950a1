//! Two cells: the strip joining them, in bins per step (`strip_<column>`).

use fibernet_analysis::interaction::StripEnergy;

use serde::{Deserialize, Serialize};

use crate::codec::columns::Note;
use crate::codec::Error;
use crate::keys::{DEFINITION, UNITS};

use super::at;

/// Two cells: the strip joining them, in bins per step.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Strip {
    er: Vec<Vec<f64>>,
    stretch: Vec<Vec<f64>>,
    bend: Vec<Vec<f64>>,
    count: Vec<Vec<u32>>,
}

pub const STRIP_NOTES: [Note; 3] = [
    (
        "er",
        DEFINITION,
        "E_R of the 2 um bins of the 2 um strip joining the cells; NaN: a bin without elements",
    ),
    ("stretch", UNITS, "pN um"),
    ("bend", UNITS, "pN um"),
];

/// The stored columns of the strip energies.
pub fn strip(strip: &[StripEnergy]) -> Strip {
    let per = |f: fn(&(f64, f64, usize)) -> f64| -> Vec<Vec<f64>> {
        strip.iter().map(|b| b.iter().map(f).collect()).collect()
    };
    Strip {
        er: per(|&(st, be, n)| if n > 0 { st / be } else { f64::NAN }),
        stretch: per(|b| b.0),
        bend: per(|b| b.1),
        count: strip
            .iter()
            .map(|b| b.iter().map(|x| x.2 as u32).collect())
            .collect(),
    }
}

/// The strip energies of `s` steps.
pub fn read_strip(p: &Strip, s: usize) -> Result<Vec<StripEnergy>, Error> {
    let bins = p.stretch.first().map_or(0, Vec::len);
    (0..s)
        .map(|k| {
            (0..bins)
                .map(|j| {
                    Ok((
                        at(&p.stretch, "strip_stretch", k, j)?,
                        at(&p.bend, "strip_bend", k, j)?,
                        at(&p.count, "strip_count", k, j)? as usize,
                    ))
                })
                .collect()
        })
        .collect()
}
