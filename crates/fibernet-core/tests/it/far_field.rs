//! The continuum far field around a network: the annulus mesh keeps every
//! fiber end on the interface, the coupled model's energy is the sum of its
//! parts with a consistent gradient and tangent, and the interface passes
//! the fibers' forces to the sheet's clamped outer edge.

use fibernet_core::beam::corotate;
use fibernet_core::continuum::annulus::{self, AnnulusSpec};
use fibernet_core::continuum::attached::AttachedSheet;
use fibernet_core::continuum::sheet::SheetMaterial;
use fibernet_core::continuum::surround::{surround, FarFieldGrid};
use fibernet_core::continuum::triangle::{self, Tri6};
use fibernet_core::frame::Frame;
use fibernet_core::loads::{Loads, THETA, UX, UY};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;
use fibernet_core::solve::{Newton, NewtonOptions};

use crate::common::{material, run};

/// A lattice of straight fibers across `[-10, 10]^2` at uneven offsets,
/// with one diagonal: nodes at crossings, fiber ends on the edge.
fn network() -> (Frame, Vec<u32>) {
    let h = 10.0;
    let at = [-7.0, -2.5, 1.0, 6.0];
    let mut nodes: Vec<[f64; 2]> = Vec::new();
    let id = |p: [f64; 2], nodes: &mut Vec<[f64; 2]>| -> u32 {
        if let Some(k) = nodes
            .iter()
            .position(|q| (q[0] - p[0]).abs() < 1e-12 && (q[1] - p[1]).abs() < 1e-12)
        {
            return k as u32;
        }
        nodes.push(p);
        (nodes.len() - 1) as u32
    };
    let mut elements = Vec::new();
    for &c in &at {
        for horizontal in [true, false] {
            let mut line: Vec<[f64; 2]> = std::iter::once(-h)
                .chain(at.iter().copied())
                .chain(std::iter::once(h))
                .map(|s| if horizontal { [s, c] } else { [c, s] })
                .collect();
            line.dedup();
            let ids: Vec<u32> = line.iter().map(|&p| id(p, &mut nodes)).collect();
            for w in ids.windows(2) {
                elements.push([w[0], w[1]]);
            }
        }
    }
    // A diagonal from the bottom edge to the right edge through no crossing.
    let (a, b) = (id([4.0, -h], &mut nodes), id([h, -4.5], &mut nodes));
    elements.push([a, b]);
    let edge = (0..nodes.len() as u32)
        .filter(|&i| {
            let p = nodes[i as usize];
            (p[0].abs() - h).abs() < 1e-12 || (p[1].abs() - h).abs() < 1e-12
        })
        .collect();
    let section = material(0.2, BeamTheory::Timoshenko).section();
    (Frame::uniform(nodes, elements, section), edge)
}

const GRID: FarFieldGrid = FarFieldGrid {
    size_factor: 6.0,
    h_inner_um: None,
    h_far_over_width: 1.0,
    grading: 0.3,
    min_angle_deg: 25.0,
    quadratic: true,
};

const SHEET: SheetMaterial = SheetMaterial {
    mu_pa: 100.0,
    bulk_modulus_pa: None,
    thickness_um: 1.0,
};

/// A compressible sheet whose bulk modulus equals its shear modulus
/// (`lambda = 0`: a 2-D Poisson ratio of 0, the softest allowed).
const COMPRESSIBLE: SheetMaterial = SheetMaterial {
    bulk_modulus_pa: Some(100.0),
    ..SHEET
};

