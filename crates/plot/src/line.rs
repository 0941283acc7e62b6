//! Single-panel line plots and multi-panel time histories sharing one time axis.

use crate::figure::Rendered;
use crate::render::{self, Curve, FigureSpec, Layer, LegendEntry, PanelSpec};
use crate::ticks::StepFamily;
use crate::{Axis, Canvas, LegendPosition, PlotError, Series, XMark, palette_color};

/// Display name of series `i` in errors: its name when it has one.
pub(crate) fn series_what(prefix: &str, i: usize, name: &str) -> String {
    if name.is_empty() {
        format!("{prefix}series {}", i + 1)
    } else {
        format!("{prefix}series {} \"{name}\"", i + 1)
    }
}

/// Layers and legend entries for a list of series; uncoloured series take palette colours
/// by their index, so the same index has the same colour in every panel.
pub(crate) fn series_layers<'a>(
    prefix: &str,
    series: &'a [Series],
    default_color: impl Fn(usize) -> crate::Rgb,
) -> (Vec<Layer<'a>>, Vec<LegendEntry>) {
    let mut layers = Vec::with_capacity(series.len());
    let mut entries = Vec::new();
    for (i, s) in series.iter().enumerate() {
        let curve = Curve {
            what: series_what(prefix, i, &s.name),
            x: &s.x,
            y: &s.y,
            color: s.color.unwrap_or_else(|| default_color(i)),
            width_px: s.width_px,
            style: s.style,
            marker: s.marker,
        };
        if let Some(e) = LegendEntry::for_curve(&curve, &s.name) {
            entries.push(e);
        }
        layers.push(Layer::Curve(curve));
    }
    (layers, entries)
}

/// A line plot: several series over one pair of axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinePlot {
    /// Size and title.
    pub canvas: Canvas,
    /// Horizontal axis.
    pub x_axis: Axis,
    /// Vertical axis.
    pub y_axis: Axis,
    /// Series, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Legend placement (named series only).
    pub legend: LegendPosition,
}

impl LinePlot {
    /// Renders the plot; `panels[0]` is its plot area.
    pub fn render(&self) -> Result<Rendered, PlotError> {
        let (layers, entries) = series_layers("", &self.series, palette_color);
        let spec = FigureSpec {
            canvas: &self.canvas,
            x_axis: &self.x_axis,
            x_family: StepFamily::Decimal,
            panels: vec![PanelSpec {
                what: "line plot".to_string(),
                y_axis: &self.y_axis,
                y_family: StepFamily::Decimal,
                layers,
                legend: self.legend,
                legend_entries: entries,
            }],
            heat: None,
            equal_aspect: false,
            x_marks: &[],
        };
        render::render(&spec)
    }
}

/// Renders a line plot to PNG bytes.
pub fn line_plot(plot: &LinePlot) -> Result<Vec<u8>, PlotError> {
    Ok(plot.render()?.png)
}

/// One panel of a stacked time history.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// The panel's vertical axis (label with unit, e.g. `"φ (deg)"`).
    pub y_axis: Axis,
    /// Series in this panel; x values are on the shared axis.
    pub series: Vec<Series>,
    /// Legend placement for this panel.
    pub legend: LegendPosition,
}

impl Panel {
    /// A panel with `y_axis` and `series`, automatic legend.
    pub fn new(y_axis: Axis, series: Vec<Series>) -> Self {
        Panel {
            y_axis,
            series,
            legend: LegendPosition::Auto,
        }
    }

    /// Sets the legend placement.
    pub fn legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }
}

/// Time histories in the style of NASA reports: panels stacked top to bottom, all sharing the
/// x (time) axis, which is labelled under the last panel only.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StackedPlot {
    /// Size and title.
    pub canvas: Canvas,
    /// The shared x axis (usually time).
    pub x_axis: Axis,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Vertical lines across every panel (e.g. the first wake contact), listed in the first
    /// panel's legend.
    pub x_marks: Vec<XMark>,
}

impl StackedPlot {
    /// Renders the figure; `panels[i]` is the plot area of panel `i`.
    pub fn render(&self) -> Result<Rendered, PlotError> {
        let mut panels = Vec::with_capacity(self.panels.len());
        for (k, p) in self.panels.iter().enumerate() {
            let what = format!("panel {}", k + 1);
            let (layers, entries) = series_layers(&format!("{what} "), &p.series, palette_color);
            panels.push(PanelSpec {
                what,
                y_axis: &p.y_axis,
                y_family: StepFamily::Decimal,
                layers,
                legend: p.legend,
                legend_entries: entries,
            });
        }
        let spec = FigureSpec {
            canvas: &self.canvas,
            x_axis: &self.x_axis,
            x_family: StepFamily::Decimal,
            panels,
            heat: None,
            equal_aspect: false,
            x_marks: &self.x_marks,
        };
        render::render(&spec)
    }
}

/// Renders a stacked time history to PNG bytes.
pub fn stacked_time_history(plot: &StackedPlot) -> Result<Vec<u8>, PlotError> {
    Ok(plot.render()?.png)
}
