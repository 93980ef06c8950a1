//! The rheology claims of the paper (Appendix A and B, Figures 8 and 9, the
//! 50 J/m^3 of Sec. 3.1) against this run's shear ensembles and fiber.

use super::format::{fmt_opt, fmt_spread, sig};
use super::{claim, Claim, Expect};
use fibernet_core::scene::Kind;

use crate::calibration::{CalibrationMap, CalibrationPoint, FEW_100_MPA};
use crate::ensemble::Spread;
use crate::file::FileAnalysis;
use crate::rheology::{CurveSummary, RheologyGroup};

/// A knee of a curve summary.
type KneeOf = fn(&CurveSummary) -> Option<f64>;
/// The per-seed spread of a knee of an ensemble.
type SpreadOf = fn(&RheologyGroup) -> &Spread;

/// The ensembles that differ only by concentration: those sharing the
/// fiber length, radius and modulus of the 3 mg/ml group (or of the first),
/// one per concentration, sorted.
pub fn concentration_series(groups: &[RheologyGroup]) -> Vec<&RheologyGroup> {
    let Some(reference) = groups
        .iter()
        .find(|g| g.network.concentration_mg_ml == Some(3.0))
        .or(groups.first())
    else {
        return Vec::new();
    };
    let same = |g: &RheologyGroup| {
        let (a, b) = (&g.network, &reference.network);
        a.concentration_mg_ml.is_some()
            && a.fiber_length_um == b.fiber_length_um
            && a.radius_um == b.radius_um
            && a.young_modulus_pa == b.young_modulus_pa
            && a.width_um == b.width_um
    };
    let mut out: Vec<&RheologyGroup> = Vec::new();
    for g in groups.iter().filter(|g| same(g)) {
        if !out
            .iter()
            .any(|o| o.network.concentration_mg_ml == g.network.concentration_mg_ml)
        {
            out.push(g);
        }
    }
    out
}

fn at_3(groups: &[RheologyGroup]) -> Option<&RheologyGroup> {
    concentration_series(groups)
        .into_iter()
        .find(|g| g.network.concentration_mg_ml == Some(3.0))
}

fn to_pct(v: Option<f64>) -> Option<f64> {
    v.map(|x| 100.0 * x)
}

/// A knee in words: the value, "from the first step" (stretching dominates
/// at the first strain measured) or "not reached by 50 %".
fn knee_words(k: Option<f64>, s: &CurveSummary, sweep_max: f64) -> String {
    match k {
        Some(x) => format!("{} %", sig(100.0 * x, 2)),
        None if s.stretch_dominated_from_start => "from the first step".into(),
        None => format!("not reached by {} %", sig(100.0 * sweep_max, 2)),
    }
}

fn spread_pct(sp: &Spread) -> Spread {
    Spread {
        mean: 100.0 * sp.mean,
        std: 100.0 * sp.std,
        min: 100.0 * sp.min,
        max: 100.0 * sp.max,
        ..*sp
    }
}

/// The knee claims at 3 mg/ml, one per definition.
fn knee_claims(groups: &[RheologyGroup]) -> Vec<Claim> {
    let defs: [(&str, KneeOf, SpreadOf); 2] = [
        (
            "Knee at 3 mg/ml, energy definition (total stretching overtakes bending, E_R = 1)",
            |s| s.knee_energy_strain,
            |g| &g.knee_energy,
        ),
        (
            "Knee at 3 mg/ml, stiffening definition (tangent modulus reaches 2 G0)",
            |s| s.knee_modulus_strain,
            |g| &g.knee_modulus,
        ),
    ];
    defs.iter()
        .map(|&(what, pick, spread_of)| {
            let c = claim(what, "App. B, Fig. 9b", "~10 % strain", Expect::About(10.0));
            let Some(g) = at_3(groups) else {
                return c.missing("no 3 mg/ml shear ensemble");
            };
            let k = pick(&g.pooled);
            let max = g.strain.last().copied().unwrap_or(f64::NAN);
            let text = format!(
                "{} (mean curve); {}",
                knee_words(k, &g.pooled, max),
                fmt_spread(spread_of(g), "%", "a knee")
            );
            c.answer_seeds(to_pct(k), spread_pct(spread_of(g)), text)
        })
        .collect()
}

fn w10_claim(groups: &[RheologyGroup]) -> Claim {
    let c = claim(
        "Nominal strain energy density of a square sample in simple shear at 10 % strain (3 mg/ml)",
        "Sec. 3.1, footnote 1",
        "~50 J/m^3",
        Expect::About(50.0),
    );
    let Some(g) = at_3(groups) else {
        return c.missing("no 3 mg/ml shear ensemble");
    };
    let text = format!(
        "{} (mean over seeds); {}; fiber E = {} MPa (W at fixed geometry scales with E)",
        fmt_opt(g.pooled.w10, "J/m^3", "none"),
        fmt_spread(&g.w10_j_m3, "J/m^3", "a value"),
        sig(g.network.young_modulus_pa / 1e6, 3)
    );
    c.answer_seeds(g.pooled.w10, g.w10_j_m3, text)
}

