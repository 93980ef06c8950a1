//! Traction-controlled cells: a uniform inward pressure lumped on the
//! surface nodes' tributary arcs. Closed form on a radial bar, the reaction
//! balance `sum r . n = p h_ref P` on networks, and the measures of a
//! displacement-controlled cell (its mean contraction is the prescribed one,
//! its pressure the energy's derivative).

use crate::common;

use common::{material, run, solve_scene};
use fibernet_core::frame::Frame;
use fibernet_core::geometry::Ellipse;
use fibernet_core::loads::{Loads, UX, UY};
use fibernet_core::model::FrameModel;
use fibernet_core::params::material::BeamTheory;
use fibernet_core::scene::cells::{CELL_CONTRACTION, CELL_PRESSURE, MEASURES};
use fibernet_core::scene::traction::Surface;
use fibernet_core::scene::{CellSceneSpec, SceneSpec};
use fibernet_core::solve::{Newton, NewtonOptions};

/// A circular cell of radius `R` with one radial bar of length `L` from its
/// surface to a clamp: the whole perimeter's pressure `p h 2 pi R` pulls the
/// bar, whose corotational axial force is exactly `EA (l - l0) / l0`, so the
/// surface node moves inward by `F L / EA` (to round-off, at any load), and
/// the node's force along the inward normal gives back `p`.
#[test]
fn one_radial_bar_carries_the_whole_perimeter() {
    let (r, l, h, p) = (4.0, 6.0, 25.0, 40.0);
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let n_el = 3;
    let angle = 0.7f64;
    let (s, c) = angle.sin_cos();
    let nodes: Vec<[f64; 2]> = (0..=n_el)
        .map(|k| {
            let rho = r + l * k as f64 / n_el as f64;
            [rho * c, rho * s]
        })
        .collect();
    let elements = (0..n_el as u32).map(|k| [k, k + 1]).collect();
    let frame = Frame::uniform(nodes.clone(), elements, sec);
    let cell = Ellipse {
        centre: [0.0, 0.0],
        a: r,
        b: r,
        angle: 0.0,
    };
    let surface = Surface::new(&[cell], &nodes[..1], &[0]);
    let f = surface.pressure_forces(p, h)[0];
    let mut loads = Loads::default();
    loads
        .clamp(n_el as u32)
        .force(0, UX, f[0])
        .force(0, UY, f[1]);
    let mut model = FrameModel::new(frame, loads).unwrap();
    let mut newton = Newton::new(NewtonOptions::default());
    let res = run(&mut model, 2, &mut newton, None);
    let last = res.steps.last().unwrap();
    let fields = model.fields(&last.u, 1.0);
    let force = p * h * 2.0 * std::f64::consts::PI * r;
    let want = force * l / sec.ea;
    let u0 = fields.displacement[0];
    let inward = -(u0[0] * c + u0[1] * s);
    assert!(
        (inward - want).abs() < 1e-9 * want,
        "inward displacement {inward} um, closed form {want} um"
    );
    let tangential = -u0[0] * s + u0[1] * c;
    assert!(tangential.abs() < 1e-9 * want, "tangential {tangential} um");
    let react = [fields.reaction[0][0], fields.reaction[0][1]];
    let back = surface.mean_pressure_pa(&[react], h);
    assert!(
        (back - p).abs() < 1e-8 * p,
        "pressure back {back} Pa, applied {p} Pa"
    );
}

fn cell_scene(boundary: &str, ar: f64) -> String {
    let extra = if boundary == "traction" {
        "boundary = \"traction\"\npressure_pa = 30.0\n"
    } else {
        ""
    };
    format!(
        r#"
[domain]
width_um = 50.0
height_um = 50.0
[network]
fiber_length_um = 10.0
concentration_mg_ml = 3.0
seed = 2
n_el = 2
[cells]
aspect_ratio = {ar}
{extra}
[contraction]
max = 0.1
step = 0.05
"#
    )
}

fn measure_index(name: &str) -> usize {
    MEASURES.iter().position(|m| m.name == name).unwrap()
}

