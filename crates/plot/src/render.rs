//! The figure engine shared by every plot kind, on plotters' chart layer: a vertical stack of
//! charts (`ChartBuilder`) sharing one x axis, with plotters drawing the axes, grid, tick
//! marks, tick labels, axis labels and legends (`configure_mesh`,
//! `configure_series_labels`). This module lays the charts out, chooses ranges and ticks
//! (ranges fitted to the data; ticks from `ticks`), and hands plotters the data layers as
//! elements clipped to the plot area (see `elements`). Plot kinds translate their options into
//! a [`FigureSpec`].

use plotters::chart::{ChartBuilder, SeriesLabelPosition};
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, IntoDrawingArea};
use plotters::element::{BitMapElement, MultiLineText, Rectangle};
use plotters::prelude::BitMapBackend;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, ShapeStyle, TextStyle};

use crate::elements::{Geom, GeomElement, Sample, SampleElement};
use crate::figure::{AxisFrame, PanelFrame, PixelRect, Rendered, XMark};
use crate::heatmap::{self, HeatSpec};
use crate::surface::{self, CENTRE_LIFT, Raster, SS, draw_err, logical_center, rgb, text_width};
use crate::ticks::{self, AxisCoord, AxisMap, StepFamily, Tick};
use crate::{
    Axis, Canvas, LegendPosition, LineStyle, Marker, MarkerShape, PlotError, Rgb, Scale,
    ScatterPoint,
};

const TEXT: Rgb = Rgb(0x10, 0x10, 0x10);
const FRAME: Rgb = Rgb::BLACK;
const GRID_MAJOR: Rgb = Rgb(0xdc, 0xdc, 0xdc);
const GRID_MINOR: Rgb = Rgb(0xef, 0xef, 0xef);
/// Grey of the legend box border (tests look for it).
pub(crate) const LEGEND_BORDER: Rgb = Rgb(0xa8, 0xa8, 0xa8);

/// A line (and/or marker) series in data coordinates.
pub(crate) struct Curve<'a> {
    pub what: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub color: Rgb,
    pub width_px: f64,
    pub style: LineStyle,
    pub marker: Option<Marker>,
}

/// Markers with a filled/hollow flag per point.
pub(crate) struct PointSet<'a> {
    pub what: String,
    pub points: &'a [ScatterPoint],
    pub shape: MarkerShape,
    pub size_px: f64,
    pub color: Rgb,
}

/// Something drawn in a plot area, in order.
pub(crate) enum Layer<'a> {
    Curve(Curve<'a>),
    Points(PointSet<'a>),
}

fn check_width(what: &str, width_px: f64) -> Result<(), PlotError> {
    if width_px.is_finite() && width_px > 0.0 && width_px <= 20.0 {
        Ok(())
    } else {
        Err(PlotError::InvalidOption {
            what: format!("{what} width_px"),
            value: width_px,
            expected: "a finite width in (0, 20] px",
        })
    }
}

fn check_marker_size(what: &str, size_px: f64) -> Result<(), PlotError> {
    if size_px.is_finite() && size_px > 0.0 && size_px <= 60.0 {
        Ok(())
    } else {
        Err(PlotError::InvalidOption {
            what: format!("{what} marker size_px"),
            value: size_px,
            expected: "a finite size in (0, 60] px",
        })
    }
}

impl Layer<'_> {
    fn what(&self) -> &str {
        match self {
            Layer::Curve(c) => &c.what,
            Layer::Points(p) => &p.what,
        }
    }

    fn validate(&self) -> Result<(), PlotError> {
        match self {
            Layer::Curve(c) => {
                if c.x.len() != c.y.len() {
                    return Err(PlotError::LengthMismatch {
                        what: c.what.clone(),
                        left: "x",
                        left_len: c.x.len(),
                        right: "y",
                        right_len: c.y.len(),
                    });
                }
                if c.x.is_empty() {
                    return Err(PlotError::Empty {
                        what: c.what.clone(),
                        expected: "point",
                    });
                }
                if c.style != LineStyle::None {
                    check_width(&c.what, c.width_px)?;
                }
                if let Some(m) = c.marker {
                    check_marker_size(&c.what, m.size_px)?;
                }
                Ok(())
            }
            Layer::Points(p) => {
                if p.points.is_empty() {
                    return Err(PlotError::Empty {
                        what: p.what.clone(),
                        expected: "point",
                    });
                }
                check_marker_size(&p.what, p.size_px)
            }
        }
    }

    fn points(&self) -> Box<dyn Iterator<Item = (f64, f64)> + '_> {
        match self {
            Layer::Curve(c) => Box::new(c.x.iter().copied().zip(c.y.iter().copied())),
            Layer::Points(p) => Box::new(p.points.iter().map(|q| (q.x, q.y))),
        }
    }
}

/// One legend row: its text and what is drawn beside it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub label: String,
    pub sample: Sample,
}

impl LegendEntry {
    /// The entry describing a curve, if it has a name.
    pub fn for_curve(c: &Curve<'_>, name: &str) -> Option<LegendEntry> {
        if name.is_empty() {
            return None;
        }
        Some(LegendEntry {
            label: name.to_string(),
            sample: Sample {
                line: (c.style != LineStyle::None).then_some((c.color, c.width_px, c.style)),
                markers: c.marker.map(|m| vec![(m, c.color)]).unwrap_or_default(),
            },
        })
    }
}

/// One plot area.
pub(crate) struct PanelSpec<'a> {
    pub what: String,
    pub y_axis: &'a Axis,
    pub y_family: StepFamily,
    pub layers: Vec<Layer<'a>>,
    pub legend: LegendPosition,
    pub legend_entries: Vec<LegendEntry>,
}

/// A whole figure: panels stacked top to bottom sharing the x axis.
pub(crate) struct FigureSpec<'a> {
    pub canvas: &'a Canvas,
    pub x_axis: &'a Axis,
    pub x_family: StepFamily,
    pub panels: Vec<PanelSpec<'a>>,
    /// Colour field behind the (single) panel plus a colour bar at the right.
    pub heat: Option<HeatSpec<'a>>,
    /// Make one x unit as long as one y unit on screen (heat maps of physical space).
    pub equal_aspect: bool,
    /// Vertical lines across every panel (events), listed in the first panel's legend.
    pub x_marks: &'a [XMark],
}

/// Min/max of the values seen.
#[derive(Debug, Clone, Copy)]
struct Extent {
    lo: f64,
    hi: f64,
}

