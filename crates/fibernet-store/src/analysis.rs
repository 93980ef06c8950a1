//! The stored analysis: `/scenes/<id>/analysis` of every analysed scene and
//! `/phase_diagrams`, written by `fibernet analyze` and read back by `plot`
//! and `reproduce` (so figures never recompute the measures). Every group,
//! dataset and attribute, with its shape and unit: docs/file-layout.md,
//! "The analysis" and "The phase diagrams". The diagrams are pure functions
//! of the scene analyses: reading a file back assembles them again from the
//! stored scene analyses.

use std::path::Path;

use hdf5_pure::AttrValue;

use fibernet_analysis::analysis::{Options, SceneAnalysis};
use fibernet_analysis::displacement::DisplacementZone;
use fibernet_analysis::ensemble::Spread;
use fibernet_analysis::fiber::FiberAnalysis;
use fibernet_analysis::file::{FileAnalysis, Parts, SceneEntry, Use};
use fibernet_analysis::network_box::BoxAnalysis;
use fibernet_analysis::orientation::Orientation;
use fibernet_analysis::phase::{SingleCellPhase, TwoCellPhase};
use fibernet_analysis::rheology::{CurveSummary, RheologyGroup};
use fibernet_analysis::rings::Ring;
use fibernet_analysis::zone::Zone;
use fibernet_core::scene::cells::{ASPECT_RATIO, CONTRACTION, R0, SEPARATION};
use fibernet_core::scene::SEED;

use crate::error::StoreError;
use crate::file::ResultFile;
use crate::keys::*;
use crate::record::attr_str;
use crate::sweepfile::SweepFile;
use crate::tree::{vstr, Data, Tree};

/// Attribute: which analysis the group holds (`cell`, `box`, `fiber` or `sheet`).
const ANALYSIS_KIND: &str = "analysis_kind";
/// The analysis kind of network boxes.
const BOX: &str = "box";
/// The analysis kind of single fibers.
const FIBER_ANALYSIS: &str = "fiber";
/// The analysis kind of neo-Hookean sheets.
const SHEET_ANALYSIS: &str = "sheet";
/// Attribute: the whole sheet analysis as JSON (read back by `plot`).
const SHEET_JSON: &str = "analysis_json";
/// The group of shear ensembles under `/phase_diagrams`.
pub const RHEOLOGY: &str = "rheology";
const RING_WIDTH: &str = "ring_width_um";
/// Attribute: long semi-axis of the cell, um.
const A_UM: &str = "semi_axis_a_um";
/// Attribute: short semi-axis of the cell, um.
const B_UM: &str = "semi_axis_b_um";
const PROFILES: [&str; 3] = ["la", "sa", "la_cone"];

