//! `/phase_diagrams`: the assembled diagrams (single cell, two cells, the
//! calibration map, the shear ensembles) and the scene table, written by
//! `analyze` and never read back (reading a file assembles them again from
//! the stored scene analyses). Every dataset with its shape and unit:
//! docs/file-layout.md, "The phase diagrams".

use hdf5_pure::AttrValue;

use fibernet_analysis::ensemble::Spread;
use fibernet_analysis::file::FileAnalysis;
use fibernet_analysis::phase::{SingleCellPhase, TwoCellPhase};
use fibernet_analysis::rheology::RheologyGroup;

use super::series::{series, summary_attrs};
use super::table;
use crate::codec::Error;
use crate::keys::*;
use crate::tree::{vstr, Data, Tree};

/// The group of shear ensembles under `/phase_diagrams`.
pub const RHEOLOGY: &str = "rheology";

fn nan(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

fn spread_attrs(t: &mut Tree, name: &str, s: &Spread) {
    t.attr(&format!("{name}_seed_mean"), AttrValue::F64(s.mean))
        .attr(&format!("{name}_seed_std"), AttrValue::F64(s.std))
        .attr(&format!("{name}_seed_min"), AttrValue::F64(s.min))
        .attr(&format!("{name}_seed_max"), AttrValue::F64(s.max))
        .attr(
            &format!("{name}_seed_none"),
            AttrValue::I64(s.n_none as i64),
        );
}

fn rheology_tree(t: &mut Tree, g: &RheologyGroup) {
    let n = &g.network;
    t.attr("label", vstr(n.label()))
        .attr(
            "concentration_mg_ml",
            AttrValue::F64(nan(n.concentration_mg_ml)),
        )
        .attr("line_density_per_um", AttrValue::F64(n.line_density_per_um))
        .attr("fiber_length_um", AttrValue::F64(n.fiber_length_um))
        .attr("radius_um", AttrValue::F64(n.radius_um))
        .attr("young_modulus_pa", AttrValue::F64(n.young_modulus_pa))
        .attr(
            "crosslink_spacing_um",
            AttrValue::F64(n.crosslink_spacing_um),
        )
        .attr(
            "length_over_spacing",
            AttrValue::F64(n.length_over_spacing()),
        )
        .attr("kappa", AttrValue::F64(n.kappa()))
        .attr("affine_modulus_pa", AttrValue::F64(n.affine_modulus_pa()))
        .attr("members", AttrValue::I64(g.ids.len() as i64))
        .attr("network", vstr(n.key.clone()));
    summary_attrs(t, &g.pooled, "pa");
    spread_attrs(t, "g0_pa", &g.g0_pa);
    spread_attrs(t, "knee_energy_strain", &g.knee_energy);
    spread_attrs(t, "knee_modulus_strain", &g.knee_modulus);
    spread_attrs(t, "w10_j_m3", &g.w10_j_m3);
    series(t, "strain", g.strain.clone());
    let k = g.count.len() as u64;
    t.dataset(
        "count",
        Data::U32(g.count.iter().map(|&c| c as u32).collect()),
        vec![k],
    )
    .attr(DEFINITION, vstr("members that reached the step"));
    series(t, "stress_mean_pa", g.stress_mean_pa.clone()).attr(UNITS, vstr("Pa"));
    series(t, "stress_std_pa", g.stress_std_pa.clone()).attr(UNITS, vstr("Pa"));
    series(
        t,
        "energy_density_mean_j_m3",
        g.energy_density_mean_j_m3.clone(),
    )
    .attr(UNITS, vstr("J/m^3"));
    for (i, name) in ["stretch_share", "bend_share", "shear_share"]
        .iter()
        .enumerate()
    {
        series(t, name, g.shares.iter().map(|s| s[i]).collect()).attr(
            DEFINITION,
            vstr("share of the energy pooled over the members"),
        );
    }
    let m = g.seeds.len() as u64;
    t.dataset(
        "seeds",
        Data::U32(g.seeds.iter().map(|&s| s as u32).collect()),
        vec![m],
    );
    t.dataset("ids", Data::Str(g.ids.clone()), vec![m]);
}

/// A stored map of the calibration: name, unit, meaning, value per point.
type PointMap = (
    &'static str,
    &'static str,
    &'static str,
    fn(&fibernet_analysis::calibration::CalibrationPoint) -> f64,
);

fn calibration_tree(t: &mut Tree, m: &fibernet_analysis::calibration::CalibrationMap) {
    let (nx, ny) = (m.length_over_spacing.len() as u64, m.kappa.len() as u64);
    series(t, "length_over_spacing", m.length_over_spacing.clone());
    series(t, "kappa", m.kappa.clone());
    let maps: [PointMap; 11] = [
        (
            "knee_energy_strain",
            "",
            "stretching overtakes bending (mean curve); NaN: none",
            |p| p.knee_energy,
        ),
        (
            "knee_modulus_strain",
            "",
            "tangent modulus reaches 2 G0 (mean curve); NaN: none",
            |p| p.knee_modulus,
        ),
        ("w10_sim_j_m3", "J/m^3", "W(10 %) as simulated", |p| {
            p.w10_sim_j_m3
        }),
        (
            "w10_3mg_j_m3",
            "J/m^3",
            "W(10 %) of the same network at 3 mg/ml and the simulated E",
            |p| p.w10_3mg_j_m3(),
        ),
        (
            "young_for_50_pa",
            "Pa",
            "fiber modulus giving W(10 %) = 50 J/m^3 at 3 mg/ml",
            |p| p.young_for_paper_w10_pa(),
        ),
        (
            "spacing_3mg_um",
            "um",
            "crosslink spacing at 3 mg/ml",
            |p| p.spacing_3mg_um(),
        ),
        ("radius_3mg_um", "um", "fiber radius at 3 mg/ml", |p| {
            p.radius_3mg_um()
        }),
        ("length_3mg_um", "um", "fiber length at 3 mg/ml", |p| {
            p.length_3mg_um()
        }),
        ("seeds", "", "members of the ensemble", |p| p.seeds as f64),
        (
            "stretch_from_start",
            "",
            "1: stretching dominates from the first step (no energy knee); 0: not",
            |p| f64::from(u8::from(p.stretch_from_start)),
        ),
        ("strain_max", "", "the largest strain of the sweep", |p| {
            p.strain_max
        }),
    ];
    for (name, unit, doc, f) in maps {
        let d = t.dataset(
            name,
            Data::F64(m.values(f).into_iter().flatten().collect()),
            vec![ny, nx],
        );
        d.attr("axes", vstr("kappa, length_over_spacing"))
            .attr(DEFINITION, vstr(doc));
        if !unit.is_empty() {
            d.attr(UNITS, vstr(unit));
        }
    }
}

/// The `/phase_diagrams` group.
pub fn write(fa: &FileAnalysis) -> Result<Tree, Error> {
    let mut t = Tree::default();
    if let Some(p) = &fa.single {
        single_tree(t.group("single_cell"), p);
    }
    if let Some(p) = &fa.two {
        two_tree(t.group("two_cell"), p);
    }
    if let Some(m) = &fa.calibration {
        calibration_tree(t.group("calibration"), m);
    }
    if !fa.rheology.is_empty() {
        let r = t.group(RHEOLOGY);
        for (k, g) in fa.rheology.iter().enumerate() {
            rheology_tree(r.group(&format!("g{k:02}")), g);
        }
    }
    t.groups
        .push((table::TABLE.into(), table::write(&fa.table)?));
    t.attr(
        ANALYSIS_OPTIONS,
        vstr(serde_json::to_string(&fa.options).unwrap_or_default()),
    );
    Ok(t)
}

fn single_tree(g: &mut Tree, p: &SingleCellPhase) {
    let (na, nc) = (p.aspect_ratios.len() as u64, p.contraction.len() as u64);
    g.dataset("aspect_ratio", Data::F64(p.aspect_ratios.clone()), vec![na]);
    g.dataset("contraction", Data::F64(p.contraction.clone()), vec![nc]);
    g.dataset("zone_la_r_over_r0", Data::F64(p.zone_la.iter().flatten().copied().collect()), vec![na, nc])
        .attr("axes", vstr("aspect_ratio, contraction"))
        .attr(DEFINITION, vstr("zone of influence along LA from ring energies pooled over seeds, r / r0 from the centre; NaN: none"));
    g.dataset(
        "zone_sa_r_over_r0",
        Data::F64(p.zone_sa.iter().flatten().copied().collect()),
        vec![na, nc],
    )
    .attr(
        DEFINITION,
        vstr("as zone_la_r_over_r0, along SA; NaN: none"),
    );
    g.dataset("zone_la_cone_r_over_r0", Data::F64(p.zone_la_cone.iter().flatten().copied().collect()), vec![na, nc])
        .attr(DEFINITION, vstr("as zone_la_r_over_r0, with rings by distance from the surface in the tip cone (nearest-surface normal within 45 degrees of LA); (a + distance) / r0; NaN: none"));
    let sp = |f: &dyn Fn(&fibernet_analysis::ensemble::Spread) -> f64| {
        Data::F64(p.spread_la.iter().flatten().map(f).collect())
    };
    for (name, f) in [
        ("seed_zone_la_mean", (|s| s.mean) as fn(&Spread) -> f64),
        ("seed_zone_la_min", |s| s.min),
        ("seed_zone_la_max", |s| s.max),
        ("seed_zone_la_std", |s| s.std),
    ] {
        g.dataset(name, sp(&f), vec![na, nc]).attr(
            DEFINITION,
            vstr("over the seeds with a zone (seed_zone_la_none have none); NaN: no seed has one (std: fewer than two)"),
        );
    }
    g.dataset(
        "seed_zone_la_none",
        Data::U32(
            p.spread_la
                .iter()
                .flatten()
                .map(|s| s.n_none as u32)
                .collect(),
        ),
        vec![na, nc],
    );
    g.dataset(
        "seeds",
        Data::U32(p.seeds.iter().map(|&s| s as u32).collect()),
        vec![na],
    );
    g.dataset(
        "seeds_pooled",
        Data::U32(p.seeds_pooled.iter().flatten().map(|&s| s as u32).collect()),
        vec![na, nc],
    )
    .attr(
        DEFINITION,
        vstr(
            "seeds whose scene reached the contraction (truncated scenes drop out of later steps)",
        ),
    );
}

fn two_tree(g: &mut Tree, p: &TwoCellPhase) {
    let (na, nd) = (p.aspect_ratios.len() as u64, p.separations_um.len() as u64);
    g.dataset("aspect_ratio", Data::F64(p.aspect_ratios.clone()), vec![na]);
    g.dataset(
        "separation_um",
        Data::F64(p.separations_um.clone()),
        vec![nd],
    )
    .attr(UNITS, vstr("um"));
    g.dataset("critical_contraction", Data::F64(p.critical.iter().flatten().copied().collect()), vec![na, nd])
        .attr("axes", vstr("aspect_ratio, separation_um"))
        .attr(DEFINITION, vstr("first contraction at which every 2 um bin of the strip joining the cells has E_R > 1, strip energies pooled over seeds; NaN: no tract up to max_contraction"));
    let sp = |f: &dyn Fn(&fibernet_analysis::ensemble::Spread) -> f64| {
        Data::F64(p.spread.iter().flatten().map(f).collect())
    };
    for (name, f) in [
        ("seed_critical_mean", (|s| s.mean) as fn(&Spread) -> f64),
        ("seed_critical_min", |s| s.min),
        ("seed_critical_max", |s| s.max),
    ] {
        g.dataset(name, sp(&f), vec![na, nd]).attr(
            DEFINITION,
            vstr(
                "over the seeds with a tract (seed_critical_none have none); NaN: no seed has one",
            ),
        );
    }
    g.dataset(
        "seed_critical_none",
        Data::U32(p.spread.iter().flatten().map(|s| s.n_none as u32).collect()),
        vec![na, nd],
    );
    g.dataset(
        "max_contraction",
        Data::F64(p.max_contraction.iter().flatten().copied().collect()),
        vec![na, nd],
    );
    g.dataset(
        "seeds_pooled",
        Data::U32(p.seeds_pooled.iter().flatten().map(|&s| s as u32).collect()),
        vec![na, nd],
    );
}