/// A knee for ordering: below the sweep when stretching dominates from
/// the start, beyond it when there is no crossing.
fn ordered_knee(k: Option<f64>, s: &CurveSummary) -> f64 {
    match k {
        Some(v) => v,
        None if s.stretch_dominated_from_start => 0.0,
        None => f64::INFINITY,
    }
}

fn trend_claims(groups: &[RheologyGroup]) -> Vec<Claim> {
    let series = concentration_series(groups);
    let conc = |g: &RheologyGroup| g.network.concentration_mg_ml.unwrap_or(f64::NAN);
    let names: Vec<String> = series.iter().map(|g| format!("{}", conc(g))).collect();
    let enough = series.len() >= 2;
    let mut out = Vec::new();
    let c = claim(
        "The gel stiffens with concentration: G0 rises from 2 to 5 mg/ml",
        "App. A, Fig. 8",
        "holds",
        Expect::Holds,
    );
    out.push(if !enough {
        c.missing("fewer than two concentrations")
    } else {
        let g0: Vec<f64> = series.iter().map(|g| g.pooled.g0).collect();
        let holds = g0.windows(2).all(|w| w[1] > w[0]);
        let text = format!(
            "G0 {} Pa at {} mg/ml (mean curves of {} seeds); affine bound {} Pa",
            g0.iter().map(|&v| sig(v, 2)).collect::<Vec<_>>().join(", "),
            names.join(", "),
            series
                .iter()
                .map(|g| g.ids.len().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            series
                .iter()
                .map(|g| sig(g.network.affine_modulus_pa(), 2))
                .collect::<Vec<_>>()
                .join(", ")
        );
        c.answer(Some(if holds { 1.0 } else { 0.0 }), text)
    });
    let defs: [(&str, KneeOf); 2] = [
        ("energy", |s| s.knee_energy_strain),
        ("stiffening", |s| s.knee_modulus_strain),
    ];
    for (what, pick) in defs {
        let c = claim(
            &format!("The knee falls with concentration ({what} definition)"),
            "App. A, Fig. 8",
            "holds",
            Expect::Holds,
        );
        out.push(if !enough {
            c.missing("fewer than two concentrations")
        } else {
            let k: Vec<f64> = series
                .iter()
                .map(|g| ordered_knee(pick(&g.pooled), &g.pooled))
                .collect();
            let holds = k.windows(2).all(|w| w[1] <= w[0]) && k.first() > k.last();
            let words: Vec<String> = series
                .iter()
                .map(|g| {
                    let max = g.strain.last().copied().unwrap_or(f64::NAN);
                    knee_words(pick(&g.pooled), &g.pooled, max)
                })
                .collect();
            let text = format!(
                "knee {} at {} mg/ml (mean curves)",
                words.join("; "),
                names.join(", ")
            );
            c.answer(Some(if holds { 1.0 } else { 0.0 }), text)
        });
    }
    out
}

/// App. B, Fig. 9a, at the network's own fiber length (that of the 3 mg/ml
/// shear ensemble): the paper does not give its fiber's length, and the
/// knee scales as `r / L`, so the claim is read where the network is; the
/// other lengths of the run show the `r / L` law beside it.
fn fiber_claim(fa: &FileAnalysis) -> Claim {
    let c = claim(
        "One fiber of the network's length, top moved sideways: stretching overtakes bending at this strain",
        "App. B, Fig. 9a",
        "~10 %",
        Expect::About(10.0),
    );
    if fa.fibers.is_empty() {
        return c.missing("no fiber scene");
    }
    let Some(l) = at_3(&fa.rheology).map(|g| g.network.fiber_length_um) else {
        return c.missing("no 3 mg/ml shear ensemble to give the network's fiber length");
    };
    let Some(f) = fa
        .fibers
        .iter()
        .find(|f| (f.length_um - l).abs() < 1e-9 * l)
    else {
        return c.missing(&format!("no fiber of the network's length, {l} um"));
    };
    let words = |f: &crate::fiber::FiberAnalysis| {
        let max = f.strain.last().copied().unwrap_or(f64::NAN);
        knee_words(f.summary.knee_energy_strain, &f.summary, max)
    };
    let mut others: Vec<_> = fa.fibers.iter().filter(|o| o.length_um != l).collect();
    others.sort_by(|a, b| a.length_um.total_cmp(&b.length_um));
    let law = |f: &crate::fiber::FiberAnalysis| format!("{} %", sig(100.0 * f.knee_estimate, 2));
    let text = format!(
        "{} at L = {} um, the network's fiber length (small-strain estimate sqrt(25/3) r / L = {}){}",
        words(f),
        sig(l, 2),
        law(f),
        if others.is_empty() {
            String::new()
        } else {
            format!(
                "; the knee scales as r / L: {}",
                others
                    .iter()
                    .map(|o| format!("{} at {} um (estimate {})", words(o), sig(o.length_um, 2), law(o)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    c.answer(to_pct(f.summary.knee_energy_strain), text)
}

fn point_words(p: &CalibrationPoint) -> String {
    format!(
        "L/l_c {}, kappa {:.1e} (knees {} and {})",
        p.length_over_spacing,
        p.kappa,
        fmt_opt(
            p.knee_energy.is_finite().then_some(p.knee_energy),
            "%",
            "none"
        ),
        fmt_opt(
            p.knee_modulus.is_finite().then_some(p.knee_modulus),
            "%",
            "none"
        ),
    )
}

const NO_MAP: &str =
    "no calibration map in this file (`fibernet reproduce --sweep data/sweeps/calibration.toml`)";

fn calibration_claims(map: Option<&CalibrationMap>) -> Vec<Claim> {
    let mut out = Vec::new();
    for (modulus, what) in [(false, "energy"), (true, "stiffening")] {
        let c = claim(
            &format!("Calibration map: networks (L/l_c, kappa) whose {what} knee is ~10 %"),
            "App. B, Fig. 9b; this model's map",
            "knee ~10 %",
            Expect::Holds,
        );
        out.push(match map {
            None => c.missing(NO_MAP),
            Some(m) => {
                let hits = m.matching(modulus);
                let n: usize = m.points.iter().flatten().flatten().count();
                let text = if hits.is_empty() {
                    format!("none of the {n} points")
                } else {
                    format!(
                        "{} of {n} points: {}",
                        hits.len(),
                        hits.iter()
                            .map(|p| format!(
                                "{}, E for 50 J/m^3 {} MPa",
                                point_words(p),
                                sig(p.young_for_paper_w10_pa() / 1e6, 2)
                            ))
                            .collect::<Vec<_>>()
                            .join("; ")
                    )
                };
                c.answer(Some(if hits.is_empty() { 0.0 } else { 1.0 }), text)
            }
        });
    }
    let c = claim(
        "Fiber modulus that gives W(10 %) = 50 J/m^3 at 3 mg/ml, at the map's point closest to the knee",
        "Sec. 2 (collagen fibers: a few 100 MPa)",
        "100 MPa - 1 GPa",
        Expect::Holds,
    );
    out.push(match map.and_then(|m| m.best()) {
        None => c.missing(NO_MAP),
        Some(p) => {
            let e = p.young_for_paper_w10_pa();
            let holds = e >= FEW_100_MPA.0 && e <= FEW_100_MPA.1;
            let text = format!(
                "{} MPa at {}; at 3 mg/ml that network has r = {:.3} um, L = {:.1} um, l_c = {:.2} um",
                sig(e / 1e6, 2),
                point_words(p),
                p.radius_3mg_um(),
                p.length_3mg_um(),
                p.spacing_3mg_um()
            );
            c.answer(Some(if holds { 1.0 } else { 0.0 }), text)
        }
    });
    out
}

/// Every rheology claim.
pub fn claims(fa: &FileAnalysis) -> Vec<Claim> {
    let groups = &fa.rheology;
    let ids = |gs: &[&RheologyGroup]| -> Vec<String> {
        gs.iter().flat_map(|g| g.ids.iter().cloned()).collect()
    };
    let at3 = super::path_of_ids(fa, &ids(&at_3(groups).into_iter().collect::<Vec<_>>()));
    let series = super::path_of_ids(fa, &ids(&concentration_series(groups)));
    let all = super::path_of_ids(fa, &ids(&groups.iter().collect::<Vec<_>>()));
    let mut out: Vec<Claim> = knee_claims(groups)
        .into_iter()
        .zip(["knee_energy", "knee_stiffening"])
        .map(|(c, key)| c.on_path(at3.clone()).keyed(key))
        .collect();
    out.push(w10_claim(groups).on_path(at3.clone()));
    out.extend(
        trend_claims(groups)
            .into_iter()
            .map(|c| c.on_path(series.clone())),
    );
    out.push(fiber_claim(fa).on_path(super::path_of_kind(fa, Kind::Fiber)));
    out.extend(
        calibration_claims(fa.calibration.as_ref())
            .into_iter()
            .map(|c| c.on_path(all.clone())),
    );
    out
}