fn nan(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

fn profile_datasets(t: &mut Tree, prefix: &str, steps: &[Vec<Ring>], sed: &[Vec<f64>]) {
    let s = steps.len() as u64;
    let r = steps.first().map(|p| p.len()).unwrap_or(0) as u64;
    let first = steps.first().cloned().unwrap_or_default();
    t.dataset(
        &format!("{prefix}_r_inner"),
        Data::F64(first.iter().map(|x| x.r_inner).collect()),
        vec![r],
    )
    .attr(UNITS, vstr("um"));
    t.dataset(
        &format!("{prefix}_r_outer"),
        Data::F64(first.iter().map(|x| x.r_outer).collect()),
        vec![r],
    )
    .attr(UNITS, vstr("um"));
    let flat =
        |f: &dyn Fn(&Ring) -> f64| Data::F64(steps.iter().flat_map(|p| p.iter().map(f)).collect());
    t.dataset(&format!("{prefix}_er"), flat(&|x| x.ratio()), vec![s, r])
        .attr(
            DEFINITION,
            vstr("sum E_stretch / sum E_bend per ring; NaN: a ring without elements"),
        );
    t.dataset(
        &format!("{prefix}_er_median"),
        flat(&|x| x.median),
        vec![s, r],
    )
    .attr(
        DEFINITION,
        vstr("median of per-element ratios; NaN: a ring without elements"),
    );
    t.dataset(&format!("{prefix}_er_mean"), flat(&|x| x.mean), vec![s, r])
        .attr(
            DEFINITION,
            vstr("mean of per-element ratios (the paper's wording); NaN: a ring without elements"),
        );
    t.dataset(
        &format!("{prefix}_stretch"),
        flat(&|x| x.stretch),
        vec![s, r],
    )
    .attr(UNITS, vstr("pN um"));
    t.dataset(&format!("{prefix}_bend"), flat(&|x| x.bend), vec![s, r])
        .attr(UNITS, vstr("pN um"));
    t.dataset(&format!("{prefix}_total"), flat(&|x| x.total), vec![s, r])
        .attr(UNITS, vstr("pN um"))
        .attr(
            DEFINITION,
            vstr("stretch + bend + shear energy of the ring"),
        );
    t.dataset(
        &format!("{prefix}_count"),
        Data::U32(
            steps
                .iter()
                .flat_map(|p| p.iter().map(|x| x.count as u32))
                .collect(),
        ),
        vec![s, r],
    );
    t.dataset(
        &format!("{prefix}_sed"),
        Data::F64(sed.iter().flatten().copied().collect()),
        vec![s, r],
    )
    .attr(UNITS, vstr("J/m^3"))
    .attr(
        DEFINITION,
        vstr("ring energy / (sector area outside the cell x h_ref); NaN: no area, or not computed (la_cone)"),
    );
}

fn series<'a>(t: &'a mut Tree, name: &str, v: Vec<f64>) -> &'a mut crate::tree::Dataset {
    let n = v.len() as u64;
    t.dataset(name, Data::F64(v), vec![n])
}