/// On a random network, a traction cell's pressure ramps linearly to
/// `pressure_pa` over the contraction's steps, its surface nodes push back
/// with the applied pressure at every step (the sum of their forces along the
/// inward normals equals `p h_ref P` within 1e-8, the scale of the solver's
/// residual at the surface nodes, which this difference is; measured up to
/// 4.9e-13 where the last step was a fresh Newton step),
/// and the cell contracts more as the pressure grows.
#[test]
fn a_traction_cell_balances_its_pressure_on_a_network() {
    for ar in [1.0, 4.0] {
        let spec = SceneSpec::from_toml(&cell_scene("traction", ar)).unwrap();
        let mut scene = spec.build().unwrap();
        assert_eq!(scene.load().name, "pressure");
        let (pressure, m) = solve_scene(scene.as_mut());
        let (ic, ip) = (
            measure_index(CELL_CONTRACTION),
            measure_index(CELL_PRESSURE),
        );
        // The pressure ramps linearly over contraction.max / contraction.step
        // = 2 steps to pressure_pa = 30 Pa (the load factors of
        // `equal_targets`, which the runner uses).
        assert_eq!(scene.n_steps(), 2);
        assert!(
            (pressure[0] - 15.0).abs() < 1e-12 && (pressure[1] - 30.0).abs() < 1e-12,
            "{pressure:?}"
        );
        for (k, &p) in pressure.iter().enumerate() {
            let back = m[k][ip];
            println!("AR {ar} step {k}: pressure back {:.1e} off", back / p - 1.0);
            assert!(
                (back - p).abs() < 1e-8 * p,
                "AR {ar} step {k}: pressure back {back} Pa, applied {p} Pa"
            );
        }
        assert!(
            m[0][ic] > 0.0 && m[1][ic] > m[0][ic],
            "AR {ar}: contraction {} then {}",
            m[0][ic],
            m[1][ic]
        );
    }
}

/// A displacement-controlled cell reports its prescribed contraction as the
/// measured one (to round-off) and pulls inward (positive pressure).
#[test]
fn a_displacement_cell_measures_its_prescribed_contraction() {
    let spec = SceneSpec::from_toml(&cell_scene("displacement", 4.0)).unwrap();
    let mut scene = spec.build().unwrap();
    let (eps, m) = solve_scene(scene.as_mut());
    let (ic, ip) = (
        measure_index(CELL_CONTRACTION),
        measure_index(CELL_PRESSURE),
    );
    for (k, &e) in eps.iter().enumerate() {
        assert!(
            (m[k][ic] - e).abs() < 1e-12,
            "step {k}: {} against {e}",
            m[k][ic]
        );
        assert!(m[k][ip] > 0.0, "step {k}: pressure {} Pa", m[k][ip]);
    }
}

/// The pressure a displacement-controlled circular cell reports is the
/// energy's derivative: with the surface nodes at `p_i = c + R e_i` moved
/// by `-eps (p_i - c)`, `dU/d eps = -sum r_i . (p_i - c) = R sum r_i . n_i`,
/// so `p = sum r_i . n_i / (h_ref 2 pi R) = (dU/d eps) / (h_ref 2 pi r0^2)`.
/// `dU/d eps` by central differences over +-2e-5 of contraction about 5 %,
/// each neighbour solved from the 5 % state (the same branch): truncation
/// `(d / eps)^2` about 1e-7, the energies' round-off about 1e-9 of the
/// derivative; within 1e-7 (measured 2e-9).
#[test]
fn a_displacement_cells_pressure_is_the_energy_derivative() {
    use fibernet_core::model::EnergyModel;
    use fibernet_core::scene::CellScene;
    let (eps, d) = (0.05, 2e-5);
    let SceneSpec::Cell(spec) = SceneSpec::from_toml(&cell_scene("displacement", 1.0)).unwrap()
    else {
        unreachable!()
    };
    let mut scene = CellScene::build(&spec).unwrap();
    let full = spec.contraction.max;
    // Load factors of eps - d, eps, eps + d: the path to eps, then each
    // neighbour from there.
    let targets = [eps / full];
    let u0 = vec![0.0; scene.model.n_free()];
    let mut newton = Newton::new(NewtonOptions::default());
    let opts = fibernet_core::solve::StepOptions::default();
    let base = fibernet_core::solve::solve_path_at(
        &mut scene.model,
        &targets,
        &u0,
        &mut newton,
        None,
        &opts,
        &mut |_| {},
    );
    assert!(base.failure.is_none(), "{:?}", base.failure);
    let at = base.steps.last().unwrap();
    let energy_at = |model: &mut fibernet_core::model::FrameModel, e: f64| -> f64 {
        let mut newton = Newton::new(NewtonOptions::default());
        let r = fibernet_core::solve::solve_path_at(
            model,
            &[e / full],
            &at.u,
            &mut newton,
            None,
            &fibernet_core::solve::StepOptions {
                path_tolerance: f64::INFINITY,
                ..Default::default()
            },
            &mut |_| {},
        );
        assert!(r.failure.is_none(), "{:?}", r.failure);
        r.steps[0].energy
    };
    let (_, m) = {
        let spec = SceneSpec::Cell(CellSceneSpec {
            contraction: fibernet_core::params::ContractionSpec {
                max: eps,
                step: eps,
            },
            ..spec.clone()
        });
        let mut s = spec.build().unwrap();
        solve_scene(s.as_mut())
    };
    let p = m[0][measure_index(CELL_PRESSURE)];
    let up = energy_at(&mut scene.model, eps + d);
    let um = energy_at(&mut scene.model, eps - d);
    let du = (up - um) / (2.0 * d);
    let (h, area) = (spec.network.h_ref_um, spec.cells.area_um2);
    // 2 pi r0^2 = 2 x the cell's area.
    let want = du / (h * 2.0 * area);
    eprintln!(
        "pressure {p} Pa, (dU/deps) / (h 2 pi r0^2) = {want} Pa: {:.2e}",
        p / want - 1.0
    );
    assert!(p > 0.0);
    assert!(
        (p / want - 1.0).abs() < 1e-7,
        "pressure {p} Pa against dU/deps / (h 2 pi r0^2) = {want} Pa"
    );
}

