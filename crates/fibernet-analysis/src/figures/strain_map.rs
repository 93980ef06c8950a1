//! Fiber strain maps (Figures 3 d-f and 6 a-d): every element in a window,
//! drawn in its deformed position, red where the axial strain exceeds +1 %,
//! blue in compression, and black to white for strains from 0 to 1 %; the
//! cells' reference outlines dashed.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{ellipse_outline, err, FONT};
use crate::data::SceneData;
use fibernet_core::geometry::{Ellipse, P2};

/// What a strain map shows: the deformed elements in its window with their
/// axial strains, and the cells' reference outlines.
#[derive(Debug, Clone)]
pub struct StrainMap {
    /// Title.
    pub title: String,
    /// Half widths of the window around the origin, um.
    pub half: [f64; 2],
    /// Deformed end points and axial strain of every element with an end in the window.
    pub segments: Vec<(P2, P2, f64)>,
    /// Cells to outline.
    pub cells: Vec<Ellipse>,
}

impl StrainMap {
    /// The map of stored step `step` of `scene` over the window `half`.
    pub fn of(scene: &SceneData, step: usize, half: [f64; 2], title: String) -> Self {
        let disp = &scene.displacement[step];
        let strain = &scene.axial_strain[step];
        let inside = |p: [f64; 2]| p[0].abs() <= half[0] && p[1].abs() <= half[1];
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
            segments,
            cells: scene.cells.clone(),
        }
    }
}

/// The colour of an element with axial strain `e`.
pub fn strain_color(e: f64) -> RGBColor {
    if e > 0.01 {
        RGBColor(220, 30, 30)
    } else if e < 0.0 {
        RGBColor(40, 80, 230)
    } else {
        let g = (255.0 * e / 0.01) as u8;
        RGBColor(g, g, g)
    }
}

/// Draw a strain map into `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &StrainMap,
) -> Result<(), String> {
    let half = m.half;
    let mut chart = ChartBuilder::on(area)
        .caption(&m.title, (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(-half[0]..half[0], -half[1]..half[1])
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (um)")
        .y_desc("y (um)")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(-half[0], -half[1]), (half[0], half[1])],
            RGBColor(150, 150, 150).filled(),
        )))
        .map_err(err)?;
    let lines = m.segments.iter().map(|&(a, b, e)| {
        PathElement::new(
            vec![(a[0], a[1]), (b[0], b[1])],
            strain_color(e).stroke_width(1),
        )
    });
    chart.draw_series(lines).map_err(err)?;
    for c in &m.cells {
        let pts = ellipse_outline(c);
        chart
            .draw_series(std::iter::once(PathElement::new(
                pts,
                RGBColor(255, 200, 0).stroke_width(2),
            )))
            .map_err(err)?;
    }
    // Legend.
    let legend = [
        (RGBColor(220, 30, 30), "strain > 1 %"),
        (RGBColor(255, 255, 255), "1 %"),
        (RGBColor(0, 0, 0), "0 %"),
        (RGBColor(40, 80, 230), "compression"),
        (RGBColor(255, 200, 0), "cell (reference)"),
    ];
    for (k, (c, label)) in legend.iter().enumerate() {
        let y = 50 + 22 * k as i32;
        area.draw(&Rectangle::new(
            [
                (area.dim_in_pixel().0 as i32 - 190, y),
                (area.dim_in_pixel().0 as i32 - 172, y + 14),
            ],
            c.filled(),
        ))
        .map_err(err)?;
        area.draw(&Text::new(
            *label,
            (area.dim_in_pixel().0 as i32 - 165, y),
            (FONT, 14).into_font().color(&BLACK),
        ))
        .map_err(err)?;
    }
    Ok(())
}