/// The network with its far field, the loaded node pulled by `pull` um in x.
fn coupled(pull: f64) -> (FrameModel, Vec<u32>, Vec<u32>, u32) {
    let (mut frame, edge) = network();
    let n_network = frame.nodes.len();
    let far = surround(&frame.nodes, &edge, [10.0, 10.0], &GRID).unwrap();
    frame.nodes.extend(&far.new_nodes);
    let mut loads = Loads::new(3);
    for n in n_network as u32..frame.nodes.len() as u32 {
        loads.prescribe(n, THETA, 0.0);
    }
    for &n in &far.outer_nodes {
        loads.prescribe(n, UX, 0.0).prescribe(n, UY, 0.0);
    }
    let pulled = frame
        .nodes
        .iter()
        .position(|p| (p[0] - 1.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12)
        .unwrap() as u32;
    loads
        .prescribe(pulled, UX, pull)
        .prescribe(pulled, UY, 0.0)
        .prescribe(pulled, THETA, 0.0);
    let sheet =
        AttachedSheet::new(&frame.nodes, far.element_type, far.connectivity, SHEET).unwrap();
    let model = FrameModel::with_sheet(frame, loads, sheet).unwrap();
    (model, edge, far.outer_nodes, pulled)
}

/// The element vector `(ux, uy, theta)` of nodes `i` and `j` of a full
/// displacement vector.
fn element_dofs(full: &[f64], i: usize, j: usize) -> [f64; 6] {
    std::array::from_fn(|k| full[3 * if k < 3 { i } else { j } + k % 3])
}

/// The converged steps of `model` along `steps` equal steps, by Newton.
fn newton_path(model: &mut dyn EnergyModel, steps: usize) -> Vec<fibernet_core::solve::StepRecord> {
    let u0 = vec![0.0; model.n_free()];
    let res = fibernet_core::solve::solve_path(
        model,
        steps,
        &u0,
        &mut Newton::new(NewtonOptions::default()),
        None,
        &fibernet_core::solve::StepOptions::default(),
        &mut |_| {},
    );
    assert!(res.failure.is_none(), "{:?}", res.failure);
    res.steps
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn the_annulus_keeps_every_interface_vertex_and_fills_the_ring() {
    // Interface vertices along a 20 x 20 square, some 0.01 um apart.
    let mut rng = Rng(7);
    let mut inner = Vec::new();
    let h = 10.0;
    for side in 0..4 {
        let mut s: Vec<f64> = (0..9).map(|_| -h + 2.0 * h * rng.next()).collect();
        s.push(s[0] + 0.01);
        s.sort_by(f64::total_cmp);
        for t in s {
            inner.push(match side {
                0 => [t, -h],
                1 => [h, t],
                2 => [-t, h],
                _ => [-h, -t],
            });
        }
        inner.push(match side {
            0 => [h, -h],
            1 => [h, h],
            2 => [-h, h],
            _ => [-h, -h],
        });
    }
    inner.rotate_right(1);
    let spec = AnnulusSpec {
        inner: inner.clone(),
        outer_half_um: [80.0, 80.0],
        h_inner_um: 2.0,
        h_far_um: 20.0,
        grading: 0.3,
        min_angle_deg: 25.0,
        quadratic: true,
    };
    let m = annulus::mesh(&spec).unwrap();
    assert_eq!(m.inner_nodes.len(), inner.len());
    for (k, &n) in m.inner_nodes.iter().enumerate() {
        assert_eq!(m.nodes[n as usize], inner[k], "vertex {k}");
    }
    // The elements fill the ring exactly: outer area minus the square, to
    // round-off (1e-12; measured 3.3e-15).
    let area: f64 = m
        .connectivity
        .chunks_exact(6)
        .map(|ids| {
            let x: [[f64; 2]; 6] = std::array::from_fn(|a| m.nodes[ids[a] as usize]);
            triangle::area::<Tri6, 6>(&x)
        })
        .sum();
    let expected = 160.0 * 160.0 - 20.0 * 20.0;
    println!("ring area {:.1e} off", area / expected - 1.0);
    assert!(
        (area - expected).abs() < 1e-12 * expected,
        "area {area}, expected {expected}"
    );
    // No element inside the square.
    for ids in m.connectivity.chunks_exact(6) {
        let c: Vec<[f64; 2]> = ids[..3].iter().map(|&i| m.nodes[i as usize]).collect();
        let centroid = [
            (c[0][0] + c[1][0] + c[2][0]) / 3.0,
            (c[0][1] + c[1][1] + c[2][1]) / 3.0,
        ];
        assert!(
            centroid[0].abs() > h || centroid[1].abs() > h,
            "element inside at {centroid:?}"
        );
    }
    assert!(m.min_angle_deg >= 20.0, "min angle {}", m.min_angle_deg);
    let outer_ok = m.outer_nodes.iter().all(|&i| {
        let p = m.nodes[i as usize];
        ((p[0].abs() - 80.0).abs() < 1e-9) || ((p[1].abs() - 80.0).abs() < 1e-9)
    });
    assert!(outer_ok && m.outer_nodes.len() >= 4 * 8);
}

#[test]
fn the_coupled_energy_is_its_parts_with_a_consistent_gradient_and_tangent() {
    let (mut model, edge, _, _) = coupled(0.5);
    model.set_load_factor(0.3);
    let n = model.n_free();
    let mut rng = Rng(3);
    let u: Vec<f64> = (0..n).map(|_| 0.05 * (rng.next() - 0.5)).collect();
    // The parts, from the kernels directly.
    let mut full = vec![0.0; model.dofs.n_dof()];
    model.dofs.expand(&u, 0.3, &mut full);
    let f = &model.frame;
    let beams: f64 = (0..f.n_elements())
        .map(|e| {
            let [i, j] = f.elements[e].map(|k| k as usize);
            let d = element_dofs(&full, i, j);
            corotate(f.section(e), f.nodes[i], f.nodes[j], &d).energy_total()
        })
        .sum();
    let sheet = model.sheet.as_ref().unwrap();
    let sheet_energy: f64 = sheet
        .connectivity
        .chunks_exact(6)
        .map(|ids| {
            let x: [[f64; 2]; 6] = std::array::from_fn(|a| f.nodes[ids[a] as usize]);
            let d: [[f64; 2]; 6] = std::array::from_fn(|a| {
                let i = ids[a] as usize;
                [full[3 * i], full[3 * i + 1]]
            });
            triangle::energy::<Tri6, 6>(&x, &d, SHEET.law(), SHEET.thickness_um)
        })
        .sum();
    assert!(beams > 0.0 && sheet_energy > 0.0);
    let total = model.energy(&u);
    assert!(
        (total - beams - sheet_energy).abs() <= 1e-12 * total,
        "energy {total}, parts {beams} + {sheet_energy}"
    );
    // Gradient against central differences of the energy, tangent against
    // central differences of the gradient, on a few DOFs of each kind.
    let mut g = vec![0.0; n];
    let mut values = vec![0.0; model.pattern().nnz()];
    let e0 = model.hessian(&u, &mut g, &mut values).energy;
    assert!((e0 - total).abs() <= 1e-12 * total);
    let p = model.pattern().clone();
    let column = |j: usize| -> Vec<f64> {
        // K e_j from the upper triangle.
        let mut x = vec![0.0; n];
        x[j] = 1.0;
        let mut y = vec![0.0; n];
        p.sym_mul(&values, &x, &mut y);
        y
    };
    let step = 1e-6;
    let mut checked = 0;
    // Every free DOF of the interface nodes, and a sample of the rest.
    let interface: Vec<usize> = edge
        .iter()
        .flat_map(|&nd| (0..3).map(move |c| 3 * nd as usize + c))
        .map(|d| model.dofs.free_of[d])
        .filter(|&f| f != u32::MAX)
        .map(|f| f as usize)
        .collect();
    assert!(interface.len() >= 3 * edge.len() - 3);
    let sample: Vec<usize> = (0..n).step_by((n / 40).max(1)).collect();
    for j in interface.into_iter().chain(sample) {
        let mut up = u.clone();
        up[j] += step;
        let mut dn = u.clone();
        dn[j] -= step;
        let fd = (model.energy(&up) - model.energy(&dn)) / (2.0 * step);
        assert!(
            (fd - g[j]).abs()
                <= 1e-5 * (g[j].abs() + 1e-3 * g.iter().fold(0.0, |m: f64, v| m.max(v.abs()))),
            "gradient {j}: {} vs fd {fd}",
            g[j]
        );
        let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
        model.gradient(&up, &mut gp);
        model.gradient(&dn, &mut gm);
        let k = column(j);
        let scale = k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            let fd = (gp[i] - gm[i]) / (2.0 * step);
            assert!(
                (fd - k[i]).abs() <= 1e-5 * scale,
                "tangent ({i}, {j}): {} vs fd {fd}",
                k[i]
            );
        }
        checked += 1;
    }
    assert!(checked >= 20 + 3 * edge.len() - 3);
}

#[test]
fn a_local_solve_sees_the_triangles_it_touches() {
    // The restriction to the unknowns near the interface (beams and
    // triangles touching them) has the whole model's gradient there, to
    // round-off (1e-12 of the largest, as relax.rs; measured 0: the same
    // kernels on the same elements).
    let (mut model, edge, _, _) = coupled(0.5);
    model.set_load_factor(0.6);
    let n = model.n_free();
    let mut rng = Rng(11);
    let u: Vec<f64> = (0..n).map(|_| 0.05 * (rng.next() - 0.5)).collect();
    let mut inside = vec![false; n];
    for (f, &dof) in model.dofs.free_dofs.iter().enumerate() {
        let p = model.frame.nodes[dof as usize / 3];
        inside[f] = p[0] > 6.0 && p[0] < 14.0 && p[1].abs() < 8.0;
    }
    assert!(edge
        .iter()
        .any(|&nd| inside[model.dofs.free_of[3 * nd as usize] as usize]));
    let r = model.restrict(&u, &inside).expect("a restriction");
    assert_eq!(r.free.len(), inside.iter().filter(|&&b| b).count());
    let mut g = vec![0.0; n];
    model.gradient(&u, &mut g);
    let mut sub = r.model;
    let us: Vec<f64> = r.free.iter().map(|&f| u[f as usize]).collect();
    let mut gs = vec![0.0; us.len()];
    sub.gradient(&us, &mut gs);
    let scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let dev = r
        .free
        .iter()
        .enumerate()
        .map(|(k, &f)| (gs[k] - g[f as usize]).abs())
        .fold(0.0, f64::max);
    println!(
        "restricted gradient within {:.1e} of the largest",
        dev / scale
    );
    for (k, &f) in r.free.iter().enumerate() {
        assert!(
            (gs[k] - g[f as usize]).abs() <= 1e-12 * scale,
            "unknown {f}: restricted {} against whole {}",
            gs[k],
            g[f as usize]
        );
    }
}

#[test]
fn bad_far_fields_are_refused_with_the_field_and_the_rule() {
    use fibernet_core::scene::CellSceneSpec;
    let base = crate::common::ar4_scene_toml(0.05, 0.05).replace("60.0", "40.0");
    let refused = |extra: &str| {
        let text = format!("{base}{extra}");
        CellSceneSpec::from_toml(&text)
            .and_then(|s| s.validate().map(|_| s))
            .and_then(|s| fibernet_core::scene::CellScene::build(&s).map(|_| ()))
            .unwrap_err()
            .to_string()
    };
    let e = refused("[far_field]\nsize_factor = 10.0\n");
    assert!(
        e.contains("far_field.mu_pa") && e.contains("--mu-from"),
        "{e}"
    );
    let e = refused("[far_field]\nmu_pa = -5.0\n");
    assert!(e.contains("far_field.mu_pa") && e.contains("> 0"), "{e}");
    let e = refused("[far_field]\nmu_pa = 975.0\nbulk_modulus_pa = 500.0\n");
    assert!(
        e.contains("far_field.bulk_modulus_pa") && e.contains(">= far_field.mu_pa"),
        "{e}"
    );
    let e = refused("[far_field]\nmu_pa = 975.0\nsize_factor = 1.5\n");
    assert!(
        e.contains("far_field.size_factor") && e.contains("[2, 1000]"),
        "{e}"
    );
    let e = refused("[far_field]\nmu_pa = 975.0\nelement = \"quad\"\n");
    assert!(e.contains("element") || e.contains("quad"), "{e}");
    let traction = base.replace(
        "aspect_ratio = 4.0",
        "aspect_ratio = 4.0\nboundary = \"traction\"\npressure_pa = 10.0",
    );
    let e = CellSceneSpec::from_toml(&format!("{traction}[far_field]\nmu_pa = 975.0\n"))
        .unwrap()
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("far_field") && e.contains("traction"), "{e}");
    // A sheet node of its own whose rotation is left free has no stiffness.
    let (frame, edge) = network();
    let mut frame = frame;
    let far = surround(&frame.nodes, &edge, [10.0, 10.0], &GRID).unwrap();
    frame.nodes.extend(&far.new_nodes);
    let mut loads = Loads::new(3);
    for &nd in &far.outer_nodes {
        loads.prescribe(nd, UX, 0.0).prescribe(nd, UY, 0.0);
    }
    let sheet =
        AttachedSheet::new(&frame.nodes, far.element_type, far.connectivity, SHEET).unwrap();
    let e = FrameModel::with_sheet(frame, loads, sheet)
        .unwrap_err()
        .to_string();
    assert!(e.contains("rotation is free"), "{e}");
}

