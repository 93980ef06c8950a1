//! The solver against closed-form mechanics: axial bar, small-deflection
//! cantilevers (Euler-Bernoulli and Timoshenko), the large-deflection
//! elastica, and Euler buckling of a clamped-free column.

use crate::common;

use common::{elastica_tip, line, material, run};
use fibernet_core::loads::{Loads, THETA, UX, UY};
use fibernet_core::model::FrameModel;
use fibernet_core::params::material::BeamTheory;
use fibernet_core::solve::{Newton, NewtonOptions};
use std::f64::consts::PI;

/// Section constants computed here, independently of the library's
/// `Material::section`: `E A`, `E I` and `k_s G A` of a solid circle of
/// radius `r` (E = 200 MPa, nu = 0.3, Cowper's `k_s = 6 (1 + nu) / (7 + 6 nu)`).
fn section_by_hand(r: f64) -> (f64, f64, f64) {
    let (e, nu) = (2.0e8, 0.3);
    let area = PI * r * r;
    let inertia = PI * r.powi(4) / 4.0;
    let g = e / (2.0 * (1.0 + nu));
    let ks = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    (e * area, e * inertia, ks * g * area)
}

/// Axial bar along two directions: force `E A u / L` (1e-9 relative, the
/// solver's tolerance; measured 2.1e-14), energy `E A u^2 / (2 L)` (5e-12;
/// measured 4.3e-14, the round-off of `l - l0` at `u / L = 1e-3`), `E A`
/// computed in the test; no bending or shear.
#[test]
fn axial_bar() {
    let mat = material(0.25, BeamTheory::Timoshenko);
    let sec = mat.section();
    let (ea, _, _) = section_by_hand(0.25);
    let (l, u) = (10.0, 0.01);
    for angle in [0.0, 0.7] {
        let frame = line(4, l, angle, sec, |_| 0.0);
        let mut loads = Loads::default();
        loads.clamp(0);
        loads
            .prescribe(4, UX, u * angle.cos())
            .prescribe(4, UY, u * angle.sin())
            .prescribe(4, THETA, 0.0);
        let mut model = FrameModel::new(frame, loads).unwrap();
        let res = run(
            &mut model,
            1,
            &mut Newton::new(NewtonOptions::default()),
            None,
        );
        let last = res.steps.last().unwrap();
        let f = model.fields(&last.u, 1.0);
        let n_exact = ea * u / l;
        let r = f.reaction[4];
        let n_fe = r[0] * angle.cos() + r[1] * angle.sin();
        assert!(
            (n_fe - n_exact).abs() <= 1e-9 * n_exact,
            "N {n_fe} vs {n_exact}"
        );
        // No transverse reaction: the bar is pulled along its axis.
        let t_fe = -r[0] * angle.sin() + r[1] * angle.cos();
        assert!(t_fe.abs() <= 1e-9 * n_exact, "transverse {t_fe}");
        let e: f64 = f.energy.iter().map(|e| e.stretch).sum();
        let e_exact = ea * u * u / (2.0 * l);
        println!(
            "angle {angle}: N {:.1e}, energy {:.1e}, transverse {:.1e} (relative)",
            n_fe / n_exact - 1.0,
            e / e_exact - 1.0,
            t_fe / n_exact
        );
        assert!(
            (e - e_exact).abs() <= 5e-12 * e_exact,
            "energy {e} vs {e_exact}"
        );
        let eb: f64 = f.energy.iter().map(|e| e.bend + e.shear).sum();
        assert!(eb <= 1e-12 * e_exact);
    }
}