/// The `analysis` group of one cell scene.
pub fn scene_tree(a: &SceneAnalysis, o: &Options) -> Tree {
    let mut t = Tree::default();
    let s = a.contraction.len() as u64;
    t.attr(ANALYSIS_KIND, vstr("cell"))
        .attr(RING_WIDTH, AttrValue::F64(o.rings.width_um))
        .attr(R0, AttrValue::F64(a.r0_um))
        .attr(ASPECT_RATIO, AttrValue::F64(a.aspect_ratio))
        .attr(SEED, AttrValue::I64(a.seed as i64))
        .attr(SEPARATION, AttrValue::F64(nan(a.separation_um)))
        .attr(A_UM, AttrValue::F64(a.semi_axes_um[0]))
        .attr(B_UM, AttrValue::F64(a.semi_axes_um[1]));
    t.dataset(CONTRACTION, Data::F64(a.contraction.clone()), vec![s]);
    profile_datasets(&mut t, "la", &a.la, &a.sed_la);
    profile_datasets(&mut t, "sa", &a.sa, &a.sed_sa);
    let cone_sed: Vec<Vec<f64>> = a.la_cone.iter().map(|p| vec![f64::NAN; p.len()]).collect();
    profile_datasets(&mut t, "la_cone", &a.la_cone, &cone_sed);
    for (name, z) in [
        ("la", &a.zone_la),
        ("sa", &a.zone_sa),
        ("la_cone", &a.zone_la_cone),
    ] {
        series(
            &mut t,
            &format!("zone_{name}_r_over_r0"),
            z.iter().map(|z| nan(z.map(|z| z.r_over_r0))).collect(),
        )
        .attr(
            "none",
            vstr("NaN: the first ring is not stretching dominated"),
        );
        series(
            &mut t,
            &format!("zone_{name}_from_surface_um"),
            z.iter()
                .map(|z| nan(z.map(|z| z.from_surface_um)))
                .collect(),
        )
        .attr(UNITS, vstr("um"))
        .attr(
            "none",
            vstr("NaN: the first ring is not stretching dominated"),
        );
        t.dataset(
            &format!("zone_{name}_rings"),
            Data::U32(z.iter().map(|z| z.map_or(0, |z| z.rings as u32)).collect()),
            vec![s],
        );
    }
    if !a.orientation.is_empty() {
        let (li, si) = &a.orientation_initial;
        t.attr("s_la_initial", AttrValue::F64(li.s))
            .attr("s_sa_initial", AttrValue::F64(si.s))
            .attr("aligned_la_initial", AttrValue::F64(li.aligned_fraction))
            .attr("aligned_sa_initial", AttrValue::F64(si.aligned_fraction));
        let o = &a.orientation;
        series(&mut t, "s_la", o.iter().map(|(l, _)| l.s).collect());
        series(&mut t, "s_sa", o.iter().map(|(_, x)| x.s).collect());
        series(&mut t, "ds_la", o.iter().map(|(l, _)| l.s - li.s).collect());
        series(&mut t, "ds_sa", o.iter().map(|(_, x)| x.s - si.s).collect());
        series(
            &mut t,
            "aligned_la",
            o.iter().map(|(l, _)| l.aligned_fraction).collect(),
        );
        series(
            &mut t,
            "aligned_sa",
            o.iter().map(|(_, x)| x.aligned_fraction).collect(),
        );
        let hist = |f: &dyn Fn(&(Orientation, Orientation)) -> Vec<f64>| {
            Data::F64(o.iter().flat_map(f).collect())
        };
        t.dataset(
            "histogram_la",
            hist(&|(l, _)| l.histogram.clone()),
            vec![s, 18],
        )
        .attr(
            "bins",
            vstr("theta from the long axis, 10 degree bins over [0, 180)"),
        );
        t.dataset(
            "histogram_sa",
            hist(&|(_, x)| x.histogram.clone()),
            vec![s, 18],
        );
        t.dataset(
            "histogram_la_initial",
            Data::F64(li.histogram.clone()),
            vec![18],
        );
        t.dataset(
            "histogram_sa_initial",
            Data::F64(si.histogram.clone()),
            vec![18],
        );
    }
    if !a.displacement_zone.is_empty() {
        let dz = &a.displacement_zone;
        series(
            &mut t,
            "displacement_zone_r_over_r0",
            dz.iter().map(|z| z.equivalent_radius_over_r0).collect(),
        )
        .attr(
            DEFINITION,
            vstr("sqrt(area with |u| > 1 um, cell excluded / pi) / r0"),
        );
        series(
            &mut t,
            "displacement_la_extent_r_over_r0",
            dz.iter().map(|z| z.la_extent_over_r0).collect(),
        );
        series(
            &mut t,
            "displacement_sa_extent_r_over_r0",
            dz.iter().map(|z| z.sa_extent_over_r0).collect(),
        );
        series(
            &mut t,
            "displacement_connected_la_r_over_r0",
            dz.iter().map(|z| z.connected_la_over_r0).collect(),
        )
        .attr(
            DEFINITION,
            vstr("extent along LA of the connected |u| > 1 um region touching the cell: farthest pixel centre from the centre over r0"),
        );
        series(
            &mut t,
            "displacement_connected_sa_r_over_r0",
            dz.iter().map(|z| z.connected_sa_over_r0).collect(),
        );
        t.dataset(
            "displacement_joins_cells",
            Data::U32(dz.iter().map(|z| u32::from(z.joins_cells)).collect()),
            vec![s],
        )
        .attr(
            DEFINITION,
            vstr("two cells: 1 when the connected |u| > 1 um region of the first cell reaches the second"),
        );
    }
    if a.limit_points.len() == a.contraction.len() && s > 0 {
        t.dataset(
            LIMIT_POINTS_CROSSED,
            Data::U32(a.limit_points.iter().map(|&n| n as u32).collect()),
            vec![s],
        )
        .attr(
            DEFINITION,
            vstr("limit points the solver's path crossed in the step (the step's stats/limit_points)"),
        );
    }
    if let Some(strip) = &a.strip {
        let bins = strip.first().map(|b| b.len()).unwrap_or(0) as u64;
        t.attr(
            "critical_contraction",
            AttrValue::F64(nan(a.critical_contraction)),
        );
        let col = |f: &dyn Fn(&(f64, f64, usize)) -> f64| {
            Data::F64(strip.iter().flat_map(|b| b.iter().map(f)).collect())
        };
        t.dataset(
            "strip_er",
            col(&|&(st, be, n)| if n > 0 { st / be } else { f64::NAN }),
            vec![s, bins],
        )
        .attr(
            DEFINITION,
            vstr("E_R of the 2 um bins of the 2 um strip joining the cells; NaN: a bin without elements"),
        );
        t.dataset("strip_stretch", col(&|b| b.0), vec![s, bins])
            .attr(UNITS, vstr("pN um"));
        t.dataset("strip_bend", col(&|b| b.1), vec![s, bins])
            .attr(UNITS, vstr("pN um"));
        t.dataset(
            "strip_count",
            Data::U32(
                strip
                    .iter()
                    .flat_map(|b| b.iter().map(|x| x.2 as u32))
                    .collect(),
            ),
            vec![s, bins],
        );
    }
    t
}