#[test]
fn the_interface_passes_the_fibers_forces_to_the_outer_edge() {
    let (mut model, edge, outer, pulled) = coupled(1.0);
    let res = run(
        &mut model,
        2,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let u = &res.steps.last().unwrap().u;
    let fields = model.fields(u, 1.0);
    let full: Vec<f64> = fields.displacement.iter().flatten().copied().collect();
    // The fibers' forces on the interface nodes, from the beam kernel.
    let f = &model.frame;
    let mut on_edge = [0.0f64; 2];
    for e in 0..f.n_elements() {
        let [i, j] = f.elements[e].map(|k| k as usize);
        let d = element_dofs(&full, i, j);
        let force = corotate(f.section(e), f.nodes[i], f.nodes[j], &d).force();
        for (a, node) in [i, j].into_iter().enumerate() {
            if edge.contains(&(node as u32)) {
                on_edge[0] += force[3 * a];
                on_edge[1] += force[3 * a + 1];
            }
        }
    }
    let mut at_outer = [0.0f64; 2];
    for &n in &outer {
        at_outer[0] += fields.reaction[n as usize][0];
        at_outer[1] += fields.reaction[n as usize][1];
    }
    let pull = fields.reaction[pulled as usize];
    assert!(
        pull[0] > 0.0,
        "the pulled node needs a force along x: {pull:?}"
    );
    // The fibers push on the interface what the sheet's clamped edge holds,
    // and the outer edge holds what the pulled node gets.
    for c in 0..2 {
        assert!(
            (on_edge[c] - at_outer[c]).abs() <= 1e-8 * pull[0],
            "component {c}: fibers on the interface {}, outer reaction {}",
            on_edge[c],
            at_outer[c]
        );
        assert!(
            (at_outer[c] + pull[c]).abs() <= 1e-8 * pull[0],
            "component {c}: outer {} against pulled {}",
            at_outer[c],
            pull[c]
        );
    }
    assert!(model.sheet_energy(&full) > 0.0);
}

/// A cell scene with a far field of modulus `mu_pa` (none: clamped edge),
/// solved to 5 % contraction: its measures and the built scene.
fn cell_scene(mu_pa: Option<f64>) -> (Vec<f64>, fibernet_core::scene::CellScene) {
    use fibernet_core::scene::{CellScene, CellSceneSpec};
    let mut text = crate::common::ar4_scene_toml(0.05, 0.05).replace("60.0", "40.0");
    if let Some(mu) = mu_pa {
        text.push_str(&format!(
            "[far_field]\nmu_pa = {mu}\nsize_factor = 8.0\nelement = \"tri3\"\n"
        ));
    }
    let spec = CellSceneSpec::from_toml(&text).unwrap();
    let mut scene = CellScene::build(&spec).unwrap();
    let (_, measures) = crate::common::solve_scene(&mut scene);
    (measures.last().unwrap().clone(), scene)
}

#[test]
fn a_cell_scene_hands_its_network_edge_to_the_far_field() {
    use fibernet_core::scene::Scene;
    let (clamped, plain) = cell_scene(None);
    let (soft, scene) = cell_scene(Some(975.0));
    let far = scene.far_field.as_ref().unwrap();
    let sheet = scene.model.sheet.as_ref().unwrap();
    // Every node the clamped scene held on the edge is a node of the sheet,
    // and its rotation is free.
    assert_eq!(far.network_nodes, plain.model.frame.n_nodes());
    for &n in &plain.fixed_nodes {
        assert!(
            sheet.connectivity.contains(&n),
            "edge node {n} is not in the sheet"
        );
        assert_ne!(scene.model.dofs.free_of[3 * n as usize + 2], u32::MAX);
    }
    // A soft far field lets the cell contract against less: the pressure the
    // cell needs for the same contraction drops, and the sheet holds energy.
    let (p_clamped, p_soft) = (clamped[3], soft[3]);
    assert!(
        p_soft > 0.0 && p_soft < p_clamped,
        "pressure {p_soft} Pa, clamped {p_clamped} Pa"
    );
    assert!(
        soft[4] > 0.0 && soft[4] < 1.0,
        "far-field share {}",
        soft[4]
    );
    assert_eq!(scene.measures().len(), 5);
    // A far field 10^4 times stiffer than the network holds its edge as
    // pins do (translations held, rotations free): the same network with
    // its edge pinned needs the same cell pressure, to 1 %, and the far
    // field holds below 1 % of the energy. Measured 3.2e-3 and 3.3e-3: the
    // far field's finite stiffness (G0 / mu = 1e-4, raised by the point
    // attachment at the edge nodes), a difference of the limit case, not
    // an error, the same on every machine.
    let mut loads = plain.model.loads.clone();
    for &n in &plain.fixed_nodes {
        loads.prescribed.remove(&(3 * n + 2));
    }
    let mut pinned = FrameModel::new(plain.model.frame.clone(), loads).unwrap();
    let res = run(
        &mut pinned,
        1,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let f = pinned.fields(&res.steps[0].u, 1.0);
    let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
    let (_, p_pinned) = plain.cell_measures(&flat(&f.displacement), &flat(&f.reaction));
    let (stiff, _) = cell_scene(Some(1e7));
    println!(
        "stiff far field: pressure {:.2e} off the pinned edge's, energy share {:.2e}",
        stiff[3] / p_pinned - 1.0,
        stiff[4]
    );
    assert!(
        p_soft < p_pinned && p_pinned < p_clamped,
        "pinned {p_pinned} Pa between soft {p_soft} and clamped {p_clamped}"
    );
    assert!(
        (stiff[3] - p_pinned).abs() < 1e-2 * p_pinned,
        "stiff far field {} Pa, pinned edge {p_pinned} Pa",
        stiff[3]
    );
    assert!(
        stiff[4] < 1e-2,
        "a stiff far field holds {} of the energy",
        stiff[4]
    );
}

#[test]
fn the_attached_sheet_alone_is_the_plain_sheet() {
    // The ring around a square hole whose edge vertices are pulled inward:
    // as the far field of a frame (3 DOFs per node, the sheet's rotations
    // held, one beam with both ends clamped and so no energy) and as a
    // plain sheet (2 DOFs per node), the same states and energies, for the
    // incompressible and a compressible law.
    for sheet_material in [SHEET, COMPRESSIBLE] {
        attached_equals_plain(sheet_material);
    }
}

fn attached_equals_plain(sheet_material: SheetMaterial) {
    use fibernet_core::continuum::sheet::SheetModel;
    let h = 10.0;
    let n = 8;
    let mut inner = Vec::new();
    for side in 0..4 {
        for k in 0..n {
            let t = -h + 2.0 * h * k as f64 / n as f64;
            inner.push(match side {
                0 => [t, -h],
                1 => [h, t],
                2 => [-t, h],
                _ => [-h, -t],
            });
        }
    }
    let m = annulus::mesh(&AnnulusSpec {
        inner,
        outer_half_um: [40.0, 40.0],
        h_inner_um: 2.5,
        h_far_um: 10.0,
        grading: 0.3,
        min_angle_deg: 25.0,
        quadratic: true,
    })
    .unwrap();
    let pull = |p: [f64; 2]| [-0.1 * p[0], -0.05 * p[1]];
    let (mut sheet_loads, mut frame_loads) = (Loads::new(2), Loads::new(3));
    for &nd in &m.inner_nodes {
        let u = pull(m.nodes[nd as usize]);
        sheet_loads.prescribe(nd, UX, u[0]).prescribe(nd, UY, u[1]);
        frame_loads.prescribe(nd, UX, u[0]).prescribe(nd, UY, u[1]);
    }
    for &nd in &m.outer_nodes {
        sheet_loads.prescribe(nd, UX, 0.0).prescribe(nd, UY, 0.0);
        frame_loads.clamp(nd);
    }
    for nd in 0..m.nodes.len() as u32 {
        frame_loads.prescribe(nd, THETA, 0.0);
    }
    let mut plain = SheetModel::new(
        m.nodes.clone(),
        m.element_type,
        m.connectivity.clone(),
        sheet_material,
        sheet_loads,
    )
    .unwrap();
    let (a, b) = (m.outer_nodes[0], m.outer_nodes[1]);
    let section = material(0.2, BeamTheory::Timoshenko).section();
    let frame = Frame::uniform(m.nodes.clone(), vec![[a, b]], section);
    let sheet = AttachedSheet::new(
        &m.nodes,
        m.element_type,
        m.connectivity.clone(),
        sheet_material,
    )
    .unwrap();
    let mut attached = FrameModel::with_sheet(frame, frame_loads, sheet).unwrap();
    assert_eq!(attached.n_free(), plain.n_free());
    let (sp, sa) = (newton_path(&mut plain, 2), newton_path(&mut attached, 2));
    for (p, q) in sp.iter().zip(&sa) {
        assert!(p.energy > 0.0);
        assert!(
            (p.energy - q.energy).abs() <= 1e-10 * p.energy,
            "energy {} against {}",
            p.energy,
            q.energy
        );
        let scale = p.u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // Both number the free translations in increasing node order.
        for (x, y) in p.u.iter().zip(&q.u) {
            assert!((x - y).abs() <= 1e-8 * scale, "{x} against {y}");
        }
    }
}

#[test]
fn the_far_field_decays_as_the_plane_solution() {
    // A circular network edge (radius a, 96 vertices) contracted radially
    // by eps in a far field 40 times larger: in plane elasticity the ring
    // carries u_r = B (1 / r - r / R^2), B = -eps a / (1 / a - a / R^2)
    // (pure shear, whatever the bulk modulus: the strain B / r^2 is
    // traceless), so u_r r = -eps a^2 far from the outer edge. Between 2 a
    // and 4 a the sheet's nodes follow that law to 1 % (one strength for
    // every node; measured within 2.7e-3 of the mean over the three sheets,
    // the graded mesh's discretisation error); the strength is that of the
    // held circle within 3 % (measured 1.4-2.2 % below): the
    // edge is held at its vertices only, the sheet between them free, as
    // between fiber ends (2 % softer at this spacing). The same for a
    // compressible sheet whose bulk modulus equals its shear modulus, and
    // one 20 times stiffer in bulk: the decay does not see the bulk modulus.
    for sheet_material in [
        SHEET,
        COMPRESSIBLE,
        SheetMaterial {
            bulk_modulus_pa: Some(20.0 * SHEET.mu_pa),
            ..SHEET
        },
    ] {
        decays_as_the_plane_solution(sheet_material);
    }
}

fn decays_as_the_plane_solution(sheet_material: SheetMaterial) {
    use fibernet_core::continuum::sheet::SheetModel;
    let (a, eps, half) = (10.0, 1e-3, 400.0);
    let inner: Vec<[f64; 2]> = (0..96)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 96.0;
            [a * t.cos(), a * t.sin()]
        })
        .collect();
    let m = annulus::mesh(&AnnulusSpec {
        inner,
        outer_half_um: [half, half],
        h_inner_um: 0.7,
        h_far_um: 40.0,
        grading: 0.2,
        min_angle_deg: 25.0,
        quadratic: true,
    })
    .unwrap();
    let mut loads = Loads::new(2);
    for &nd in &m.inner_nodes {
        let p = m.nodes[nd as usize];
        loads
            .prescribe(nd, UX, -eps * p[0])
            .prescribe(nd, UY, -eps * p[1]);
    }
    for &nd in &m.outer_nodes {
        loads.prescribe(nd, UX, 0.0).prescribe(nd, UY, 0.0);
    }
    let mut sheet = SheetModel::new(
        m.nodes.clone(),
        m.element_type,
        m.connectivity.clone(),
        sheet_material,
        loads,
    )
    .unwrap();
    let steps = newton_path(&mut sheet, 1);
    let f = fibernet_core::model::FieldModel::state(&mut sheet, &steps[0].u, 1.0);
    let b = -eps * a / (1.0 / a - a / (half * half));
    let mut ratios = Vec::new();
    for (i, p) in m.nodes.iter().enumerate() {
        let r = p[0].hypot(p[1]);
        if !(2.0 * a..=4.0 * a).contains(&r) {
            continue;
        }
        let u = [f.displacement[2 * i], f.displacement[2 * i + 1]];
        let ur = (u[0] * p[0] + u[1] * p[1]) / r;
        ratios.push((r, ur / (b * (1.0 / r - r / (half * half)))));
    }
    assert!(ratios.len() > 50, "{} nodes checked", ratios.len());
    let mean = ratios.iter().map(|x| x.1).sum::<f64>() / ratios.len() as f64;
    let spread = ratios
        .iter()
        .map(|x| (x.1 / mean - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "{} nodes: within {spread:.2e} of the mean {mean:.4}",
        ratios.len()
    );
    for &(r, q) in &ratios {
        assert!(
            (q / mean - 1.0).abs() <= 0.01,
            "{sheet_material:?}: r = {r:.2} um: {q:.4} of the law, mean {mean:.4}"
        );
    }
    assert!(
        (mean - 1.0).abs() <= 0.03,
        "{sheet_material:?}: strength {mean:.4} of the held circle's"
    );
}

/// The boundary check warns exactly above 2 % of the energy near the edge,
/// with a message of its own when a far field takes over there: a cell
/// scene's warnings for measured shares around the limit (the share is
/// the first measure; `run_scene.rs` holds it to its recomputation).
#[test]
fn the_boundary_check_warns_above_2_percent_with_or_without_a_far_field() {
    let base = crate::common::ar4_scene_toml(0.05, 0.05).replace("60.0", "40.0");
    for (extra, says) in [
        ("", "enlarge the domain"),
        (
            "[far_field]\nmu_pa = 975.0\n",
            "where the far field takes over",
        ),
    ] {
        let spec = fibernet_core::scene::SceneSpec::from_toml(&format!("{base}{extra}")).unwrap();
        let scene = spec.build().unwrap();
        let n = scene.measures().len();
        let steps = |shares: &[f64]| -> Vec<Vec<f64>> {
            shares
                .iter()
                .map(|&x| {
                    let mut m = vec![0.0; n];
                    m[0] = x;
                    m
                })
                .collect()
        };
        for quiet in [[0.0, 0.0199], [0.01, 0.02]] {
            assert!(
                scene.warnings(&steps(&quiet)).is_empty(),
                "{extra}: {quiet:?}"
            );
        }
        let w = scene.warnings(&steps(&[0.0201, 0.005]));
        assert_eq!(w.len(), 1, "{extra}: {w:?}");
        assert!(
            w[0].contains("boundary check failed: up to 2.0 %")
                && w[0].contains("(limit 2 %)")
                && w[0].contains(says),
            "{extra}: {w:?}"
        );
    }
}