impl Extent {
    fn new() -> Self {
        Extent {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
    fn add(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }
    fn is_empty(&self) -> bool {
        self.lo > self.hi
    }
}

/// Font sizes and spacings derived from the canvas font size, logical px.
struct Metrics {
    f: f64,
    label_fs: f64,
    title_fs: f64,
    subtitle_fs: f64,
    legend_fs: f64,
    pad: f64,
    tick_len: f64,
    /// Between a tick label's box and the axis: plotters puts it two tick lengths out.
    label_dist: f64,
}

impl Metrics {
    fn new(f: f64) -> Self {
        let tick_len = (0.35 * f).round().max(2.0);
        Metrics {
            f,
            label_fs: f * 1.08,
            title_fs: f * 1.3,
            subtitle_fs: f * 1.0,
            legend_fs: f * 0.95,
            pad: (0.8 * f).round(),
            tick_len,
            label_dist: 2.0 * tick_len,
        }
    }

    /// Legend sample width and the gap after it.
    fn sample_w(&self) -> f64 {
        (2.3 * self.f).round()
    }
    fn sample_gap(&self) -> f64 {
        (0.5 * self.f).round()
    }
    /// Space between a legend box's border and its rows.
    fn legend_margin(&self) -> f64 {
        (0.45 * self.f).round()
    }
}

/// The range of an axis: the fixed one, or the data extent with the axis' margin.
fn axis_range(axis: &Axis, ext: Extent) -> (f64, f64) {
    if let Some(r) = axis.range {
        return r;
    }
    let m = axis.margin_pct / 100.0;
    match axis.scale {
        Scale::Linear => ticks::fit_linear(ext.lo, ext.hi, m),
        Scale::Log10 => ticks::fit_log(ext.lo, ext.hi, m),
    }
}

/// Resolves an axis (range and ticks) for a length in pixels: labelled ticks about
/// `spacing_px` apart, never closer than `min_room_px`.
fn resolve_axis(
    axis: &Axis,
    ext: Extent,
    len_px: f64,
    (spacing_px, min_room_px): (f64, f64),
    family: StepFamily,
) -> AxisCoord {
    let (lo, hi) = axis_range(axis, ext);
    let map = AxisMap {
        scale: axis.scale,
        lo,
        hi,
    };
    let ticks = match axis.scale {
        Scale::Linear => {
            // A user step too fine for the range falls back to an automatic one.
            if let Some(step) = axis
                .tick_step
                .filter(|s| (hi - lo) / s <= ticks::MAX_TICKS as f64)
            {
                ticks::linear_ticks(lo, hi, step)
            } else {
                let mut step = ticks::linear_step(lo, hi, len_px, spacing_px, family);
                let mut t = ticks::linear_ticks(lo, hi, step);
                // A fitted range need not end on a tick: take the next finer round step
                // while fewer than three ticks fall inside and the labels still have room.
                for _ in 0..3 {
                    let finer = ticks::nice_step(step * 0.45, family);
                    let room = len_px * finer / (hi * 0.5 - lo * 0.5) / 2.0;
                    if t.len() >= 3 || finer >= step || room.is_nan() || room < min_room_px {
                        break;
                    }
                    step = finer;
                    t = ticks::linear_ticks(lo, hi, step);
                }
                t
            }
        }
        Scale::Log10 => {
            let max_labels = (len_px / spacing_px.max(1.0)).floor().max(1.0) as usize;
            ticks::log_ticks(lo, hi, max_labels)
        }
    };
    AxisCoord { map, ticks }
}

fn max_label_width(ticks: &[Tick], fs: f64) -> Result<f64, PlotError> {
    let mut w: f64 = 0.0;
    for t in ticks {
        if let Some(l) = &t.label {
            w = w.max(text_width(l, fs)?);
        }
    }
    Ok(w)
}

/// Shrinks a font size so that `text` fits `avail_px` (never below 70% or 6 px).
fn fit_font(text: &str, fs: f64, avail_px: f64) -> Result<f64, PlotError> {
    let w = text_width(text, fs)?;
    if w <= avail_px || w <= 0.0 {
        return Ok(fs);
    }
    Ok((fs * avail_px / w).max(fs * 0.7).max(6.0))
}

fn frame_of(rect: PixelRect, x: &AxisMap, y: &AxisMap) -> PanelFrame {
    let af = |m: &AxisMap| AxisFrame {
        scale: m.scale,
        min: m.lo,
        max: m.hi,
    };
    PanelFrame {
        area: rect,
        x: af(x),
        y: af(y),
    }
}

fn px_x(rect: &PixelRect, m: &AxisMap, v: f64) -> Option<f64> {
    let f = m.frac(v)?;
    let p = rect.left_px + f * (rect.right_px - rect.left_px);
    p.is_finite().then_some(p)
}

fn px_y(rect: &PixelRect, m: &AxisMap, v: f64) -> Option<f64> {
    let f = m.frac(v)?;
    let p = rect.bottom_px - f * (rect.bottom_px - rect.top_px);
    p.is_finite().then_some(p)
}

/// Physical pixel of a logical coordinate (layout breakpoints are whole logical pixels).
fn ph(v: f64) -> i32 {
    surface::p(v)
}

type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;

/// Where a legend goes once the layout is known.
#[derive(Debug, Clone, Copy, PartialEq)]
enum LegendAt {
    None,
    /// Inside, top-left corner of the box in logical px.
    Inside(f64, f64),
    Outside,
}

/// Everything about one figure's geometry, in whole logical pixels.
struct Layout {
    /// Top of the first panel's area.
    top: f64,
    /// Height of each plot area.
    plot_h: f64,
    gap: f64,
    /// Left margin before the y label area, and the y label area's width.
    margin_left: f64,
    ylabel_w: f64,
    /// Right margin after the plot area (tick overflow, legends, colour bar).
    margin_right: f64,
    xlabel_h: f64,
    /// Extra space on each side of an equal-aspect plot area.
    shrink: (f64, f64),
    x: AxisCoord,
    ys: Vec<AxisCoord>,
    rects: Vec<PixelRect>,
}

/// A legend box size, logical px, as plotters' series-label layout will draw it.
fn legend_box(m: &Metrics, entries: &[LegendEntry]) -> Result<(f64, f64), PlotError> {
    let style: TextStyle = surface::text_style(m.legend_fs, TEXT);
    let mut text = MultiLineText::<_, &str>::new((0, 0), &style);
    for e in entries {
        text.push_line(e.label.as_str());
    }
    let (w, h) = text.estimate_dimension().map_err(draw_err)?;
    let margin = m.legend_margin() * 2.0;
    Ok((
        f64::from(w) / SS + m.sample_w() + m.sample_gap() + margin,
        f64::from(h) / SS + margin,
    ))
}

/// Renders a figure.
pub(crate) fn render(spec: &FigureSpec<'_>) -> Result<Rendered, PlotError> {
    let canvas = spec.canvas;
    canvas.validate()?;
    if spec.panels.is_empty() {
        return Err(PlotError::Empty {
            what: "figure".to_string(),
            expected: "panel",
        });
    }
    spec.x_axis.validate("x axis")?;
    let xs = spec.x_axis.scale;
    let mut x_ext = Extent::new();
    let mut y_exts = Vec::with_capacity(spec.panels.len());
    for panel in &spec.panels {
        panel
            .y_axis
            .validate(&format!("y axis of {}", panel.what))?;
        if panel.layers.is_empty() && spec.heat.is_none() {
            return Err(PlotError::Empty {
                what: panel.what.clone(),
                expected: "series",
            });
        }
        let ys = panel.y_axis.scale;
        let mut y_ext = Extent::new();
        for layer in &panel.layers {
            layer.validate()?;
            let mut n = 0usize;
            for (x, y) in layer.points() {
                if AxisMap::t(xs, x).is_none() || AxisMap::t(ys, y).is_none() {
                    continue;
                }
                n += 1;
                x_ext.add(x);
                // A fixed x range zooms: fit y to what is visible.
                let visible = spec.x_axis.range.is_none_or(|(lo, hi)| x >= lo && x <= hi);
                if visible {
                    y_ext.add(y);
                }
            }
            if n == 0 {
                let log = xs == Scale::Log10 || ys == Scale::Log10;
                return Err(PlotError::NoFinitePoint {
                    what: layer.what().to_string(),
                    log_note: if log { " or <= 0 on a log axis" } else { "" },
                });
            }
        }
        if y_ext.is_empty() {
            // Nothing visible in a zoomed x range: fit all of the panel's data instead.
            for layer in &panel.layers {
                for (x, y) in layer.points() {
                    if AxisMap::t(xs, x).is_some() && AxisMap::t(ys, y).is_some() {
                        y_ext.add(y);
                    }
                }
            }
        }
        y_exts.push(y_ext);
    }
    for (i, mk) in spec.x_marks.iter().enumerate() {
        let what = format!("x mark {} \"{}\"", i + 1, mk.label);
        if AxisMap::t(xs, mk.x).is_none() {
            return Err(PlotError::InvalidOption {
                what: format!("{what} x"),
                value: mk.x,
                expected: "a finite value (> 0 on a log axis)",
            });
        }
        if !(mk.width_px.is_finite() && mk.width_px > 0.0 && mk.width_px <= 20.0) {
            return Err(PlotError::InvalidOption {
                what: format!("{what} width_px"),
                value: mk.width_px,
                expected: "a finite width in (0, 20] px",
            });
        }
    }
    if let Some(h) = &spec.heat {
        x_ext.add(h.x_range.0);
        x_ext.add(h.x_range.1);
        y_exts[0].add(h.y_range.0);
        y_exts[0].add(h.y_range.1);
    }
    for e in y_exts.iter_mut() {
        if e.is_empty() {
            // Only reachable with a fixed y range and no visible data; any extent will do.
            e.add(0.0);
            e.add(1.0);
        }
    }

    surface::ensure_font()?;
    let m = Metrics::new(canvas.font_size_px);
    // Marks outside the x range are left out, legend entry and all.
    let (x_lo, x_hi) = axis_range(spec.x_axis, x_ext);
    let x_marks: Vec<XMark> = spec
        .x_marks
        .iter()
        .filter(|mk| mk.x >= x_lo && mk.x <= x_hi)
        .cloned()
        .collect();

    // Legend entries per panel: the x marks' go to the first panel.
    let mut entries: Vec<Vec<LegendEntry>> = spec
        .panels
        .iter()
        .map(|p| {
            if p.legend == LegendPosition::Hidden {
                Vec::new()
            } else {
                p.legend_entries.clone()
            }
        })
        .collect();
    if spec.panels[0].legend != LegendPosition::Hidden {
        for mk in x_marks.iter().filter(|mk| !mk.label.is_empty()) {
            entries[0].push(LegendEntry {
                label: mk.label.clone(),
                sample: Sample {
                    line: Some((mk.color, mk.width_px, mk.style)),
                    markers: Vec::new(),
                },
            });
        }
    }
    let boxes: Vec<Option<(f64, f64)>> = entries
        .iter()
        .map(|e| {
            if e.is_empty() {
                Ok(None)
            } else {
                legend_box(&m, e).map(Some)
            }
        })
        .collect::<Result<_, _>>()?;

    // Lay out, see where the legends fit, and lay out again with room for those that go
    // outside.
    let mut reserve = 0.0;
    let mut attempt = 0;
    // Set when the canvas has no room for legends outside: those are left out.
    let mut no_room = false;
    let (layout, geoms, mut legend_at) = loop {
        attempt += 1;
        let layout = match lay_out(spec, &m, &x_ext, &y_exts, reserve) {
            Ok(l) => l,
            Err(PlotError::TooSmall { .. }) if reserve > 0.0 => {
                no_room = true;
                reserve = 0.0;
                lay_out(spec, &m, &x_ext, &y_exts, reserve)?
            }
            Err(e) => return Err(e),
        };
        let geoms: Vec<Vec<Geom>> = spec
            .panels
            .iter()
            .enumerate()
            .map(|(i, panel)| {
                let rect = layout.rects[i];
                // Marks first, so that the data are drawn over them.
                let mut g = x_mark_geoms(&x_marks, &rect, &layout.x.map);
                g.extend(
                    panel
                        .layers
                        .iter()
                        .map(|l| build_geom(l, &rect, &layout.x.map, &layout.ys[i].map)),
                );
                g
            })
            .collect();
        let mut legend_at = Vec::with_capacity(spec.panels.len());
        let mut outside_w: f64 = 0.0;
        for (i, panel) in spec.panels.iter().enumerate() {
            let Some((bw, bh)) = boxes[i] else {
                legend_at.push(LegendAt::None);
                continue;
            };
            let at = place_legend(&m, &layout.rects[i], panel.legend, (bw, bh), &geoms[i]);
            if at == LegendAt::Outside {
                outside_w = outside_w.max(bw);
            }
            legend_at.push(at);
        }
        let need = if outside_w > 0.0 {
            (outside_w + m.pad).ceil()
        } else {
            0.0
        };
        if need > reserve && attempt < 3 && !no_room {
            reserve = need;
            continue;
        }
        break (layout, geoms, legend_at);
    };
    // A legend outside needs its width reserved; one that did not get it is left out rather
    // than drawn over the data.
    for (at, b) in legend_at.iter_mut().zip(&boxes) {
        if *at == LegendAt::Outside && b.is_none_or(|(bw, _)| bw + m.pad > reserve) {
            *at = LegendAt::None;
        }
    }

    // Draw.
    let mut raster = Raster::new(canvas.width_px, canvas.height_px)?;
    let phys = raster.phys_size();
    let mut frames = Vec::with_capacity(spec.panels.len() + 1);
    {
        let root: Area<'_> = BitMapBackend::with_buffer(&mut raster.buf, phys).into_drawing_area();
        root.fill(&rgb(Rgb::WHITE)).map_err(draw_err)?;
        // An equal-aspect plot area shrunk in height is centred; its titles move down with it.
        draw_titles(&root, canvas, &m, layout.shrink.1)?;
        let n = spec.panels.len();
        let ylabel_fs = {
            let mut fs = m.label_fs;
            for panel in &spec.panels {
                fs = fs.min(fit_font(
                    &panel.y_axis.label,
                    m.label_fs,
                    layout.plot_h - 2.0,
                )?);
            }
            fs
        };
        for (i, panel) in spec.panels.iter().enumerate() {
            let last = i + 1 == n;
            let rect = layout.rects[i];
            let area = panel_area(&root, &layout, i, last, canvas);
            let mut chart = ChartBuilder::on(&area)
                .margin_left(ph(layout.margin_left + layout.shrink.0))
                .margin_right(ph(layout.margin_right + layout.shrink.0))
                .y_label_area_size(ph(layout.ylabel_w))
                .x_label_area_size(if last { ph(layout.xlabel_h) } else { 0 })
                .build_cartesian_2d(layout.x.clone(), layout.ys[i].clone())
                .map_err(draw_err)?;
            if i == 0
                && let Some(h) = &spec.heat
            {
                let img = heatmap::field_image(h, &rect, &layout.x.map, &layout.ys[i].map);
                blit(&root, &rect, img)?;
            }
            let (xc, yc) = (layout.x.clone(), layout.ys[i].clone());
            let fmt_x = move |v: &f64| xc.label(*v);
            let fmt_y = move |v: &f64| yc.label(*v);
            let label_style = surface::text_style(m.f, TEXT);
            let desc_style = surface::text_style(ylabel_fs, TEXT);
            let mut mesh = chart.configure_mesh();
            mesh.label_style(label_style)
                .axis_desc_style(desc_style)
                .axis_style(ShapeStyle::from(&rgb(FRAME)).stroke_width(SS as u32))
                .bold_line_style(ShapeStyle::from(&rgb(GRID_MAJOR)).stroke_width(SS as u32))
                .light_line_style(ShapeStyle::from(&rgb(GRID_MINOR)).stroke_width(SS as u32))
                .set_all_tick_mark_size(ph(m.tick_len))
                .y_label_offset(ph(CENTRE_LIFT * m.f))
                .x_label_formatter(&fmt_x)
                .y_label_formatter(&fmt_y);
            if spec.heat.is_some() {
                mesh.disable_mesh();
            }
            if !panel.y_axis.label.is_empty() {
                mesh.y_desc(panel.y_axis.label.clone());
            }
            if last && !spec.x_axis.label.is_empty() {
                mesh.x_desc(spec.x_axis.label.clone());
            }
            mesh.draw().map_err(draw_err)?;
            for g in &geoms[i] {
                chart
                    .draw_series(std::iter::once(GeomElement(g.clone())))
                    .map_err(draw_err)?;
            }
            if i == 0
                && let Some(h) = &spec.heat
            {
                heatmap::draw_marks(&root, h, &rect, &layout.x.map, &layout.ys[i].map, m.f)?;
            }
            draw_frame(&root, &rect)?;
            match legend_at[i] {
                LegendAt::None => {}
                LegendAt::Inside(lx, ly) => {
                    add_legend_rows(&mut chart, &m, &entries[i])?;
                    let pos = SeriesLabelPosition::Coordinate(
                        ph(lx) - ph(rect.left_px),
                        ph(ly) - ph(rect.top_px),
                    );
                    draw_legend(&mut chart, &m, pos)?;
                }
                LegendAt::Outside => {
                    // A chart of its own right of the plot area, holding only the legend.
                    let la = root.clone().shrink(
                        (ph(rect.right_px + m.pad), ph(rect.top_px)),
                        (
                            ph(f64::from(canvas.width_px) - rect.right_px - m.pad),
                            ph(rect.bottom_px - rect.top_px),
                        ),
                    );
                    let mut lc = ChartBuilder::on(&la)
                        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                        .map_err(draw_err)?;
                    add_legend_rows(&mut lc, &m, &entries[i])?;
                    draw_legend(&mut lc, &m, SeriesLabelPosition::Coordinate(0, 0))?;
                }
            }
            frames.push(frame_of(rect, &layout.x.map, &layout.ys[i].map));
        }
        if let Some(h) = &spec.heat {
            frames.push(heatmap::draw_colorbar(
                &root,
                h,
                &layout.rects[0],
                &m_for_bar(&m),
            )?);
        }
        root.present().map_err(draw_err)?;
    }
    let rgb_img = raster.downsample();
    let png = crate::encode::png_rgb(canvas.width_px, canvas.height_px, &rgb_img)?;
    Ok(Rendered {
        png,
        width_px: canvas.width_px,
        height_px: canvas.height_px,
        panels: frames,
    })
}

/// The sizes the colour bar needs from the figure's metrics.
pub(crate) struct BarMetrics {
    pub f: f64,
    pub label_fs: f64,
    pub tick_len: f64,
    pub label_dist: f64,
    pub pad: f64,
}

fn m_for_bar(m: &Metrics) -> BarMetrics {
    BarMetrics {
        f: m.f,
        label_fs: m.label_fs,
        tick_len: m.tick_len,
        label_dist: m.label_dist,
        pad: m.pad,
    }
}

/// Width the colour bar and its labels take right of the plot area, logical px.
pub(crate) fn colorbar_reserve(
    h: &HeatSpec<'_>,
    m: &BarMetrics,
    len_px: f64,
) -> Result<f64, PlotError> {
    let t = heatmap::colorbar_ticks(h, len_px, 3.5 * m.f);
    let lw = max_label_width(&t, m.f)?;
    let label = if h.z_label.is_empty() {
        0.0
    } else {
        0.5 * m.f + m.label_fs
    };
    Ok((heatmap::BAR_GAP_EM * m.f
        + heatmap::BAR_WIDTH_EM * m.f
        + m.label_dist
        + lw
        + label
        + m.pad)
        .ceil())
}

/// Title and subtitle, centred at the top.
fn draw_titles(
    root: &Area<'_>,
    canvas: &Canvas,
    m: &Metrics,
    shift_px: f64,
) -> Result<(), PlotError> {
    let w = f64::from(canvas.width_px);
    let mut y = m.pad + shift_px;
    for (text, fs0) in [
        (&canvas.title, m.title_fs),
        (&canvas.subtitle, m.subtitle_fs),
    ] {
        if text.is_empty() {
            continue;
        }
        let fs = fit_font(text, fs0, w - 2.0 * m.pad)?;
        let style = surface::text_style(fs, TEXT).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw_text(text, &style, (ph(w / 2.0), ph(y)))
            .map_err(draw_err)?;
        y += (fs0 * 1.3).round();
    }
    Ok(())
}

/// Height of the title block, logical px.
fn titles_h(canvas: &Canvas, m: &Metrics) -> f64 {
    let mut h = m.pad;
    if !canvas.title.is_empty() {
        h += (m.title_fs * 1.3).round();
    }
    if !canvas.subtitle.is_empty() {
        h += (m.subtitle_fs * 1.3).round();
    }
    if canvas.title.is_empty() && canvas.subtitle.is_empty() {
        h += (0.4 * m.f).round();
    } else {
        h += (0.5 * m.f).round();
    }
    h
}

/// The drawing area of panel `i`: its plot area plus the margins and label areas around it.
fn panel_area<'b>(root: &Area<'b>, l: &Layout, i: usize, last: bool, canvas: &Canvas) -> Area<'b> {
    let top = l.top + i as f64 * (l.plot_h + l.gap) + l.shrink.1;
    let h = l.plot_h + if last { l.xlabel_h } else { 0.0 };
    root.clone()
        .shrink((0, ph(top)), (ph(f64::from(canvas.width_px)), ph(h)))
}