/// The `analysis` group of an analysis given as named per-step series
/// (network boxes: [`BoxAnalysis::to_series`]).
pub fn series_tree(kind: &str, columns: &[fibernet_core::record::Series]) -> Tree {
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
fn summary_attrs(t: &mut Tree, s: &CurveSummary, unit: &str) {
    let o = |v: Option<f64>| AttrValue::F64(nan(v));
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
pub fn phase_tree(fa: &FileAnalysis) -> Tree {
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
    table_tree(t.group(TABLE), &fa.table);
    t.attr(
        ANALYSIS_OPTIONS,
        vstr(serde_json::to_string(&fa.options).unwrap_or_default()),
    );
    t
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

const TABLE: &str = "scenes";

fn table_tree(g: &mut Tree, rows: &[SceneEntry]) {
    let n = rows.len() as u64;
    let strs = |f: &dyn Fn(&SceneEntry) -> String| Data::Str(rows.iter().map(f).collect());
    let f64s = |f: &dyn Fn(&SceneEntry) -> f64| Data::F64(rows.iter().map(f).collect());
    let u32s =
        |f: &dyn Fn(&SceneEntry) -> usize| Data::U32(rows.iter().map(|r| f(r) as u32).collect());
    g.attr(
        DEFINITION,
        vstr("every scene of the file and how the analysis used it: pooled, truncated (its converged steps pooled) or excluded (reason)"),
    );
    g.dataset("id", strs(&|r| r.id.clone()), vec![n]);
    g.dataset(KIND, strs(&|r| r.kind.clone()), vec![n]);
    g.dataset(ASPECT_RATIO, f64s(&|r| r.aspect_ratio), vec![n])
        .attr(DEFINITION, vstr("of the cells; NaN: a kind without cells"));
    g.dataset(SEPARATION, f64s(&|r| r.separation_um), vec![n])
        .attr(
            DEFINITION,
            vstr("centre separation of two cells, um; NaN: one cell or none"),
        );
    g.dataset(SEED, u32s(&|r| r.seed as usize), vec![n]);
    g.dataset("steps_stored", u32s(&|r| r.steps.0), vec![n]);
    g.dataset("steps_requested", u32s(&|r| r.steps.1), vec![n]);
    g.dataset("last_load", f64s(&|r| r.last_load), vec![n]);
    g.dataset("saddle_steps", u32s(&|r| r.saddle_steps), vec![n]);
    g.dataset(LIMIT_POINTS_CROSSED, u32s(&|r| r.limit_points), vec![n]);
    g.dataset("boundary_share", f64s(&|r| r.boundary_share), vec![n])
        .attr(
            DEFINITION,
            vstr("largest share of the strain energy within one fiber length of the edge over the steps; NaN: not measured for this kind"),
        );
    g.dataset("wall_time_s", f64s(&|r| r.wall_time_s), vec![n])
        .attr(UNITS, vstr("s"));
    g.dataset("use", strs(&|r| r.used.label().to_string()), vec![n]);
    g.dataset(
        "reason",
        strs(&|r| match &r.used {
            Use::Excluded(why) => why.clone(),
            _ => String::new(),
        }),
        vec![n],
    );
}

fn read_table(f: &ResultFile) -> Result<Vec<SceneEntry>, StoreError> {
    let g = format!("{PHASE_DIAGRAMS}/{TABLE}");
    if !f.exists(&g) {
        return Ok(Vec::new());
    }
    let strs = |n: &str| f.strings(&format!("{g}/{n}"));
    let f64s = |n: &str| f.f64s(&format!("{g}/{n}")).map(|x| x.0);
    let u32s = |n: &str| f.u32s(&format!("{g}/{n}")).map(|x| x.0);
    let (id, kind, usage, reason) = (strs("id")?, strs(KIND)?, strs("use")?, strs("reason")?);
    let (ar, sep, last, share, wall) = (
        f64s(ASPECT_RATIO)?,
        f64s(SEPARATION)?,
        f64s("last_load")?,
        f64s("boundary_share")?,
        f64s("wall_time_s")?,
    );
    let (seed, stored, requested, saddles) = (
        u32s(SEED)?,
        u32s("steps_stored")?,
        u32s("steps_requested")?,
        u32s("saddle_steps")?,
    );
    // Files analysed before the defined path have no limit-point column.
    let crossed = if f.exists(&format!("{g}/{LIMIT_POINTS_CROSSED}")) {
        u32s(LIMIT_POINTS_CROSSED)?
    } else {
        vec![0; id.len()]
    };
    Ok((0..id.len())
        .map(|k| SceneEntry {
            id: id[k].clone(),
            kind: kind[k].clone(),
            aspect_ratio: ar[k],
            separation_um: sep[k],
            seed: seed[k] as u64,
            steps: (stored[k] as usize, requested[k] as usize),
            last_load: last[k],
            saddle_steps: saddles[k] as usize,
            limit_points: crossed[k] as usize,
            boundary_share: share[k],
            wall_time_s: wall[k],
            used: match usage[k].as_str() {
                "pooled" => Use::Pooled,
                "truncated" => Use::Truncated,
                _ => Use::Excluded(reason[k].clone()),
            },
        })
        .collect())
}

/// The analysis of a sheet: its `|u| > 1 um` zone per step and the decay
/// of `|u|` at the last step, with the whole analysis as JSON.
fn sheet_tree(a: &fibernet_analysis::sheet::SheetAnalysis) -> Tree {
    use fibernet_core::record::Series;
    let col = |name: &str, unit: &str, doc: &str, values: Vec<f64>| Series {
        name: name.into(),
        unit: unit.into(),
        doc: doc.into(),
        values,
    };
    let z = &a.displacement_zone;
    let mut t = series_tree(
        SHEET_ANALYSIS,
        &[
            col(
                "contraction",
                "",
                "contraction per step",
                a.contraction.clone(),
            ),
            col(
                "displacement_connected_la_r_over_r0",
                "",
                "extent along LA of the connected |u| > 1 um region touching the cell, r / r0",
                z.iter().map(|z| z.connected_la_over_r0).collect(),
            ),
            col(
                "displacement_connected_sa_r_over_r0",
                "",
                "the same along SA",
                z.iter().map(|z| z.connected_sa_over_r0).collect(),
            ),
            col(
                "displacement_joins_cells",
                "",
                "1: the first cell's connected region reaches the second",
                z.iter()
                    .map(|z| f64::from(u8::from(z.joins_cells)))
                    .collect(),
            ),
        ],
    );
    let d = series(&mut t, "decay_r_over_r0", a.decay_r_over_r0.clone());
    d.attr(
        DEFINITION,
        vstr("bin centres, distance from the first cell's centre over r0 (last step)"),
    );
    let d = series(&mut t, "decay_u_um", a.decay_u_um.clone());
    d.attr(UNITS, vstr("um")).attr(
        DEFINITION,
        vstr("mean |u| of the nodes in each bin (last step)"),
    );
    t.attr(
        SHEET_JSON,
        vstr(serde_json::to_string(a).expect("serialises")),
    );
    t
}

/// Store `fa` in the file at `path`, replacing what a previous analysis
/// stored (so running it twice gives the same contents).
pub fn store(path: &Path, fa: &FileAnalysis) -> Result<(), StoreError> {
    let mut f = SweepFile::open(path)?;
    for a in &fa.scenes {
        f.replace_group(
            &format!("{SCENES}/{}/{ANALYSIS}", a.id),
            &scene_tree(a, &fa.options),
        )?;
    }
    for b in &fa.boxes {
        let mut t = series_tree(BOX, &b.to_series());
        summary_attrs(&mut t, &b.summary, "pa");
        f.replace_group(&format!("{SCENES}/{}/{ANALYSIS}", b.id), &t)?;
    }
    for a in &fa.fibers {
        let mut t = series_tree(FIBER_ANALYSIS, &a.to_series());
        summary_attrs(&mut t, &a.summary, "pn");
        t.attr("knee_estimate", AttrValue::F64(a.knee_estimate));
        f.replace_group(&format!("{SCENES}/{}/{ANALYSIS}", a.id), &t)?;
    }
    for a in &fa.sheets {
        f.replace_group(&format!("{SCENES}/{}/{ANALYSIS}", a.id), &sheet_tree(a))?;
    }
    for e in fa
        .table
        .iter()
        .filter(|e| matches!(e.used, Use::Excluded(_)))
    {
        f.remove_group(&format!("{SCENES}/{}/{ANALYSIS}", e.id))?;
    }
    f.replace_group(PHASE_DIAGRAMS, &phase_tree(fa))?;
    Ok(())
}

fn rows<T: Clone>(v: Vec<T>, width: usize) -> Vec<Vec<T>> {
    if width == 0 {
        return Vec::new();
    }
    v.chunks(width).map(<[T]>::to_vec).collect()
}

/// Ring profiles per step and the SED of their rings per step.
type Profiles = (Vec<Vec<Ring>>, Vec<Vec<f64>>);

fn read_profiles(f: &ResultFile, g: &str, p: &str) -> Result<Profiles, StoreError> {
    let get = |n: &str| f.f64s(&format!("{g}/{p}_{n}"));
    let (ri, _) = get("r_inner")?;
    let (ro, _) = get("r_outer")?;
    let r = ri.len();
    let (stretch, _) = get("stretch")?;
    let (bend, _) = get("bend")?;
    let (total, _) = get("total")?;
    let (median, _) = get("er_median")?;
    let (mean, _) = get("er_mean")?;
    let (sed, _) = get("sed")?;
    let (count, _) = f.u32s(&format!("{g}/{p}_count"))?;
    let s = stretch.len().checked_div(r).unwrap_or(0);
    let profiles = (0..s)
        .map(|k| {
            (0..r)
                .map(|j| {
                    let i = k * r + j;
                    Ring {
                        r_inner: ri[j],
                        r_outer: ro[j],
                        stretch: stretch[i],
                        bend: bend[i],
                        total: total[i],
                        median: median[i],
                        mean: mean[i],
                        count: count[i] as usize,
                    }
                })
                .collect()
        })
        .collect();
    Ok((profiles, rows(sed, r)))
}

fn read_zones(f: &ResultFile, g: &str, p: &str) -> Result<Vec<Option<Zone>>, StoreError> {
    let (r, _) = f.f64s(&format!("{g}/zone_{p}_r_over_r0"))?;
    let (d, _) = f.f64s(&format!("{g}/zone_{p}_from_surface_um"))?;
    let (n, _) = f.u32s(&format!("{g}/zone_{p}_rings"))?;
    Ok((0..r.len())
        .map(|k| {
            (n[k] > 0).then_some(Zone {
                from_surface_um: d[k],
                r_over_r0: r[k],
                rings: n[k] as usize,
            })
        })
        .collect())
}

fn opt(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Read the stored analysis of cell scene `id`.
fn read_scene_analysis(f: &ResultFile, id: &str) -> Result<SceneAnalysis, StoreError> {
    let g = format!("{SCENES}/{id}/{ANALYSIS}");
    let a = f.attrs(&g)?;
    let num = |k: &str| a.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
    let (contraction, _) = f.f64s(&format!("{g}/{CONTRACTION}"))?;
    let s = contraction.len();
    let (la, sed_la) = read_profiles(f, &g, PROFILES[0])?;
    let (sa, sed_sa) = read_profiles(f, &g, PROFILES[1])?;
    let (la_cone, _) = read_profiles(f, &g, PROFILES[2])?;
    let mut orientation = Vec::new();
    let mut orientation_initial = (empty_orientation(), empty_orientation());
    if f.exists(&format!("{g}/s_la")) {
        let get = |n: &str| f.f64s(&format!("{g}/{n}")).map(|x| x.0);
        let (sl, ss, al, asa) = (
            get("s_la")?,
            get("s_sa")?,
            get("aligned_la")?,
            get("aligned_sa")?,
        );
        let (hl, hs) = (
            rows(get("histogram_la")?, 18),
            rows(get("histogram_sa")?, 18),
        );
        orientation = (0..s)
            .map(|k| {
                (
                    Orientation {
                        s: sl[k],
                        aligned_fraction: al[k],
                        histogram: hl[k].clone(),
                    },
                    Orientation {
                        s: ss[k],
                        aligned_fraction: asa[k],
                        histogram: hs[k].clone(),
                    },
                )
            })
            .collect();
        orientation_initial = (
            Orientation {
                s: num("s_la_initial"),
                aligned_fraction: num("aligned_la_initial"),
                histogram: get("histogram_la_initial")?,
            },
            Orientation {
                s: num("s_sa_initial"),
                aligned_fraction: num("aligned_sa_initial"),
                histogram: get("histogram_sa_initial")?,
            },
        );
    }
    let mut displacement_zone = Vec::new();
    if f.exists(&format!("{g}/displacement_zone_r_over_r0")) {
        let get = |n: &str| f.f64s(&format!("{g}/{n}")).map(|x| x.0);
        let (e, l, sa_) = (
            get("displacement_zone_r_over_r0")?,
            get("displacement_la_extent_r_over_r0")?,
            get("displacement_sa_extent_r_over_r0")?,
        );
        let (cl, cs) = (
            get("displacement_connected_la_r_over_r0")?,
            get("displacement_connected_sa_r_over_r0")?,
        );
        let (joins, _) = f.u32s(&format!("{g}/displacement_joins_cells"))?;
        displacement_zone = (0..s)
            .map(|k| DisplacementZone {
                equivalent_radius_over_r0: e[k],
                la_extent_over_r0: l[k],
                sa_extent_over_r0: sa_[k],
                connected_la_over_r0: cl[k],
                connected_sa_over_r0: cs[k],
                joins_cells: joins[k] != 0,
            })
            .collect();
    }
    let strip = if f.exists(&format!("{g}/strip_stretch")) {
        let (st, shape) = f.f64s(&format!("{g}/strip_stretch"))?;
        let (be, _) = f.f64s(&format!("{g}/strip_bend"))?;
        let (n, _) = f.u32s(&format!("{g}/strip_count"))?;
        let bins = shape.get(1).copied().unwrap_or(0) as usize;
        Some(
            (0..s)
                .map(|k| {
                    (0..bins)
                        .map(|j| {
                            let i = k * bins + j;
                            (st[i], be[i], n[i] as usize)
                        })
                        .collect()
                })
                .collect(),
        )
    } else {
        None
    };
    Ok(SceneAnalysis {
        id: id.to_string(),
        aspect_ratio: num(ASPECT_RATIO),
        seed: a.get(SEED).and_then(|v| v.as_i64()).unwrap_or(0) as u64,
        separation_um: opt(num(SEPARATION)),
        r0_um: num(R0),
        semi_axes_um: [num(A_UM), num(B_UM)],
        zone_la: read_zones(f, &g, PROFILES[0])?,
        zone_sa: read_zones(f, &g, PROFILES[1])?,
        zone_la_cone: read_zones(f, &g, PROFILES[2])?,
        contraction,
        la,
        sa,
        la_cone,
        sed_la,
        sed_sa,
        orientation_initial,
        orientation,
        displacement_zone,
        critical_contraction: strip
            .as_ref()
            .and_then(|_| opt(num("critical_contraction"))),
        strip,
        limit_points: if f.exists(&format!("{g}/{LIMIT_POINTS_CROSSED}")) {
            let (n, _) = f.u32s(&format!("{g}/{LIMIT_POINTS_CROSSED}"))?;
            n.into_iter().map(|x| x as usize).collect()
        } else {
            Vec::new()
        },
    })
}

fn empty_orientation() -> Orientation {
    Orientation {
        s: f64::NAN,
        aligned_fraction: f64::NAN,
        histogram: Vec::new(),
    }
}

/// Read an analysis stored as named series.
fn read_series(f: &ResultFile, g: &str) -> Result<Vec<fibernet_core::record::Series>, StoreError> {
    f.datasets(g)?
        .into_iter()
        .map(|name| {
            let path = format!("{g}/{name}");
            let a = f.attrs(&path)?;
            Ok(fibernet_core::record::Series {
                unit: attr_str(&a, UNITS).unwrap_or_default(),
                doc: attr_str(&a, DEFINITION).unwrap_or_default(),
                values: f.f64s(&path)?.0,
                name,
            })
        })
        .collect()
}

/// Read back what `analyze` stored in the file at `path` (the phase
/// diagrams assembled again from the stored scene analyses). Fails when the
/// file has not been analysed.
pub fn read(path: &Path) -> Result<FileAnalysis, StoreError> {
    let f = ResultFile::open(path)?;
    if !f.exists(PHASE_DIAGRAMS) {
        return Err(StoreError::NotAResultFile {
            path: path.display().to_string(),
            reason: "it holds no analysis: run `fibernet analyze` on it first".into(),
        });
    }
    let mut parts = Parts::default();
    // The options the analysis ran with (files from before they were
    // stored: the defaults, with each scene's ring width below).
    let stored_options = f
        .attrs(PHASE_DIAGRAMS)
        .ok()
        .and_then(|a| attr_str(&a, ANALYSIS_OPTIONS))
        .and_then(|j| serde_json::from_str::<Options>(&j).ok());
    let mut options = stored_options.unwrap_or_default();
    let table = read_table(&f)?;
    let lacks = |id: &str, what: &str| StoreError::Layout {
        path: path.display().to_string(),
        scene: id.to_string(),
        reason: format!("its {what} analysis lacks a column"),
    };
    for e in table.iter().filter(|e| !matches!(e.used, Use::Excluded(_))) {
        let id = e.id.clone();
        let g = format!("{SCENES}/{id}/{ANALYSIS}");
        if !f.exists(&g) {
            continue;
        }
        let a = f.attrs(&g)?;
        match attr_str(&a, ANALYSIS_KIND).as_deref() {
            Some("cell") => {
                if stored_options.is_none() {
                    if let Some(w) = a.get(RING_WIDTH).and_then(|v| v.as_f64()) {
                        options.rings.width_um = w;
                    }
                }
                parts.scenes.push(read_scene_analysis(&f, &id)?);
            }
            Some(BOX) => {
                let rec = f.record(&id, false)?;
                let cols = read_series(&f, &g)?;
                let b = BoxAnalysis::from_series(&rec, &cols).ok_or_else(|| lacks(&id, "box"))?;
                parts.boxes.push(b);
            }
            Some(SHEET_ANALYSIS) => {
                let json = attr_str(&a, SHEET_JSON).ok_or_else(|| lacks(&id, "sheet"))?;
                let s = serde_json::from_str(&json).map_err(|_| lacks(&id, "sheet"))?;
                parts.sheets.push(s);
            }
            Some(FIBER_ANALYSIS) => {
                let rec = f.record(&id, false)?;
                let cols = read_series(&f, &g)?;
                let b =
                    FiberAnalysis::from_series(&rec, &cols).ok_or_else(|| lacks(&id, "fiber"))?;
                parts.fibers.push(b);
            }
            other => {
                return Err(StoreError::Layout {
                    path: path.display().to_string(),
                    scene: id.clone(),
                    reason: match other {
                        Some(k) => format!(
                            "its analysis has `{ANALYSIS_KIND}` {k:?}: must be cell, {BOX}, {SHEET_ANALYSIS} or {FIBER_ANALYSIS}"
                        ),
                        None => format!("its analysis has no attribute `{ANALYSIS_KIND}`"),
                    },
                })
            }
        }
    }
    Ok(FileAnalysis::assemble(options, parts, table))
}
