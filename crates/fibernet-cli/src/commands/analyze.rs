//! `fibernet analyze`: compute the measures of every cell scene of a result
//! file and store them in it (`/scenes/<id>/analysis`, `/phase_diagrams`).
//! Stored groups are replaced, so running it twice gives the same contents.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use fibernet_analysis::analysis::{analyze_scene, Options, SceneAnalysis};
use fibernet_analysis::phase::{self, SingleCellPhase, TwoCellPhase};
use fibernet_analysis::rings::Ring;
use fibernet_sweep::store::read::ResultFile;
use fibernet_sweep::store::sweepfile::SweepFile;
use fibernet_sweep::store::tree::{vstr, Data, Tree};
use hdf5_pure::AttrValue;

use super::load::{cell_scene_ids, load_scene};

/// Arguments of `fibernet analyze`.
#[derive(Args)]
pub struct AnalyzeArgs {
    /// A result file of `run`, `sweep` or `merge`.
    #[arg(value_name = "RESULTS.h5")]
    file: PathBuf,
}

/// Everything `analyze` computes for a file.
pub struct FileAnalysis {
    /// Per complete cell scene.
    pub scenes: Vec<SceneAnalysis>,
    /// Single-cell phase diagram.
    pub single: Option<SingleCellPhase>,
    /// Two-cell phase diagram.
    pub two: Option<TwoCellPhase>,
}

/// Compute the measures of every complete cell scene of `path`.
pub fn compute(path: &Path, quiet: bool) -> Result<FileAnalysis> {
    let f = ResultFile::open(path)?;
    let ids = cell_scene_ids(&f)?;
    let o = Options::default();
    let mut scenes = Vec::new();
    for id in &ids {
        let data = load_scene(&f, id, true).with_context(|| format!("scene {id}"))?;
        if data.energy.is_empty() {
            continue;
        }
        scenes.push(analyze_scene(&data, &o));
        if !quiet {
            eprintln!("analyzed {id}");
        }
    }
    Ok(FileAnalysis {
        single: phase::single_cell(&scenes),
        two: phase::two_cell(&scenes),
        scenes,
    })
}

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
    .attr("units", vstr("um"));
    t.dataset(
        &format!("{prefix}_r_outer"),
        Data::F64(first.iter().map(|x| x.r_outer).collect()),
        vec![r],
    )
    .attr("units", vstr("um"));
    let flat =
        |f: &dyn Fn(&Ring) -> f64| Data::F64(steps.iter().flat_map(|p| p.iter().map(f)).collect());
    t.dataset(&format!("{prefix}_er"), flat(&|x| x.ratio()), vec![s, r])
        .attr("definition", vstr("sum E_stretch / sum E_bend per ring"));
    t.dataset(
        &format!("{prefix}_er_median"),
        flat(&|x| x.median),
        vec![s, r],
    );
    t.dataset(&format!("{prefix}_er_mean"), flat(&|x| x.mean), vec![s, r])
        .attr(
            "definition",
            vstr("mean of per-element ratios (the paper's wording)"),
        );
    t.dataset(
        &format!("{prefix}_stretch"),
        flat(&|x| x.stretch),
        vec![s, r],
    )
    .attr("units", vstr("pN um"));
    t.dataset(&format!("{prefix}_bend"), flat(&|x| x.bend), vec![s, r])
        .attr("units", vstr("pN um"));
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
    .attr("units", vstr("J/m^3"));
}