/// Each surface node of a traction cell carries `p h_ref s_i n_i`, its
/// share of the perimeter's load, with `s_i` and `n_i` computed here from
/// the nodes alone: sorted by their parametric angle `t_i` on the ellipse,
/// node `i` owns the arc between the parameter midpoints to its
/// neighbours, integrated by Simpson's rule over 2 000 panels of
/// `|dp/dt| = sqrt(a^2 sin^2 t + b^2 cos^2 t)`; `n_i` is the unit inward
/// normal `-(cos t / a, sin t / b)` normalised. For AR 1 and AR 4: to 1e-11
/// of the mean nodal force (measured 1.3e-13; the code integrates by
/// Gauss-Legendre), the arcs summing to the perimeter within 1e-11
/// (measured 4.9e-14).
#[test]
fn each_surface_node_carries_its_share_of_the_pressure() {
    use fibernet_core::scene::CellScene;
    for ar in [1.0, 4.0] {
        let SceneSpec::Cell(spec) = SceneSpec::from_toml(&cell_scene("traction", ar)).unwrap()
        else {
            unreachable!()
        };
        let scene = CellScene::build(&spec).unwrap();
        let cell = scene.cells[0];
        // The ellipse frame is the global one turned by nothing.
        assert_eq!(cell.angle, 0.0);
        let (p, h) = (spec.cells.pressure_pa.unwrap(), spec.network.h_ref_um);
        let nodes = &scene.model.frame.nodes;
        let local = |q: [f64; 2]| [q[0] - cell.centre[0], q[1] - cell.centre[1]];
        let mut own: Vec<(f64, u32)> = scene
            .cell_nodes
            .iter()
            .map(|&i| {
                let q = local(nodes[i as usize]);
                ((q[1] / cell.b).atan2(q[0] / cell.a), i)
            })
            .collect();
        own.sort_by(|x, y| x.0.total_cmp(&y.0));
        let speed = |t: f64| (cell.a * t.sin()).hypot(cell.b * t.cos());
        let arc = |t0: f64, t1: f64| {
            let n = 2000;
            let dt = (t1 - t0) / n as f64;
            let mut sum = speed(t0) + speed(t1);
            for k in 1..n {
                sum += if k % 2 == 1 { 4.0 } else { 2.0 } * speed(t0 + k as f64 * dt);
            }
            sum * dt / 3.0
        };
        let tau = 2.0 * std::f64::consts::PI;
        let m = own.len();
        assert!(m > 8, "AR {ar}: {m} surface nodes");
        let force = |i: u32, c: usize| {
            scene
                .model
                .loads
                .forces
                .get(&(3 * i + c as u32))
                .copied()
                .unwrap_or(0.0)
        };
        let scale = p * h * cell.perimeter() / m as f64;
        let mut total = 0.0;
        let mut worst = 0.0f64;
        for k in 0..m {
            let (t, i) = own[k];
            let prev = if k == 0 {
                own[m - 1].0 - tau
            } else {
                own[k - 1].0
            };
            let next = if k + 1 == m {
                own[0].0 + tau
            } else {
                own[k + 1].0
            };
            let s_i = arc(0.5 * (prev + t), 0.5 * (t + next));
            total += s_i;
            let (nx, ny) = (t.cos() / cell.a, t.sin() / cell.b);
            let n = nx.hypot(ny);
            let want = [-p * h * s_i * nx / n, -p * h * s_i * ny / n];
            for (c, w) in want.iter().enumerate() {
                let got = force(i, c);
                worst = worst.max((got - w).abs() / scale);
                assert!(
                    (got - w).abs() <= 1e-11 * scale,
                    "AR {ar}, node {i}: force {c} {got} pN against {w} pN"
                );
            }
        }
        println!(
            "AR {ar}: nodal forces within {worst:.1e} of the mean, arcs sum {:.1e} off",
            total / cell.perimeter() - 1.0
        );
        assert!(
            (total / cell.perimeter() - 1.0).abs() < 1e-11,
            "AR {ar}: arcs sum to {total}"
        );
    }
}

