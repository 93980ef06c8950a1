//! The claims of the cell scenes: zones of influence, the onset around a
//! circular cell, bending along SA, the critical contraction of pairs,
//! alignment, the displacement zone, the first-ring SED, and the
//! neo-Hookean sheet's displacement claims.

use fibernet_core::scene::Kind;

use super::format::{fmt_opt, fmt_spread, pct, per_seed, sig};
use super::{at_step, claim, path_at, path_of_kind, rheology, Claim, Expect};
use crate::analysis::SceneAnalysis;
use crate::ensemble::{pool_rings, spread, zone_ensemble, zone_of, Profile, Spread};
use crate::file::FileAnalysis;
use crate::orientation::Orientation;

/// The single cells of aspect ratio `ar`, in seed order.
fn members(scenes: &[SceneAnalysis], ar: f64) -> Vec<&SceneAnalysis> {
    let mut m: Vec<&SceneAnalysis> = scenes
        .iter()
        .filter(|s| s.separation_um.is_none() && (s.aspect_ratio - ar).abs() < 1e-9)
        .collect();
    m.sort_by_key(|s| s.seed);
    m
}

/// The step of `c` within 0.03 of `eps`, if any.
fn step_near(c: &[f64], eps: f64) -> Option<usize> {
    (0..c.len())
        .min_by(|&a, &b| (c[a] - eps).abs().total_cmp(&(c[b] - eps).abs()))
        .filter(|&k| (c[k] - eps).abs() < 0.0301)
}

/// The longest contraction list of the members (truncated scenes are shorter).
fn longest(m: &[&SceneAnalysis]) -> Vec<f64> {
    m.iter()
        .max_by_key(|s| s.contraction.len())
        .map(|s| s.contraction.clone())
        .unwrap_or_default()
}

fn zone_claim(scenes: &[SceneAnalysis], ar: f64, eps: f64, c: Claim, which: Profile) -> Claim {
    let m = members(scenes, ar);
    let Some(k) = step_near(&longest(&m), eps) else {
        return c.missing(&format!("no AR {ar} scene at {:.0} %", 100.0 * eps));
    };
    let (z, sp) = zone_of(&m, k, which);
    let pooled = z.map(|z| z.r_over_r0);
    let per: Vec<Option<f64>> = m
        .iter()
        .filter(|s| s.contraction.len() > k)
        .map(|s| {
            let rings = match which {
                Profile::La => &s.la[k],
                Profile::Sa => &s.sa[k],
                Profile::LaCone => &s.la_cone[k],
            };
            crate::zone::zone(rings, s.r0_um).map(|z| z.r_over_r0)
        })
        .collect();
    let r0 = |x: f64| format!("{} r0", sig(x, 2));
    let text = format!(
        "{} at {} (rings pooled over the seeds: {})",
        per_seed(&per, &r0, "no zone", "r0", "a zone"),
        pct(longest(&m)[k]),
        fmt_opt(pooled, "r0", "no zone")
    );
    c.answer_per_seed(every_seed(&sp), per, text)
        .on_path(path_at(&at_step(&m, k)))
}

/// The headline number of an ensemble: the mean over the seeds when every
/// seed has a value, else none (the text gives the seeds).
fn every_seed(sp: &Spread) -> Option<f64> {
    (sp.n > 0 && sp.n_none == 0).then_some(sp.mean)
}

