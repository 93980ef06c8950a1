//! The corotational kernel and the assembled model against finite differences,
//! rigid-body motion and the energy split identity.

use crate::common;

use common::{material, random_frame, Rng};
use fibernet_core::beam::corotate;
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;

fn random_state(rng: &mut Rng) -> ([f64; 2], [f64; 2], [f64; 6]) {
    let x1 = [rng.next() * 2.0 - 1.0, rng.next() * 2.0 - 1.0];
    let a = rng.next() * std::f64::consts::TAU;
    let l0 = 0.5 + rng.next();
    let x2 = [x1[0] + l0 * a.cos(), x1[1] + l0 * a.sin()];
    // Large rigid rotation (up to +-2.5 rad) plus moderate local deformation.
    let rot = 5.0 * (rng.next() - 0.5);
    let (c, s) = (rot.cos(), rot.sin());
    let t = [rng.next() - 0.5, rng.next() - 0.5];
    let mv = |p: [f64; 2]| {
        [
            c * p[0] - s * p[1] + t[0] - p[0],
            s * p[0] + c * p[1] + t[1] - p[1],
        ]
    };
    let (d1, d2) = (mv(x1), mv(x2));
    let d = [
        d1[0] + 0.02 * (rng.next() - 0.5),
        d1[1] + 0.02 * (rng.next() - 0.5),
        rot + 0.4 * (rng.next() - 0.5),
        d2[0] + 0.02 * (rng.next() - 0.5),
        d2[1] + 0.02 * (rng.next() - 0.5),
        rot + 0.4 * (rng.next() - 0.5),
    ];
    (x1, x2, d)
}

/// Central differences of the energy give the force, and of the force the
/// tangent, to a relative error below 1e-6 at random large-rotation states.
#[test]
fn kernel_force_and_tangent_match_finite_differences() {
    let mut rng = Rng(7);
    for beam in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
        // A thick section so that shear matters for Timoshenko.
        let sec = material(0.1, beam).section();
        for _ in 0..200 {
            let (x1, x2, d) = random_state(&mut rng);
            let st = corotate(&sec, x1, x2, &d);
            let f = st.force();
            let k = st.tangent();
            let h = 1e-6;
            let fscale = f.norm();
            let kscale = k.norm();
            for a in 0..6 {
                let (mut dp, mut dm) = (d, d);
                dp[a] += h;
                dm[a] -= h;
                let sp = corotate(&sec, x1, x2, &dp);
                let sm = corotate(&sec, x1, x2, &dm);
                let fd_force = (sp.energy_total() - sm.energy_total()) / (2.0 * h);
                assert!(
                    (fd_force - f[a]).abs() <= 1e-6 * fscale,
                    "force {a}: analytic {} vs fd {fd_force}",
                    f[a]
                );
                let col = (sp.force() - sm.force()) / (2.0 * h);
                let err = (col - k.column(a)).norm();
                assert!(
                    err <= 1e-6 * kscale,
                    "tangent column {a}: error {err:e} of {kscale:e}"
                );
            }
            let asym = (k - k.transpose()).norm();
            assert!(asym <= 1e-12 * kscale, "tangent not symmetric: {asym:e}");
        }
    }
}

/// Bending plus shear energy equal the local rotational energy
/// `(M1 tb1 + M2 tb2) / 2`: the split loses nothing (1e-12 relative).
#[test]
fn energy_split_adds_up() {
    let mut rng = Rng(11);
    for beam in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
        let sec = material(0.2, beam).section();
        for _ in 0..100 {
            let (x1, x2, d) = random_state(&mut rng);
            let st = corotate(&sec, x1, x2, &d);
            let e = st.energy(&sec);
            let total = st.energy_total();
            assert!((e.total() - total).abs() <= 1e-12 * total.abs().max(1e-30));
            assert!(e.stretch >= 0.0 && e.bend >= 0.0 && e.shear >= 0.0);
            if beam == BeamTheory::EulerBernoulli {
                assert_eq!(e.shear, 0.0);
            } else {
                assert!(e.shear > 0.0);
            }
        }
    }
}