/// Computes the layout for a right margin reserve (legends outside).
fn lay_out(
    spec: &FigureSpec<'_>,
    m: &Metrics,
    x_ext: &Extent,
    y_exts: &[Extent],
    reserve: f64,
) -> Result<Layout, PlotError> {
    let canvas = spec.canvas;
    let f = m.f;
    let (w_img, h_img) = (f64::from(canvas.width_px), f64::from(canvas.height_px));
    let top = titles_h(canvas, m);
    // Tick labels two tick lengths below the axis, the axis label under them.
    let xtick_h = m.label_dist + 0.8 * f;
    let xlabel_h = if spec.x_axis.label.is_empty() {
        (xtick_h + 0.3 * f).ceil()
    } else {
        (xtick_h + 0.45 * f + 1.05 * m.label_fs).ceil()
    };
    let bottom = (0.5 * m.pad).round();
    let n = spec.panels.len() as f64;
    let gap = if spec.panels.len() > 1 {
        (0.9 * f).round()
    } else {
        0.0
    };
    let plot_h = ((h_img - top - xlabel_h - bottom - gap * (n - 1.0)) / n).floor();
    let min_area = f64::from(crate::MIN_PLOT_AREA_PX);
    let too_small = |aw: f64, ah: f64| PlotError::TooSmall {
        width_px: canvas.width_px,
        height_px: canvas.height_px,
        area_width_px: aw.max(0.0),
        area_height_px: ah.max(0.0),
    };
    if plot_h < min_area {
        return Err(too_small(w_img - 2.0 * m.pad, plot_h));
    }

    // Y axes and the label area left of the plot areas.
    let (y_spacing, y_room) = (3.0 * f, 1.7 * f);
    let mut ys: Vec<AxisCoord> = spec
        .panels
        .iter()
        .zip(y_exts)
        .map(|(p, e)| resolve_axis(p.y_axis, *e, plot_h, (y_spacing, y_room), p.y_family))
        .collect();
    let mut max_yw: f64 = 0.0;
    for y in &ys {
        max_yw = max_yw.max(max_label_width(&y.ticks, f)?);
    }
    let has_ylabel = spec.panels.iter().any(|p| !p.y_axis.label.is_empty());
    // The rotated axis label sits at the outer edge of the label area; its capitals reach a
    // little outside it, which the left margin holds.
    let ylabel_w = (m.label_dist
        + max_yw
        + if has_ylabel {
            0.5 * f + 0.75 * m.label_fs
        } else {
            0.0
        })
    .ceil();
    let margin_left = (m.pad + if has_ylabel { 0.2 * m.label_fs } else { 0.0 }).ceil();

    let bar = spec.heat.as_ref().map(|_| m_for_bar(m));
    let mut margin_right = match (&spec.heat, &bar) {
        (Some(h), Some(b)) => colorbar_reserve(h, b, plot_h)?,
        _ => (m.pad + 0.3 * f).ceil(),
    } + reserve;

    // X axis (two passes: the last tick label may need a wider right margin).
    let mut x = None;
    let mut plot_w = 0.0;
    for _pass in 0..2 {
        plot_w = (w_img - margin_left - ylabel_w - margin_right).floor();
        if plot_w < min_area {
            return Err(too_small(plot_w, plot_h));
        }
        let res = resolve_x(spec, x_ext, plot_w, f)?;
        let left = margin_left + ylabel_w;
        let rect = PixelRect {
            left_px: left,
            top_px: 0.0,
            right_px: left + plot_w,
            bottom_px: 1.0,
        };
        let mut overflow: f64 = 0.0;
        for t in &res.ticks {
            if let (Some(l), Some(px)) = (&t.label, px_x(&rect, &res.map, t.value)) {
                let half = text_width(l, f)? / 2.0;
                overflow = overflow.max(px + half - (w_img - 0.5 * m.pad));
            }
        }
        x = Some(res);
        if overflow <= 0.0 || spec.heat.is_some() {
            break;
        }
        margin_right = (margin_right + overflow).ceil();
    }
    let Some(mut x) = x else {
        return Err(PlotError::Draw("x axis layout failed".to_string()));
    };

    // Equal aspect: shrink one side of the (single) plot area, centred in the space it had.
    let mut shrink = (0.0, 0.0);
    let mut plot_h = plot_h;
    if spec.equal_aspect && spec.panels.len() == 1 {
        let (xspan, yspan) = (x.map.hi - x.map.lo, ys[0].map.hi - ys[0].map.lo);
        if xspan > 0.0 && yspan > 0.0 {
            let want = xspan / yspan;
            if plot_w / plot_h > want {
                let w = (plot_h * want).round().max(min_area);
                shrink.0 = ((plot_w - w) / 2.0).floor();
                plot_w -= 2.0 * shrink.0;
            } else {
                let h = (plot_w / want).round().max(min_area);
                shrink.1 = ((plot_h - h) / 2.0).floor();
                plot_h -= 2.0 * shrink.1;
            }
            x = resolve_x(spec, x_ext, plot_w, f)?;
            ys[0] = resolve_axis(
                spec.panels[0].y_axis,
                y_exts[0],
                plot_h,
                (y_spacing, y_room),
                spec.panels[0].y_family,
            );
        }
    }
    let left = margin_left + ylabel_w + shrink.0;
    let rects = (0..spec.panels.len())
        .map(|i| {
            let t = top + i as f64 * (plot_h + gap) + shrink.1;
            PixelRect {
                left_px: left,
                top_px: t,
                right_px: left + plot_w,
                bottom_px: t + plot_h,
            }
        })
        .collect();
    Ok(Layout {
        top,
        plot_h,
        gap,
        margin_left,
        ylabel_w,
        margin_right,
        xlabel_h,
        shrink,
        x,
        ys,
        rects,
    })
}

