//! The raster under every figure and the drawing primitives plotters lacks.
//!
//! Figures are drawn by plotters' chart layer into an in-memory RGB buffer at [`SUPERSAMPLE`] x
//! the logical size and box-filtered down, so that lines, markers and text come out
//! anti-aliased (plotters' bitmap rasterizer does not anti-alias lines). [`Pen`] strokes
//! polylines with round joins (plotters polygonizes a wide path into one polygon, which leaves
//! holes where a noisy series crosses itself) and draws the marker shapes; it works on any
//! plotters backend, in logical pixels.

use std::sync::OnceLock;

use plotters::prelude::DrawingBackend;
use plotters::style::{FontDesc, FontFamily, FontStyle, RGBColor, ShapeStyle, TextStyle};
use plotters_backend::DrawingErrorKind;

use crate::{PlotError, Rgb};

/// Linear supersampling factor of the raster.
pub(crate) const SUPERSAMPLE: u32 = 2;
/// [`SUPERSAMPLE`] as a float: physical pixels per logical pixel.
pub(crate) const SS: f64 = SUPERSAMPLE as f64;

/// The name the bundled font is registered under: unique, so the application's own plotters
/// fonts (if any) are neither used nor replaced.
const FAMILY: &str = "wakesim-plot-dejavu-sans";

/// DejaVu Sans, bundled so that output never depends on the host's fonts.
static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font once per process.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Height above the baseline of capital letters, as a fraction of the font size (DejaVu Sans:
/// cap height 1493 of 2384 units of ascent+descent, which is what ab_glyph scales to the size).
pub(crate) const CAP_HEIGHT: f64 = 0.626;

/// The bundled font at `size_px` logical pixels, as plotters draws it on the raster.
pub(crate) fn font(size_px: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FAMILY), size_px * SS, FontStyle::Normal)
}

/// Text style of the bundled font in `color`.
pub(crate) fn text_style(size_px: f64, color: Rgb) -> TextStyle<'static> {
    font(size_px).color(&rgb(color))
}

/// Advance width of `text` at `size_px`, logical pixels.
pub(crate) fn text_width(text: &str, size_px: f64) -> Result<f64, PlotError> {
    if text.is_empty() {
        return Ok(0.0);
    }
    let (w, _) = font(size_px).box_size(text).map_err(draw_err)?;
    Ok(f64::from(w) / SS)
}

/// How far above its anchor plotters' ab_glyph renderer draws vertically centred text, as a
/// fraction of the font size: it centres the layout box (size / 1.24 high) whose top is half a
/// size above the baseline, so the middle of the capitals sits this much too high.
pub(crate) const CENTRE_LIFT: f64 = 0.5 / 1.24 - 0.5 + CAP_HEIGHT / 2.0;

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

pub(crate) fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Physical pixel index of a logical coordinate.
pub(crate) fn p(v: f64) -> i32 {
    (v * SS).round() as i32
}

/// An owned supersampled RGB raster that the plotters backend draws into.
pub(crate) struct Raster {
    pub width_px: u32,
    pub height_px: u32,
    pub buf: Vec<u8>,
}

impl Raster {
    /// A white raster for a `width_px` x `height_px` logical image.
    pub fn new(width_px: u32, height_px: u32) -> Result<Raster, PlotError> {
        ensure_font()?;
        let n = (width_px as usize * SUPERSAMPLE as usize)
            * (height_px as usize * SUPERSAMPLE as usize)
            * 3;
        Ok(Raster {
            width_px,
            height_px,
            buf: vec![255; n],
        })
    }

    /// Size of the supersampled buffer, physical pixels.
    pub fn phys_size(&self) -> (u32, u32) {
        (self.width_px * SUPERSAMPLE, self.height_px * SUPERSAMPLE)
    }