/// A whole frame translated and rotated rigidly carries no force and no
/// energy (to round-off), at rotations of every quadrant and beyond a full
/// turn, where the chord angle wraps while the nodal rotations do not.
/// Forces below 1e-12 EA (measured 3.2e-15 EA), energy below 1e-27 EA um
/// (measured 4.3e-30 EA um: strains of order machine epsilon, squared).
#[test]
fn rigid_body_motion_gives_zero_force_and_energy() {
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let (frame, _) = random_frame(5, 4, 1.0, sec, 3);
    let ea = sec.ea;
    let (mut e_max, mut f_max) = (0.0f64, 0.0f64);
    for rot in [
        0.3,
        std::f64::consts::FRAC_PI_2,
        1.7,
        3.0,
        std::f64::consts::PI,
        4.0,
        5.9,
        7.0,
        9.0,
    ] {
        // No constraints: every DOF prescribed to the rigid motion, internal
        // forces read as reactions.
        let mut loads = fibernet_core::loads::Loads::default();
        let (c, s) = (rot.cos(), rot.sin());
        let t = [3.0, -2.0];
        for (i, p) in frame.nodes.iter().enumerate() {
            let q = [c * p[0] - s * p[1] + t[0], s * p[0] + c * p[1] + t[1]];
            loads.prescribe(i as u32, 0, q[0] - p[0]);
            loads.prescribe(i as u32, 1, q[1] - p[1]);
            loads.prescribe(i as u32, 2, rot);
        }
        let mut model = FrameModel::new(frame.clone(), loads).unwrap();
        model.set_load_factor(1.0);
        let fields = model.fields(&[], 1.0);
        let e: f64 = fields.energy.iter().map(|e| e.total()).sum();
        let fmax = fields
            .reaction
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        // Round-off scale: EA times machine epsilon times a few.
        assert!(
            fmax <= 1e-12 * ea,
            "rotation {rot}: max force {fmax:e} (EA = {ea:e})"
        );
        assert!(e <= 1e-27 * ea, "rotation {rot}: energy {e:e}");
        (e_max, f_max) = (e_max.max(e.abs()), f_max.max(fmax));
    }
    println!(
        "rigid motion: energy up to {:.1e} EA um, force up to {:.1e} EA",
        e_max / ea,
        f_max / ea
    );
}

