//! The neo-Hookean sheet's `|u| > 1 um` zone against the finite-element
//! field's own contour: around a circular cell the connected region's extent
//! along LA is where `|u|` falls through 1 um on the x axis, found here by
//! bisection on the element field at single points (independent of any
//! pixel map). The analysis measures it within 1 % of that radius: its
//! extent is the farthest pixel centre above 1 um, on pixels of r0 / 100,
//! so it may differ by about a pixel, 0.73 % of the 1.38 r0 here
//! (measured 1.3e-5: where the contour falls on the pixel grid).

use fibernet_analysis::sed::Raster;
use fibernet_analysis::sheet::{analyze_sheet, displacements, record_map};
use fibernet_core::scene::SceneSpec;
use fibernet_sweep::runner::run_scene;

const SHEET: &str = r#"
kind = "neo_hookean"
[domain]
width_um = 80.0
height_um = 80.0
[cells]
aspect_ratio = 1.0
[material]
mu_pa = 975.0
[contraction]
max = 0.375
step = 0.125
"#;

#[test]
fn sheet_zone_follows_the_field_contour() {
    let spec = SceneSpec::from_toml(SHEET).unwrap();
    let rec = run_scene("sheet", &spec, &mut |_| {}, None).unwrap();
    assert!(rec.failure.is_none(), "{:?}", rec.failure);
    let a = analyze_sheet(&rec, 1.0, 1.0).unwrap();
    let u = displacements(&rec).pop().unwrap();
    // |u| at one point (x, 0): a raster of one pixel centred there.
    let at = |x: f64| {
        let mut m = Raster::around([x, 0.0], 1e-6, [0.5e-6, 0.5e-6]);
        record_map(&rec, &u, &mut m);
        m.values[0]
    };
    let r0 = a.r0_um;
    let (mut lo, mut hi) = (r0 * 1.0001, 8.0 * r0);
    assert!(at(lo) > 1.0 && at(hi) < 1.0, "{} {}", at(lo), at(hi));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if at(mid) > 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let contour = lo / r0;
    let measured = a.displacement_zone.last().unwrap().connected_la_over_r0;
    println!(
        "zone {measured:.4} r0, contour {contour:.4} r0: {:.2e}",
        measured / contour - 1.0
    );
    assert!(
        (measured / contour - 1.0).abs() < 0.01,
        "zone {measured:.4} r0 against the field's contour {contour:.4} r0"
    );
}
