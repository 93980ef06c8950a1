//! The measures on synthetic element data with known answers.

use fibernet_analysis::analysis::{analyze_scene, Options};
use fibernet_analysis::ensemble::{pool_rings, spread, zone_ensemble};
use fibernet_analysis::interaction::{critical_contraction, joined, Strip, StripSpec};
use fibernet_analysis::orientation::orientation;
use fibernet_analysis::rings::{Axis, RingIndex, RingSpec};
use fibernet_analysis::sed::sector_area;
use fibernet_analysis::zone::zone;
use fibernet_analysis::SceneData;
use fibernet_core::geometry::Ellipse;

/// A circular cell of radius 4 um at the origin and short radial elements at
/// distances `r` along the x axis (LA) and the y axis (SA).
fn radial(rs: &[f64]) -> SceneData {
    let mut s = SceneData {
        id: "synthetic".into(),
        aspect_ratio: 1.0,
        r0_um: 4.0,
        h_ref_um: 25.0,
        domain_um: [200.0, 200.0],
        cells: vec![Ellipse {
            centre: [0.0, 0.0],
            a: 4.0,
            b: 4.0,
            angle: 0.0,
        }],
        ..Default::default()
    };
    for &r in rs {
        for dir in [[1.0, 0.0], [0.0, 1.0]] {
            let k = s.nodes.len() as u32;
            s.nodes.push([dir[0] * (r - 0.1), dir[1] * (r - 0.1)]);
            s.nodes.push([dir[0] * (r + 0.1), dir[1] * (r + 0.1)]);
            s.elements.push([k, k + 1]);
        }
    }
    s
}

/// Rings with known energies give the exact ring E_R (all three statistics)
/// and the zone: E_R = 3, 2, 0.5, 4 in the first four LA rings -> two rings
/// of zone, 4 um from the surface, (4 + 4) / 4 = 2 r0 from the centre; the
/// SA side, whose first ring is below 1, has none.
#[test]
fn rings_and_zone_are_exact() {
    let rs = [5.0, 7.0, 9.0, 11.0];
    let s = radial(&rs);
    let idx = RingIndex::new(
        &s,
        &RingSpec {
            width_um: 2.0,
            reach_um: 20.0,
            ..Default::default()
        },
    );
    let la_ratio = [3.0, 2.0, 0.5, 4.0];
    let mut energy = Vec::new();
    for (k, _) in rs.iter().enumerate() {
        energy.push([la_ratio[k], 1.0, 0.25]); // LA element: stretch, bend, shear
        energy.push([0.5, 1.0, 0.0]); // SA element: bending dominated
    }
    let la = idx.profile(&energy, Axis::La);
    for k in 0..4 {
        assert_eq!(la[k].count, 1);
        assert!((la[k].ratio() - la_ratio[k]).abs() < 1e-15);
        assert!((la[k].median - la_ratio[k]).abs() < 1e-15);
        assert!((la[k].mean - la_ratio[k]).abs() < 1e-15);
        assert!((la[k].r_inner - (4.0 + 2.0 * k as f64)).abs() < 1e-12);
    }
    let z = zone(&la, 4.0).unwrap();
    assert_eq!(z.rings, 2);
    assert!((z.from_surface_um - 4.0).abs() < 1e-12 && (z.r_over_r0 - 2.0).abs() < 1e-12);
    let sa = idx.profile(&energy, Axis::Sa);
    assert!(zone(&sa, 4.0).is_none());
}

