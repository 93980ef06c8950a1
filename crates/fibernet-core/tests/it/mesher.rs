//! Graded meshes of a rectangle with elliptical holes: area, quality,
//! nodes on the holes, grading, and a contracting hole solved on one
//! against the linear solution.

use fibernet_core::continuum::mesher::{mesh, min_angle, MeshSpec, SheetMesh};
use fibernet_core::continuum::sheet::{SheetMaterial, SheetModel};
use fibernet_core::continuum::triangle::{self, Tri3, Tri6};
use fibernet_core::geometry::Ellipse;
use fibernet_core::loads::{Loads, UX, UY};
use fibernet_core::mesh::ElementType;
use fibernet_core::model::FieldModel;

const R0: f64 = 3.989_422_804_014_327; // sqrt(50 / pi)

fn cell(ar: f64, x: f64) -> Ellipse {
    Ellipse {
        centre: [x, 0.0],
        a: R0 * ar.sqrt(),
        b: R0 / ar.sqrt(),
        angle: 0.0,
    }
}

fn spec(holes: Vec<Ellipse>, w: f64, h: f64, quadratic: bool) -> MeshSpec {
    let b = holes.iter().map(|e| e.b).fold(f64::INFINITY, f64::min);
    MeshSpec {
        width_um: w,
        height_um: h,
        h_hole_um: (0.1 * R0).min(b / 4.0),
        h_far_um: 2.0 * R0,
        grading: 0.3,
        min_angle_deg: 25.0,
        quadratic,
        holes,
    }
}

fn area(m: &SheetMesh) -> f64 {
    let k = m.element_type.arity();
    m.connectivity
        .chunks_exact(k)
        .map(|c| match m.element_type {
            ElementType::Tri6 => {
                triangle::area::<Tri6, 6>(&[0, 1, 2, 3, 4, 5].map(|a| m.nodes[c[a] as usize]))
            }
            _ => triangle::area::<Tri3, 3>(&[0, 1, 2].map(|a| m.nodes[c[a] as usize])),
        })
        .sum()
}

fn check(m: &SheetMesh, s: &MeshSpec, area_tol: f64) {
    let exact = s.width_um * s.height_um
        - s.holes
            .iter()
            .map(|e| std::f64::consts::PI * e.a * e.b)
            .sum::<f64>();
    let a = area(m);
    println!("area {:.1e} off", a / exact - 1.0);
    assert!(
        (a - exact).abs() < area_tol * exact,
        "area {a} against {exact}"
    );
    assert!(
        m.min_angle_deg >= 24.9,
        "smallest angle {}",
        m.min_angle_deg
    );
    for &(i, h) in &m.hole_nodes {
        let l = s.holes[h as usize].level(m.nodes[i as usize]);
        assert!((l - 1.0).abs() < 1e-12, "hole node {i}: level {l}");
    }
    for p in &m.nodes {
        for e in &s.holes {
            assert!(e.level(*p) > 1.0 - 1e-9, "node {p:?} inside a hole");
        }
    }
    assert!(!m.edge_nodes.is_empty());
    // Grading: edges on a hole about h_hole (their mean within 25 %;
    // measured 0.997-0.999 h_hole), none longer than 1.6 h_far.
    let k = m.element_type.arity();
    let mut on_hole = (0.0, 0usize);
    let mut longest = 0.0f64;
    let holes: std::collections::HashSet<u32> = m.hole_nodes.iter().map(|h| h.0).collect();
    for c in m.connectivity.chunks_exact(k) {
        for e in 0..3 {
            let (i, j) = (c[e], c[(e + 1) % 3]);
            let (p, q) = (m.nodes[i as usize], m.nodes[j as usize]);
            let l = (p[0] - q[0]).hypot(p[1] - q[1]);
            longest = longest.max(l);
            if holes.contains(&i) && holes.contains(&j) {
                on_hole = (on_hole.0 + l, on_hole.1 + 1);
            }
        }
        let t = [0, 1, 2].map(|a| m.nodes[c[a] as usize]);
        // Every element against the requested limit (not the mesh's own report).
        assert!(
            min_angle(t) >= s.min_angle_deg - 0.1,
            "an element of {:.2} deg",
            min_angle(t)
        );
    }
    let mean = on_hole.0 / on_hole.1 as f64;
    println!("hole edges {:.3} h_hole", mean / s.h_hole_um);
    assert!(
        (mean - s.h_hole_um).abs() < 0.25 * s.h_hole_um,
        "hole edges {mean} against {}",
        s.h_hole_um
    );
    assert!(longest < 1.6 * s.h_far_um, "longest edge {longest}");
}

#[test]
fn one_circular_hole() {
    for quadratic in [false, true] {
        let s = spec(vec![cell(1.0, 0.0)], 60.0, 60.0, quadratic);
        let m = mesh(&s).unwrap();
        // Curved Tri6 follow the hole; Tri3 cut it by chords of length
        // h_hole. Areas measured 2.9e-9 (Tri6) and 2.3e-5 (Tri3, the chords'
        // deficit, the same on every machine) off.
        check(&m, &s, if quadratic { 1e-7 } else { 1e-4 });
    }
}