/// The x axis for a plot width: labelled ticks about six font sizes apart, or further when
/// the labels are wide, never so close that neighbouring labels touch.
fn resolve_x(
    spec: &FigureSpec<'_>,
    x_ext: &Extent,
    plot_w: f64,
    f: f64,
) -> Result<AxisCoord, PlotError> {
    let spacing = 6.0 * f;
    let coarse = resolve_axis(
        spec.x_axis,
        *x_ext,
        plot_w,
        (spacing, spacing),
        spec.x_family,
    );
    let lw = max_label_width(&coarse.ticks, f)?;
    let spacing = spacing.max(lw + 1.5 * f);
    let res = resolve_axis(
        spec.x_axis,
        *x_ext,
        plot_w,
        (spacing, lw + 1.2 * f),
        spec.x_family,
    );
    // Finer ticks may need more decimals: keep them only if their labels still fit.
    let labelled: Vec<f64> = res
        .ticks
        .iter()
        .filter(|t| t.label.is_some())
        .filter_map(|t| res.map.frac(t.value))
        .collect();
    let gap = labelled
        .windows(2)
        .map(|w| (w[1] - w[0]).abs() * plot_w)
        .fold(f64::INFINITY, f64::min);
    if max_label_width(&res.ticks, f)? + 0.8 * f <= gap {
        Ok(res)
    } else {
        Ok(resolve_axis(
            spec.x_axis,
            *x_ext,
            plot_w,
            (spacing, spacing),
            spec.x_family,
        ))
    }
}

