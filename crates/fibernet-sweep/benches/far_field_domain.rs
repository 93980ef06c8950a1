//! Domain convergence with and without the continuum far field: the same
//! network (generated over one 200 um box and clipped to each domain)
//! around one cell, in square domains of growing size, with its edge
//! clamped and with a far field of shear modulus `mu` (`[far_field]`),
//! contracted to `max` in steps of 5 %. Per domain: the cell pressure at
//! the last step and the ring `E_R` (ratio of sums) of the first three LA
//! and SA rings, with the largest change against the largest domain's
//! values with the same edge (clamped or far field), the LA zone at the
//! last step and a pair's critical contraction; scenes that cannot be built
//! or fail are named in the table with why.
//!
//! Run: `cargo bench -p fibernet-sweep --bench far_field_domain`; narrow or
//! widen it with `FIBERNET_FAR_ARS=1,4,16`, `..._SEEDS=1,2`,
//! `..._DOMAINS=60,100,180`, `..._MU=975`, `..._MAX=0.2`,
//! `FIBERNET_FAR_ELEMENT=tri6` (default: the scene's, tri3),
//! `FIBERNET_FAR_BULK=5700` (the sheet's bulk modulus, Pa: the compressible
//! law; default: the incompressible sheet, `K = 3 mu`),
//! `FIBERNET_FAR_PAIR_UM=50` (two cells this far apart on the x axis),
//! `FIBERNET_FAR_NETWORK=FILE.toml` (the `[network]` and `[material]`
//! tables of another network, with a `generation_box_um` that holds the
//! largest domain; default: 3 mg/ml, 10 um fibers, `n_el = 4`, over 200 um).

use rayon::prelude::*;

use fibernet_analysis::analysis::{analyze_scene, Options};
use fibernet_analysis::SceneData;
use fibernet_core::scene::cells::CELL_PRESSURE;
use fibernet_core::scene::SceneSpec;
use fibernet_sweep::runner::run_scene;

fn list(var: &str, default: &[f64]) -> Vec<f64> {
    std::env::var(var)
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| default.to_vec())
}

fn scene(ar: f64, seed: u64, w: f64, max: f64, mu: Option<f64>) -> SceneSpec {
    let element = std::env::var("FIBERNET_FAR_ELEMENT").unwrap_or_else(|_| "tri3".into());
    let bulk = std::env::var("FIBERNET_FAR_BULK")
        .map(|k| format!("bulk_modulus_pa = {k}\n"))
        .unwrap_or_default();
    let pair = std::env::var("FIBERNET_FAR_PAIR_UM")
        .map(|d| format!("count = 2\nseparation_um = {d}\n"))
        .unwrap_or_default();
    let far = mu.map_or(String::new(), |mu| {
        format!("[far_field]\nmu_pa = {mu}\nelement = \"{element}\"\n{bulk}")
    });
    let network = std::env::var("FIBERNET_FAR_NETWORK").map_or_else(
        |_| {
            "[network]\nconcentration_mg_ml = 3.0\nn_el = 4\ngeneration_box_um = [200.0, 200.0]\n"
                .to_string()
        },
        |path| std::fs::read_to_string(&path).expect("FIBERNET_FAR_NETWORK: a readable file"),
    );
    let mut spec = SceneSpec::from_toml(&format!(
        "[domain]\nwidth_um = {w}\nheight_um = {w}\n{network}\n[cells]\naspect_ratio = {ar}\n{pair}[contraction]\nmax = {max}\nstep = 0.05\n{far}"
    ))
    .expect("a valid scene");
    spec.set_seed(seed).expect("a seeded kind");
    spec
}

struct Outcome {
    pressure: f64,
    /// LA then SA ring E_R of the first three rings at the last step.
    rings: [f64; 6],
    /// The LA zone at the last step, r / r0 (none: 0).
    zone_la: f64,
    /// A pair's critical contraction (none within the run: NaN).
    critical: f64,
    dofs: usize,
    seconds: f64,
}