/// The claims of the paper, answered by this run.
pub fn claims(fa: &FileAnalysis) -> Vec<Claim> {
    let scenes = &fa.scenes;
    let mut out = vec![
        zone_claim(
            scenes,
            1.0,
            0.5,
            claim(
                "Zone of influence of a circular cell (AR 1) at 50 % contraction, along LA",
                "Sec. 3.2, Fig. 4a",
                "~2.5 r0",
                Expect::About(2.5),
            ),
            Profile::La,
        ),
        zone_claim(
            scenes,
            16.0,
            0.5,
            claim(
                "Zone of influence of a spindle cell (AR 16) at 50 % contraction, along LA",
                "Sec. 3.2, Fig. 4b",
                "~10 r0",
                Expect::About(10.0),
            ),
            Profile::La,
        ),
        zone_claim(
            scenes,
            16.0,
            0.5,
            claim(
                "The same AR 16 zone with rings from the surface in the tip cone (an option of this model)",
                "Sec. 3.2, Fig. 4b",
                "~10 r0",
                Expect::About(10.0),
            ),
            Profile::LaCone,
        ),
    ];
    for (c, key) in out
        .iter_mut()
        .zip(["zone_ar1", "zone_ar16", "zone_ar16_cone"])
    {
        c.key = key.into();
    }
    out.push(onset_claim(scenes).keyed("onset_ar1"));
    out.push(sa_bending_claim(scenes).keyed("sa_bending"));
    for (ar, paper) in [(16.0, 0.10), (1.0, 0.80)] {
        out.push(critical_claim(fa, ar, paper).keyed(&format!("critical_ar{ar}")));
    }
    for la in [true, false] {
        out.push(alignment_claim(scenes, la).keyed(if la { "ds_la" } else { "ds_sa" }));
    }
    for la in [true, false] {
        out.push(aligned_fraction_claim(scenes, la));
    }
    out.push(displacement_claim(scenes));
    out.push(two_cell_displacement_claim(scenes));
    for (ar, la, paper) in [
        (1.0, true, 40.0),
        (4.0, true, 300.0),
        (4.0, false, 40.0),
        (16.0, true, 400.0),
        (16.0, false, 30.0),
    ] {
        let key = format!("sed_ar{ar}_{}", if la { "la" } else { "sa" });
        out.push(sed_claim(scenes, ar, la, paper).keyed(&key));
    }
    let sheet_path = path_of_kind(fa, Kind::NeoHookean);
    out.extend(
        continuum_claims(&fa.sheets)
            .into_iter()
            .map(|c| c.on_path(sheet_path.clone())),
    );
    out.extend(rheology::claims(fa));
    out
}

fn onset_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "A circular cell stays bending dominated up to this contraction",
        "Sec. 3.2, Fig. 5",
        "~35 %",
        Expect::About(0.35),
    );
    let m = members(scenes, 1.0);
    if m.is_empty() {
        return c.missing("no AR 1 scene");
    }
    let axis = longest(&m);
    let onset = (0..axis.len())
        .find(|&k| zone_ensemble(&m, k, true).0.is_some())
        .map(|k| axis[k]);
    let per: Vec<Option<f64>> = m
        .iter()
        .map(|s| {
            s.zone_la
                .iter()
                .position(|z| z.is_some())
                .map(|k| s.contraction[k])
        })
        .collect();
    let last = axis.last().copied().unwrap_or(f64::NAN);
    let first = axis.first().copied().unwrap_or(f64::NAN);
    let sp = spread(&per);
    let word = |x: f64| {
        if x == first {
            format!("from the first step ({})", pct(x))
        } else {
            pct(x)
        }
    };
    let not_reached = format!("not reached by {}", pct(last));
    let text = format!(
        "first stretching-dominated ring at the surface, {} (rings pooled over the seeds: {})",
        per_seed(&per, &word, &not_reached, "%", "an onset"),
        onset.map_or(not_reached.clone(), word)
    );
    c.answer_per_seed(every_seed(&sp), per, text)
        .on_path(path_at(&at_step(&m, axis.len().saturating_sub(1))))
}