#[test]
fn two_spindle_holes() {
    let s = spec(vec![cell(16.0, -25.0), cell(16.0, 25.0)], 150.0, 60.0, true);
    let m = mesh(&s).unwrap();
    // Area within 1e-7 (measured 1.3e-9).
    check(&m, &s, 1e-7);
    let per_hole = |h: u8| m.hole_nodes.iter().filter(|x| x.1 == h).count();
    assert!(per_hole(0) > 100 && per_hole(0) == per_hole(1));
}

#[test]
fn bad_mesh_input_is_refused_with_the_field() {
    let mut s = spec(vec![cell(1.0, 0.0)], 60.0, 60.0, true);
    s.h_far_um = 0.1;
    assert!(mesh(&s).unwrap_err().to_string().contains("h_far_um"));
    let mut s = spec(vec![cell(1.0, 40.0)], 60.0, 60.0, true);
    s.min_angle_deg = 25.0;
    assert!(mesh(&s).unwrap_err().to_string().contains("holes"));
    let mut s = spec(vec![cell(1.0, 0.0)], 60.0, 60.0, true);
    s.min_angle_deg = 40.0;
    assert!(mesh(&s).unwrap_err().to_string().contains("min_angle_deg"));
}

/// A hole contracted by 1e-6 in a 30 r0 square clamped at its edge: near
/// the hole the displacement is the annulus solution `A r + B / r` with
/// `b` half the width (the square edge changes it by about `(a / b)^2`,
/// 0.4 %), within 1 %.
#[test]
fn contracting_hole_on_a_graded_mesh() {
    let w = 30.0 * R0;
    let s = spec(vec![cell(1.0, 0.0)], w, w, true);
    let m = mesh(&s).unwrap();
    let eps = 1e-6;
    let mut loads = Loads::new(2);
    for &(i, _) in &m.hole_nodes {
        let p = m.nodes[i as usize];
        loads
            .prescribe(i, UX, -eps * p[0])
            .prescribe(i, UY, -eps * p[1]);
    }
    for &i in &m.edge_nodes {
        loads.prescribe(i, UX, 0.0).prescribe(i, UY, 0.0);
    }
    let material = SheetMaterial {
        mu_pa: 300.0,
        bulk_modulus_pa: None,
        thickness_um: 25.0,
    };
    let mut model = SheetModel::new(
        m.nodes.clone(),
        m.element_type,
        m.connectivity.clone(),
        material,
        loads,
    )
    .unwrap();
    let res = crate::common::newton_path(&mut model, 1);
    let f = model.state(&res.steps[0].u, 1.0);
    let (a, b) = (R0, w / 2.0);
    let big_a = eps * a * a / (b * b - a * a);
    let big_b = -big_a * b * b;
    let mut worst = 0.0f64;
    for (i, p) in m.nodes.iter().enumerate() {
        let r = p[0].hypot(p[1]);
        if r > 3.0 * a {
            continue;
        }
        let ur = big_a * r + big_b / r;
        let got = -(f.displacement[2 * i] * p[0] + f.displacement[2 * i + 1] * p[1]) / r;
        worst = worst.max((got + ur).abs() / (eps * a));
    }
    assert!(worst < 0.01, "relative error near the hole {worst}");
}

/// The size estimate made before meshing lies within -10 % and +200 % of
/// the mesher's triangle count (measured 1.04-1.47), over one and
/// two holes, circles and spindles, fine and coarse far fields, and a
/// small and a large domain: what `--max-memory-gb` is checked against.
#[test]
fn expected_triangles_bound_the_mesh() {
    let cases = [
        (vec![cell(1.0, 0.0)], 40.0 * R0, 40.0 * R0, 2.0 * R0),
        (vec![cell(1.0, 0.0)], 10.0 * R0, 10.0 * R0, 0.5 * R0),
        (vec![cell(16.0, 0.0)], 30.0 * R0, 20.0 * R0, 2.0 * R0),
        (
            vec![cell(4.0, -15.0), cell(4.0, 15.0)],
            30.0 * R0,
            20.0 * R0,
            2.0 * R0,
        ),
        (vec![cell(1.0, 0.0)], 20.0 * R0, 20.0 * R0, 6.0 * R0),
    ];
    for (holes, w, h, far) in cases {
        let mut s = spec(holes, w, h, false);
        s.h_far_um = far;
        let m = mesh(&s).unwrap();
        let got = (m.connectivity.len() / 3) as f64;
        let est = s.expected_triangles();
        assert!(
            est >= 0.9 * got && est <= 3.0 * got,
            "{w} x {h} um, h_far {far}: {got} triangles, estimate {est}"
        );
    }
}