/// The `analysis` group of one scene.
pub fn scene_tree(a: &SceneAnalysis) -> Tree {
    let mut t = Tree::default();
    let s = a.contraction.len() as u64;
    t.attr("ring_width_um", AttrValue::F64(2.0))
        .attr("r0_um", AttrValue::F64(a.r0_um));
    t.dataset("contraction", Data::F64(a.contraction.clone()), vec![s]);
    profile_datasets(&mut t, "la", &a.la, &a.sed_la);
    profile_datasets(&mut t, "sa", &a.sa, &a.sed_sa);
    let cone_sed: Vec<Vec<f64>> = a.la_cone.iter().map(|p| vec![f64::NAN; p.len()]).collect();
    profile_datasets(&mut t, "la_cone", &a.la_cone, &cone_sed);
    for (name, z) in [
        ("la", &a.zone_la),
        ("sa", &a.zone_sa),
        ("la_cone", &a.zone_la_cone),
    ] {
        t.dataset(
            &format!("zone_{name}_r_over_r0"),
            Data::F64(z.iter().map(|z| nan(z.map(|z| z.r_over_r0))).collect()),
            vec![s],
        )
        .attr(
            "none",
            vstr("NaN: the first ring is not stretching dominated"),
        );
        t.dataset(
            &format!("zone_{name}_from_surface_um"),
            Data::F64(
                z.iter()
                    .map(|z| nan(z.map(|z| z.from_surface_um)))
                    .collect(),
            ),
            vec![s],
        )
        .attr("units", vstr("um"));
    }
    if !a.orientation.is_empty() {
        let (li, si) = &a.orientation_initial;
        t.attr("s_la_initial", AttrValue::F64(li.s))
            .attr("s_sa_initial", AttrValue::F64(si.s));
        t.dataset(
            "ds_la",
            Data::F64(a.orientation.iter().map(|(l, _)| l.s - li.s).collect()),
            vec![s],
        );
        t.dataset(
            "ds_sa",
            Data::F64(a.orientation.iter().map(|(_, x)| x.s - si.s).collect()),
            vec![s],
        );
        t.dataset(
            "aligned_la",
            Data::F64(
                a.orientation
                    .iter()
                    .map(|(l, _)| l.aligned_fraction)
                    .collect(),
            ),
            vec![s],
        );
        t.dataset(
            "aligned_sa",
            Data::F64(
                a.orientation
                    .iter()
                    .map(|(_, x)| x.aligned_fraction)
                    .collect(),
            ),
            vec![s],
        );
        let hist = |f: &dyn Fn(
            &(
                fibernet_analysis::orientation::Orientation,
                fibernet_analysis::orientation::Orientation,
            ),
        ) -> Vec<f64>| { Data::F64(a.orientation.iter().flat_map(f).collect()) };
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
        let dz = &a.displacement_zone;
        t.dataset(
            "displacement_zone_r_over_r0",
            Data::F64(dz.iter().map(|z| z.equivalent_radius_over_r0).collect()),
            vec![s],
        )
        .attr(
            "definition",
            vstr("sqrt(area with |u| > 1 um, cell excluded / pi) / r0"),
        );
        t.dataset(
            "displacement_la_extent_r_over_r0",
            Data::F64(dz.iter().map(|z| z.la_extent_over_r0).collect()),
            vec![s],
        );
        t.dataset(
            "displacement_sa_extent_r_over_r0",
            Data::F64(dz.iter().map(|z| z.sa_extent_over_r0).collect()),
            vec![s],
        );
    }
    if let Some(strip) = &a.strip {
        let bins = strip.first().map(|b| b.len()).unwrap_or(0) as u64;
        t.attr(
            "critical_contraction",
            AttrValue::F64(nan(a.critical_contraction)),
        );
        let er: Vec<f64> = strip
            .iter()
            .flat_map(|b| {
                b.iter()
                    .map(|&(st, be, n)| if n > 0 { st / be } else { f64::NAN })
            })
            .collect();
        t.dataset("strip_er", Data::F64(er), vec![s, bins]).attr(
            "definition",
            vstr("E_R of the 2 um bins of the 2 um strip joining the cells"),
        );
    }
    t
}