/// Fig. 4d: along SA the deformation is entirely bending dominated at 50 %:
/// every SA ring of every aspect ratio has E_R < 1, judged per seed (each
/// seed's own rings; the seeds' verdicts combine as for any ensemble) with
/// the pooled profile's largest ring beside it.
fn sa_bending_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "Along SA the deformation is entirely bending dominated at 50 % contraction (every SA ring E_R < 1, every aspect ratio)",
        "Sec. 3.2, Fig. 4d",
        "holds",
        Expect::Holds,
    );
    let worst_of = |rings: &[crate::rings::Ring]| {
        rings
            .iter()
            .enumerate()
            .filter(|(_, r)| r.count > 0)
            .map(|(j, r)| (r.ratio(), j))
            .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a })
    };
    let ars = super::single_aspect_ratios(scenes);
    let mut parts = Vec::new();
    let mut used = Vec::new();
    // Per seed (scene order within each aspect ratio): 1 when every SA ring
    // of that seed is below 1 at every aspect ratio it has.
    let mut per: Vec<(u64, bool)> = Vec::new();
    for ar in ars {
        let m = members(scenes, ar);
        let Some(k) = step_near(&longest(&m), 0.5) else {
            continue;
        };
        used.extend(at_step(&m, k));
        let with: Vec<_> = m.iter().filter(|s| s.sa.len() > k).collect();
        let profiles: Vec<_> = with.iter().map(|s| s.sa[k].as_slice()).collect();
        let (worst, at) = worst_of(&pool_rings(&profiles));
        let seeds_worst: Vec<f64> = profiles.iter().map(|p| worst_of(p).0).collect();
        for (s, w) in with.iter().zip(&seeds_worst) {
            match per.iter_mut().find(|(seed, _)| *seed == s.seed) {
                Some((_, ok)) => *ok &= *w < 1.0,
                None => per.push((s.seed, *w < 1.0)),
            }
        }
        parts.push(format!(
            "AR {ar}: largest SA ring E_R per seed {} (pooled {}, ring {})",
            seeds_worst
                .iter()
                .map(|&w| sig(w, 2))
                .collect::<Vec<_>>()
                .join(", "),
            sig(worst, 2),
            at + 1
        ));
    }
    if parts.is_empty() {
        return c.missing("no single-cell scene at 50 %");
    }
    let values: Vec<Option<f64>> = per
        .iter()
        .map(|(_, ok)| Some(if *ok { 1.0 } else { 0.0 }))
        .collect();
    let holding = per.iter().filter(|(_, ok)| *ok).count();
    let head = match (holding, per.len()) {
        (h, n) if h == n => "holds in every seed".to_string(),
        (0, _) => "holds in no seed".to_string(),
        (h, n) => format!("holds in {h} of {n} seeds"),
    };
    let value = (holding == per.len()).then_some(1.0).or(Some(0.0));
    c.answer_per_seed(value, values, format!("{head}: {}", parts.join("; ")))
        .on_path(path_at(&used))
}

fn critical_claim(fa: &FileAnalysis, ar: f64, paper: f64) -> Claim {
    let c = claim(
        &format!("Critical contraction for two AR {ar} cells 50 um apart"),
        "Sec. 3.3, Fig. 6e",
        &format!("~{}", pct(paper)),
        Expect::About(paper),
    );
    let Some(t) = &fa.two else {
        return c.missing("no two-cell scene");
    };
    let i = t.aspect_ratios.iter().position(|&a| (a - ar).abs() < 1e-9);
    let j = t
        .separations_um
        .iter()
        .position(|&d| (d - 50.0).abs() < 1e-9);
    let (Some(i), Some(j)) = (i, j) else {
        return c.missing(&format!("no AR {ar} pair 50 um apart"));
    };
    let pooled = Some(t.critical[i][j]).filter(|x| x.is_finite());
    let sp = t.spread[i][j];
    let not_reached = format!("no tract by {}", pct(t.max_contraction[i][j]));
    let per: Vec<Option<f64>> = pair_scenes(fa, ar)
        .iter()
        .map(|s| s.critical_contraction)
        .collect();
    let exact = per.len() == sp.n + sp.n_none;
    let seeds_text = if exact {
        per_seed(&per, &pct, &not_reached, "%", "a tract")
    } else {
        fmt_spread(&sp, "%", "a tract")
    };
    let text = format!(
        "{seeds_text} (strip energies pooled over the seeds bin by bin: {}; a pool can join before any single seed does)",
        pooled.map_or(not_reached.clone(), pct)
    );
    let pairs: Vec<_> = pair_scenes(fa, ar)
        .into_iter()
        .map(|s| (s, s.contraction.len().saturating_sub(1)))
        .collect();
    let c = if exact {
        c.answer_per_seed(every_seed(&sp), per, text)
    } else {
        c.answer_seeds(every_seed(&sp), sp, text)
    };
    c.on_path(path_at(&pairs))
}