/// Vertical lines of the x marks inside `rect`.
fn x_mark_geoms(marks: &[XMark], rect: &PixelRect, xm: &AxisMap) -> Vec<Geom> {
    marks
        .iter()
        .filter_map(|mk| {
            let x = px_x(rect, xm, mk.x)?;
            (x >= rect.left_px && x <= rect.right_px).then(|| Geom {
                runs: vec![vec![(x, rect.bottom_px), (x, rect.top_px)]],
                markers: Vec::new(),
                color: mk.color,
                width_px: mk.width_px,
                style: mk.style,
                shape: MarkerShape::Circle,
                marker_size_px: 1.0,
                halo: None,
            })
        })
        .collect()
}

/// Where a legend of size `(bw, bh)` goes in `rect`.
fn place_legend(
    m: &Metrics,
    rect: &PixelRect,
    pos: LegendPosition,
    (bw, bh): (f64, f64),
    geoms: &[Geom],
) -> LegendAt {
    let inset = (0.6 * m.f).round();
    let fits = bw + 2.0 * inset <= rect.right_px - rect.left_px
        && bh + 2.0 * inset <= rect.bottom_px - rect.top_px;
    let at = |p: LegendPosition| {
        let (l, t) = match p {
            LegendPosition::UpperLeft => (rect.left_px + inset, rect.top_px + inset),
            LegendPosition::LowerRight => (rect.right_px - inset - bw, rect.bottom_px - inset - bh),
            LegendPosition::LowerLeft => (rect.left_px + inset, rect.bottom_px - inset - bh),
            _ => (rect.right_px - inset - bw, rect.top_px + inset),
        };
        (l.round(), t.round())
    };
    let boxed = |(l, t): (f64, f64)| PixelRect {
        left_px: l,
        top_px: t,
        right_px: l + bw,
        bottom_px: t + bh,
    };
    match pos {
        LegendPosition::Hidden => LegendAt::None,
        LegendPosition::Outside => LegendAt::Outside,
        LegendPosition::Auto => {
            if !fits {
                return LegendAt::Outside;
            }
            let order = [
                LegendPosition::UpperRight,
                LegendPosition::UpperLeft,
                LegendPosition::LowerRight,
                LegendPosition::LowerLeft,
            ];
            order
                .iter()
                .map(|&p| at(p))
                .find(|&c| coverage(&boxed(c), geoms) == 0)
                .map_or(LegendAt::Outside, |(l, t)| LegendAt::Inside(l, t))
        }
        corner => {
            if fits {
                let (l, t) = at(corner);
                LegendAt::Inside(l, t)
            } else {
                LegendAt::Outside
            }
        }
    }
}