/// A bent and stretched beam spun through three half turns in 24 steps,
/// each solved from the last (interior nodes free, both ends prescribed to
/// the rotated state): at every step the energy is that of the unrotated
/// beam (2e-12 relative; measured 2.1e-14) and the free nodes sit where the
/// rotation puts them (1e-9, the solver's tolerance), though the chords pass
/// through angles beyond pi where `atan2` wraps.
#[test]
fn a_beam_spun_through_three_pi_keeps_its_state() {
    use fibernet_core::solve::{Minimizer, Newton, NewtonOptions};
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let n = 8;
    let nodes: Vec<[f64; 2]> = (0..=n).map(|k| [k as f64 / n as f64, 0.0]).collect();
    let elements: Vec<[u32; 2]> = (0..n as u32).map(|k| [k, k + 1]).collect();
    let frame = fibernet_core::frame::Frame::uniform(nodes.clone(), elements, sec);
    // End states at angle 0: left end clamped at the origin, right end pulled
    // by 1 % and turned by 0.3 rad.
    let (end_u, end_t) = ([0.01, 0.05], 0.3);
    let solve_at = |phi: f64, start: &[f64]| -> (f64, Vec<f64>) {
        let (c, s) = (phi.cos(), phi.sin());
        let rotate = |p: [f64; 2]| [c * p[0] - s * p[1], s * p[0] + c * p[1]];
        let mut loads = fibernet_core::loads::Loads::default();
        loads
            .prescribe(0, 0, 0.0)
            .prescribe(0, 1, 0.0)
            .prescribe(0, 2, phi);
        let tip = rotate([1.0 + end_u[0], end_u[1]]);
        loads
            .prescribe(n as u32, 0, tip[0] - 1.0)
            .prescribe(n as u32, 1, tip[1])
            .prescribe(n as u32, 2, phi + end_t);
        let mut model = FrameModel::new(frame.clone(), loads).unwrap();
        model.set_load_factor(1.0);
        let mut u = start.to_vec();
        Newton::new(NewtonOptions::default())
            .minimize(&mut model, &mut u)
            .unwrap();
        let f = model.fields(&u, 1.0);
        (
            f.energy.iter().map(|e| e.total()).sum(),
            f.displacement.iter().flatten().copied().collect(),
        )
    };
    let (e0, d0) = solve_at(0.0, &vec![0.0; 3 * (n - 1)]);
    assert!(e0 > 0.0);
    let steps = 24;
    let mut start = vec![0.0; 3 * (n - 1)];
    let mut de_max = 0.0f64;
    for k in 1..=steps {
        let phi = 3.0 * std::f64::consts::PI * k as f64 / steps as f64;
        let (c, s) = (phi.cos(), phi.sin());
        // Newton starts from the state of the previous angle.
        let (e, d) = solve_at(phi, &start);
        de_max = de_max.max(((e - e0) / e0).abs());
        assert!(
            ((e - e0) / e0).abs() < 2e-12,
            "phi {phi}: energy {e} vs {e0}"
        );
        for i in 1..n {
            let p = nodes[i];
            let q0 = [p[0] + d0[3 * i], p[1] + d0[3 * i + 1]];
            let q = [c * q0[0] - s * q0[1], s * q0[0] + c * q0[1]];
            let got = [p[0] + d[3 * i], p[1] + d[3 * i + 1]];
            assert!(
                (got[0] - q[0]).hypot(got[1] - q[1]) < 1e-9,
                "phi {phi}: node {i} at {got:?}, expected {q:?}"
            );
            assert!(
                (d[3 * i + 2] - (d0[3 * i + 2] + phi)).abs() < 1e-9,
                "phi {phi}: rotation of node {i}"
            );
        }
        start = (1..n)
            .flat_map(|i| [d[3 * i], d[3 * i + 1], d[3 * i + 2]])
            .collect();
    }
    println!("spun beam: energy within {de_max:.1e} of the unrotated one's");
}

/// The assembled residual is the gradient of the assembled energy and the
/// assembled tangent its Hessian, at a random large-rotation state.
#[test]
fn assembled_model_matches_finite_differences() {
    let sec = material(0.05, BeamTheory::Timoshenko).section();
    let (frame, mut loads) = random_frame(4, 4, 1.0, sec, 5);
    loads
        .prescribe(14, 0, 0.7)
        .prescribe(14, 1, -0.4)
        .force(9, 2, 0.3);
    let mut model = FrameModel::new(frame, loads).unwrap();
    model.set_load_factor(0.8);
    let n = model.n_free();
    let mut rng = Rng(13);
    let u: Vec<f64> = (0..n)
        .map(|k| {
            if k % 3 == 2 {
                1.5 * (rng.next() - 0.5)
            } else {
                0.3 * (rng.next() - 0.5)
            }
        })
        .collect();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; model.pattern().nnz()];
    model.hessian(&u, &mut g, &mut h);
    let gscale = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    let hstep = 1e-6;
    let mut kcol = vec![0.0; n];
    let mut e = vec![0.0; n];
    let hscale = h.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for a in 0..n {
        let (mut up, mut um) = (u.clone(), u.clone());
        up[a] += hstep;
        um[a] -= hstep;
        let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
        let ep = model.gradient(&up, &mut gp).energy;
        let em = model.gradient(&um, &mut gm).energy;
        let fd = (ep - em) / (2.0 * hstep);
        assert!(
            (fd - g[a]).abs() <= 1e-6 * gscale,
            "gradient {a}: {} vs {fd}",
            g[a]
        );
        e.iter_mut().for_each(|x| *x = 0.0);
        e[a] = 1.0;
        model.pattern().sym_mul(&h, &e, &mut kcol);
        for b in 0..n {
            let fdk = (gp[b] - gm[b]) / (2.0 * hstep);
            assert!(
                (fdk - kcol[b]).abs() <= 1e-6 * hscale,
                "K[{b},{a}]: {} vs {fdk}",
                kcol[b]
            );
        }
    }
}
