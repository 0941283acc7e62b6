//! Bode plots: gain (dB) over phase (deg) against log frequency, each series with an optional
//! analytic line and optional measured points.

use crate::elements::Sample;
use crate::figure::Rendered;
use crate::render::{self, Curve, FigureSpec, Layer, LegendEntry, PanelSpec};
use crate::ticks::StepFamily;
use crate::{Axis, Canvas, LegendPosition, LineStyle, Marker, PlotError, Rgb, palette_color};

/// Frequency response samples. `frequency` is in the unit the frequency axis label states
/// (rad/s by default).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrequencyResponse {
    /// Frequencies.
    pub frequency: Vec<f64>,
    /// Gain at each frequency, dB.
    pub gain_db: Vec<f64>,
    /// Phase at each frequency, deg, in any branch: [`BodePlot::unwrap_phase`] makes it
    /// continuous.
    pub phase_deg: Vec<f64>,
}

/// One system on a Bode plot.
#[derive(Debug, Clone, PartialEq)]
pub struct BodeSeries {
    /// Legend label; empty keeps it out of the legend.
    pub name: String,
    /// Colour of line and points; `None` takes the palette colour of its index.
    pub color: Option<Rgb>,
    /// Analytic (dense) response drawn as a line.
    pub line: Option<FrequencyResponse>,
    /// Measured response drawn as markers.
    pub points: Option<FrequencyResponse>,
    /// Line style of `line`.
    pub line_style: LineStyle,
    /// Line width of `line`, logical px.
    pub width_px: f64,
    /// Marker of `points`.
    pub marker: Marker,
}

impl Default for BodeSeries {
    fn default() -> Self {
        BodeSeries {
            name: String::new(),
            color: None,
            line: None,
            points: None,
            line_style: LineStyle::Solid,
            width_px: 1.75,
            marker: Marker::hollow(crate::MarkerShape::Circle),
        }
    }
}

/// A Bode plot: gain panel above phase panel on a shared (log) frequency axis.
#[derive(Debug, Clone, PartialEq)]
pub struct BodePlot {
    /// Size and title.
    pub canvas: Canvas,
    /// Shared frequency axis (log10 by default).
    pub frequency_axis: Axis,
    /// Gain axis, dB.
    pub gain_axis: Axis,
    /// Phase axis, deg (auto ticks prefer 15/30/45/90 deg steps).
    pub phase_axis: Axis,
    /// Systems, drawn in order.
    pub series: Vec<BodeSeries>,
    /// Legend placement in the gain panel.
    pub legend: LegendPosition,
    /// Draw each phase continuous ([`crate::unwrap_phase_deg`]: no 360 deg jumps), with the
    /// points moved by whole turns onto the branch of their series' line.
    pub unwrap_phase: bool,
    /// What the lines are (e.g. `"transfer function"`), a legend row with a grey line sample;
    /// empty for none.
    pub line_label: String,
    /// What the points are (e.g. `"measured"`), a legend row with a grey marker; empty for
    /// none.
    pub points_label: String,
}

/// The phases drawn for one series' line and points (`None`: as given).
type DrawnPhases = (Option<Vec<f64>>, Option<Vec<f64>>);

/// Grey of the legend rows that explain lines and points (they apply to every series).
const KEY_COLOR: Rgb = Rgb(0x50, 0x50, 0x50);

impl Default for BodePlot {
    fn default() -> Self {
        BodePlot {
            canvas: Canvas::default(),
            frequency_axis: Axis::new("Frequency, ω (rad/s)").log10(),
            gain_axis: Axis::new("Gain (dB)"),
            phase_axis: Axis::new("Phase (deg)"),
            series: Vec::new(),
            legend: LegendPosition::Auto,
            unwrap_phase: true,
            line_label: String::new(),
            points_label: String::new(),
        }
    }
}

fn check_response(what: &str, r: &FrequencyResponse) -> Result<(), PlotError> {
    for (name, v) in [("gain_db", &r.gain_db), ("phase_deg", &r.phase_deg)] {
        if v.len() != r.frequency.len() {
            return Err(PlotError::LengthMismatch {
                what: what.to_string(),
                left: "frequency",
                left_len: r.frequency.len(),
                right: name,
                right_len: v.len(),
            });
        }
    }
    Ok(())
}

/// Gain and phase layers of one response (`phase_deg` as drawn, e.g. unwrapped).
fn response_layers<'a>(
    what: &str,
    r: &'a FrequencyResponse,
    phase_deg: &'a [f64],
    color: Rgb,
    width_px: f64,
    style: LineStyle,
    marker: Option<Marker>,
) -> (Layer<'a>, Layer<'a>) {
    let curve = |y: &'a [f64], part: &str| {
        Layer::Curve(Curve {
            what: format!("{what} ({part})"),
            x: &r.frequency,
            y,
            color,
            width_px,
            style,
            marker,
        })
    };
    (curve(&r.gain_db, "gain"), curve(phase_deg, "phase"))
}