/// Registers the legend rows with a chart as label-only series (plotters' legend lists the
/// series annotations in order).
fn add_legend_rows<'a, 'b, CT: plotters::coord::CoordTranslate<From = (f64, f64)>>(
    chart: &mut plotters::chart::ChartContext<'a, BitMapBackend<'b>, CT>,
    m: &Metrics,
    entries: &[LegendEntry],
) -> Result<(), PlotError>
where
    'b: 'a,
{
    let (sample_w, font_px) = (m.sample_w(), m.legend_fs);
    for e in entries {
        let sample = e.sample.clone();
        chart
            .draw_series(std::iter::empty::<GeomElement>())
            .map_err(draw_err)?
            .label(e.label.clone())
            .legend(move |at| SampleElement {
                at,
                sample: sample.clone(),
                width_px: sample_w,
                font_px,
            });
    }
    Ok(())
}

/// Draws a chart's legend at `pos` (relative to its plot area), white with a grey border.
fn draw_legend<'a, 'b, CT: plotters::coord::CoordTranslate>(
    chart: &mut plotters::chart::ChartContext<'a, BitMapBackend<'b>, CT>,
    m: &Metrics,
    pos: SeriesLabelPosition,
) -> Result<(), PlotError>
where
    'b: 'a,
{
    chart
        .configure_series_labels()
        .position(pos)
        .margin(ph(m.legend_margin()))
        .legend_area_size(ph(m.sample_w() + m.sample_gap()))
        .label_font(surface::text_style(m.legend_fs, TEXT))
        .background_style(rgb(Rgb::WHITE).filled())
        .border_style(ShapeStyle::from(&rgb(LEGEND_BORDER)).stroke_width(SS as u32))
        .draw()
        .map_err(draw_err)
}

