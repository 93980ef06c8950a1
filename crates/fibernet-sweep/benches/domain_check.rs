//! The domain-size check: the zone of influence of a cell changes by less
//! than 2 % (or one ring) when the domain grows by 25 %.
//!
//! For each aspect ratio and seed, the scene of the sizing rule of the paper
//! presets (half widths `a + d/2 + m`, `b + m`, `m = 60 um + 3 a`, rounded up
//! to 10 um) and the same scene in a domain 25 % larger in both directions
//! are solved from 0 to 55 % contraction in steps of 5 %. Both networks are
//! generated over the larger box and clipped to their domains, so the inner
//! network is the same and only the domain differs. Per step the LA zone
//! (ring ratio of sums, `r / r0`) of the two is compared.
//!
//! Run: `cargo bench -p fibernet-sweep --bench domain_check` (2 cores: about
//! 20 minutes); `FIBERNET_DOMAIN_CHECK_ARS=1,4` and `..._SEEDS=1` narrow it.

use rayon::prelude::*;

use fibernet_analysis::analysis::{analyze_scene, Options};
use fibernet_analysis::SceneData;
use fibernet_core::scene::cells::MEASURES;
use fibernet_core::scene::SceneSpec;
use fibernet_sweep::runner::run_scene;

fn list(var: &str, default: &[f64]) -> Vec<f64> {
    std::env::var(var)
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| default.to_vec())
}

fn scene(ar: f64, seed: u64, w: f64, h: f64, gen: [f64; 2]) -> SceneSpec {
    SceneSpec::from_toml(&format!(
        "[domain]\nwidth_um = {w}\nheight_um = {h}\n[network]\nconcentration_mg_ml = 3.0\nseed = {seed}\nn_el = 4\n\
         generation_box_um = [{}, {}]\n[cells]\naspect_ratio = {ar}\n[contraction]\nmax = 0.55\nstep = 0.05\n",
        gen[0], gen[1]
    ))
    .expect("a valid scene")
}

struct Outcome {
    zones: Vec<Option<f64>>,
    /// LA ring E_R (ratio of sums) of the first three rings per step.
    rings: Vec<[f64; 3]>,
    boundary: f64,
    dofs: usize,
    seconds: f64,
}

fn solve(spec: &SceneSpec) -> Outcome {
    let t = std::time::Instant::now();
    let rec = run_scene("check", spec, &mut |_| {}, None).expect("builds");
    assert!(rec.failure.is_none(), "{:?}", rec.failure);
    let data = SceneData::from_record(&rec).expect("a cell scene");
    let a = analyze_scene(&data, &Options::default());
    Outcome {
        zones: a.zone_la.iter().map(|z| z.map(|z| z.r_over_r0)).collect(),
        rings: a
            .la
            .iter()
            .map(|p| [p[0].ratio(), p[1].ratio(), p[2].ratio()])
            .collect(),
        boundary: rec
            .measure(MEASURES[0].name)
            .map(|v| v.iter().copied().fold(0.0, f64::max))
            .unwrap_or(f64::NAN),
        dofs: rec.n_free,
        seconds: t.elapsed().as_secs_f64(),
    }
}

fn main() {
    let ars = list("FIBERNET_DOMAIN_CHECK_ARS", &[1.0, 2.0, 4.0, 8.0, 16.0]);
    let seeds: Vec<u64> = list("FIBERNET_DOMAIN_CHECK_SEEDS", &[1.0, 2.0])
        .into_iter()
        .map(|s| s as u64)
        .collect();
    let r0 = (50.0f64 / std::f64::consts::PI).sqrt();
    let ring = 2.0 / r0;
    let mut jobs = Vec::new();
    for &ar in &ars {
        let (a, b) = (r0 * ar.sqrt(), r0 / ar.sqrt());
        let m = 60.0 + 3.0 * a;
        let round = |x: f64| (x / 10.0).ceil() * 10.0;
        let (w, h) = (round(2.0 * (a + m)), round(2.0 * (b + m)));
        let big = [round(1.25 * w), round(1.25 * h)];
        for &seed in &seeds {
            jobs.push((ar, seed, [w, h], big, false));
            jobs.push((ar, seed, [w, h], big, true));
        }
    }
    // Largest first, two at a time.
    jobs.sort_by(|x, y| {
        (y.3[0] * y.3[1] * (y.4 as u8 as f64 + 1.0))
            .total_cmp(&(x.3[0] * x.3[1] * (x.4 as u8 as f64 + 1.0)))
    });
    let outcomes: Vec<_> = jobs
        .par_iter()
        .map(|&(ar, seed, d, big, large)| {
            let (w, h) = if large {
                (big[0], big[1])
            } else {
                (d[0], d[1])
            };
            ((ar, seed, large), solve(&scene(ar, seed, w, h, big)))
        })
        .collect();
    let find = |ar: f64, seed: u64, large: bool| {
        &outcomes
            .iter()
            .find(|((a, s, l), _)| *a == ar && *s == seed && *l == large)
            .expect("solved")
            .1
    };
    println!("| AR | seed | domain (um) | larger (um) | DOFs | largest LA zone change (r0) | steps within 2 % or one ring | largest change of E_R in the first three LA rings | boundary share | larger: boundary share | wall (s) |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut all = (0, 0);
    for &(ar, seed, d, big, large) in &jobs {
        if large {
            continue;
        }
        let (s, l) = (find(ar, seed, false), find(ar, seed, true));
        let (mut worst, mut ok) = (0.0f64, 0);
        for (zs, zl) in s.zones.iter().zip(&l.zones) {
            let change = match (zs, zl) {
                (None, None) => 0.0,
                (Some(a), Some(b)) => (a - b).abs(),
                (Some(a), None) | (None, Some(a)) => *a,
            };
            let allowed = ring.max(0.02 * zs.or(*zl).unwrap_or(0.0));
            worst = worst.max(change);
            ok += usize::from(change <= allowed + 1e-12);
        }
        all.0 += ok;
        all.1 += s.zones.len();
        let ring_change = s
            .rings
            .iter()
            .zip(&l.rings)
            .flat_map(|(a, b)| (0..3).map(move |j| ((a[j] - b[j]) / a[j]).abs()))
            .filter(|x| x.is_finite())
            .fold(0.0f64, f64::max);
        println!(
            "| {ar} | {seed} | {} x {} | {} x {} | {} / {} | {worst:.2} | {ok} of {} | {:.1} % | {:.1} % | {:.1} % | {:.0} / {:.0} |",
            d[0],
            d[1],
            big[0],
            big[1],
            s.dofs,
            l.dofs,
            s.zones.len(),
            100.0 * ring_change,
            100.0 * s.boundary,
            100.0 * l.boundary,
            s.seconds,
            l.seconds
        );
    }
    println!(
        "\n{} of {} steps within 2 % or one ring ({ring:.2} r0)",
        all.0, all.1
    );
}