fn cantilever_tip(
    n_el: usize,
    l: f64,
    radius: f64,
    beam: BeamTheory,
    p: f64,
    steps: usize,
) -> (f64, f64, FrameModel, Vec<f64>) {
    let sec = material(radius, beam).section();
    let frame = line(n_el, l, 0.0, sec, |_| 0.0);
    let mut loads = Loads::default();
    loads.clamp(0);
    loads.force(n_el as u32, UY, p);
    let mut model = FrameModel::new(frame, loads).unwrap();
    let res = run(
        &mut model,
        steps,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let u = res.steps.last().unwrap().u.clone();
    let f = model.fields(&u, 1.0);
    let tip = f.displacement[n_el];
    (tip[0], tip[1], model, u)
}

/// Small-deflection Euler-Bernoulli cantilever: the two-node element is
/// nodally exact, so the tip deflection is `P L^3 / (3 E I)` with one
/// element and with four, to 1e-9 (deflection 1e-6 L: the geometric
/// nonlinearity is of order 1e-12); `E I` computed in the test.
#[test]
fn cantilever_euler_bernoulli_stiffness() {
    let (l, r): (f64, f64) = (10.0, 0.1);
    let (_, ei, _) = section_by_hand(r);
    let k = 3.0 * ei / l.powi(3);
    let p = k * 1e-6 * l;
    for n_el in [1, 4] {
        let (_, v, _, _) = cantilever_tip(n_el, l, r, BeamTheory::EulerBernoulli, p, 1);
        let k_fe = p / v;
        assert!(
            (k_fe / k - 1.0).abs() < 1e-9,
            "n_el {n_el}: stiffness {k_fe} vs {k}"
        );
    }
}

/// Short, thick Timoshenko cantilever (L / r = 4): the exact two-node
/// Timoshenko element is nodally exact, tip deflection
/// `P L^3 / (3 E I) + P L / (k_s G A)` to 1e-9 with one and four elements
/// (constants computed in the test); the shear term is a large part of it,
/// and Euler-Bernoulli misses it.
#[test]
fn cantilever_timoshenko_short_thick() {
    let (l, r): (f64, f64) = (1.0, 0.25);
    let (_, ei, ksga) = section_by_hand(r);
    let flex = l.powi(3) / (3.0 * ei) + l / ksga;
    let p = 1e-6 * l / flex;
    let expected = p * flex;
    for n_el in [1, 4] {
        let (_, v, _, _) = cantilever_tip(n_el, l, r, BeamTheory::Timoshenko, p, 1);
        assert!(
            (v / expected - 1.0).abs() < 1e-9,
            "n_el {n_el}: tip {v} vs {expected}"
        );
    }
    let shear_share = (l / ksga) / flex;
    assert!(
        shear_share > 0.1,
        "the case must exercise shear: share {shear_share}"
    );
    let (_, v_eb, _, _) = cantilever_tip(4, l, r, BeamTheory::EulerBernoulli, p, 1);
    assert!((v_eb / (p * l.powi(3) / (3.0 * ei)) - 1.0).abs() < 1e-9);
    assert!(
        (v_eb / expected - 1.0).abs() > 0.1,
        "Euler-Bernoulli should miss the shear term"
    );
}

/// The reference elastica itself: small loads recover `y/L = alpha / 3`
/// (1e-5 at `alpha = 1e-4`; measured -7.7e-8, the next term of order
/// `alpha^2`), and the length identity `x^2 + ...` is checked by a direct
/// quadrature of `y = int sin(theta) ds` (midpoint rule, 20 000 points):
/// length within 3e-9 and tip `y` within 2e-8 for `alpha` = 1-10 (measured
/// up to 3.0e-11 and 1.8e-10).
#[test]
fn elastica_reference_is_right() {
    let (x, y, _) = elastica_tip(1e-4);
    println!(
        "alpha 1e-4: y / (alpha / 3) - 1 = {:.2e}, x - 1 = {:.1e}",
        y / (1e-4 / 3.0) - 1.0,
        x - 1.0
    );
    assert!((y / (1e-4 / 3.0) - 1.0).abs() < 1e-5, "y {y}");
    assert!((x - 1.0).abs() < 1e-8);
    // Quadrature of L = sqrt(EI / 2P) int_0^t0 dtheta / sqrt(sin t0 - sin theta),
    // with theta = t0 (1 - v^2) to remove the end singularity.
    for alpha in [1.0, 2.0, 5.0, 10.0] {
        let (_, y_ref, t0) = elastica_tip(alpha);
        let n = 20000;
        let (mut len, mut yy) = (0.0, 0.0);
        for k in 0..n {
            let v = (k as f64 + 0.5) / n as f64;
            let th = t0 * (1.0 - v * v);
            let jac = 2.0 * t0 * v / (t0.sin() - th.sin()).sqrt();
            len += jac / n as f64;
            yy += th.sin() * jac / n as f64;
        }
        // In units of L: L = sqrt(1 / (2 alpha)) * len, so len = sqrt(2 alpha).
        println!(
            "alpha {alpha}: length {:.1e}, y {:.1e}",
            len / (2.0 * alpha).sqrt() - 1.0,
            yy / len - y_ref
        );
        assert!(
            (len / (2.0 * alpha).sqrt() - 1.0).abs() < 3e-9,
            "alpha {alpha}: length {len}"
        );
        let y_q = yy / len;
        assert!(
            (y_q - y_ref).abs() < 2e-8,
            "alpha {alpha}: y {y_q} vs {y_ref}"
        );
    }
}

/// Large deflection: a cantilever with a dead tip load at `P L^2 / (E I)` =
/// 1, 2, 5, 10 against the elastica. The tip error falls as `h^2` with the
/// elements per beam (observed order printed, asserted above 1.8), and is
/// below 2e-4 L with 32 elements.
#[test]
fn elastica_convergence() {
    let (l, r) = (10.0, 0.01);
    let sec = material(r, BeamTheory::EulerBernoulli).section();
    println!("alpha  n_el   tip error / L   order");
    for alpha in [1.0, 2.0, 5.0, 10.0] {
        let p = alpha * sec.ei / (l * l);
        let (xr, yr, _) = elastica_tip(alpha);
        let mut errs = Vec::new();
        for n_el in [4, 8, 16, 32] {
            let (u, v, _, _) = cantilever_tip(n_el, l, r, BeamTheory::EulerBernoulli, p, 10);
            let (x, y) = ((l + u) / l, v / l);
            let err = (x - xr).hypot(y - yr);
            let order = errs.last().map(|e: &f64| (e / err).log2());
            println!(
                "{alpha:5.1}  {n_el:4}   {err:.3e}      {}",
                order.map_or("-".into(), |o| format!("{o:.2}"))
            );
            errs.push(err);
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order > 1.8, "alpha {alpha}: order {order:.2} ({errs:?})");
        }
        assert!(
            errs[3] < 2e-4,
            "alpha {alpha}: error with 32 elements {}",
            errs[3]
        );
    }
}