/// Solve one scene; a scene that cannot be built or fails to converge is
/// named with its reason (the table says so instead of a number).
fn solve(spec: &SceneSpec) -> Result<Outcome, String> {
    let t = std::time::Instant::now();
    let rec = run_scene("far", spec, &mut |_| {}, None).map_err(|e| format!("not built: {e}"))?;
    if let Some(f) = &rec.failure {
        return Err(format!("failed: {f:?}"));
    }
    let data = SceneData::from_record(&rec).expect("a cell scene");
    let a = analyze_scene(&data, &Options::default());
    let (la, sa) = (a.la.last().expect("steps"), a.sa.last().expect("steps"));
    Ok(Outcome {
        pressure: *rec
            .measure(CELL_PRESSURE)
            .and_then(|v| v.last())
            .expect("a pressure"),
        rings: [0.0; 6],
        zone_la: a
            .zone_la
            .last()
            .copied()
            .flatten()
            .map_or(0.0, |z| z.r_over_r0),
        critical: a.critical_contraction.unwrap_or(f64::NAN),
        dofs: rec.n_free,
        seconds: t.elapsed().as_secs_f64(),
    }
    .with_rings(la, sa))
}

impl Outcome {
    fn with_rings(
        mut self,
        la: &[fibernet_analysis::rings::Ring],
        sa: &[fibernet_analysis::rings::Ring],
    ) -> Self {
        for j in 0..3 {
            self.rings[j] = la[j].ratio();
            self.rings[3 + j] = sa[j].ratio();
        }
        self
    }
}

fn main() {
    let ars = list("FIBERNET_FAR_ARS", &[1.0, 4.0, 16.0]);
    let seeds: Vec<u64> = list("FIBERNET_FAR_SEEDS", &[1.0, 2.0])
        .into_iter()
        .map(|s| s as u64)
        .collect();
    let domains = list("FIBERNET_FAR_DOMAINS", &[60.0, 100.0, 180.0]);
    let mu = list("FIBERNET_FAR_MU", &[975.0])[0];
    let max = list("FIBERNET_FAR_MAX", &[0.2])[0];
    let mut jobs = Vec::new();
    for &ar in &ars {
        for &seed in &seeds {
            for &w in &domains {
                for far in [false, true] {
                    jobs.push((ar, seed, w, far));
                }
            }
        }
    }
    jobs.sort_by(|x, y| y.2.total_cmp(&x.2));
    let outcomes: Vec<_> = jobs
        .par_iter()
        .map(|&(ar, seed, w, far)| {
            let spec = scene(ar, seed, w, max, far.then_some(mu));
            ((ar, seed, w as u64, far), solve(&spec))
        })
        .collect();
    let find =
        |k: (f64, u64, u64, bool)| &outcomes.iter().find(|(j, _)| *j == k).expect("solved").1;
    let largest = domains.iter().copied().fold(0.0, f64::max) as u64;
    println!("mu = {mu} Pa, contraction {max}; changes against the {largest} um domain with the same edge");
    println!();
    println!("| AR | seed | domain (um) | edge | DOFs | cell pressure (Pa) | change | LA E_R rings 1-3 | SA E_R rings 1-3 | largest ring change | LA zone (r / r0) | critical contraction | wall (s) |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for &ar in &ars {
        for &seed in &seeds {
            for far in [false, true] {
                let edge = if far { "far field" } else { "clamped" };
                let reference = find((ar, seed, largest, far));
                for &w in &domains {
                    let o = match (find((ar, seed, w as u64, far)), reference) {
                        (Ok(o), Ok(reference)) => (o, reference),
                        (Err(e), _) | (_, Err(e)) => {
                            let whose = if find((ar, seed, w as u64, far)).is_err() {
                                "this scene"
                            } else {
                                "the reference (largest domain)"
                            };
                            println!(
                                "| {ar} | {seed} | {w} | {edge} | {whose}: {} |{}",
                                e.replace('|', "/"),
                                " - |".repeat(8)
                            );
                            continue;
                        }
                    };
                    let (o, reference) = o;
                    let ring_change = (0..6)
                        .map(|j| ((o.rings[j] - reference.rings[j]) / reference.rings[j]).abs())
                        .filter(|x| x.is_finite())
                        .fold(0.0f64, f64::max);
                    let r = |k: usize| {
                        format!(
                            "{:.3} {:.3} {:.3}",
                            o.rings[k],
                            o.rings[k + 1],
                            o.rings[k + 2]
                        )
                    };
                    println!(
                        "| {ar} | {seed} | {w} | {edge} | {} | {:.1} | {:+.1} % | {} | {} | {:.0} % | {:.1} | {:.2} | {:.1} |",
                        o.dofs,
                        o.pressure,
                        100.0 * (o.pressure / reference.pressure - 1.0),
                        r(0),
                        r(3),
                        100.0 * ring_change,
                        o.zone_la,
                        o.critical,
                        o.seconds
                    );
                }
            }
        }
    }
}