/// The ratio of sums, the median and the mean differ as they should on a
/// ring of three elements with E_R = 1/9, 1 and 9 and bending 9, 1, 1.
#[test]
fn ring_statistics_differ() {
    let s = {
        let mut s = radial(&[5.0]);
        // Two more LA elements in the same ring.
        for dy in [0.3, -0.3] {
            let k = s.nodes.len() as u32;
            s.nodes.push([4.9, dy]);
            s.nodes.push([5.1, dy]);
            s.elements.push([k, k + 1]);
        }
        s
    };
    let idx = RingIndex::new(&s, &RingSpec::default());
    let energy = vec![
        [1.0, 9.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [9.0, 1.0, 0.0],
    ];
    let r = idx.profile(&energy, Axis::La)[0];
    assert_eq!(r.count, 3);
    assert!((r.ratio() - 11.0 / 11.0).abs() < 1e-15);
    assert!((r.median - 1.0).abs() < 1e-15);
    assert!((r.mean - (1.0 / 9.0 + 1.0 + 9.0) / 3.0).abs() < 1e-15);
}

/// Pooling sums energies before the ratio (not the mean of ratios), and the
/// spread is the hand-computed one.
#[test]
fn ensemble_pools_energies_and_reports_spread() {
    let s = radial(&[5.0]);
    let idx = RingIndex::new(&s, &RingSpec::default());
    let a = idx.profile(&[[3.0, 1.0, 0.0], [0.0, 1.0, 0.0]], Axis::La);
    let b = idx.profile(&[[1.0, 3.0, 0.0], [0.0, 1.0, 0.0]], Axis::La);
    let pooled = pool_rings(&[&a, &b]);
    assert!(
        (pooled[0].ratio() - 1.0).abs() < 1e-15,
        "pooled (3 + 1) / (1 + 3) = 1, not the mean ratio 5/3"
    );
    assert_eq!(pooled[0].count, 2);
    let sp = spread(&[Some(2.0), None, Some(4.0), Some(3.0)]);
    assert_eq!((sp.n, sp.n_none), (3, 1));
    assert!((sp.mean - 3.0).abs() < 1e-15 && (sp.std - 1.0).abs() < 1e-15);
    assert_eq!((sp.min, sp.max), (2.0, 4.0));
}

/// The zone ensemble of two analysed synthetic scenes: per-seed zones 1 and
/// 2 rings, pooled profile decides the pooled zone.
#[test]
fn zone_ensemble_over_seeds() {
    let mut s1 = radial(&[5.0, 7.0]);
    s1.contraction = vec![0.5];
    s1.energy = vec![vec![
        [2.0, 1.0, 0.0],
        [0.1, 1.0, 0.0],
        [0.5, 1.0, 0.0],
        [0.1, 1.0, 0.0],
    ]];
    let mut s2 = s1.clone();
    s2.energy = vec![vec![
        [2.0, 1.0, 0.0],
        [0.1, 1.0, 0.0],
        [3.0, 1.0, 0.0],
        [0.1, 1.0, 0.0],
    ]];
    let o = Options::default();
    let (a1, a2) = (analyze_scene(&s1, &o), analyze_scene(&s2, &o));
    assert_eq!(a1.zone_la[0].unwrap().rings, 1);
    assert_eq!(a2.zone_la[0].unwrap().rings, 2);
    let (pooled, sp) = zone_ensemble(&[&a1, &a2], 0, true);
    // Pooled second ring: (0.5 + 3) / 2 = 1.75 > 1: two rings, (4 + 4) / 4 = 2 r0.
    assert!((pooled.unwrap().r_over_r0 - 2.0).abs() < 1e-12);
    assert!((sp.min - 1.5).abs() < 1e-12 && (sp.max - 2.0).abs() < 1e-12);
}

/// A tract along the axis between two cells: the critical contraction is the
/// first step at which every strip bin is stretching dominated.
#[test]
fn tract_gives_critical_contraction() {
    let mut s = SceneData {
        id: "two".into(),
        r0_um: 4.0,
        h_ref_um: 25.0,
        domain_um: [100.0, 60.0],
        cells: vec![
            Ellipse {
                centre: [-10.0, 0.0],
                a: 4.0,
                b: 4.0,
                angle: 0.0,
            },
            Ellipse {
                centre: [10.0, 0.0],
                a: 4.0,
                b: 4.0,
                angle: 0.0,
            },
        ],
        ..Default::default()
    };
    // Elements along the axis from x = -6 to 6 (the gap), 0.5 um each.
    for k in 0..24 {
        let x = -6.0 + 0.5 * k as f64;
        let n = s.nodes.len() as u32;
        s.nodes.push([x, 0.0]);
        s.nodes.push([x + 0.5, 0.0]);
        s.elements.push([n, n + 1]);
    }
    // An element off the strip that never matters.
    let n = s.nodes.len() as u32;
    s.nodes.push([0.0, 5.0]);
    s.nodes.push([0.5, 5.0]);
    s.elements.push([n, n + 1]);
    let strip = Strip::new(&s, &StripSpec::default()).unwrap();
    assert_eq!(strip.bins, 6);
    let m = s.elements.len();
    let step = |stretched_upto: f64| -> Vec<[f64; 3]> {
        (0..m)
            .map(|e| {
                let x = s.midpoint(e)[0];
                if e < 24 && x < stretched_upto {
                    [2.0, 1.0, 0.0]
                } else {
                    [0.5, 1.0, 0.0]
                }
            })
            .collect()
    };
    let contraction = [0.1, 0.2, 0.3, 0.4];
    let strips: Vec<_> = [-6.0, 0.0, 6.0, 6.0]
        .iter()
        .map(|&u| strip.energies(&step(u)))
        .collect();
    assert!(!joined(&strips[1]));
    assert!(joined(&strips[2]));
    assert_eq!(critical_contraction(&contraction, &strips), Some(0.3));
    assert_eq!(critical_contraction(&contraction[..2], &strips[..2]), None);
}

/// Fibers all along the long axis give S = 1 in the LA sector (and -1 in
/// the SA sector, where theta is measured from the short axis); an
/// isotropic set (3 600 equal elements at evenly spaced angles) gives S = 0
/// to round-off (1e-13; measured 2.9e-16).
#[test]
fn orientation_parameter() {
    let mut s = radial(&[]);
    for k in 0..40 {
        let (x, y) = (8.0 + k as f64 * 0.3, 0.5);
        let n = s.nodes.len() as u32;
        s.nodes.push([x, y]);
        s.nodes.push([x + 0.2, y]);
        s.elements.push([n, n + 1]);
    }
    let (la, _) = orientation(&s, None, 100.0);
    assert!((la.s - 1.0).abs() < 1e-12, "{}", la.s);
    assert!((la.aligned_fraction - 1.0).abs() < 1e-12);
    let mut iso = radial(&[]);
    for k in 0..3600 {
        let t = std::f64::consts::PI * (k as f64 + 0.5) / 3600.0;
        let p = [10.0 + (k % 7) as f64, ((k % 11) as f64 - 5.0) * 0.5];
        let n = iso.nodes.len() as u32;
        iso.nodes.push(p);
        iso.nodes.push([p[0] + 0.3 * t.cos(), p[1] + 0.3 * t.sin()]);
        iso.elements.push([n, n + 1]);
    }
    let (la, _) = orientation(&iso, None, 100.0);
    println!("isotropic set: S = {:.1e}", la.s);
    assert!(la.s.abs() < 1e-13, "{}", la.s);
    let total: f64 = la.histogram.iter().sum();
    assert!((total - 1.0).abs() < 1e-12);
}

/// The sector area of a full LA annulus outside a circle is half the annulus,
/// to round-off (1e-12; measured 8.9e-15): the midpoints split evenly
/// between the sectors, none on a boundary.
#[test]
fn sector_areas() {
    let a = sector_area(4.0, 4.0, 4.0, 6.0, Axis::La);
    let exact = 0.5 * std::f64::consts::PI * (36.0 - 16.0);
    println!(
        "sector areas {:.1e} and {:.1e} off",
        a / exact - 1.0,
        sector_area(4.0, 4.0, 4.0, 6.0, Axis::Sa) / exact - 1.0
    );
    assert!((a / exact - 1.0).abs() < 1e-12, "{a} vs {exact}");
    let s = sector_area(4.0, 4.0, 4.0, 6.0, Axis::Sa);
    assert!((s / exact - 1.0).abs() < 1e-12);
}

/// Rasters: the SED of one element in one pixel is its energy over the
/// pixel volume (J/m^3), and the displacement map averages the nodes of a pixel.
#[test]
fn rasters() {
    let mut s = radial(&[10.0]);
    let energy = vec![[2.0, 1.0, 0.5], [0.0, 0.0, 0.0]];
    let m = fibernet_analysis::sed::map(&s, &energy, 1.0, [20.0, 20.0]);
    let total: f64 = m.values.iter().filter(|v| v.is_finite()).sum();
    assert!((total - 3.5 / 25.0).abs() < 1e-15);
    // Pixels without an element hold no data.
    assert_eq!(m.values.iter().filter(|v| v.is_finite()).count(), 2);
    let k = m.index([10.0, 0.0]).unwrap();
    assert!((m.values[k] - 3.5 / 25.0).abs() < 1e-15);
    s.displacement = vec![vec![
        [3.0, 4.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
    ]];
    let d =
        fibernet_analysis::displacement::magnitude_map(&s, &s.displacement[0], 1.0, [20.0, 20.0]);
    // Nodes 0 and 1 lie at x = 9.9 and 10.1, in two pixels: 5 and 1 um.
    assert!((d.values[d.index([9.9, 0.0]).unwrap()] - 5.0).abs() < 1e-15);
    assert!((d.values[d.index([10.1, 0.0]).unwrap()] - 1.0).abs() < 1e-15);
}

/// The nearest point on an ellipse lies on it (level within 1e-13; measured
/// 6.7e-16), and the offset is normal to it (2e-11; measured 1.5e-13, the
/// round-off of the point over the offset's length, largest for the points
/// closest to the ellipse).
#[test]
fn nearest_point_on_ellipse() {
    use fibernet_analysis::rings::nearest_on_ellipse;
    let (a, b) = (16.0, 1.0);
    let mut seed: u64 = 1;
    let (mut level, mut normal) = (0.0f64, 0.0f64);
    for _ in 0..2000 {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let v = (seed >> 11) as f64 / (1u64 << 53) as f64;
        let (px, py) = (60.0 * (u - 0.5), 20.0 * (v - 0.5));
        if (px / a).powi(2) + (py / b).powi(2) <= 1.0 {
            continue;
        }
        let q = nearest_on_ellipse(a, b, px, py);
        level = level.max(((q[0] / a).powi(2) + (q[1] / b).powi(2) - 1.0).abs());
        assert!(
            ((q[0] / a).powi(2) + (q[1] / b).powi(2) - 1.0).abs() < 1e-13,
            "{q:?}"
        );
        let n = [q[0] / (a * a), q[1] / (b * b)];
        let d = [px - q[0], py - q[1]];
        let cross = (n[0] * d[1] - n[1] * d[0]).abs() / (n[0].hypot(n[1]) * d[0].hypot(d[1]));
        normal = normal.max(cross);
        assert!(cross < 2e-11, "offset not normal at {px}, {py}: {cross}");
    }
    println!("nearest points: level within {level:.1e}, offsets normal within {normal:.1e}");
    let q = nearest_on_ellipse(4.0, 2.0, 10.0, 0.0);
    assert!((q[0] - 4.0).abs() < 1e-12 && q[1] == 0.0, "{q:?}");
}

/// Surface rings: a point 3 um in front of the pole of an AR 16 cell is in
/// the second LA ring; a point 3 um off the flank at the middle is in the
/// second SA ring.
#[test]
fn surface_rings_and_tip_cone() {
    use fibernet_analysis::rings::RingMode;
    let mut s = radial(&[]);
    s.cells = vec![Ellipse {
        centre: [0.0, 0.0],
        a: 16.0,
        b: 1.0,
        angle: 0.0,
    }];
    for p in [[19.0, 0.0], [0.0, 4.0]] {
        let k = s.nodes.len() as u32;
        s.nodes.push([p[0] - 0.05, p[1]]);
        s.nodes.push([p[0] + 0.05, p[1]]);
        s.elements.push([k, k + 1]);
    }
    let idx = RingIndex::new(
        &s,
        &RingSpec {
            mode: RingMode::Surface,
            ..Default::default()
        },
    );
    assert_eq!(idx.of[0], Some((Axis::La, 1)));
    assert_eq!(idx.of[1], Some((Axis::Sa, 1)));
    // The polar assignment puts the flank point in the SA sector too, at ring 1 from b = 1.
    let polar = RingIndex::new(&s, &RingSpec::default());
    assert_eq!(polar.of[1], Some((Axis::Sa, 1)));
}

/// A grid of nodes every 0.5 um over `[-h, h]^2` outside the `cells`, with
/// the displacement `field(p)` (um) at each: the synthetic scene of the
/// displacement-zone test.
fn field_scene(cells: Vec<Ellipse>, h: f64, field: impl Fn([f64; 2]) -> [f64; 2]) -> SceneData {
    let mut s = SceneData {
        id: "field".into(),
        aspect_ratio: 1.0,
        r0_um: 4.0,
        h_ref_um: 25.0,
        domain_um: [2.0 * h, 2.0 * h],
        cells,
        ..Default::default()
    };
    let n = (2.0 * h / 0.5) as i64;
    let mut u = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let p = [-h + 0.5 * i as f64 + 0.25, -h + 0.5 * j as f64 + 0.25];
            if p[0].abs() > h || p[1].abs() > h || s.cells.iter().any(|c| c.level(p) < 1.0) {
                continue;
            }
            s.nodes.push(p);
            let d = field(p);
            u.push([d[0], d[1], 0.0]);
        }
    }
    s.displacement = vec![u];
    s
}

