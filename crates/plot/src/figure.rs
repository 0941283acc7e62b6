//! Options shared by every plot kind (canvas, axes, series) and the description of a rendered
//! figure's geometry.

use crate::{LineStyle, Marker, PlotError, Rgb};

/// Largest accepted canvas side. The raster is supersampled 2x, so this bounds memory to
/// about 200 MB at worst.
pub const MAX_SIDE_PX: u32 = 4096;
/// Smallest plot area (each side) a figure may be squeezed to before rendering is refused.
pub const MIN_PLOT_AREA_PX: u32 = 24;

/// Image size, title and text size of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    /// Width of the PNG in pixels.
    pub width_px: u32,
    /// Height of the PNG in pixels.
    pub height_px: u32,
    /// Title centred above the plot area; empty for none.
    pub title: String,
    /// A second, smaller title line under the title (e.g. the condition flown); empty for none.
    pub subtitle: String,
    /// Size of tick labels; axis labels, legend and title scale from it.
    pub font_size_px: f64,
}

impl Default for Canvas {
    fn default() -> Self {
        Canvas {
            width_px: 960,
            height_px: 640,
            title: String::new(),
            subtitle: String::new(),
            font_size_px: 14.0,
        }
    }
}

impl Canvas {
    /// A canvas of the given size with the default font size and no title.
    pub fn new(width_px: u32, height_px: u32) -> Self {
        Canvas {
            width_px,
            height_px,
            ..Canvas::default()
        }
    }

    /// Sets the title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// Sets the subtitle.
    pub fn subtitle(mut self, subtitle: impl Into<String>) -> Self {
        self.subtitle = subtitle.into();
        self
    }

    /// Checks the size and font size.
    pub fn validate(&self) -> Result<(), PlotError> {
        let ok = |v: u32| (1..=MAX_SIDE_PX).contains(&v);
        if !ok(self.width_px) || !ok(self.height_px) {
            return Err(PlotError::InvalidSize {
                width_px: self.width_px,
                height_px: self.height_px,
            });
        }
        if !(self.font_size_px.is_finite() && (6.0..=48.0).contains(&self.font_size_px)) {
            return Err(PlotError::InvalidOption {
                what: "canvas.font_size_px".to_string(),
                value: self.font_size_px,
                expected: "a finite size in 6..=48 px",
            });
        }
        Ok(())
    }
}

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Linear.
    #[default]
    Linear,
    /// Base-10 logarithmic; values <= 0 are skipped like non-finite ones.
    Log10,
}

/// Margin added on each side of an automatic range, % of the data span.
pub const DEFAULT_MARGIN_PCT: f64 = 3.0;

/// One axis: label (with its unit), scale, optional fixed range and tick step.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Label including the unit, e.g. `"Bank angle, φ (deg)"`.
    pub label: String,
    /// Linear or log10.
    pub scale: Scale,
    /// Fixed `(min, max)`; `None` fits the finite data with [`Axis::margin_pct`] on each
    /// side (in decades on log axes). Data outside a fixed range are clipped at the frame.
    pub range: Option<(f64, f64)>,
    /// Margin of an automatic range on each side, % of the data span (0 puts the extreme
    /// points on the frame, e.g. for a time axis).
    pub margin_pct: f64,
    /// Fixed spacing of labelled ticks on a linear axis; `None` picks a round step for the
    /// axis length. Ignored on log axes (ticks sit on decades).
    pub tick_step: Option<f64>,
}

impl Default for Axis {
    fn default() -> Self {
        Axis {
            label: String::new(),
            scale: Scale::Linear,
            range: None,
            margin_pct: DEFAULT_MARGIN_PCT,
            tick_step: None,
        }
    }
}

impl Axis {
    /// A linear, auto-ranged axis with `label`.
    pub fn new(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            ..Axis::default()
        }
    }

    /// Switches to a log10 scale.
    pub fn log10(mut self) -> Self {
        self.scale = Scale::Log10;
        self
    }

    /// Fixes the range.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.range = Some((min, max));
        self
    }

    /// Sets the margin of an automatic range, % of the data span on each side.
    pub fn margin_pct(mut self, margin_pct: f64) -> Self {
        self.margin_pct = margin_pct;
        self
    }

    /// Fixes the tick step (linear axes).
    pub fn tick_step(mut self, step: f64) -> Self {
        self.tick_step = Some(step);
        self
    }

    /// Checks the fixed range and tick step; `what` names the axis in errors.
    pub fn validate(&self, what: &str) -> Result<(), PlotError> {
        if let Some((min, max)) = self.range {
            if !(min.is_finite() && max.is_finite() && min < max) {
                return Err(PlotError::InvalidRange {
                    what: what.to_string(),
                    min,
                    max,
                    expected: "finite bounds with min < max",
                });
            }
            if self.scale == Scale::Log10 && min <= 0.0 {
                return Err(PlotError::InvalidRange {
                    what: what.to_string(),
                    min,
                    max,
                    expected: "min > 0 on a log axis",
                });
            }
            if let Some(step) = self.tick_step
                && step.is_finite()
                && step > 0.0
                && (max - min) / step > crate::ticks::MAX_TICKS as f64
            {
                return Err(PlotError::InvalidOption {
                    what: format!("{what} tick_step"),
                    value: step,
                    expected: "a step giving at most 400 ticks over the range",
                });
            }
        }
        if !(self.margin_pct.is_finite() && (0.0..=50.0).contains(&self.margin_pct)) {
            return Err(PlotError::InvalidOption {
                what: format!("{what} margin_pct"),
                value: self.margin_pct,
                expected: "a finite margin in 0..=50 %",
            });
        }
        if let Some(step) = self.tick_step
            && !(step.is_finite() && step > 0.0)
        {
            return Err(PlotError::InvalidOption {
                what: format!("{what} tick_step"),
                value: step,
                expected: "a finite step > 0",
            });
        }
        Ok(())
    }
}