/// The stored total energy of a step is the strain energy minus the work
/// of the nodal loads (docs/file-layout.md, `steps/total_energy`): for a
/// traction cell, whose surface nodes carry `lambda f`, the path's energy
/// equals the elements' summed energies minus `lambda f . u`, to 1e-12;
/// the work is a fair share of it (the test sees a load).
#[test]
fn the_total_energy_is_strain_energy_minus_the_loads_work() {
    use fibernet_core::model::FieldModel;
    use fibernet_core::scene::CellScene;
    let SceneSpec::Cell(spec) = SceneSpec::from_toml(&cell_scene("traction", 1.0)).unwrap() else {
        unreachable!()
    };
    let mut scene = CellScene::build(&spec).unwrap();
    let forces = scene.model.loads.forces.clone();
    assert!(!forces.is_empty());
    let res = run(
        &mut scene.model,
        2,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    for step in &res.steps {
        let f = scene.model.state(&step.u, step.load_factor);
        let strain: f64 = f.energy.iter().sum();
        let work: f64 = forces
            .iter()
            .map(|(&dof, &v)| step.load_factor * v * f.displacement[dof as usize])
            .sum();
        assert!(
            work > 0.1 * strain,
            "work {work} against strain energy {strain}"
        );
        let total = strain - work;
        assert!(
            (step.energy - total).abs() <= 1e-12 * strain,
            "energy {} against {strain} - {work} = {total}",
            step.energy
        );
    }
}

/// Bad traction input gets a clear error naming the field.
#[test]
fn traction_fields_are_validated() {
    let text = cell_scene("displacement", 1.0)
        .replace("[contraction]", "pressure_pa = 10.0\n[contraction]");
    let err = SceneSpec::from_toml(&text).unwrap().validate().unwrap_err();
    assert!(err.to_string().contains("cells.pressure_pa"), "{err}");
    let text = cell_scene("traction", 1.0).replace("pressure_pa = 30.0\n", "");
    let err = SceneSpec::from_toml(&text).unwrap().validate().unwrap_err();
    assert!(err.to_string().contains("cells.pressure_pa"), "{err}");
    let text = cell_scene("traction", 1.0).replace("30.0", "-1.0");
    let err = SceneSpec::from_toml(&text).unwrap().validate().unwrap_err();
    assert!(err.to_string().contains("cells.pressure_pa"), "{err}");
}

/// A traction cell whose surface reaches its centre is not a physical
/// state: the scene says so (the runner then ends the path there with
/// that cause); the same displacement of a displacement cell passes, and
/// a surface halfway in passes.
#[test]
fn a_traction_surface_through_its_centre_is_unphysical() {
    for (boundary, shrink, rejected) in [
        ("traction", 0.5, false),
        ("traction", 1.0, true),
        ("displacement", 1.0, false),
    ] {
        let spec = SceneSpec::from_toml(&cell_scene(boundary, 1.0)).unwrap();
        let mut scene = spec.build().unwrap();
        let nodes: Vec<[f64; 2]> = scene.model().mesh().nodes.to_vec();
        let n_free = scene.model().n_free();
        let mut fields = scene.model().state(&vec![0.0; n_free], 1.0);
        // Every node moved towards the cell centre (the origin) by `shrink`
        // of its distance.
        for (i, p) in nodes.iter().enumerate() {
            fields.displacement[3 * i] = -shrink * p[0];
            fields.displacement[3 * i + 1] = -shrink * p[1];
        }
        let why = scene.check_state(&fields);
        assert_eq!(why.is_some(), rejected, "{boundary} {shrink}: {why:?}");
        if let Some(w) = why {
            assert!(
                w.contains("passed its centre") && w.contains("cells.pressure_pa"),
                "{w}"
            );
        }
    }
}