/// A 1 px frame just outside `rect` (plotters draws axis lines on the label-area side only).
pub(crate) fn draw_frame(root: &Area<'_>, r: &PixelRect) -> Result<(), PlotError> {
    let (l, t, rr, b) = (ph(r.left_px), ph(r.top_px), ph(r.right_px), ph(r.bottom_px));
    let k = SS as i32;
    let style = rgb(FRAME).filled();
    for [a, c] in [
        [(l - k, t - k), (rr + k, t)],
        [(l - k, b), (rr + k, b + k)],
        [(l - k, t), (l, b)],
        [(rr, t), (rr + k, b)],
    ] {
        root.draw(&Rectangle::new([a, c], style))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Copies a supersampled RGB image over `rect` (plotters' bitmap element).
pub(crate) fn blit(root: &Area<'_>, rect: &PixelRect, img: Vec<u8>) -> Result<(), PlotError> {
    let (x0, y0) = (ph(rect.left_px), ph(rect.top_px));
    let (w, h) = (
        (ph(rect.right_px) - x0).max(0) as u32,
        (ph(rect.bottom_px) - y0).max(0) as u32,
    );
    if w == 0 || h == 0 {
        return Ok(());
    }
    let el = BitMapElement::with_owned_buffer((x0, y0), (w, h), img)
        .ok_or_else(|| PlotError::Draw("image buffer too short".to_string()))?;
    root.draw(&el).map_err(draw_err)
}

/// A colour field over `rect` at the raster's resolution: `color_at(x, y)` is called once per
/// logical pixel centre (plot areas have whole-pixel edges, so each covers a full
/// supersampled block).
pub(crate) fn field(rect: &PixelRect, mut color_at: impl FnMut(f64, f64) -> Rgb) -> Vec<u8> {
    let (x0, y0, x1, y1) = (
        ph(rect.left_px),
        ph(rect.top_px),
        ph(rect.right_px),
        ph(rect.bottom_px),
    );
    if x1 <= x0 || y1 <= y0 {
        return Vec::new();
    }
    let (w, h) = ((x1 - x0) as usize, (y1 - y0) as usize);
    let mut img = Vec::with_capacity(w * h * 3);
    let mut row: Vec<u8> = Vec::with_capacity(w * 3);
    let mut row_y = f64::NAN;
    for py in y0..y1 {
        let ly = logical_center(py);
        if ly != row_y {
            row.clear();
            let mut last: Option<(f64, Rgb)> = None;
            for px in x0..x1 {
                let lx = logical_center(px);
                let c = match last {
                    Some((x, c)) if x == lx => c,
                    _ => color_at(lx, ly),
                };
                last = Some((lx, c));
                row.extend_from_slice(&[c.0, c.1, c.2]);
            }
            row_y = ly;
        }
        img.extend_from_slice(&row);
    }
    img
}

/// Liang–Barsky clip of segment `a`-`b` to `r`; returns the endpoints bit-exactly when they
/// are inside, so consecutive segments join into one run.
fn clip(a: (f64, f64), b: (f64, f64), r: &PixelRect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (pk, qk) in [
        (-dx, a.0 - r.left_px),
        (dx, r.right_px - a.0),
        (-dy, a.1 - r.top_px),
        (dy, r.bottom_px - a.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let t = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

fn inside(p: (f64, f64), r: &PixelRect) -> bool {
    p.0 >= r.left_px && p.0 <= r.right_px && p.1 >= r.top_px && p.1 <= r.bottom_px
}

/// Largest distance (logical px) a simplified polyline may stray from the data; well below
/// what survives the 2x box filter.
const SIMPLIFY_TOLERANCE_PX: f64 = 0.2;

/// Douglas–Peucker simplification of a pixel-space polyline: dense time histories (thousands
/// of samples over a few hundred pixels) keep only the vertices that change the drawing.
fn simplify(run: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    let n = run.len();
    if n <= 2 {
        return run.to_vec();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (p, q) = (run[a], run[b]);
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let len2 = dx * dx + dy * dy;
        let mut worst = (0.0, a);
        for (i, &r) in run.iter().enumerate().take(b).skip(a + 1) {
            let d2 = if len2 > 0.0 {
                // Distance to the segment (not the infinite line), so spikes back along the
                // chord are kept.
                let t = (((r.0 - p.0) * dx + (r.1 - p.1) * dy) / len2).clamp(0.0, 1.0);
                let (ex, ey) = (p.0 + t * dx - r.0, p.1 + t * dy - r.1);
                ex * ex + ey * ey
            } else {
                (r.0 - p.0).powi(2) + (r.1 - p.1).powi(2)
            };
            if d2 > worst.0 {
                worst = (d2, i);
            }
        }
        if worst.0 > tol * tol {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    run.iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(*p))
        .collect()
}

/// Drops points closer than a fraction of a pixel to the last kept one, then simplifies what
/// is left; both ends are always kept.
fn decimate(run: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    simplify(&radial_decimate(run), SIMPLIFY_TOLERANCE_PX)
}

/// Drops points closer than a fraction of a pixel to the last kept one, keeping both ends.
fn radial_decimate(run: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if run.len() <= 2 {
        return run;
    }
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(run.len().min(4096));
    let last = run.len() - 1;
    for (i, p) in run.iter().copied().enumerate() {
        match out.last() {
            Some(&q) if i != last => {
                let (dx, dy): (f64, f64) = (p.0 - q.0, p.1 - q.1);
                if dx.abs() + dy.abs() >= 0.35 {
                    out.push(p);
                }
            }
            _ => out.push(p),
        }
    }
    out
}

fn build_geom(layer: &Layer<'_>, rect: &PixelRect, xm: &AxisMap, ym: &AxisMap) -> Geom {
    let to_px = |x: f64, y: f64| Some((px_x(rect, xm, x)?, px_y(rect, ym, y)?));
    match layer {
        Layer::Curve(c) => {
            let mut runs = Vec::new();
            if c.style != LineStyle::None {
                let mut cur: Vec<(f64, f64)> = Vec::new();
                let mut prev: Option<(f64, f64)> = None;
                let flush = |cur: &mut Vec<(f64, f64)>, runs: &mut Vec<Vec<(f64, f64)>>| {
                    if cur.len() >= 2 {
                        runs.push(decimate(std::mem::take(cur)));
                    } else {
                        cur.clear();
                    }
                };
                for (&x, &y) in c.x.iter().zip(c.y) {
                    match to_px(x, y) {
                        None => {
                            flush(&mut cur, &mut runs);
                            prev = None;
                        }
                        Some(p) => {
                            if let Some(q) = prev {
                                match clip(q, p, rect) {
                                    Some((a, b)) => {
                                        if cur.last() != Some(&a) {
                                            flush(&mut cur, &mut runs);
                                            cur.push(a);
                                        }
                                        cur.push(b);
                                        if b != p {
                                            flush(&mut cur, &mut runs);
                                        }
                                    }
                                    None => flush(&mut cur, &mut runs),
                                }
                            }
                            prev = Some(p);
                        }
                    }
                }
                flush(&mut cur, &mut runs);
            }
            let mut markers = Vec::new();
            if let Some(mk) = c.marker {
                for (&x, &y) in c.x.iter().zip(c.y) {
                    if let Some(p) = to_px(x, y)
                        && inside(p, rect)
                    {
                        markers.push((p, mk.filled));
                    }
                }
            }
            let mk = c.marker.unwrap_or_default();
            Geom {
                runs,
                markers,
                color: c.color,
                width_px: c.width_px,
                style: c.style,
                shape: mk.shape,
                marker_size_px: mk.size_px,
                halo: None,
            }
        }
        Layer::Points(ps) => {
            let markers = ps
                .points
                .iter()
                .filter_map(|q| {
                    let p = to_px(q.x, q.y)?;
                    inside(p, rect).then_some((p, q.filled))
                })
                .collect();
            Geom {
                runs: Vec::new(),
                markers,
                color: ps.color,
                width_px: 1.0,
                style: LineStyle::None,
                shape: ps.shape,
                marker_size_px: ps.size_px,
                halo: None,
            }
        }
    }
}

/// Number of drawn things a legend box at `r` would hide.
fn coverage(r: &PixelRect, geoms: &[Geom]) -> usize {
    let mut n = 0;
    for g in geoms {
        for run in &g.runs {
            n += run
                .windows(2)
                .filter(|s| clip(s[0], s[1], r).is_some())
                .count();
        }
        let pad = g.marker_size_px / 2.0;
        let grown = PixelRect {
            left_px: r.left_px - pad,
            top_px: r.top_px - pad,
            right_px: r.right_px + pad,
            bottom_px: r.bottom_px + pad,
        };
        n += g.markers.iter().filter(|(p, _)| inside(*p, &grown)).count();
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect() -> PixelRect {
        PixelRect {
            left_px: 0.0,
            top_px: 0.0,
            right_px: 10.0,
            bottom_px: 10.0,
        }
    }

    #[test]
    fn clip_keeps_inside_endpoints_exactly() {
        let a = (1.1, 2.3);
        let b = (7.7, 3.9);
        assert_eq!(clip(a, b, &rect()), Some((a, b)));
    }

    #[test]
    fn clip_cuts_at_the_frame() {
        let Some((a, b)) = clip((-5.0, 5.0), (15.0, 5.0), &rect()) else {
            panic!("segment crosses the rectangle");
        };
        assert!((a.0 - 0.0).abs() < 1e-12 && (b.0 - 10.0).abs() < 1e-12);
        assert_eq!(clip((-5.0, -1.0), (15.0, -1.0), &rect()), None);
    }

    #[test]
    fn simplify_stays_within_tolerance_of_every_sample() {
        // A dense sine: the simplified polyline is much shorter and within tolerance of
        // every original sample.
        let run: Vec<(f64, f64)> = (0..5000)
            .map(|i| {
                let x = i as f64 * 0.1;
                (x, 100.0 + 40.0 * (x / 23.0).sin())
            })
            .collect();
        let s = simplify(&run, 0.2);
        assert!(s.len() < 300, "{}", s.len());
        assert_eq!(s.first(), run.first());
        assert_eq!(s.last(), run.last());
        for &(x, y) in &run {
            let seg = s.windows(2).find(|w| w[0].0 <= x && x <= w[1].0);
            let Some(w) = seg else {
                panic!("x {x} covered")
            };
            // Distance from the sample to its covering segment.
            let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            let t = (((x - w[0].0) * dx + (y - w[0].1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            let d = (w[0].0 + t * dx - x).hypot(w[0].1 + t * dy - y);
            assert!(d <= 0.2 + 1e-12, "x {x}: {d}");
        }
        // A one-sample spike survives.
        let mut spike = vec![(0.0, 0.0), (1.0, 0.0), (2.0, 9.0), (3.0, 0.0), (4.0, 0.0)];
        spike = simplify(&spike, 0.2);
        assert!(spike.contains(&(2.0, 9.0)));
    }

    #[test]
    fn decimate_keeps_ends_and_drops_subpixel_steps() {
        let run: Vec<(f64, f64)> = (0..=1000).map(|i| (i as f64 * 0.01, 0.0)).collect();
        let d = decimate(run);
        assert_eq!(d.first(), Some(&(0.0, 0.0)));
        assert_eq!(d.last(), Some(&(10.0, 0.0)));
        assert!(d.len() < 40, "{}", d.len());
    }
}
