//! The stored analysis of a neo-Hookean sheet, `analysis_kind = "sheet"`:
//! the scene's geometry and modulus as attributes, the contraction per
//! step, the `|u| > 1 um` zone per step as `displacement_<column>` (the
//! cell scenes' columns) and the decay of `|u|` at the last step, defined
//! by [`Sheet`] through the codec. Layout version 2 stored the whole
//! analysis as JSON in the attribute `analysis_json`; such groups are
//! still read.

use serde::{Deserialize, Serialize};

use fibernet_analysis::sheet::SheetAnalysis;

use super::parts::displacement::{put_displacement, read_displacement};
use crate::codec::columns::{annotate, Note};
use crate::codec::{from_tree, to_tree, Error};
use crate::keys::{DEFINITION, UNITS};
use crate::tree::Tree;

/// The value of `analysis_kind` for sheets.
pub const SHEET: &str = "sheet";
/// Attribute of layout version 2: the whole analysis as JSON.
const V2_JSON: &str = "analysis_json";

#[derive(Debug, Default, Serialize, Deserialize)]
struct Sheet {
    analysis_kind: String,
    aspect_ratio: f64,
    /// NaN: one cell.
    separation_um: f64,
    r0_um: f64,
    mu_pa: f64,
    mu_source: String,
    contraction: Vec<f64>,
    decay_r_over_r0: Vec<f64>,
    decay_u_um: Vec<f64>,
}

const NOTES: [Note; 4] = [
    (
        "decay_r_over_r0",
        DEFINITION,
        "bin centres, distance from the first cell's centre over r0 (last step)",
    ),
    ("decay_u_um", UNITS, "um"),
    (
        "decay_u_um",
        DEFINITION,
        "mean |u| of the nodes in each bin (last step)",
    ),
    ("mu_pa", UNITS, "Pa"),
];

/// The `analysis` group of a sheet.
pub fn write(a: &SheetAnalysis) -> Result<Tree, Error> {
    let mut t = to_tree(&Sheet {
        analysis_kind: SHEET.into(),
        aspect_ratio: a.aspect_ratio,
        separation_um: a.separation_um.unwrap_or(f64::NAN),
        r0_um: a.r0_um,
        mu_pa: a.mu_pa,
        mu_source: a.mu_source.clone(),
        contraction: a.contraction.clone(),
        decay_r_over_r0: a.decay_r_over_r0.clone(),
        decay_u_um: a.decay_u_um.clone(),
    })?;
    annotate(&mut t, &NOTES);
    put_displacement(&mut t, &a.displacement_zone)?;
    Ok(t)
}

/// Read the analysis of sheet `id` from its group `t`.
pub fn read(t: &Tree, id: &str) -> Result<SheetAnalysis, Error> {
    if let Some(json) = t.get_attr(V2_JSON).and_then(|v| v.as_str()) {
        return serde_json::from_str(json)
            .map_err(|e| Error(format!("`{V2_JSON}` is not a sheet analysis: {e}")));
    }
    let s: Sheet = from_tree(t)?;
    Ok(SheetAnalysis {
        id: id.to_string(),
        aspect_ratio: s.aspect_ratio,
        separation_um: s.separation_um.is_finite().then_some(s.separation_um),
        r0_um: s.r0_um,
        mu_pa: s.mu_pa,
        mu_source: s.mu_source,
        displacement_zone: read_displacement(t, s.contraction.len())?,
        contraction: s.contraction,
        decay_r_over_r0: s.decay_r_over_r0,
        decay_u_um: s.decay_u_um,
    })
}

#[cfg(test)]
mod tests {
    use fibernet_analysis::displacement::DisplacementZone;

    use super::*;
    use crate::codec::columns::unknown_notes;

    fn sample() -> SheetAnalysis {
        SheetAnalysis {
            id: "s".into(),
            aspect_ratio: 4.0,
            separation_um: None,
            r0_um: 7.5,
            mu_pa: 430.0,
            mu_source: "shear ensemble".into(),
            contraction: vec![0.1, 0.2],
            displacement_zone: (0..2)
                .map(|k| DisplacementZone {
                    equivalent_radius_over_r0: 1.0 + k as f64,
                    la_extent_over_r0: 2.0,
                    sa_extent_over_r0: f64::NAN,
                    connected_la_over_r0: 3.0,
                    connected_sa_over_r0: 1.5,
                    joins_cells: k == 1,
                })
                .collect(),
            decay_r_over_r0: vec![1.25, 1.5],
            decay_u_um: vec![2.0, 1.0],
        }
    }

    #[test]
    fn a_sheet_comes_back_from_its_columns_and_from_version_2_json() {
        assert!(unknown_notes::<Sheet>(&NOTES, &[]).unwrap().is_empty());
        let a = sample();
        let t = write(&a).unwrap();
        assert!(t.get_dataset("displacement_joins_cells").is_some());
        let back = read(&t, "s").unwrap();
        assert_eq!(
            serde_json::to_string(&back).unwrap(),
            serde_json::to_string(&a).unwrap()
        );
        assert!(back.displacement_zone[0].sa_extent_over_r0.is_nan());
        // JSON has no NaN: version 2 files held finite values only.
        let mut finite = a.clone();
        for z in &mut finite.displacement_zone {
            z.sa_extent_over_r0 = 2.5;
        }
        let mut v2 = Tree::default();
        v2.attr(
            V2_JSON,
            crate::tree::vstr(serde_json::to_string(&finite).unwrap()),
        );
        let old = read(&v2, "s").unwrap();
        assert_eq!(old.mu_source, a.mu_source);
        assert_eq!(old.displacement_zone.len(), 2);
        let mut short = t.clone();
        short.attrs.retain(|(n, _)| n != "mu_pa");
        let e = read(&short, "s").unwrap_err().to_string();
        assert!(e.contains("mu_pa"), "{e}");
    }
}