    /// The logical-resolution RGB image (box filter over each supersampled block).
    pub fn downsample(&self) -> Vec<u8> {
        const K: usize = SUPERSAMPLE as usize;
        let (w, h) = (self.width_px as usize, self.height_px as usize);
        let phys_row = w * K * 3;
        let mut out = Vec::with_capacity(w * h * 3);
        let n = (K * K) as u32;
        for rows in self.buf.chunks_exact(phys_row * K).take(h) {
            for x in 0..w {
                let mut sum = [0u32; 3];
                for dy in 0..K {
                    let base = dy * phys_row + x * K * 3;
                    for px in rows[base..base + K * 3].chunks_exact(3) {
                        sum[0] += u32::from(px[0]);
                        sum[1] += u32::from(px[1]);
                        sum[2] += u32::from(px[2]);
                    }
                }
                out.extend(sum.iter().map(|s| ((s + n / 2) / n) as u8));
            }
        }
        out
    }
}

/// Result of a backend drawing call.
pub(crate) type DrawResult<DB> = Result<(), DrawingErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Drawing operations in logical pixels on a plotters backend whose pixels are physical.
pub(crate) struct Pen<'a, DB: DrawingBackend> {
    pub be: &'a mut DB,
}

impl<DB: DrawingBackend> Pen<'_, DB> {
    /// Filled polygon.
    pub fn fill_polygon(&mut self, pts: &[(f64, f64)], color: Rgb) -> DrawResult<DB> {
        if pts.len() < 3 {
            return Ok(());
        }
        let v: Vec<(i32, i32)> = pts.iter().map(|&(x, y)| (p(x), p(y))).collect();
        self.be.fill_polygon(v, &rgb(color))
    }

    /// Filled disc.
    pub fn fill_circle(
        &mut self,
        (x, y): (f64, f64),
        radius_px: f64,
        color: Rgb,
    ) -> DrawResult<DB> {
        let r = (radius_px * SS).round().max(1.0) as u32;
        self.be.draw_circle((p(x), p(y)), r, &rgb(color), true)
    }

    /// Circle outline of stroke `width_px` centred on radius `radius_px`.
    pub fn stroke_circle(
        &mut self,
        (x, y): (f64, f64),
        radius_px: f64,
        width_px: f64,
        color: Rgb,
    ) -> DrawResult<DB> {
        let r = (radius_px * SS).round().max(1.0) as u32;
        let w = (width_px * SS).round().max(1.0) as u32;
        let style = ShapeStyle::from(&rgb(color)).stroke_width(w);
        self.be.draw_circle((p(x), p(y)), r, &style, false)
    }

    /// Polyline of `width_px` with round joins and caps: one quad per segment plus a disc at
    /// every vertex, which stays clean at sharp turns and where the line crosses itself.
    pub fn stroke_polyline(
        &mut self,
        pts: &[(f64, f64)],
        width_px: f64,
        color: Rgb,
    ) -> DrawResult<DB> {
        if pts.len() < 2 {
            return Ok(());
        }
        let c = rgb(color);
        let w_phys = width_px * SS;
        if w_phys <= 1.5 {
            for s in pts.windows(2) {
                self.be
                    .draw_line((p(s[0].0), p(s[0].1)), (p(s[1].0), p(s[1].1)), &c)?;
            }
            return Ok(());
        }
        let r = w_phys / 2.0;
        for s in pts.windows(2) {
            let (ax, ay) = (s[0].0 * SS, s[0].1 * SS);
            let (bx, by) = (s[1].0 * SS, s[1].1 * SS);
            let (dx, dy) = (bx - ax, by - ay);
            let len = dx.hypot(dy);
            if len < 1e-9 {
                continue;
            }
            let (nx, ny) = (-dy / len * r, dx / len * r);
            let quad = [
                ((ax + nx).round() as i32, (ay + ny).round() as i32),
                ((bx + nx).round() as i32, (by + ny).round() as i32),
                ((bx - nx).round() as i32, (by - ny).round() as i32),
                ((ax - nx).round() as i32, (ay - ny).round() as i32),
            ];
            self.be.fill_polygon(quad, &c)?;
        }
        let jr = (r - 0.25).round().max(1.0) as u32;
        for &(x, y) in pts {
            self.be.draw_circle((p(x), p(y)), jr, &c, true)?;
        }
        Ok(())
    }
}

/// Centre of the logical pixel that contains physical pixel `i`.
pub(crate) fn logical_center(i: i32) -> f64 {
    (f64::from(i) / SS).floor() + 0.5
}