/// The pairs of AR `ar` 50 um apart that the two-cell diagram pools (a
/// study's base point only).
fn pair_scenes(fa: &FileAnalysis, ar: f64) -> Vec<&SceneAnalysis> {
    let variants = fa.scenes.iter().any(|s| !crate::study::is_base(&s.id));
    let mut pairs: Vec<&SceneAnalysis> = fa
        .scenes
        .iter()
        .filter(|s| {
            (!variants || crate::study::is_base(&s.id))
                && (s.aspect_ratio - ar).abs() < 1e-9
                && s.separation_um.is_some_and(|d| (d - 50.0).abs() < 1e-9)
        })
        .collect();
    pairs.sort_by_key(|s| s.seed);
    pairs
}

/// The AR 16 members at their largest contraction, if it is at least 50 %.
fn spindle_at_large(scenes: &[SceneAnalysis]) -> Result<(Vec<&SceneAnalysis>, usize, f64), String> {
    let m = members(scenes, 16.0);
    let axis = longest(&m);
    match axis.last() {
        None => Err("no AR 16 scene".into()),
        Some(&c) if c < 0.5 => Err(format!("AR 16 scenes reach only {:.0} %", 100.0 * c)),
        Some(&c) => Ok((m, axis.len() - 1, c)),
    }
}

/// The mean over seeds, every seed's value, the contraction and the path.
type SeedChange = (Option<f64>, Vec<Option<f64>>, f64, super::PathOf);

/// The change of an orientation measure of AR 16 from the reference state
/// to its largest contraction (at least 50 %), per seed: `change(initial, final)`
/// of the LA (`la`) or SA sector. The values, their spread and the contraction.
fn spindle_orientation_change(
    scenes: &[SceneAnalysis],
    la: bool,
    change: &dyn Fn(&Orientation, &Orientation) -> f64,
) -> Result<SeedChange, String> {
    let (m, k, eps) = spindle_at_large(scenes)?;
    let vals: Vec<Option<f64>> = m
        .iter()
        .filter(|s| s.orientation.len() > k)
        .map(|s| {
            let (li, si) = &s.orientation_initial;
            let (l, x) = &s.orientation[k];
            Some(if la { change(li, l) } else { change(si, x) })
        })
        .collect();
    let sp = spread(&vals);
    Ok((
        (sp.n > 0).then_some(sp.mean),
        vals,
        eps,
        path_at(&at_step(&m, k)),
    ))
}

fn alignment_claim(scenes: &[SceneAnalysis], la: bool) -> Claim {
    let (axis, paper) = if la { ("LA", 0.10) } else { ("SA", 0.04) };
    let c = claim(
        &format!("Alignment dS along {axis} of a spindle cell (AR 16) at its largest contraction (at least 50 %)"),
        "App. C, Fig. 11b",
        &format!("~{paper} (AR 16, very large contraction)"),
        Expect::About(paper),
    );
    match spindle_orientation_change(scenes, la, &|i, f| f.s - i.s) {
        Err(why) => c.missing(&why),
        Ok((v, vals, eps, path)) => {
            let text = format!(
                "{} (mean over seeds) at {} ({})",
                fmt_opt(v, "", "none"),
                pct(eps),
                per_seed(&vals, &|x| sig(x, 2), "none", "", "a value")
            );
            c.answer_per_seed(v, vals, text).on_path(path)
        }
    }
}

