//! The `fiber` scene kind (the paper's Figure 9a) against the extensible,
//! shearable elastica solved by shooting, over its whole strain sweep; its
//! knee against the reference and the small-strain estimate.

use crate::common;

use common::reissner;
use common::solve_scene;
use fibernet_core::scene::fiber::MEASURES;
use fibernet_core::scene::{FiberSceneSpec, SceneSpec};

fn spec(text: &str) -> FiberSceneSpec {
    match SceneSpec::from_toml(text).unwrap() {
        SceneSpec::Fiber(s) => s,
        other => panic!("not a fiber scene: {}", other.kind()),
    }
}

/// The first strain where `a` overtakes `b` (linear interpolation between steps).
fn crossing(x: &[f64], a: &[f64], b: &[f64]) -> Option<f64> {
    (1..x.len()).find_map(|k| {
        let (d0, d1) = (a[k - 1] - b[k - 1], a[k] - b[k]);
        (d0 < 0.0 && d1 >= 0.0).then(|| x[k - 1] + (x[k] - x[k - 1]) * d0 / (d0 - d1))
    })
}

/// The reference along the sweep of `s`.
fn reference(s: &FiberSceneSpec, strains: &[f64]) -> Vec<reissner::Elastica> {
    reissner::sweep(
        s.length_um,
        s.angle_deg.to_radians(),
        &s.material.section(),
        strains,
    )
}

/// The shooting reference itself: at a tiny sideways motion the clamped-
/// guided Timoshenko beam, `F = 12 EI delta / (L^3 (1 + Phi))` with
/// `Phi = 12 EI / (k_s G A L^2)`, within 1e-6.
#[test]
fn reference_matches_the_clamped_guided_beam() {
    let s = FiberSceneSpec::default();
    let sec = s.material.section();
    let l = s.length_um;
    let d = 1e-5 * l;
    let e = reissner::solve([d, l], l, std::f64::consts::FRAC_PI_2, &sec, [0.0; 3]);
    let phi = 12.0 * sec.ei / (sec.ksga * l * l);
    let f = 12.0 * sec.ei * d / (l.powi(3) * (1.0 + phi));
    assert!(
        (e.force[0] / f - 1.0).abs() < 1e-6,
        "{} vs {f} pN",
        e.force[0]
    );
}

/// Vertical and inclined fibers (90 and 60 degrees) against the elastica
/// over 30 graded steps from 0.1 % to 50 % (20 % inclined): top force and
/// energy within 1 %, energy shares within 0.01 of the total (the stretch
/// and shear shares within 0.02 once the tension exceeds 0.1 k_s G A).
/// These are the two models' differences, not round-off: the element's
/// discretisation and, at high tension, the shear force's definition
/// (below). Measured at worst, vertical: force 2.3e-3 of `|F|`, energy
/// 1.3e-3; shares below 0.1 k_s G A 6.3e-4 (stretch), 2.7e-3 (bend) and
/// 1.5e-3 (shear), above it 9.8e-3 (stretch) and 1.25e-2 (shear), at 50 %;
/// inclined all below 1.6e-3. The same on every machine.
#[test]
fn fiber_matches_the_elastica_over_the_sweep() {
    // The inclined fiber is a stretched string by 20 % (its chord 11 %
    // longer) and its shooting too sensitive beyond: it is compared to 20 %.
    for (angle, max) in [(90.0, 0.5), (60.0, 0.2)] {
        let s = spec(&format!(
            "kind = \"fiber\"\nangle_deg = {angle}\n[strain]\nmax = {max}\nfirst = 0.001\nsteps = 30\n"
        ));
        let (gamma, m) = solve_scene(&mut *SceneSpec::Fiber(s.clone()).build().unwrap());
        assert_eq!(m[0].len(), MEASURES.len());
        let refs = reference(&s, &gamma);
        let sec = s.material.section();
        // Worst F (of |F|), U, then the shares: stretch, bend and shear
        // below 0.1 k_s G A, stretch and shear above it.
        let mut worst = [0.0f64; 7];
        for (k, (mk, r)) in m.iter().zip(&refs).enumerate() {
            let fref = r.force[0].hypot(r.force[1]);
            let u: f64 = r.energy.iter().sum();
            let ctx = format!("{angle} deg, step {k}, strain {:.4}", gamma[k]);
            worst[0] = worst[0]
                .max((mk[0] - r.force[0]).abs() / fref)
                .max((mk[1] - r.force[1]).abs() / fref);
            worst[1] = worst[1].max((mk[2] / u - 1.0).abs());
            for i in 0..3 {
                let d = (mk[3 + i] - r.energy[i] / u).abs();
                let high = fref / sec.ksga >= 0.1;
                let j = match i {
                    0 if high => 5,
                    2 if high => 6,
                    _ => 2 + i,
                };
                worst[j] = worst[j].max(d);
            }
            assert!(
                (mk[0] - r.force[0]).abs() < 0.01 * fref,
                "{ctx}: F_x {} vs {} pN",
                mk[0],
                r.force[0]
            );
            assert!(
                (mk[1] - r.force[1]).abs() < 0.01 * fref,
                "{ctx}: F_y {} vs {} pN",
                mk[1],
                r.force[1]
            );
            assert!((mk[2] / u - 1.0).abs() < 0.01, "{ctx}: U {} vs {u}", mk[2]);
            // The transverse shear force is normal to the section in the
            // elastica and normal to the chord in the corotational element:
            // they differ by `N gamma_s`, which matters once the tension is a
            // fair part of `k_s G A` (an axial strain of several per cent),
            // and moves as much energy between shear and stretching.
            let tension = fref / sec.ksga;
            let shear_tol = if tension < 0.1 { 0.01 } else { 0.02 };
            for (i, part) in ["stretch", "bend", "shear"].iter().enumerate() {
                let tol = if i == 1 { 0.01 } else { shear_tol };
                assert!(
                    (mk[3 + i] - r.energy[i] / u).abs() < tol,
                    "{ctx}: {part} share {} vs {} (|F| / k_s G A = {tension:.3})",
                    mk[3 + i],
                    r.energy[i] / u
                );
            }
        }
        println!(
            "{angle} deg: F {:.1e}, U {:.1e}, shares {:.1e} {:.1e} {:.1e}, above 0.1 k_s G A {:.1e} {:.1e}",
            worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6]
        );
    }
}

