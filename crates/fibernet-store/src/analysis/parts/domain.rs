//! The domain check of a cell scene against its clipped twin
//! (`domain_check_<column>`; fibernet_analysis::domain_check).

use fibernet_analysis::domain_check::DomainCheck;

use serde::{Deserialize, Serialize};

use crate::codec::columns::Note;
use crate::codec::Error;
use crate::keys::DEFINITION;
use crate::tree::Tree;

use super::{nan, nth, put, take};

/// The domain check's columns.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Domain {
    scale: f64,
    er_change: Vec<f64>,
    zone_la_twin_r_over_r0: Vec<f64>,
    /// NaN: no tract formed in the twin, or one cell.
    critical_twin: f64,
}

// Scalars are attributes, which take no notes: `scale` and `critical_twin`
// are documented in docs/file-layout.md.
pub const DOMAIN_NOTES: [Note; 2] = [
    (
        "er_change",
        DEFINITION,
        "largest |E_R(scene) - E_R(twin)| / |E_R(scene)| over rings 1-3 along LA and SA (rings with E_R above 100 in both left out); NaN: the twin did not reach the step, or no ring had a finite ratio",
    ),
    (
        "zone_la_twin_r_over_r0",
        DEFINITION,
        "the twin's LA zone of influence, r / r0; NaN: none",
    ),
];

/// Hoist `d` into `t`.
pub fn put_domain(t: &mut Tree, d: &DomainCheck) -> Result<(), Error> {
    let part = Domain {
        scale: d.scale,
        er_change: d.er_change.clone(),
        zone_la_twin_r_over_r0: d.zone_la_twin.iter().map(|&z| nan(z)).collect(),
        critical_twin: nan(d.critical_twin),
    };
    put(t, "domain_check_", &part, &DOMAIN_NOTES)
}

/// The domain check of `s` steps, if stored.
pub fn read_domain(t: &Tree, s: usize) -> Result<Option<DomainCheck>, Error> {
    let Some(d) = take::<Domain>(t, "domain_check_")? else {
        return Ok(None);
    };
    let finite = |x: f64| x.is_finite().then_some(x);
    let er_change = (0..s)
        .map(|k| nth(&d.er_change, "domain_check_er_change", k))
        .collect::<Result<Vec<_>, _>>()?;
    let zone_la_twin = (0..s)
        .map(|k| {
            nth(
                &d.zone_la_twin_r_over_r0,
                "domain_check_zone_la_twin_r_over_r0",
                k,
            )
            .map(finite)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Some(DomainCheck {
        scale: d.scale,
        er_change,
        zone_la_twin,
        critical_twin: finite(d.critical_twin),
    }))
}