/// A named x/y data series drawn as a line and/or markers.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label; empty keeps the series out of the legend.
    pub name: String,
    /// Abscissae (same length as `y`).
    pub x: Vec<f64>,
    /// Ordinates. Non-finite values (or <= 0 on a log axis) break the line there.
    pub y: Vec<f64>,
    /// Colour; `None` takes the next [`crate::PALETTE`] colour.
    pub color: Option<Rgb>,
    /// Line width in logical pixels.
    pub width_px: f64,
    /// Line style; [`LineStyle::None`] draws markers only.
    pub style: LineStyle,
    /// Marker drawn at every point.
    pub marker: Option<Marker>,
}

impl Default for Series {
    fn default() -> Self {
        Series {
            name: String::new(),
            x: Vec::new(),
            y: Vec::new(),
            color: None,
            width_px: 1.75,
            style: LineStyle::Solid,
            marker: None,
        }
    }
}

impl Series {
    /// A solid-line series in the next palette colour.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            ..Series::default()
        }
    }

    /// Sets the colour.
    pub fn color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }

    /// Sets the line width.
    pub fn width(mut self, width_px: f64) -> Self {
        self.width_px = width_px;
        self
    }

    /// Sets the line style.
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// Adds a marker at every point.
    pub fn marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }
}

/// A vertical line across every panel at one x value (an event such as the first wake
/// contact), with a legend entry in the first panel.
#[derive(Debug, Clone, PartialEq)]
pub struct XMark {
    /// Position on the x axis; a mark outside the x range is not drawn.
    pub x: f64,
    /// Legend text; empty keeps it out of the legend.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// Line style (dashed by default, so it is not taken for data).
    pub style: LineStyle,
    /// Line width, logical px.
    pub width_px: f64,
}

impl XMark {
    /// A dark grey dashed line at `x` with `label`.
    pub fn new(x: f64, label: impl Into<String>) -> Self {
        XMark {
            x,
            label: label.into(),
            color: Rgb(0x40, 0x40, 0x40),
            style: LineStyle::Dashed,
            width_px: 1.5,
        }
    }
}

/// A rectangle in image pixels (origin top left, y down); edges on pixel boundaries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelRect {
    /// Left edge.
    pub left_px: f64,
    /// Top edge.
    pub top_px: f64,
    /// Right edge (exclusive).
    pub right_px: f64,
    /// Bottom edge (exclusive).
    pub bottom_px: f64,
}

/// How one axis of a panel maps to pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisFrame {
    /// Scale.
    pub scale: Scale,
    /// Data value at the left/bottom edge.
    pub min: f64,
    /// Data value at the right/top edge.
    pub max: f64,
}

/// Geometry of one plot area of a rendered figure, so callers (and tests) can locate data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelFrame {
    /// The plot area; `min` maps to its left/bottom edge and `max` to its right/top edge.
    pub area: PixelRect,
    /// Horizontal axis.
    pub x: AxisFrame,
    /// Vertical axis.
    pub y: AxisFrame,
}

impl PanelFrame {
    /// Image position (continuous pixels) of data point `(x, y)`; `None` when a value cannot be
    /// placed (non-finite, or <= 0 on a log axis). Points outside the ranges map outside `area`.
    pub fn to_pixel(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let fx = crate::ticks::AxisMap {
            scale: self.x.scale,
            lo: self.x.min,
            hi: self.x.max,
        }
        .frac(x)?;
        let fy = crate::ticks::AxisMap {
            scale: self.y.scale,
            lo: self.y.min,
            hi: self.y.max,
        }
        .frac(y)?;
        let a = &self.area;
        Some((
            a.left_px + fx * (a.right_px - a.left_px),
            a.bottom_px - fy * (a.bottom_px - a.top_px),
        ))
    }
}

/// A rendered figure: the PNG and where its plot areas ended up.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// PNG file contents.
    pub png: Vec<u8>,
    /// Image width.
    pub width_px: u32,
    /// Image height.
    pub height_px: u32,
    /// Plot areas, top to bottom (a heat map adds its colour bar last).
    pub panels: Vec<PanelFrame>,
}