/// The knee of the vertical fiber (stretching overtakes bending): within
/// 1 % of the elastica's (found by bisection; measured 6.5e-3: the linear
/// interpolation between output steps 24 % apart and the models' share
/// differences, the same on every machine), and of the order of the
/// small-strain estimate
/// `sqrt(25/3) r / L` (which neglects the tension's stiffening of the
/// bending: the exact knee lies above it, within a factor 1.5). At the
/// first step (0.1 %) the ratio of stretching to bending energy is the
/// estimate's `0.03 (EA / EI) delta^2` within 2 %: measured 9.9e-3, and the
/// elastica's own ratio is 1.14e-2 off it, the estimate's error.
#[test]
fn fiber_knee_matches_the_elastica_and_the_estimate() {
    let s = FiberSceneSpec::default();
    let (gamma, m) = solve_scene(&mut *SceneSpec::Fiber(s.clone()).build().unwrap());
    let st: Vec<f64> = m.iter().map(|r| r[3]).collect();
    let be: Vec<f64> = m.iter().map(|r| r[4]).collect();
    let knee = crossing(&gamma, &st, &be).expect("a knee within the sweep");
    let sec = s.material.section();
    let l = s.length_um;
    // The elastica's crossing: bracketed on a fine path, then bisected.
    let fine: Vec<f64> = (1..=250).map(|k| 0.002 * k as f64).collect();
    let path = reissner::sweep(l, std::f64::consts::FRAC_PI_2, &sec, &fine);
    let k = path
        .iter()
        .position(|e| e.energy[0] > e.energy[1])
        .expect("the elastica stretches more than it bends by 50 %");
    assert!(k > 0);
    let (mut lo, mut hi) = (fine[k - 1], fine[k]);
    let seed = [
        path[k - 1].force[0],
        path[k - 1].force[1],
        path[k - 1].base_moment,
    ];
    let ratio = |g: f64| {
        let e = reissner::solve([g * l, l], l, std::f64::consts::FRAC_PI_2, &sec, seed);
        e.energy[0] / e.energy[1]
    };
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let exact = 0.5 * (lo + hi);
    let d = gamma[0] * l;
    let small = 0.03 * sec.ea / sec.ei * d * d;
    println!(
        "knee {knee} against {exact}: {:.1e}; first step {:.1e} off the estimate",
        knee / exact - 1.0,
        m[0][3] / m[0][4] / small - 1.0
    );
    let r0 = &reference(&s, &gamma[..1])[0];
    println!(
        "the elastica's first step {:.1e} off the estimate",
        r0.energy[0] / r0.energy[1] / small - 1.0
    );
    assert!(
        (knee / exact - 1.0).abs() < 0.01,
        "knee {knee} vs elastica {exact}"
    );
    let estimate = s.knee_estimate();
    assert!(
        exact > estimate && exact < 1.5 * estimate,
        "elastica knee {exact} vs estimate {estimate}"
    );
    assert!(
        (m[0][3] / m[0][4] / small - 1.0).abs() < 0.02,
        "first step: E_stretch / E_bend {} vs {small}",
        m[0][3] / m[0][4]
    );
}
