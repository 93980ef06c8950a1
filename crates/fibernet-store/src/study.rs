//! The stored atlas of a study: `/study` (written by `fibernet study`).
//!
//! Attributes `name`, `quantities_doc` (JSON list of the quantities'
//! meanings); datasets over variants `V` and quantities `Q`: `label`,
//! `axis`, `value` (V, strings); `quantity` (Q, strings), `paper` (Q, NaN:
//! the paper gives none), `seeds_needed` (Q, NaN: not measurable); `pooled`,
//! `none_as` (V x Q, f64; NaN pooled: "none"), `available` (V x Q, u32:
//! the variant has the scenes), `seed_mean`, `seed_std`, `seed_min`,
//! `seed_max` (V x Q, f64), `seed_n`, `seed_none` (V x Q, u32).

use std::path::Path;

use fibernet_analysis::ensemble::Spread;
use fibernet_analysis::study::{Atlas, AtlasRow, Value, QUANTITIES};

use crate::error::StoreError;
use crate::file::ResultFile;
use crate::keys::DEFINITION;
use crate::record::attr_str;
use crate::sweepfile::SweepFile;
use crate::tree::{vstr, Data, Tree};

/// The group of the atlas.
pub const STUDY: &str = "study";
/// Attribute: the study's name.
const NAME: &str = "name";

fn table(v: usize, q: usize, f: impl Fn(usize, usize) -> f64) -> Data {
    Data::F64(
        (0..v)
            .flat_map(|i| (0..q).map(move |j| (i, j)))
            .map(|(i, j)| f(i, j))
            .collect(),
    )
}

/// One stored number of a value.
type ValueOf = fn(&Value) -> f64;

/// The `/study` group of an atlas.
pub fn atlas_tree(a: &Atlas) -> Tree {
    let mut t = Tree::default();
    let (v, q) = (a.rows.len(), QUANTITIES.len());
    t.attr(NAME, vstr(a.name.clone())).attr(
        "quantities_doc",
        vstr(
            serde_json::to_string(&QUANTITIES.iter().map(|x| x.doc()).collect::<Vec<_>>())
                .expect("strings"),
        ),
    );
    let strings = |f: &dyn Fn(&AtlasRow) -> String| Data::Str(a.rows.iter().map(f).collect());
    t.dataset("label", strings(&|r| r.label.clone()), vec![v as u64]);
    t.dataset("axis", strings(&|r| r.axis.clone()), vec![v as u64]);
    t.dataset("value", strings(&|r| r.value.clone()), vec![v as u64]);
    t.dataset(
        "quantity",
        Data::Str(QUANTITIES.iter().map(|x| x.name().to_string()).collect()),
        vec![q as u64],
    );
    t.dataset(
        "paper",
        Data::F64(
            QUANTITIES
                .iter()
                .map(|x| x.paper().unwrap_or(f64::NAN))
                .collect(),
        ),
        vec![q as u64],
    );
    t.dataset(
        "seeds_needed",
        Data::F64(
            a.seeds_needed
                .iter()
                .map(|n| n.map_or(f64::NAN, |n| n as f64))
                .collect(),
        ),
        vec![q as u64],
    )
    .attr(
        DEFINITION,
        vstr("seeds for a standard error below 20 % of the value at the base point"),
    );
    let shape = vec![v as u64, q as u64];
    let at = |i: usize, j: usize| &a.rows[i].values[j];
    let cols: [(&str, ValueOf); 7] = [
        ("pooled", |x| x.pooled.unwrap_or(f64::NAN)),
        ("none_as", |x| x.none_as),
        ("seed_mean", |x| x.seeds.mean),
        ("seed_std", |x| x.seeds.std),
        ("seed_min", |x| x.seeds.min),
        ("seed_max", |x| x.seeds.max),
        ("available", |x| if x.available { 1.0 } else { 0.0 }),
    ];
    for (name, f) in cols {
        t.dataset(name, table(v, q, |i, j| f(at(i, j))), shape.clone())
            .attr("axes", vstr("variant, quantity"));
    }
    for (name, f) in [
        (
            "seed_n",
            (|x: &Value| x.seeds.n as u32) as fn(&Value) -> u32,
        ),
        ("seed_none", |x: &Value| x.seeds.n_none as u32),
    ] {
        t.dataset(
            name,
            Data::U32(
                (0..v)
                    .flat_map(|i| (0..q).map(move |j| (i, j)))
                    .map(|(i, j)| f(at(i, j)))
                    .collect(),
            ),
            shape.clone(),
        );
    }
    t
}

/// Store the atlas in the file at `path` (replacing a previous one).
pub fn store_atlas(path: &Path, a: &Atlas) -> Result<(), StoreError> {
    let mut f = SweepFile::open(path)?;
    f.replace_group(STUDY, &atlas_tree(a))
}

/// Read the atlas back.
pub fn read_atlas(path: &Path) -> Result<Atlas, StoreError> {
    let f = ResultFile::open(path)?;
    let bad = |reason: &str| StoreError::Layout {
        path: path.display().to_string(),
        scene: STUDY.into(),
        reason: reason.into(),
    };
    if !f.exists(STUDY) {
        return Err(bad("the file holds no study: run `fibernet study` on it"));
    }
    let name = attr_str(&f.attrs(STUDY)?, NAME).unwrap_or_default();
    let g = |n: &str| format!("{STUDY}/{n}");
    let (label, axis, value) = (
        f.strings(&g("label"))?,
        f.strings(&g("axis"))?,
        f.strings(&g("value"))?,
    );
    let q = QUANTITIES.len();
    let read = |n: &str| -> Result<Vec<f64>, StoreError> {
        let (v, _) = f.f64s(&g(n))?;
        if v.len() != label.len() * q {
            return Err(bad(&format!(
                "{n} has {} values for {} variants",
                v.len(),
                label.len()
            )));
        }
        Ok(v)
    };
    let (pooled, none_as, mean, std, min, max, avail) = (
        read("pooled")?,
        read("none_as")?,
        read("seed_mean")?,
        read("seed_std")?,
        read("seed_min")?,
        read("seed_max")?,
        read("available")?,
    );
    let (n, _) = f.u32s(&g("seed_n"))?;
    let (none, _) = f.u32s(&g("seed_none"))?;
    let (needed, _) = f.f64s(&g("seeds_needed"))?;
    let rows = (0..label.len())
        .map(|i| AtlasRow {
            label: label[i].clone(),
            axis: axis[i].clone(),
            value: value[i].clone(),
            values: (0..q)
                .map(|j| {
                    let k = i * q + j;
                    Value {
                        pooled: pooled[k].is_finite().then_some(pooled[k]),
                        available: avail[k] > 0.5,
                        none_as: none_as[k],
                        seeds: Spread {
                            n: n[k] as usize,
                            n_none: none[k] as usize,
                            mean: mean[k],
                            std: std[k],
                            min: min[k],
                            max: max[k],
                        },
                    }
                })
                .collect(),
        })
        .collect();
    Ok(Atlas {
        name,
        rows,
        seeds_needed: needed
            .iter()
            .map(|&x| x.is_finite().then_some(x as usize))
            .collect(),
    })
}
