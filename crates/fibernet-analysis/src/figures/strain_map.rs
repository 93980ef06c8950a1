//! Fiber strain maps (Figures 3 d-f and 6 a-d): every element in a window,
//! drawn in its deformed position on white, coloured by its axial strain on
//! a diverging scale centred on zero (compression blue, tension red, both
//! graded, near zero light grey) on one scale for every map, saturating at
//! +-1 % (the paper's threshold), with a colour bar in percent; the cells' reference
//! outlines in black; equal scales on both axes.

use crate::figures::DrawError;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::layout::{
    colour_bar, equal_aspect, legend, Mark, MAP_MARGIN, MAP_X_LABELS, MAP_Y_LABELS,
};
use super::{ellipse_outline, err, FONT};
use crate::data::SceneData;
use fibernet_core::geometry::{Ellipse, P2};

/// What a strain map shows: the deformed elements in its window with their
/// axial strains, and the cells' reference outlines.
#[derive(Debug, Clone)]
pub struct StrainMap {
    /// Title.
    pub title: String,
    /// Half widths of the window around its centre, um.
    pub half: [f64; 2],
    /// Centre of the window, um.
    pub centre: P2,
    /// Deformed end points and axial strain of every element with an end in the window.
    pub segments: Vec<(P2, P2, f64)>,
    /// Cells to outline.
    pub cells: Vec<Ellipse>,
}

/// The colour scale's end: 1 % strain (the paper's threshold).
pub const STRAIN_RANGE: f64 = 0.01;

const COMPRESSION: (f64, f64, f64) = (30.0, 70.0, 220.0);
const NEUTRAL: (f64, f64, f64) = (205.0, 205.0, 205.0);
const TENSION: (f64, f64, f64) = (215.0, 25.0, 25.0);

/// The diverging colour of `t` in `[0, 1]` (0.5 is zero strain).
pub fn strain_cmap(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |a: (f64, f64, f64), b: (f64, f64, f64), u: f64| {
        RGBColor(
            (a.0 + (b.0 - a.0) * u) as u8,
            (a.1 + (b.1 - a.1) * u) as u8,
            (a.2 + (b.2 - a.2) * u) as u8,
        )
    };
    if t < 0.5 {
        mix(COMPRESSION, NEUTRAL, t / 0.5)
    } else {
        mix(NEUTRAL, TENSION, (t - 0.5) / 0.5)
    }
}

impl StrainMap {
    /// The map of stored step `step` of `scene` over the window `half`
    /// around the centre of the cells.
    pub fn of(scene: &SceneData, step: usize, half: [f64; 2], title: String) -> Self {
        let disp = &scene.displacement[step];
        let strain = &scene.axial_strain[step];
        let c = scene.cells_centre();
        let inside = |p: [f64; 2]| (p[0] - c[0]).abs() <= half[0] && (p[1] - c[1]).abs() <= half[1];
        let segments = scene
            .elements
            .iter()
            .enumerate()
            .filter_map(|(e, &[i, j])| {
                let (a, b) = (scene.nodes[i as usize], scene.nodes[j as usize]);
                if !inside(a) && !inside(b) {
                    return None;
                }
                let (da, db) = (disp[i as usize], disp[j as usize]);
                Some((
                    [a[0] + da[0], a[1] + da[1]],
                    [b[0] + db[0], b[1] + db[1]],
                    strain[e],
                ))
            })
            .collect();
        StrainMap {
            title,
            half,
            centre: c,
            segments,
            cells: scene.cells.clone(),
        }
    }

    /// The strain range of the colour scale, the same on every strain map:
    /// +-1 %, the paper's threshold of a stretched fiber (larger strains
    /// saturate), so maps side by side compare.
    pub fn colour_range(&self) -> (f64, f64) {
        (-STRAIN_RANGE, STRAIN_RANGE)
    }
}

/// Draw a strain map into `area`.
pub fn draw<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    m: &StrainMap,
) -> Result<(), DrawError> {
    let body = super::layout::titled(area, &m.title)?;
    let (w, _) = body.dim_in_pixel();
    let (main, side) = body.split_horizontally((w as f64 * 0.8) as u32);
    let (x, y) = (
        (m.centre[0] - m.half[0], m.centre[0] + m.half[0]),
        (m.centre[1] - m.half[1], m.centre[1] + m.half[1]),
    );
    let plot = equal_aspect(&main, x, y, MAP_X_LABELS, MAP_Y_LABELS, MAP_MARGIN);
    let mut chart = ChartBuilder::on(&plot)
        .margin(MAP_MARGIN)
        .x_label_area_size(MAP_X_LABELS)
        .y_label_area_size(MAP_Y_LABELS)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (um)")
        .y_desc("y (um)")
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| super::curves::tick(*v))
        .y_label_formatter(&|v| super::curves::tick(*v))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()
        .map_err(err)?;
    let (lo, hi) = m.colour_range();
    let t = |e: f64| ((e - lo) / (hi - lo)).clamp(0.0, 1.0);
    // Compressed and stretched fibers last, so they are not hidden by the grey ones.
    let mut order: Vec<&(P2, P2, f64)> = m.segments.iter().collect();
    order.sort_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
    chart
        .draw_series(order.into_iter().map(|&(a, b, e)| {
            PathElement::new(
                vec![(a[0], a[1]), (b[0], b[1])],
                strain_cmap(t(e)).stroke_width(2),
            )
        }))
        .map_err(err)?;
    for c in &m.cells {
        chart
            .draw_series(std::iter::once(PathElement::new(
                ellipse_outline(c),
                BLACK.stroke_width(2),
            )))
            .map_err(err)?;
    }
    let (_, sh) = side.dim_in_pixel();
    let (bar, key) = side.split_vertically((sh as f64 * 0.7) as u32);
    // The bar in percent (the scale itself is the strain).
    colour_bar(
        &bar,
        100.0 * lo,
        100.0 * hi,
        "axial strain (%), saturating at +-1 %",
        20,
        &strain_cmap,
    )?;
    legend(
        &key,
        5,
        &[
            (Mark::Line(strain_cmap(1.0)), "tension".into()),
            (Mark::Line(strain_cmap(0.0)), "compression".into()),
            (Mark::Line(BLACK), "cell (reference)".into()),
        ],
    )
    .map(|_| ())
}
