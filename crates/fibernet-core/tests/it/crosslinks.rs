//! Pinned crosslinks: the fibers through a crossing share its position and
//! keep their own rotations, so the crossing transmits forces and no moment.

use crate::common;

use common::{material, run, solve_scene};
use fibernet_core::frame::Frame;
use fibernet_core::loads::{Loads, THETA, UX, UY};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;
use fibernet_core::scene::SceneSpec;
use fibernet_core::solve::{Newton, NewtonOptions};

/// Two beams crossing at the origin, each of two elements: A along x with
/// its ends clamped, B along y with its ends turned rigidly about the
/// origin by `alpha` (positions and rotations prescribed). Pinned, B's
/// middle node shares A's translation only: B turns as a rigid body and A
/// feels nothing (energy and end reactions zero to round-off). Welded (one
/// node), B's rotation bends A.
fn crossing(alpha: f64, pinned: bool) -> (f64, f64) {
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let mut nodes = vec![[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]];
    let middle_b = if pinned {
        nodes.push([0.0, 0.0]);
        5
    } else {
        1
    };
    let elements = vec![[0, 1], [1, 2], [3, middle_b], [middle_b, 4]];
    let frame = Frame::uniform(nodes, elements, sec);
    let mut loads = Loads::default();
    loads.clamp(0).clamp(2);
    let (s, c) = alpha.sin_cos();
    for (node, y) in [(3u32, -1.0f64), (4, 1.0)] {
        // (0, y) turned by alpha about the origin.
        loads
            .prescribe(node, UX, -s * y)
            .prescribe(node, UY, c * y - y)
            .prescribe(node, THETA, alpha);
    }
    if pinned {
        loads.tie(5, UX, 1).tie(5, UY, 1);
    }
    let mut model = FrameModel::new(frame, loads).unwrap();
    let mut newton = Newton::new(NewtonOptions::default());
    let res = run(&mut model, 4, &mut newton, None);
    let last = res.steps.last().unwrap();
    let energy = model.energy(&last.u);
    let f = model.fields(&last.u, 1.0);
    let reaction_a = [0usize, 2]
        .iter()
        .flat_map(|&n| f.reaction[n])
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if pinned {
        assert_eq!(f.displacement[5][..2], f.displacement[1][..2]);
        // B's middle turns with B; A's middle does not turn at all.
        assert!(
            (f.displacement[5][2] - alpha).abs() < 1e-9,
            "{:?}",
            f.displacement[5]
        );
        assert!(f.displacement[1][2].abs() < 1e-9, "{:?}", f.displacement[1]);
    }
    (energy, reaction_a)
}

#[test]
fn a_pinned_crosslink_transmits_no_moment() {
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let alpha = 0.3;
    let (e, r) = crossing(alpha, true);
    // Scale: the bending energy of A with its middle turned by alpha.
    let scale = sec.ei * alpha * alpha;
    assert!(
        e.abs() < 1e-12 * scale,
        "pinned: energy {e} (scale {scale})"
    );
    assert!(r < 1e-9 * sec.ei, "pinned: reaction at A's ends {r}");
    let (e, r) = crossing(alpha, false);
    assert!(e > 0.1 * scale, "welded: energy {e} (scale {scale})");
    assert!(r > 0.1 * sec.ei, "welded: reaction at A's ends {r}");
}

/// A network with pinned crosslinks is built (the floppy check counts tied
/// nodes as joined), is softer in shear than the same network welded, and
/// at its pins keeps the copies' translations equal to the bit while their
/// rotations differ (measured: 99 % of the tied DOFs' nodes turn apart by
/// more than 0.1 %; a tie on the rotation would make it 0).
#[test]
fn pinned_networks_are_softer_than_welded() {
    let text = |crosslinks: &str| {
        format!(
            r#"
kind = "shear"
[domain]
width_um = 100.0
height_um = 100.0
[network]
concentration_mg_ml = 4.0
seed = 3
n_el = 2
crosslinks = "{crosslinks}"
[strain]
max = 0.001
step = 0.001
"#
        )
    };
    let g0 = |c: &str| {
        let spec = SceneSpec::from_toml(&text(c)).unwrap();
        let mut scene = spec.build().unwrap();
        let (gamma, m) = solve_scene(scene.as_mut());
        m[0][0] / gamma[0]
    };
    let (welded, pinned) = (g0("welded"), g0("pinned"));
    assert!(
        pinned > 0.0 && pinned < welded,
        "G0 pinned {pinned} Pa, welded {welded} Pa"
    );
    // At the pins, the copies of a crossing (one per fiber) share their
    // translations and turn freely: tied translations equal to the bit,
    // and the copies' rotations differ (a welded crossing has one).
    use fibernet_core::model::FieldModel;
    use fibernet_core::scene::network_box::{BoxLoad, BoxScene};
    let SceneSpec::Shear(s) = SceneSpec::from_toml(&text("pinned")).unwrap() else {
        unreachable!()
    };
    let mut b = BoxScene::build_with(&s.0, BoxLoad::Shear).unwrap();
    let ties = b.model.loads.ties.clone();
    assert!(ties.len() > 100, "{} tied DOFs", ties.len());
    assert!(ties.keys().all(|d| d % 3 != 2), "a rotation is tied");
    let res = run(
        &mut b.model,
        1,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let u = b.model.state(&res.steps[0].u, 1.0).displacement;
    let mut turned = 0;
    for (&d, &m) in &ties {
        assert_eq!(
            u[d as usize].to_bits(),
            u[m as usize].to_bits(),
            "DOF {d} tied to {m}"
        );
        let (node, master) = (d / 3, m / 3);
        let (a, c) = (u[3 * node as usize + 2], u[3 * master as usize + 2]);
        if (a - c).abs() > 1e-3 * (a.abs() + c.abs()) {
            turned += 1;
        }
    }
    eprintln!("pins: {turned} of {} tied DOFs turn apart", ties.len());
    // Every pin in a sheared network turns its two fibers apart.
    assert!(
        turned * 10 >= ties.len() * 9,
        "{turned} of {} tied DOFs turn apart",
        ties.len()
    );
}