/// The `/phase_diagrams` group.
pub fn phase_tree(fa: &FileAnalysis) -> Tree {
    let mut t = Tree::default();
    if let Some(p) = &fa.single {
        let g = t.group("single_cell");
        let (na, nc) = (p.aspect_ratios.len() as u64, p.contraction.len() as u64);
        g.dataset("aspect_ratio", Data::F64(p.aspect_ratios.clone()), vec![na]);
        g.dataset("contraction", Data::F64(p.contraction.clone()), vec![nc]);
        g.dataset("zone_la_r_over_r0", Data::F64(p.zone_la.iter().flatten().copied().collect()), vec![na, nc])
            .attr("axes", vstr("aspect_ratio, contraction"))
            .attr("definition", vstr("zone of influence along LA from ring energies pooled over seeds, r / r0 from the centre; NaN: none"));
        g.dataset(
            "zone_sa_r_over_r0",
            Data::F64(p.zone_sa.iter().flatten().copied().collect()),
            vec![na, nc],
        );
        g.dataset("zone_la_cone_r_over_r0", Data::F64(p.zone_la_cone.iter().flatten().copied().collect()), vec![na, nc])
            .attr("definition", vstr("as zone_la_r_over_r0, with rings by distance from the surface in the tip cone (nearest-surface normal within 45 degrees of LA); (a + distance) / r0"));
        let sp = |f: &dyn Fn(&fibernet_analysis::ensemble::Spread) -> f64| {
            Data::F64(p.spread_la.iter().flatten().map(f).collect())
        };
        g.dataset("seed_zone_la_mean", sp(&|s| s.mean), vec![na, nc]);
        g.dataset("seed_zone_la_min", sp(&|s| s.min), vec![na, nc]);
        g.dataset("seed_zone_la_max", sp(&|s| s.max), vec![na, nc]);
        g.dataset("seed_zone_la_std", sp(&|s| s.std), vec![na, nc]);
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
    }
    if let Some(p) = &fa.two {
        let g = t.group("two_cell");
        let (na, nd) = (p.aspect_ratios.len() as u64, p.separations_um.len() as u64);
        g.dataset("aspect_ratio", Data::F64(p.aspect_ratios.clone()), vec![na]);
        g.dataset(
            "separation_um",
            Data::F64(p.separations_um.clone()),
            vec![nd],
        )
        .attr("units", vstr("um"));
        g.dataset("critical_contraction", Data::F64(p.critical.iter().flatten().copied().collect()), vec![na, nd])
            .attr("axes", vstr("aspect_ratio, separation_um"))
            .attr("definition", vstr("first contraction at which every 2 um bin of the strip joining the cells has E_R > 1, strip energies pooled over seeds; NaN: no tract up to max_contraction"));
        let sp = |f: &dyn Fn(&fibernet_analysis::ensemble::Spread) -> f64| {
            Data::F64(p.spread.iter().flatten().map(f).collect())
        };
        g.dataset("seed_critical_mean", sp(&|s| s.mean), vec![na, nd]);
        g.dataset("seed_critical_min", sp(&|s| s.min), vec![na, nd]);
        g.dataset("seed_critical_max", sp(&|s| s.max), vec![na, nd]);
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
    }
    t
}

/// Store `fa` in `path`, replacing what a previous analysis stored.
pub fn store(path: &Path, fa: &FileAnalysis) -> Result<()> {
    let mut f = SweepFile::open(path)?;
    for a in &fa.scenes {
        f.replace_group(&format!("scenes/{}/analysis", a.id), &scene_tree(a))?;
    }
    f.replace_group("phase_diagrams", &phase_tree(fa))?;
    Ok(())
}

/// Run the command.
pub fn run(args: AnalyzeArgs) -> Result<()> {
    let fa = compute(&args.file, false)?;
    store(&args.file, &fa)?;
    eprintln!(
        "analyzed {} cell scenes of {}: single-cell diagram {}, two-cell diagram {}",
        fa.scenes.len(),
        args.file.display(),
        if fa.single.is_some() {
            "written"
        } else {
            "none"
        },
        if fa.two.is_some() { "written" } else { "none" }
    );
    Ok(())
}