/// The phase of `r` as drawn: with the series' line (frequency and unwrapped phase), each
/// point moved by the whole turns that bring it nearest the line at the line's closest
/// frequency (measured points are sparse: unwrapping them alone would need less than half a
/// turn between neighbours); without a line, unwrapped.
fn drawn_phase(r: &FrequencyResponse, line: Option<(&[f64], &[f64])>) -> Vec<f64> {
    let Some((lf, lp)) = line else {
        return crate::unwrap_phase_deg(&r.phase_deg);
    };
    let line: Vec<(f64, f64)> = lf
        .iter()
        .zip(lp)
        .filter(|(f, p)| f.is_finite() && **f > 0.0 && p.is_finite())
        .map(|(f, p)| (*f, *p))
        .collect();
    if line.is_empty() {
        return crate::unwrap_phase_deg(&r.phase_deg);
    }
    r.frequency
        .iter()
        .zip(&r.phase_deg)
        .map(|(&f, &ph)| {
            if !(f.is_finite() && f > 0.0 && ph.is_finite()) {
                return ph;
            }
            let nearest = line
                .iter()
                .min_by(|a, b| (a.0 / f).ln().abs().total_cmp(&(b.0 / f).ln().abs()))
                .map_or(ph, |l| l.1);
            crate::phase::align_to(&[ph], nearest)[0]
        })
        .collect()
}

impl BodePlot {
    /// Renders the plot; `panels[0]` is the gain area, `panels[1]` the phase area.
    pub fn render(&self) -> Result<Rendered, PlotError> {
        if self.series.is_empty() {
            return Err(PlotError::Empty {
                what: "Bode plot".to_string(),
                expected: "series",
            });
        }
        // Phases as drawn, per series: (line, points).
        let mut phases: Vec<DrawnPhases> = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            let what = crate::line::series_what("", i, &s.name);
            if s.line.is_none() && s.points.is_none() {
                return Err(PlotError::Empty {
                    what,
                    expected: "line or points response",
                });
            }
            if let Some(r) = &s.line {
                check_response(&format!("{what} line"), r)?;
            }
            if let Some(r) = &s.points {
                check_response(&format!("{what} points"), r)?;
            }
            if !self.unwrap_phase {
                phases.push((None, None));
                continue;
            }
            let line = s.line.as_ref().map(|r| drawn_phase(r, None));
            let points = s.points.as_ref().map(|r| {
                let reference = s.line.as_ref().zip(line.as_ref());
                drawn_phase(
                    r,
                    reference.map(|(l, p)| (l.frequency.as_slice(), p.as_slice())),
                )
            });
            phases.push((line, points));
        }
        let mut gain = Vec::new();
        let mut phase = Vec::new();
        let mut entries = Vec::new();
        for (i, (s, (line_phase, points_phase))) in self.series.iter().zip(&phases).enumerate() {
            let what = crate::line::series_what("", i, &s.name);
            let color = s.color.unwrap_or_else(|| palette_color(i));
            let mut sample = Sample::none();
            if let Some(r) = &s.line {
                let w = format!("{what} line");
                let ph = line_phase.as_deref().unwrap_or(&r.phase_deg);
                let (g, p) = response_layers(&w, r, ph, color, s.width_px, s.line_style, None);
                gain.push(g);
                phase.push(p);
                if s.line_style != LineStyle::None {
                    sample.line = Some((color, s.width_px, s.line_style));
                }
            }
            if let Some(r) = &s.points {
                let w = format!("{what} points");
                let ph = points_phase.as_deref().unwrap_or(&r.phase_deg);
                let (g, p) = response_layers(
                    &w,
                    r,
                    ph,
                    color,
                    s.width_px,
                    LineStyle::None,
                    Some(s.marker),
                );
                gain.push(g);
                phase.push(p);
                // The colour names the series; the marker shape is explained once by the
                // points row, unless there is no line to show the colour.
                if sample.line.is_none() || self.points_label.is_empty() {
                    sample.markers.push((s.marker, color));
                }
            }
            if !s.name.is_empty() {
                entries.push(LegendEntry {
                    label: s.name.clone(),
                    sample,
                });
            }
        }
        if !self.line_label.is_empty() {
            let style = self
                .series
                .iter()
                .find(|s| s.line.is_some())
                .map_or((1.75, LineStyle::Solid), |s| (s.width_px, s.line_style));
            entries.push(LegendEntry {
                label: self.line_label.clone(),
                sample: Sample {
                    line: Some((KEY_COLOR, style.0, style.1)),
                    markers: Vec::new(),
                },
            });
        }
        if !self.points_label.is_empty() {
            let marker = self
                .series
                .iter()
                .find(|s| s.points.is_some())
                .map_or(BodeSeries::default().marker, |s| s.marker);
            entries.push(LegendEntry {
                label: self.points_label.clone(),
                sample: Sample {
                    line: None,
                    markers: vec![(marker, KEY_COLOR)],
                },
            });
        }
        let spec = FigureSpec {
            canvas: &self.canvas,
            x_axis: &self.frequency_axis,
            x_family: StepFamily::Decimal,
            panels: vec![
                PanelSpec {
                    what: "gain panel".to_string(),
                    y_axis: &self.gain_axis,
                    y_family: StepFamily::Decimal,
                    layers: gain,
                    legend: self.legend,
                    legend_entries: entries,
                },
                PanelSpec {
                    what: "phase panel".to_string(),
                    y_axis: &self.phase_axis,
                    y_family: StepFamily::Degrees,
                    layers: phase,
                    legend: LegendPosition::Hidden,
                    legend_entries: Vec::new(),
                },
            ],
            heat: None,
            equal_aspect: false,
            x_marks: &[],
        };
        render::render(&spec)
    }
}

/// Renders a Bode plot to PNG bytes.
pub fn bode_plot(plot: &BodePlot) -> Result<Vec<u8>, PlotError> {
    Ok(plot.render()?.png)
}