/// App. C: "nearly 5 % of the fibers align along LA ... fraction of fibers
/// aligning to SA is less than 2.5 %": the gain in the length fraction
/// within 5 degrees of the axis, from the reference state to the largest
/// contraction, of AR 16.
fn aligned_fraction_claim(scenes: &[SceneAnalysis], la: bool) -> Claim {
    let (axis, paper, expect) = if la {
        ("LA", "~5 %", Expect::About(0.05))
    } else {
        ("SA", "< 2.5 %", Expect::Below(0.025))
    };
    let c = claim(
        &format!("Fibers newly aligned along {axis} (gain of the length fraction within 5 degrees of the axis), AR 16, largest contraction"),
        "App. C, Fig. 10",
        paper,
        expect,
    );
    match spindle_orientation_change(scenes, la, &|i, f| f.aligned_fraction - i.aligned_fraction) {
        Err(why) => c.missing(&why),
        Ok((v, vals, eps, path)) => {
            let text = format!(
                "{} at {} (mean over seeds; {})",
                fmt_opt(v, "%", "none"),
                pct(eps),
                per_seed(&vals, &pct, "none", "%", "a value")
            );
            c.answer_per_seed(v, vals, text).on_path(path)
        }
    }
}

/// Fig. 7a: the connected `|u| > 1 um` region around a circular cell
/// reaches ~4 r0; the farthest single node above 1 um as a second number.
fn displacement_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "Extent of the connected |u| > 1 um region around a circular cell (AR 1) along LA, at the largest contraction",
        "Sec. 3.4, Fig. 7a",
        "~4 r0",
        Expect::About(4.0),
    );
    let m = members(scenes, 1.0);
    let axis = longest(&m);
    let Some(k) = axis.len().checked_sub(1) else {
        return c.missing("no AR 1 scene");
    };
    let values = |f: &dyn Fn(&crate::displacement::DisplacementZone) -> f64| {
        m.iter()
            .filter_map(|s| s.displacement_zone.get(k))
            .map(|z| Some(f(z)))
            .collect::<Vec<_>>()
    };
    let la_values = values(&|z| z.connected_la_over_r0);
    let (la, sa, far) = (
        spread(&la_values),
        spread(&values(&|z| z.connected_sa_over_r0)),
        spread(&values(&|z| z.la_extent_over_r0.max(z.sa_extent_over_r0))),
    );
    let v = (la.n > 0).then_some(la.mean);
    let text = format!(
        "{} along LA, {} r0 along SA (means over seeds; LA {}); the farthest single node above 1 um at {} r0 (mean over seeds); at {}",
        fmt_opt(v, "r0", "none"),
        sig(sa.mean, 2),
        fmt_spread(&la, "r0", "a region"),
        sig(far.mean, 2),
        pct(axis[k])
    );
    c.answer_per_seed(v, la_values, text)
        .on_path(path_at(&at_step(&m, k)))
}

/// Fig. 7c: the displacement fields of two cells 50 um apart overlap in
/// the network: the connected `|u| > 1 um` region of one cell reaches the
/// other.
fn two_cell_displacement_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "The |u| > 1 um regions of two cells 50 um apart join in the network (every pair at its largest contraction)",
        "Sec. 3.4, Fig. 7c",
        "holds",
        Expect::Holds,
    );
    let pairs: Vec<&SceneAnalysis> = scenes
        .iter()
        .filter(|s| s.separation_um.is_some_and(|d| (d - 50.0).abs() < 1e-9))
        .collect();
    if pairs.is_empty() {
        return c.missing("no pair 50 um apart");
    }
    let joined = pairs
        .iter()
        .filter(|s| s.displacement_zone.last().is_some_and(|z| z.joins_cells))
        .count();
    let holds = joined == pairs.len();
    c.answer(
        Some(if holds { 1.0 } else { 0.0 }),
        format!("{joined} of {} pairs join", pairs.len()),
    )
    .on_path(path_at(
        &pairs
            .iter()
            .map(|&s| (s, s.contraction.len().saturating_sub(1)))
            .collect::<Vec<_>>(),
    ))
}

