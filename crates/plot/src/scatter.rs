//! Scatter plots of run outcomes: groups with their own marker shape, filled or hollow per
//! point (e.g. hazardous / not), with boundary polylines drawn on top.

use crate::elements::Sample;
use crate::figure::Rendered;
use crate::render::{self, FigureSpec, Layer, LegendEntry, PanelSpec, PointSet};
use crate::ticks::StepFamily;
use crate::{
    Axis, Canvas, LegendPosition, Marker, MarkerShape, PlotError, Rgb, Series, palette_color,
};

/// One data point of a scatter group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScatterPoint {
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// Filled (e.g. assessed hazardous) or hollow marker.
    pub filled: bool,
}

impl ScatterPoint {
    /// A point.
    pub fn new(x: f64, y: f64, filled: bool) -> Self {
        ScatterPoint { x, y, filled }
    }
}

/// Points sharing a marker shape and colour (e.g. one entry condition or one pilot).
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterGroup {
    /// Legend label; empty keeps it out of the legend.
    pub name: String,
    /// Marker shape.
    pub shape: MarkerShape,
    /// Colour; `None` takes the palette colour of the group index.
    pub color: Option<Rgb>,
    /// Marker diameter, logical px.
    pub size_px: f64,
    /// Points; non-finite ones are skipped.
    pub points: Vec<ScatterPoint>,
}

impl Default for ScatterGroup {
    fn default() -> Self {
        ScatterGroup {
            name: String::new(),
            shape: MarkerShape::Circle,
            color: None,
            size_px: 9.0,
            points: Vec::new(),
        }
    }
}

/// A scatter plot.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScatterPlot {
    /// Size and title.
    pub canvas: Canvas,
    /// Horizontal axis.
    pub x_axis: Axis,
    /// Vertical axis.
    pub y_axis: Axis,
    /// Marker groups, drawn in order.
    pub groups: Vec<ScatterGroup>,
    /// Polylines drawn over the markers (e.g. a fitted hazard boundary); black unless coloured.
    pub boundaries: Vec<Series>,
    /// What filled markers mean (e.g. `"Hazardous"`), listed as the legend row
    /// `filled: Hazardous`; empty for none.
    pub filled_label: String,
    /// What hollow markers mean (e.g. `"Not hazardous"`), listed as `hollow: ...`; empty for
    /// none.
    pub hollow_label: String,
    /// Legend placement.
    pub legend: LegendPosition,
}

impl ScatterPlot {
    /// Renders the plot; `panels[0]` is its plot area.
    pub fn render(&self) -> Result<Rendered, PlotError> {
        if self.groups.is_empty() {
            return Err(PlotError::Empty {
                what: "scatter plot".to_string(),
                expected: "group",
            });
        }
        let mut layers = Vec::new();
        let mut entries = Vec::new();
        for (i, g) in self.groups.iter().enumerate() {
            let what = if g.name.is_empty() {
                format!("group {}", i + 1)
            } else {
                format!("group {} \"{}\"", i + 1, g.name)
            };
            let color = g.color.unwrap_or_else(|| palette_color(i));
            if !g.name.is_empty() {
                // The group's shape filled and hollow side by side: the entry names the group
                // whatever its points' state, so no marker stands for two things.
                let mk = |filled| {
                    (
                        Marker {
                            shape: g.shape,
                            size_px: g.size_px,
                            filled,
                        },
                        color,
                    )
                };
                entries.push(LegendEntry {
                    label: g.name.clone(),
                    sample: Sample {
                        line: None,
                        markers: vec![mk(true), mk(false)],
                    },
                });
            }
            layers.push(Layer::Points(PointSet {
                what,
                points: &g.points,
                shape: g.shape,
                size_px: g.size_px,
                color,
            }));
        }
        let (lines, line_entries) =
            crate::line::series_layers("boundary ", &self.boundaries, |_| Rgb::BLACK);
        layers.extend(lines);
        entries.extend(line_entries);
        // The fill key applies to every group: text rows, no marker of their own.
        for (label, state) in [
            (&self.filled_label, "filled"),
            (&self.hollow_label, "hollow"),
        ] {
            if !label.is_empty() {
                entries.push(LegendEntry {
                    label: format!("{state}: {label}"),
                    sample: Sample::none(),
                });
            }
        }
        let spec = FigureSpec {
            canvas: &self.canvas,
            x_axis: &self.x_axis,
            x_family: StepFamily::Decimal,
            panels: vec![PanelSpec {
                what: "scatter plot".to_string(),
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

/// Renders a scatter plot to PNG bytes.
pub fn scatter_plot(plot: &ScatterPlot) -> Result<Vec<u8>, PlotError> {
    Ok(plot.render()?.png)
}