/// Euler buckling: a clamped-free column with a tip imperfection of 1e-3 L,
/// compressed by displacement control to 1 % end shortening. The axial force
/// levels off at `pi^2 E I / (4 L^2)`: within 2 % over the last quarter of
/// the path, and every step converges. Before buckling (a second path to
/// 0.8 times the critical shortening, in 8 steps) the force follows the
/// imperfect-column closed form: with `p = P / P_cr` and the imperfection
/// `w0 = a0 (1 - cos(pi x / 2L))` amplified to `a0 / (1 - p)`, the end
/// shortening is `P L / (E A) + a0^2 ((1 - p)^-2 - 1) pi^2 / (16 L)`
/// (within 1e-3 on 64 elements; measured 5e-6 to 1.3e-5, growing with the
/// load: the discretisation error, which is 1.3e-4 to 3.3e-4 on 16
/// elements; the straight bar's `E A d / L` is 8 to 18 % off).
#[test]
fn euler_buckling_clamped_free() {
    let (l, r, n_el) = (10.0, 0.05, 16);
    let sec = material(r, BeamTheory::Timoshenko).section();
    let p_cr = PI * PI * sec.ei / (4.0 * l * l);
    let frame = line(n_el, l, 0.0, sec, |s| {
        1e-3 * l * (1.0 - (PI * s / 2.0).cos())
    });
    let mut loads = Loads::default();
    loads.clamp(0);
    loads.prescribe(n_el as u32, UX, -0.01 * l);
    let mut model = FrameModel::new(frame, loads).unwrap();
    let steps = 40;
    let res = run(
        &mut model,
        steps,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    assert_eq!(res.steps.len(), steps);
    let mut forces = Vec::new();
    for s in &res.steps {
        let f = model.fields(&s.u, s.load_factor);
        forces.push(-f.reaction[n_el][0]);
    }
    for (k, p) in forces.iter().enumerate().skip(3 * steps / 4) {
        assert!(
            (p / p_cr - 1.0).abs() < 0.02,
            "step {k}: P / P_cr = {}",
            p / p_cr
        );
    }
    // Before buckling: the imperfect-column closed form, on 64 elements
    // (the discretisation error of 16 is 1.3e-4 to 3.3e-4 there).
    let n_fine = 64;
    let a0 = 1e-3 * l;
    let shortening = |p: f64| {
        p * l / sec.ea + a0 * a0 * ((1.0 - p / p_cr).powi(-2) - 1.0) * PI * PI / (16.0 * l)
    };
    let d_max = 0.8 * shortening(0.5 * p_cr);
    let frame = line(n_fine, l, 0.0, sec, |s| {
        1e-3 * l * (1.0 - (PI * s / 2.0).cos())
    });
    let mut loads = Loads::default();
    loads.clamp(0);
    loads.prescribe(n_fine as u32, UX, -d_max);
    let mut model = FrameModel::new(frame, loads).unwrap();
    let res = run(
        &mut model,
        8,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    for s in &res.steps {
        let p_fe = -model.fields(&s.u, s.load_factor).reaction[n_fine][0];
        // Invert the closed form by bisection on [0, P_cr).
        let d = s.load_factor * d_max;
        let (mut lo, mut hi) = (0.0, p_cr * (1.0 - 1e-12));
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if shortening(mid) < d {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        println!(
            "d {d:.3e}: P {p_fe:.6e}, closed form {lo:.6e}, straight bar {:.6e}",
            sec.ea * d / l
        );
        assert!(p_fe < p_cr, "pre-buckling force above P_cr: {p_fe}");
        assert!(
            (p_fe / lo - 1.0).abs() < 1e-3,
            "shortening {d:e}: P {p_fe} vs closed form {lo}"
        );
    }
}

/// A perfect column has a symmetric path: without an imperfection Newton
/// stays on the straight, unstable branch. The safeguarded solver sees the
/// negative pivot, leaves the saddle along negative curvature and ends on the
/// buckled branch at `P_cr` (2 %), with a stable tangent.
#[test]
fn perfect_column_leaves_the_saddle() {
    let (l, r, n_el) = (10.0, 0.05, 16);
    let sec = material(r, BeamTheory::Timoshenko).section();
    let p_cr = PI * PI * sec.ei / (4.0 * l * l);
    let frame = line(n_el, l, 0.0, sec, |_| 0.0);
    let mut loads = Loads::default();
    loads.clamp(0);
    loads.prescribe(n_el as u32, UX, -0.01 * l);
    let mut model = FrameModel::new(frame, loads).unwrap();
    let res = run(
        &mut model,
        20,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let last = res.steps.last().unwrap();
    let f = model.fields(&last.u, 1.0);
    let p = -f.reaction[n_el][0];
    assert!((p / p_cr - 1.0).abs() < 0.02, "P / P_cr = {}", p / p_cr);
    assert!(
        f.displacement[n_el][1].abs() > 0.05 * l,
        "tip deflection {}",
        f.displacement[n_el][1]
    );
    assert!(res
        .steps
        .iter()
        .any(|s| s.counts.escapes > 0 && s.negative_pivots > 0));
    assert_eq!(last.final_negative_pivots, 0);
}

/// The discretisation indicator `local_rotation` (the larger end rotation of
/// an element relative to its chord) on a cantilever bent by a tip moment
/// `M` into an arc of curvature `kappa = M / (E I)` with `kappa L = 1`
/// (57 degrees): corotational elements represent the arc exactly, each with
/// end rotations `+-kappa l0 / 2` (the moment `2 E I t / l0` of equal and
/// opposite end rotations `t`), so the indicator is `kappa L / (2 n_el)`
/// in every element, to 1e-9, for both beam theories (no shear in pure
/// bending): it halves as the elements halve. The nodes lie on the discrete
/// arc (chords of unchanged length `l0`, each turned by `kappa l0`; tip to
/// 1e-9 L).
#[test]
fn local_rotation_of_a_pure_bending_arc() {
    use fibernet_core::model::{FieldModel, LOCAL_ROTATION};
    let (l, r) = (10.0, 0.05);
    for beam in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
        let (_, ei, _) = section_by_hand(r);
        let kappa = 1.0 / l;
        for n_el in [4usize, 8, 16] {
            let sec = material(r, beam).section();
            let frame = line(n_el, l, 0.0, sec, |_| 0.0);
            let mut loads = Loads::default();
            loads.clamp(0);
            loads.force(n_el as u32, THETA, kappa * ei);
            let mut model = FrameModel::new(frame, loads).unwrap();
            let res = run(
                &mut model,
                4,
                &mut Newton::new(NewtonOptions::default()),
                None,
            );
            let u = res.steps.last().unwrap().u.clone();
            let fields = model.state(&u, 1.0);
            let rot = fields.element_field(LOCAL_ROTATION).expect("the field");
            let expected = kappa * l / (2.0 * n_el as f64);
            for (e, &v) in rot.iter().enumerate() {
                assert!(
                    (v / expected - 1.0).abs() < 1e-9,
                    "{beam:?}, n_el {n_el}, element {e}: {v} vs {expected}"
                );
            }
            // The nodes on the discrete arc: chords of length l0 turning by
            // kappa l0 each, on a circle of radius l0 / (2 sin(kappa l0 / 2)).
            let tip = &fields.displacement[3 * n_el..3 * n_el + 2];
            let (x, y) = (l + tip[0], tip[1]);
            let l0 = l / n_el as f64;
            let radius = l0 / (2.0 * (kappa * l0 / 2.0).sin());
            let (xe, ye) = (
                radius * (kappa * l).sin(),
                radius * (1.0 - (kappa * l).cos()),
            );
            assert!(
                (x - xe).hypot(y - ye) < 1e-9 * l,
                "{beam:?}, n_el {n_el}: tip ({x}, {y}) vs ({xe}, {ye})"
            );
        }
    }
}