fn sed_claim(scenes: &[SceneAnalysis], ar: f64, la: bool, paper: f64) -> Claim {
    let c = claim(
        &format!(
            "SED in the first ring at the surface along {}, AR {ar}, 25 % contraction",
            if la { "LA" } else { "SA" }
        ),
        "Sec. 3.1, Fig. 3 j-l",
        &format!("~{paper} J/m^3"),
        Expect::About(paper),
    );
    let m = members(scenes, ar);
    let Some(k) = step_near(&longest(&m), 0.25) else {
        return c.missing(&format!("no AR {ar} scene at 25 %"));
    };
    let vals: Vec<Option<f64>> = m
        .iter()
        .filter(|s| s.contraction.len() > k)
        .map(|s| {
            (if la { &s.sed_la } else { &s.sed_sa })[k]
                .first()
                .copied()
                .filter(|x| x.is_finite())
        })
        .collect();
    let sp = spread(&vals);
    let v = (sp.n > 0).then_some(sp.mean);
    // The path error is the preamble's (measured per tolerance in the
    // path-tolerance study); the domain error is not converged.
    let text = format!(
        "{} (mean over seeds; {}); a near-cell value, its domain error given by the boundary check beside it (with a clamped edge rings 1-3 E_R moved by up to 35 % in a 25 % larger domain; with the far field by up to 7 % from 100 to 180 um: fibernet BENCHMARKS.md); the spread is the seeds'",
        fmt_opt(v, "J/m^3", "none"),
        fmt_spread(&sp, "J/m^3", "a value")
    );
    c.answer_per_seed(v, vals, text)
        .on_path(path_at(&at_step(&m, k)))
}

/// Claims that need scene kinds this report does not run yet.
fn continuum_claims(sheets: &[crate::sheet::SheetAnalysis]) -> Vec<Claim> {
    let single = claim(
        "|u| > 1 um around a circular cell in the neo-Hookean sheet reaches only ~r0",
        "Sec. 3.4, Fig. 7b",
        "~1 r0",
        Expect::About(1.0),
    );
    let circles: Vec<_> = sheets
        .iter()
        .filter(|s| s.aspect_ratio == 1.0 && s.separation_um.is_none())
        .filter(|s| !s.displacement_zone.is_empty())
        .collect();
    let single = if circles.is_empty() {
        single.missing("no neo-Hookean sheet with one circular cell")
    } else {
        let la = spread(
            &circles
                .iter()
                .map(|s| s.displacement_zone.last().map(|z| z.connected_la_over_r0))
                .collect::<Vec<_>>(),
        );
        let sa = spread(
            &circles
                .iter()
                .map(|s| s.displacement_zone.last().map(|z| z.connected_sa_over_r0))
                .collect::<Vec<_>>(),
        );
        let s = circles[0];
        let text = format!(
            "{} r0 along LA, {} r0 along SA at {} ({} sheet{}; mu = {} Pa: {})",
            sig(la.mean, 2),
            sig(sa.mean, 2),
            pct(s.contraction.last().copied().unwrap_or(f64::NAN)),
            circles.len(),
            if circles.len() == 1 { "" } else { "s" },
            sig(s.mu_pa, 3),
            if s.mu_source.is_empty() {
                "source not given"
            } else {
                &s.mu_source
            }
        );
        single.answer(Some(la.mean), text)
    };
    let pair = claim(
        "Two cells 50 um apart in the neo-Hookean sheet: the |u| > 1 um regions stay apart",
        "Sec. 3.4, Fig. 7d",
        "holds",
        Expect::Holds,
    );
    let pairs: Vec<_> = sheets
        .iter()
        .filter(|s| s.separation_um.is_some_and(|d| (d - 50.0).abs() < 1e-9))
        .filter_map(|s| s.displacement_zone.last().map(|z| (s, z.joins_cells)))
        .collect();
    let pair = if pairs.is_empty() {
        pair.missing("no neo-Hookean sheet with two cells 50 um apart")
    } else {
        let joined = pairs.iter().filter(|p| p.1).count();
        let text = format!(
            "{joined} of {} pairs join at their largest contraction ({})",
            pairs.len(),
            pairs
                .iter()
                .map(|(s, j)| format!(
                    "AR {}: {}",
                    s.aspect_ratio,
                    if *j { "joined" } else { "apart" }
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
        pair.answer(Some(if joined == 0 { 1.0 } else { 0.0 }), text)
    };
    vec![single, pair]
}
