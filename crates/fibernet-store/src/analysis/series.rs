//! Analyses stored as named per-step series, each with its unit and
//! definition (network boxes and single fibers: `to_series` and
//! `from_series` of their analyses), and the fitted summary of a curve as
//! attributes beside them.

use hdf5_pure::AttrValue;

use fibernet_analysis::rheology::CurveSummary;
use fibernet_core::record::Series;

use super::ANALYSIS_KIND;
use crate::error::StoreError;
use crate::file::ResultFile;
use crate::keys::{DEFINITION, UNITS};
use crate::record::attr_str;
use crate::tree::{vstr, Data, Tree};

/// A one-dimensional dataset of `v`.
pub(super) fn series<'a>(t: &'a mut Tree, name: &str, v: Vec<f64>) -> &'a mut crate::tree::Dataset {
    let n = v.len() as u64;
    t.dataset(name, Data::F64(v), vec![n])
}

/// The `analysis` group of an analysis given as named per-step series
/// (network boxes: [`BoxAnalysis::to_series`]).
pub(super) fn series_tree(kind: &str, columns: &[Series]) -> Tree {
    let mut t = Tree::default();
    t.attr(ANALYSIS_KIND, vstr(kind));
    for c in columns {
        let d = series(&mut t, &c.name, c.values.clone());
        if !c.unit.is_empty() {
            d.attr(UNITS, vstr(c.unit.clone()));
        }
        if !c.doc.is_empty() {
            d.attr(DEFINITION, vstr(c.doc.clone()));
        }
    }
    t
}

/// The summary of a curve as attributes; `unit` names the modulus (`pa`
/// for boxes, `pn` for fibers).
pub(super) fn summary_attrs(t: &mut Tree, s: &CurveSummary, unit: &str) {
    let o = |v: Option<f64>| AttrValue::F64(v.unwrap_or(f64::NAN));
    t.attr(&format!("g0_{unit}"), AttrValue::F64(s.g0))
        .attr("g0_fit_max_strain", AttrValue::F64(s.g0_fit_max_strain))
        .attr("g0_fit_steps", AttrValue::I64(s.g0_fit_steps as i64))
        .attr("knee_energy_strain", o(s.knee_energy_strain))
        .attr(
            "stretch_dominated_from_start",
            AttrValue::I64(s.stretch_dominated_from_start as i64),
        )
        .attr("knee_modulus_strain", o(s.knee_modulus_strain))
        .attr(
            if unit == "pa" {
                "w10_j_m3"
            } else {
                "w10_pn_um"
            },
            o(s.w10),
        );
    let b = s.bilinear;
    t.attr("bilinear_knee_strain", o(b.map(|b| b.knee_strain)))
        .attr(
            &format!("bilinear_slope_initial_{unit}"),
            o(b.map(|b| b.slope_initial)),
        )
        .attr(
            &format!("bilinear_slope_late_{unit}"),
            o(b.map(|b| b.slope_late)),
        );
}

/// Read an analysis stored as named series.
pub(super) fn read_series(f: &ResultFile, g: &str) -> Result<Vec<Series>, StoreError> {
    f.datasets(g)?
        .into_iter()
        .map(|name| {
            let path = format!("{g}/{name}");
            let a = f.attrs(&path)?;
            Ok(Series {
                unit: attr_str(&a, UNITS).unwrap_or_default(),
                doc: attr_str(&a, DEFINITION).unwrap_or_default(),
                values: f.f64s(&path)?.0,
                name,
            })
        })
        .collect()
}