fn circle(x: f64) -> Ellipse {
    Ellipse {
        centre: [x, 0.0],
        a: 4.0,
        b: 4.0,
        angle: 0.0,
    }
}

/// The displacement zone on a synthetic field: `|u| = A r0^2 / r` inward
/// around a circular cell (r0 = 4 um, A = 1.25), whose `|u| > 1 um` zone
/// is the disc of radius `A r0^2` = 20 um = 5 r0, plus a detached island
/// (|u| = 3 um over `x` in [30, 33], `|y| <= 1.5`, beyond a gap where
/// `|u| < 1`). The connected extent along LA and SA is 5 r0 within a pixel
/// and leaves the island out; the farthest node above 1 um along LA is the
/// island's corner, exactly; the area of all pixels above 1 um counts the
/// island's 12 pixels, exactly (the disc's within a pixel ring). Two such
/// cells 24 um apart join (around the midpoint, where their fields
/// cancel); 60 um apart they do not.
#[test]
fn displacement_zone_on_a_synthetic_field() {
    use fibernet_analysis::displacement::{magnitude_map, zone};
    let (r0, a) = (4.0, 1.25);
    let radial = |c: [f64; 2], p: [f64; 2]| {
        let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
        let r = dx.hypot(dy);
        let m = a * r0 * r0 / r;
        [-m * dx / r, -m * dy / r]
    };
    let island = |p: [f64; 2]| (30.0..=33.0).contains(&p[0]) && p[1].abs() <= 1.5;
    let s = field_scene(vec![circle(0.0)], 40.0, |p| {
        if island(p) {
            [3.0, 0.0]
        } else {
            radial([0.0, 0.0], p)
        }
    });
    let u = &s.displacement[0];
    let map = magnitude_map(&s, u, 1.0, [40.0, 40.0]);
    let z = zone(&s, u, &map, 1.0);
    let pixel = 1.0 / r0;
    assert!((z.connected_la_over_r0 - 5.0).abs() <= 1.5 * pixel, "{z:?}");
    assert!((z.connected_sa_over_r0 - 5.0).abs() <= 1.5 * pixel, "{z:?}");
    // The island's farthest node: the grid's nodes sit at 0.25 + 0.5 k um,
    // so the corner node is (32.75, +-1.25).
    let corner = 32.75f64.hypot(1.25) / r0;
    assert!(
        (z.la_extent_over_r0 - corner).abs() < 1e-12,
        "{z:?} vs {corner}"
    );
    // SA: the farthest node inside the disc, within the node spacing.
    assert!((z.sa_extent_over_r0 * r0 - 20.0).abs() <= 0.5, "{z:?}");
    // All pixels above 1 um: the annulus 4-20 um within a pixel ring, and
    // the island's 12 pixels (3 columns of 1 um over x in [30, 33], 4 rows:
    // the rows at |y| in [1, 2] hold one island node at 3 um and one at
    // 0.67 um, mean above 1), exactly: with and without the island, the
    // areas differ by 12 um^2.
    let annulus = (400.0f64 - 16.0).sqrt() / r0;
    assert!(
        (z.equivalent_radius_over_r0 / annulus - 1.0).abs() < 0.03,
        "{} vs {annulus}",
        z.equivalent_radius_over_r0
    );
    let plain = field_scene(vec![circle(0.0)], 40.0, |p| radial([0.0, 0.0], p));
    let up = &plain.displacement[0];
    let zp = zone(
        &plain,
        up,
        &magnitude_map(&plain, up, 1.0, [40.0, 40.0]),
        1.0,
    );
    let area = |z: &fibernet_analysis::displacement::DisplacementZone| {
        std::f64::consts::PI * (z.equivalent_radius_over_r0 * r0).powi(2)
    };
    assert!(
        (area(&z) - area(&zp) - 12.0).abs() < 1e-9,
        "the island adds {} um^2",
        area(&z) - area(&zp)
    );
    assert_eq!(zp.connected_la_over_r0, z.connected_la_over_r0);
    assert!(!z.joins_cells);
    // Two cells: the superposed fields' zones touch at 24 um apart.
    for (d, joined) in [(24.0, true), (60.0, false)] {
        let s = field_scene(vec![circle(-d / 2.0), circle(d / 2.0)], 60.0, |p| {
            let (u1, u2) = (radial([-d / 2.0, 0.0], p), radial([d / 2.0, 0.0], p));
            [u1[0] + u2[0], u1[1] + u2[1]]
        });
        let u = &s.displacement[0];
        let map = magnitude_map(&s, u, 1.0, [60.0, 60.0]);
        let z = zone(&s, u, &map, 1.0);
        assert_eq!(z.joins_cells, joined, "{d} um apart: {z:?}");
    }
}
