//! A backend that draws a figure laid out on a design canvas ([`super::SIZE`])
//! at `k` times its size: every coordinate, stroke width, radius and font
//! size is multiplied by `k`, so the layout (label areas, legends, text
//! boxes) is the design's and only the resolution changes. PNG and SVG both
//! go through it, so they stay the same figure.

use plotters::style::{FontDesc, TextStyle};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// `inner` drawn at `k` times the design size.
pub struct Scaled<DB> {
    inner: DB,
    k: f64,
}

impl<DB> Scaled<DB> {
    /// Wrap `inner`, whose size is `k` times the design size.
    pub fn new(inner: DB, k: f64) -> Self {
        Scaled { inner, k }
    }

    fn c(&self, p: BackendCoord) -> BackendCoord {
        (
            (p.0 as f64 * self.k).round() as i32,
            (p.1 as f64 * self.k).round() as i32,
        )
    }

    fn len(&self, v: u32) -> u32 {
        (v as f64 * self.k).round() as u32
    }
}

/// A stroke with its width scaled.
struct Stroke {
    color: BackendColor,
    width: u32,
}

impl BackendStyle for Stroke {
    fn color(&self) -> BackendColor {
        self.color
    }
    fn stroke_width(&self) -> u32 {
        self.width
    }
}

impl<DB: DrawingBackend> Scaled<DB> {
    fn stroke<S: BackendStyle>(&self, s: &S) -> Stroke {
        Stroke {
            color: s.color(),
            width: self.len(s.stroke_width()).max(1),
        }
    }

    fn text<T: BackendTextStyle>(&self, s: &T) -> TextStyle<'static> {
        let family = s.family().as_str().to_string();
        // Font family names are a handful of static strings; leak the few we meet.
        let family: &'static str = match family.as_str() {
            super::FONT => super::FONT,
            "serif" => "serif",
            "monospace" => "monospace",
            _ => super::FONT,
        };
        TextStyle {
            font: FontDesc::new(family.into(), s.size() * self.k, s.style())
                .transform(s.transform()),
            color: s.color(),
            pos: s.anchor(),
        }
    }
}

impl<DB: DrawingBackend> DrawingBackend for Scaled<DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        let (w, h) = self.inner.get_size();
        (
            (w as f64 / self.k).round() as u32,
            (h as f64 / self.k).round() as u32,
        )
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let a = self.c(point);
        let b = self.c((point.0 + 1, point.1 + 1));
        let s = Stroke { color, width: 1 };
        self.inner.draw_rect(a, (b.0 - 1, b.1 - 1), &s, true)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let s = self.stroke(style);
        let (a, b) = (self.c(from), self.c(to));
        if s.width > 1 {
            self.inner.draw_path([a, b], &s)
        } else {
            self.inner.draw_line(a, b, &s)
        }
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let s = self.stroke(style);
        let (a, b) = (self.c(upper_left), self.c(bottom_right));
        if fill {
            // A filled design rectangle covers its last pixel row and column:
            // the scaled one ends where the next design pixel begins.
            let e = self.c((bottom_right.0 + 1, bottom_right.1 + 1));
            self.inner.draw_rect(a, (e.0 - 1, e.1 - 1), &s, true)
        } else if s.width > 1 {
            self.inner.draw_path([a, (b.0, a.1), b, (a.0, b.1), a], &s)
        } else {
            self.inner.draw_rect(a, b, &s, false)
        }
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let s = self.stroke(style);
        let pts: Vec<BackendCoord> = path.into_iter().map(|p| self.c(p)).collect();
        self.inner.draw_path(pts, &s)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let s = self.stroke(style);
        let (c, r) = (self.c(center), self.len(radius));
        self.inner.draw_circle(c, r, &s, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let s = self.stroke(style);
        let pts: Vec<BackendCoord> = vert.into_iter().map(|p| self.c(p)).collect();
        self.inner.fill_polygon(pts, &s)
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let t = self.text(style);
        let p = self.c(pos);
        self.inner.draw_text(text, &t, p)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        // In design pixels: the layout is the design's.
        let (w, h) = self.inner.estimate_text_size(text, &self.text(style))?;
        Ok((
            (w as f64 / self.k).round() as u32,
            (h as f64 / self.k).round() as u32,
        ))
    }
}
