//! Behaviour of every plot kind, checked on the decoded PNG pixels against an independent
//! data-to-pixel mapping computed from the reported plot-area rectangle and axis ranges.

use plot::{
    Axis, BodePlot, BodeSeries, Canvas, FrequencyResponse, HeatMap, LegendPosition, LinePlot,
    LineStyle, Mark, Marker, MarkerShape, Panel, PanelFrame, PlotError, Rendered, Rgb,
    ScatterGroup, ScatterPlot, ScatterPoint, Series, StackedPlot, XMark,
};

struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn decode(png_bytes: &[u8]) -> Image {
        let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
        let mut reader = decoder.read_info().expect("valid PNG header");
        let mut buf = vec![0; reader.output_buffer_size().expect("buffer size")];
        let info = reader.next_frame(&mut buf).expect("valid PNG data");
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.buffer_size());
        Image {
            w: info.width as usize,
            h: info.height as usize,
            rgb: buf,
        }
    }

    fn px(&self, x: i64, y: i64) -> Option<(u8, u8, u8)> {
        if x < 0 || y < 0 || x as usize >= self.w || y as usize >= self.h {
            return None;
        }
        let i = (y as usize * self.w + x as usize) * 3;
        Some((self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]))
    }

    /// Whether any pixel within `r` px of `(x, y)` satisfies `pred`.
    fn any_near(&self, (x, y): (f64, f64), r: i64, pred: impl Fn((u8, u8, u8)) -> bool) -> bool {
        let (cx, cy) = (x.floor() as i64, y.floor() as i64);
        (-r..=r).any(|dy| (-r..=r).any(|dx| self.px(cx + dx, cy + dy).is_some_and(&pred)))
    }

    /// Count of pixels inside `[x0, x1) x [y0, y1)` satisfying `pred`.
    fn count_in(
        &self,
        (x0, y0, x1, y1): (f64, f64, f64, f64),
        pred: impl Fn((u8, u8, u8)) -> bool,
    ) -> usize {
        let mut n = 0;
        for y in y0.max(0.0) as i64..(y1.min(self.h as f64)) as i64 {
            for x in x0.max(0.0) as i64..(x1.min(self.w as f64)) as i64 {
                if self.px(x, y).is_some_and(&pred) {
                    n += 1;
                }
            }
        }
        n
    }
}

fn reddish(c: (u8, u8, u8)) -> bool {
    i32::from(c.0) - i32::from(c.1.max(c.2)) > 60
}

fn bluish(c: (u8, u8, u8)) -> bool {
    i32::from(c.2) - i32::from(c.0) > 50
}

fn white(c: (u8, u8, u8)) -> bool {
    c.0 > 245 && c.1 > 245 && c.2 > 245
}

fn not_white(c: (u8, u8, u8)) -> bool {
    !white(c)
}

/// Independent linear/log mapping of a data point to pixels from the reported frame.
fn expected_px(f: &PanelFrame, x: f64, y: f64) -> (f64, f64) {
    let t = |scale: plot::Scale, v: f64| match scale {
        plot::Scale::Linear => v,
        plot::Scale::Log10 => v.log10(),
    };
    let fx =
        (t(f.x.scale, x) - t(f.x.scale, f.x.min)) / (t(f.x.scale, f.x.max) - t(f.x.scale, f.x.min));
    let fy =
        (t(f.y.scale, y) - t(f.y.scale, f.y.min)) / (t(f.y.scale, f.y.max) - t(f.y.scale, f.y.min));
    let a = f.area;
    (
        a.left_px + fx * (a.right_px - a.left_px),
        a.bottom_px - fy * (a.bottom_px - a.top_px),
    )
}

fn inner(f: &PanelFrame, inset: f64) -> (f64, f64, f64, f64) {
    (
        f.area.left_px + inset,
        f.area.top_px + inset,
        f.area.right_px - inset,
        f.area.bottom_px - inset,
    )
}

fn diagonal_plot() -> LinePlot {
    let x: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
    LinePlot {
        canvas: Canvas::new(640, 480).title("Diagonal"),
        x_axis: Axis::new("x (m)").range(0.0, 10.0),
        y_axis: Axis::new("y (m)").range(0.0, 10.0),
        series: vec![Series::new("y = x", x.clone(), x).color(Rgb::RED)],
        legend: LegendPosition::LowerRight,
    }
}

#[test]
fn line_plot_has_requested_size_and_content() {
    let r = diagonal_plot().render().expect("renders");
    let img = Image::decode(&r.png);
    assert_eq!((img.w, img.h), (640, 480));
    assert_eq!((r.width_px, r.height_px), (640, 480));
    assert_eq!(r.panels.len(), 1);
    let f = &r.panels[0];
    assert!(
        img.count_in(inner(f, 2.0), not_white) > 500,
        "data drawn in the plot area"
    );
    // The title band above the plot area holds text.
    assert!(img.count_in((0.0, 0.0, 640.0, f.area.top_px - 2.0), not_white) > 50);
    // Tick labels left of the plot area.
    assert!(
        img.count_in(
            (0.0, f.area.top_px, f.area.left_px - 2.0, f.area.bottom_px),
            not_white
        ) > 50
    );
}

#[test]
fn red_series_is_drawn_where_its_data_map() {
    let r = diagonal_plot().render().expect("renders");
    let img = Image::decode(&r.png);
    let f = &r.panels[0];
    for v in [1.5, 4.0, 6.5, 9.0] {
        let p = expected_px(f, v, v);
        assert!(
            img.any_near(p, 2, reddish),
            "red near data point ({v}, {v}) at {p:?}"
        );
        // Off the line (by 2 data units ~ 80 px) there is no red.
        let q = expected_px(f, v, (v + 2.5) % 10.0);
        assert!(!img.any_near(q, 3, reddish), "no red at {q:?}");
    }
    // And the reported mapping agrees with the closed form.
    let p = f.to_pixel(2.0, 3.0).expect("finite");
    let e = expected_px(f, 2.0, 3.0);
    assert!((p.0 - e.0).abs() < 1e-9 && (p.1 - e.1).abs() < 1e-9);
}

#[test]
fn log_axis_places_points_by_decade() {
    let plot = LinePlot {
        canvas: Canvas::new(700, 400),
        x_axis: Axis::new("Frequency (rad/s)").log10().range(0.1, 100.0),
        y_axis: Axis::new("Gain (dB)").range(-1.0, 1.0),
        series: vec![
            Series::new("", vec![1.0, 10.0], vec![0.0, 0.0])
                .color(Rgb::RED)
                .style(LineStyle::None)
                .marker(Marker::filled(MarkerShape::Square)),
        ],
        legend: LegendPosition::Hidden,
    };
    let r = plot.render().expect("renders");
    let img = Image::decode(&r.png);
    let f = &r.panels[0];
    let a = f.area;
    // x = 1 sits a third of the way across (log10: -1 .. 2), x = 10 two thirds.
    for (x, frac) in [(1.0, 1.0 / 3.0), (10.0, 2.0 / 3.0)] {
        let px = a.left_px + frac * (a.right_px - a.left_px);
        let py = (a.top_px + a.bottom_px) / 2.0;
        assert!(img.any_near((px, py), 1, reddish), "marker at x = {x}");
    }
    // Where a linear axis would have put x = 10 there is nothing red.
    let lin = a.left_px + (10.0 - 0.1) / 99.9 * (a.right_px - a.left_px);
    assert!(!img.any_near((lin, (a.top_px + a.bottom_px) / 2.0), 4, reddish));
}

#[test]
fn non_finite_points_break_the_line() {
    let x: Vec<f64> = (0..=10).map(f64::from).collect();
    let mut y = vec![5.0; 11];
    y[5] = f64::NAN;
    let plot = LinePlot {
        canvas: Canvas::new(600, 400),
        x_axis: Axis::new("x").range(0.0, 10.0),
        y_axis: Axis::new("y").range(0.0, 10.0),
        series: vec![Series::new("", x, y).color(Rgb::RED)],
        legend: LegendPosition::Hidden,
    };
    let r = plot.render().expect("one NaN is skipped, not an error");
    let img = Image::decode(&r.png);
    let f = &r.panels[0];
    assert!(img.any_near(expected_px(f, 2.0, 5.0), 1, reddish));
    assert!(img.any_near(expected_px(f, 8.0, 5.0), 1, reddish));
    assert!(
        !img.any_near(expected_px(f, 5.0, 5.0), 3, reddish),
        "gap around the NaN"
    );
}

#[test]
fn data_outside_a_fixed_range_are_clipped_to_the_plot_area() {
    let x: Vec<f64> = (0..=200).map(|i| i as f64 * 0.05).collect();
    let y: Vec<f64> = x.iter().map(|v| 30.0 * (v * 1.3).sin()).collect();
    let plot = LinePlot {
        canvas: Canvas::new(600, 400),
        x_axis: Axis::new("x").range(2.0, 8.0),
        y_axis: Axis::new("y").range(-10.0, 10.0),
        series: vec![Series::new("", x, y).color(Rgb::RED).width(3.0)],
        legend: LegendPosition::Hidden,
    };
    let r = plot.render().expect("renders");
    let img = Image::decode(&r.png);
    let f = &r.panels[0];
    let a = f.area;
    let total = img.count_in((0.0, 0.0, 600.0, 400.0), reddish);
    let inside = img.count_in(
        (
            a.left_px - 2.0,
            a.top_px - 2.0,
            a.right_px + 2.0,
            a.bottom_px + 2.0,
        ),
        reddish,
    );
    assert!(total > 100);
    assert_eq!(total, inside, "no red outside the plot area");
}

#[test]
fn auto_ranges_fit_the_data_with_the_margin_and_no_more() {
    // Data with NaN gaps: the fitted ranges hold every finite point, and are no wider than the
    // finite extent plus the axis margin on each side.
    let x: Vec<f64> = (0..50).map(|i| 0.37 + i as f64 * 0.2).collect();
    let y: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| {
            if i % 7 == 3 {
                f64::NAN
            } else {
                -3.3 + 0.9 * v + (v * 3.0).sin()
            }
        })
        .collect();
    let mut xn = x.clone();
    xn[10] = f64::NAN;
    let plot = LinePlot {
        series: vec![Series::new("s", xn.clone(), y.clone())],
        ..LinePlot::default()
    };
    let r = plot.render().expect("renders");
    let f = &r.panels[0];
    let finite: Vec<(f64, f64)> = xn
        .iter()
        .zip(&y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    let extent = |k: fn(&(f64, f64)) -> f64| {
        finite
            .iter()
            .map(k)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    let (xmin, xmax) = extent(|p| p.0);
    let (ymin, ymax) = extent(|p| p.1);
    let margin = plot::DEFAULT_MARGIN_PCT / 100.0;
    for (axis, lo, hi) in [(&f.x, xmin, xmax), (&f.y, ymin, ymax)] {
        assert!(
            axis.min <= lo && axis.max >= hi,
            "{axis:?} holds {lo}..{hi}"
        );
        let span = hi - lo;
        assert!(
            (lo - axis.min) <= margin * span * (1.0 + 1e-9)
                && (axis.max - hi) <= margin * span * (1.0 + 1e-9),
            "{axis:?} no wider than {lo}..{hi} plus {margin} of the span"
        );
        assert!(
            (lo - axis.min) > 0.5 * margin * span,
            "a margin is kept: {axis:?}"
        );
    }
    // A zero margin puts the extreme points on the frame.
    let plot = LinePlot {
        x_axis: Axis::new("t (s)").margin_pct(0.0),
        series: vec![Series::new("s", x.clone(), vec![2.0; x.len()])],
        ..LinePlot::default()
    };
    let r = plot.render().expect("renders");
    let f = &r.panels[0];
    assert_eq!((f.x.min, f.x.max), (x[0], x[49]));
    // A constant series gets a symmetric pad around its value.
    assert!(f.y.min < 2.0 && f.y.max > 2.0);
    assert!(((f.y.min + f.y.max) / 2.0 - 2.0).abs() < 1e-12);
}

#[test]
fn log_axis_ranges_fit_in_decades() {
    let w: Vec<f64> = (0..12).map(|i| 0.098 * 1.6f64.powi(i)).collect();
    let plot = LinePlot {
        x_axis: Axis::new("f (rad/s)").log10(),
        series: vec![Series::new("s", w.clone(), vec![1.0; w.len()])],
        ..LinePlot::default()
    };
    let r = plot.render().expect("renders");
    let f = &r.panels[0];
    let (a, b) = (w[0].log10(), w[11].log10());
    let m = plot::DEFAULT_MARGIN_PCT / 100.0 * (b - a);
    assert!((f.x.min.log10() - (a - m)).abs() < 1e-9, "{:?}", f.x);
    assert!((f.x.max.log10() - (b + m)).abs() < 1e-9, "{:?}", f.x);
}

/// Near-black text pixels (legend labels; the data here are red, the grid light grey).
fn dark(c: (u8, u8, u8)) -> bool {
    c.0 < 90 && c.1 < 90 && c.2 < 90
}

#[test]
fn auto_legend_avoids_the_data() {
    // Data crowd the upper right corner; the legend must go to a free one.
    let x: Vec<f64> = (0..=100).map(|i| 6.0 + i as f64 * 0.04).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|v| 6.0 + ((v * 7.0).sin() + 1.0) * 2.0)
        .collect();
    let plot = LinePlot {
        canvas: Canvas::new(600, 400),
        x_axis: Axis::new("x").range(0.0, 10.0),
        y_axis: Axis::new("y").range(0.0, 10.0),
        series: vec![Series::new("wiggle", x, y).color(Rgb::RED)],
        legend: LegendPosition::Auto,
    };
    let r = plot.render().expect("renders");
    let img = Image::decode(&r.png);
    let a = r.panels[0].area;
    let (mx, my) = (
        (a.left_px + a.right_px) / 2.0,
        (a.top_px + a.bottom_px) / 2.0,
    );
    let upper_right = img.count_in((mx, a.top_px + 2.0, a.right_px - 2.0, my), dark);
    let upper_left = img.count_in((a.left_px + 2.0, a.top_px + 2.0, mx, my), dark);
    assert_eq!(upper_right, 0);
    assert!(
        upper_left > 30,
        "legend text in the free upper left corner: {upper_left}"
    );
}

#[test]
fn legend_goes_outside_when_no_corner_is_free() {
    // A band of data through all four corners: no corner is free, so the legend sits right of
    // the plot area and the plot area narrows for it.
    let x: Vec<f64> = (0..=400).map(|i| i as f64 * 0.025).collect();
    let y: Vec<f64> = x.iter().map(|v| 5.0 + 4.8 * (v * 9.0).sin()).collect();
    let make = |legend| LinePlot {
        canvas: Canvas::new(700, 400),
        x_axis: Axis::new("x").range(0.0, 10.0),
        y_axis: Axis::new("y").range(0.0, 10.0),
        series: vec![Series::new("band", x.clone(), y.clone()).color(Rgb::RED)],
        legend,
    };
    let hidden = make(LegendPosition::Hidden).render().expect("renders");
    let auto = make(LegendPosition::Auto).render().expect("renders");
    let (ah, aa) = (hidden.panels[0].area, auto.panels[0].area);
    assert!(aa.right_px < ah.right_px - 40.0, "{aa:?} vs {ah:?}");
    let img = Image::decode(&auto.png);
    let inside = (
        aa.left_px + 2.0,
        aa.top_px + 2.0,
        aa.right_px - 2.0,
        aa.bottom_px - 2.0,
    );
    assert_eq!(img.count_in(inside, dark), 0, "no legend text inside");
    assert!(
        img.count_in((aa.right_px + 4.0, aa.top_px, 700.0, aa.bottom_px), dark) > 30,
        "legend text right of the plot area"
    );
}

#[test]
fn stacked_panels_share_x_and_keep_their_own_data() {
    let t: Vec<f64> = (0..=300).map(|i| i as f64 * 0.1).collect();
    let wave = |k: f64| t.iter().map(|v| (v * k).sin()).collect::<Vec<_>>();
    let plot = StackedPlot {
        canvas: Canvas::new(800, 700),
        x_axis: Axis::new("Time (s)").range(0.0, 30.0),
        panels: vec![
            Panel::new(
                Axis::new("φ (deg)"),
                vec![Series::new("a", t.clone(), wave(0.5)).color(Rgb::BLUE)],
            ),
            Panel::new(
                Axis::new("p (deg/s)").range(-2.0, 2.0),
                vec![Series::new("b", t.clone(), vec![1.0; t.len()]).color(Rgb::RED)],
            ),
            Panel::new(
                Axis::new("h (ft)"),
                vec![Series::new("c", t.clone(), wave(0.2)).color(Rgb::BLUE)],
            ),
        ],
        x_marks: vec![],
    };
    let r = plot.render().expect("renders");
    let img = Image::decode(&r.png);
    assert_eq!((img.w, img.h), (800, 700));
    assert_eq!(r.panels.len(), 3);
    for w in r.panels.windows(2) {
        assert_eq!(w[0].area.left_px, w[1].area.left_px);
        assert_eq!(w[0].area.right_px, w[1].area.right_px);
        assert!(
            w[1].area.top_px > w[0].area.bottom_px,
            "panels do not overlap"
        );
        assert_eq!(w[0].x, w[1].x, "shared x axis");
    }
    let f1 = &r.panels[1];
    for tv in [3.0, 15.0, 27.0] {
        assert!(
            img.any_near(expected_px(f1, tv, 1.0), 2, reddish),
            "red at t = {tv}"
        );
    }
    // The legend swatch of panel 2 is red too, so only check that panels 1 and 3 stay free of red.
    for k in [0, 2] {
        assert_eq!(
            img.count_in(inner(&r.panels[k], 0.0), reddish),
            0,
            "panel {k}"
        );
    }
}

fn bode() -> BodePlot {
    let w: Vec<f64> = (0..=80)
        .map(|i| 10f64.powf(-1.0 + 3.0 * i as f64 / 80.0))
        .collect();
    // First-order high-pass s / (s + 1).
    let gain: Vec<f64> = w
        .iter()
        .map(|&w| 20.0 * (w / w.hypot(1.0)).log10())
        .collect();
    let phase: Vec<f64> = w.iter().map(|&w| 90.0 - w.atan().to_degrees()).collect();
    BodePlot {
        canvas: Canvas::new(800, 600),
        series: vec![
            BodeSeries {
                name: "analytic".to_string(),
                color: Some(Rgb::BLUE),
                line: Some(FrequencyResponse {
                    frequency: w.clone(),
                    gain_db: gain,
                    phase_deg: phase,
                }),
                ..BodeSeries::default()
            },
            BodeSeries {
                name: "measured".to_string(),
                color: Some(Rgb::RED),
                points: Some(FrequencyResponse {
                    frequency: vec![0.3, 3.0],
                    gain_db: vec![-20.0, -10.0],
                    phase_deg: vec![0.0, 30.0],
                }),
                marker: Marker::filled(MarkerShape::Circle),
                ..BodeSeries::default()
            },
        ],
        legend: LegendPosition::LowerRight,
        ..BodePlot::default()
    }
}

#[test]
fn bode_plot_draws_gain_and_phase_panels() {
    let r = bode().render().expect("renders");
    let img = Image::decode(&r.png);
    assert_eq!((img.w, img.h), (800, 600));
    assert_eq!(r.panels.len(), 2);
    let (g, p) = (&r.panels[0], &r.panels[1]);
    assert_eq!(g.x.scale, plot::Scale::Log10);
    assert!(g.area.bottom_px < p.area.top_px, "gain above phase");
    // The frequency axis is fitted to 0.1..100 rad/s plus its margin in decades.
    let m = plot::DEFAULT_MARGIN_PCT / 100.0 * 3.0;
    assert!((g.x.min.log10() - (-1.0 - m)).abs() < 1e-9, "{:?}", g.x);
    assert!((g.x.max.log10() - (2.0 + m)).abs() < 1e-9, "{:?}", g.x);
    assert!(img.any_near(expected_px(g, 0.3, -20.0), 1, reddish));
    assert!(img.any_near(expected_px(g, 3.0, -10.0), 1, reddish));
    assert!(img.any_near(expected_px(p, 0.3, 0.0), 1, reddish));
    assert!(img.any_near(expected_px(p, 3.0, 30.0), 1, reddish));
    // The analytic phase line at w = 1 is 45 deg.
    assert!(img.any_near(expected_px(p, 1.0, 45.0), 2, bluish));
    // The phase axis is fitted to the phases drawn: 0 to 90 deg, plus its margin.
    assert!(p.y.min < 0.0 && p.y.min > -10.0, "{:?}", p.y);
    assert!(p.y.max > 84.0 && p.y.max < 100.0, "{:?}", p.y);
}

/// A pure delay e^{-sT} (gain 0 dB, phase -w T) sampled as a phase meter reports it, wrapped
/// into (-180, 180].
fn delay_bode(t_s: f64) -> (Vec<f64>, Vec<f64>) {
    let w: Vec<f64> = (0..=200)
        .map(|i| 10f64.powf(-1.0 + 2.0 * i as f64 / 200.0))
        .collect();
    let wrapped = w
        .iter()
        .map(|w| {
            let r = -w * t_s;
            r.sin().atan2(r.cos()).to_degrees()
        })
        .collect();
    (w, wrapped)
}

#[test]
fn bode_phase_is_unwrapped_past_minus_180() {
    let t_s = 1.0;
    let (w, wrapped) = delay_bode(t_s);
    assert!(wrapped.iter().any(|p| *p > 90.0), "the samples do wrap");
    let plot = |unwrap_phase| BodePlot {
        canvas: Canvas::new(800, 600),
        series: vec![BodeSeries {
            name: "delay".to_string(),
            color: Some(Rgb::BLUE),
            line: Some(FrequencyResponse {
                frequency: w.clone(),
                gain_db: vec![0.0; w.len()],
                phase_deg: wrapped.clone(),
            }),
            ..BodeSeries::default()
        }],
        unwrap_phase,
        legend: LegendPosition::Hidden,
        ..BodePlot::default()
    };
    let r = plot(true).render().expect("renders");
    let img = Image::decode(&r.png);
    let p = &r.panels[1];
    // The axis reaches the closed form's -w_max T (-573 deg at 10 rad/s), and no higher than
    // zero plus its margin.
    let end = -(w[200] * t_s).to_degrees();
    assert!(p.y.min <= end && p.y.min > end - 60.0, "{:?}", p.y);
    assert!(p.y.max < 20.0, "{:?}", p.y);
    // The line follows -w T, past -180 deg, continuously.
    for &wk in &[0.5, 2.0, 4.0, 8.0] {
        let q = expected_px(p, wk, -(wk * t_s).to_degrees());
        assert!(
            img.any_near(q, 2, bluish),
            "delay phase at {wk} rad/s ({q:?})"
        );
    }
    // Drawn as given, the phase stays within +-180 deg.
    let r = plot(false).render().expect("renders");
    assert!(r.panels[1].y.min > -200.0 && r.panels[1].y.max < 200.0);
}

#[test]
fn bode_points_move_onto_their_lines_branch() {
    // Points measured a turn away from the line's branch are drawn on it.
    let (w, wrapped) = delay_bode(1.0);
    // -172 and -458 deg, each reported a turn up (188 deg, and -98 deg: more than half a turn
    // apart, so unwrapping the points alone could not place them).
    let pts_w: Vec<f64> = vec![3.0, 8.0];
    let pts_p: Vec<f64> = pts_w.iter().map(|w| -w.to_degrees() + 360.0).collect();
    let plot = BodePlot {
        canvas: Canvas::new(800, 600),
        series: vec![BodeSeries {
            name: "delay".to_string(),
            color: Some(Rgb::RED),
            line: Some(FrequencyResponse {
                frequency: w.clone(),
                gain_db: vec![0.0; w.len()],
                phase_deg: wrapped,
            }),
            points: Some(FrequencyResponse {
                frequency: pts_w.clone(),
                gain_db: vec![0.0; 2],
                phase_deg: pts_p,
            }),
            marker: Marker::filled(MarkerShape::Square),
            ..BodeSeries::default()
        }],
        legend: LegendPosition::Hidden,
        ..BodePlot::default()
    };
    let r = plot.render().expect("renders");
    let p = &r.panels[1];
    assert!(p.y.max < 20.0, "no point a turn above the line: {:?}", p.y);
    let img = Image::decode(&r.png);
    for &wk in &pts_w {
        let q = expected_px(p, wk, -wk.to_degrees());
        assert!(
            img.any_near(q, 1, reddish),
            "point at {wk} rad/s on the line"
        );
    }
}

#[test]
fn bode_legend_lists_systems_and_explains_lines_and_points_once() {
    // Two systems plus one row each for lines and points: four rows right of the gain panel.
    let mut b = bode();
    b.line_label = "analytic".into();
    b.points_label = "measured".into();
    b.legend = LegendPosition::Outside;
    let r = b.render().expect("renders");
    let img = Image::decode(&r.png);
    let g = &r.panels[0];
    let rows: Vec<bool> = (g.area.top_px as i64..g.area.bottom_px as i64)
        // Text only: the samples end 49 px right of the plot area, the text starts at 56.
        .map(|y| (g.area.right_px as i64 + 54..800).any(|x| img.px(x, y).is_some_and(dark)))
        .collect();
    // Count runs of text rows (a descender may leave a one-row gap of its own).
    let marks: String = rows.iter().map(|r| if *r { '#' } else { '.' }).collect();
    let runs = marks
        .replace("#.#", "###")
        .replace("#..#", "####")
        .split('.')
        .filter(|r| !r.is_empty())
        .count();
    assert_eq!(runs, 4, "legend rows: {marks}");
}

#[test]
fn scatter_markers_are_filled_or_hollow_and_boundary_is_on_top() {
    let plot = ScatterPlot {
        canvas: Canvas::new(600, 450),
        x_axis: Axis::new("Encounter altitude (ft)").range(0.0, 1000.0),
        y_axis: Axis::new("Max bank angle (deg)").range(0.0, 100.0),
        groups: vec![ScatterGroup {
            name: "pilot A".to_string(),
            shape: MarkerShape::Circle,
            color: Some(Rgb::RED),
            size_px: 16.0,
            points: vec![
                ScatterPoint::new(200.0, 30.0, true),
                ScatterPoint::new(500.0, 30.0, false),
                ScatterPoint::new(800.0, 70.0, true),
            ],
        }],
        boundaries: vec![Series::new("boundary", vec![0.0, 1000.0], vec![70.0, 70.0])],
        filled_label: "Hazardous".to_string(),
        hollow_label: "Not hazardous".to_string(),
        legend: LegendPosition::UpperLeft,
    };
    let r = plot.render().expect("renders");
    let img = Image::decode(&r.png);
    let f = &r.panels[0];
    let filled = expected_px(f, 200.0, 30.0);
    let hollow = expected_px(f, 500.0, 30.0);
    assert!(
        reddish(img.px(filled.0 as i64, filled.1 as i64).unwrap_or_default()),
        "filled centre"
    );
    assert!(
        white(img.px(hollow.0 as i64, hollow.1 as i64).unwrap_or_default()),
        "hollow centre"
    );
    // The hollow ring: red 8 px left and right of the centre (within a pixel).
    assert!(img.any_near((hollow.0 - 7.0, hollow.1), 1, reddish));
    assert!(img.any_near((hollow.0 + 7.0, hollow.1), 1, reddish));
    // The black boundary runs through the third marker's centre, over it.
    let on = expected_px(f, 800.0, 70.0);
    let c = img.px(on.0 as i64, on.1 as i64).unwrap_or_default();
    assert!(
        c.0 < 60 && c.1 < 60 && c.2 < 60,
        "boundary drawn over the marker: {c:?}"
    );
}

fn ramp_heat_map() -> HeatMap {
    // z = x on a 41 x 21 grid over x -1..1, y 0..1.
    let (nx, ny) = (41, 21);
    let z: Vec<Vec<f64>> = (0..ny)
        .map(|_| {
            (0..nx)
                .map(|i| -1.0 + 2.0 * i as f64 / (nx - 1) as f64)
                .collect()
        })
        .collect();
    HeatMap {
        canvas: Canvas::new(700, 450),
        x_label: "Lateral offset (m)".to_string(),
        y_label: "Vertical offset (m)".to_string(),
        x_range: (-1.0, 1.0),
        y_range: (0.0, 1.0),
        z,
        z_label: "Cl".to_string(),
        marks: vec![Mark::new(0.5, 0.5, "core")],
        ..HeatMap::default()
    }
}

#[test]
fn heat_map_colours_follow_the_sign_and_the_colour_bar() {
    let r = ramp_heat_map().render().expect("renders");
    let img = Image::decode(&r.png);
    assert_eq!((img.w, img.h), (700, 450));
    assert_eq!(r.panels.len(), 2, "field and colour bar");
    let (f, bar) = (&r.panels[0], &r.panels[1]);
    let at = |x: f64, y: f64| {
        let p = expected_px(f, x, y);
        img.px(p.0 as i64, p.1 as i64).unwrap_or_default()
    };
    assert!(
        bluish(at(-0.8, 0.3)),
        "negative is blue: {:?}",
        at(-0.8, 0.3)
    );
    assert!(reddish(at(0.8, 0.3)), "positive is red: {:?}", at(0.8, 0.3));
    let mid = at(0.0, 0.3);
    assert!(
        mid.0 > 235 && mid.1 > 235 && mid.2 > 235,
        "zero is near white: {mid:?}"
    );
    // The colour bar spans -1..1 (largest |z|), red at the top, blue at the bottom.
    assert!((bar.y.max - 1.0).abs() < 1e-12 && (bar.y.min + 1.0).abs() < 1e-12);
    let bx = (bar.area.left_px + bar.area.right_px) / 2.0;
    let top = img
        .px(bx as i64, bar.area.top_px as i64 + 3)
        .unwrap_or_default();
    let bottom = img
        .px(bx as i64, bar.area.bottom_px as i64 - 4)
        .unwrap_or_default();
    assert!(reddish(top) && bluish(bottom), "{top:?} {bottom:?}");
    // The mark is drawn in black at its position.
    let m = expected_px(f, 0.5, 0.5);
    assert!(img.any_near(m, 2, |c| c.0 < 40 && c.1 < 40 && c.2 < 40));
}

#[test]
fn heat_map_equal_aspect_matches_the_data_aspect() {
    let mut map = ramp_heat_map();
    map.equal_aspect = true;
    let r = map.render().expect("renders");
    let a = r.panels[0].area;
    let ratio = (a.right_px - a.left_px) / (a.bottom_px - a.top_px);
    assert!((ratio - 2.0).abs() < 0.02, "aspect {ratio}");
}

#[test]
fn output_is_byte_identical_on_repeat() {
    let first = [
        plot::line_plot(&diagonal_plot()).expect("line"),
        plot::bode_plot(&bode()).expect("bode"),
        plot::heat_map(&ramp_heat_map()).expect("heat"),
    ];
    let second = [
        plot::line_plot(&diagonal_plot()).expect("line"),
        plot::bode_plot(&bode()).expect("bode"),
        plot::heat_map(&ramp_heat_map()).expect("heat"),
    ];
    assert_eq!(first, second);
}

#[test]
fn invalid_sizes_are_rejected() {
    for (w, h) in [(0, 480), (640, 0), (plot::MAX_SIDE_PX + 1, 100)] {
        let mut p = diagonal_plot();
        p.canvas.width_px = w;
        p.canvas.height_px = h;
        assert!(
            matches!(p.render(), Err(PlotError::InvalidSize { .. })),
            "{w}x{h}"
        );
    }
    let mut p = diagonal_plot();
    p.canvas = Canvas::new(60, 40);
    assert!(matches!(p.render(), Err(PlotError::TooSmall { .. })));
    let mut p = diagonal_plot();
    p.canvas.font_size_px = f64::NAN;
    assert!(matches!(p.render(), Err(PlotError::InvalidOption { .. })));
}

#[test]
fn bad_data_give_errors_naming_the_culprit() {
    let mut p = diagonal_plot();
    p.series.clear();
    assert!(matches!(p.render(), Err(PlotError::Empty { .. })));

    let mut p = diagonal_plot();
    p.series[0].y.pop();
    match p.render() {
        Err(PlotError::LengthMismatch {
            what,
            left_len,
            right_len,
            ..
        }) => {
            assert!(what.contains("y = x"), "{what}");
            assert_eq!((left_len, right_len), (101, 100));
        }
        other => panic!("expected LengthMismatch, got {other:?}"),
    }

    let mut p = diagonal_plot();
    p.series[0].y = vec![f64::NAN; 101];
    assert!(matches!(p.render(), Err(PlotError::NoFinitePoint { .. })));

    let mut p = diagonal_plot();
    p.x_axis = Axis::new("x").log10();
    p.series[0].x = vec![-1.0; 101];
    assert!(matches!(p.render(), Err(PlotError::NoFinitePoint { .. })));

    let mut p = diagonal_plot();
    p.y_axis.range = Some((5.0, 5.0));
    assert!(matches!(p.render(), Err(PlotError::InvalidRange { .. })));

    let mut p = diagonal_plot();
    p.x_axis = Axis::new("f").log10().range(0.0, 10.0);
    assert!(matches!(p.render(), Err(PlotError::InvalidRange { .. })));

    let mut p = diagonal_plot();
    p.series[0].width_px = -1.0;
    assert!(matches!(p.render(), Err(PlotError::InvalidOption { .. })));

    let mut p = diagonal_plot();
    p.y_axis.tick_step = Some(1e-9);
    assert!(matches!(p.render(), Err(PlotError::InvalidOption { .. })));
}

#[test]
fn bad_plot_specific_inputs_are_rejected() {
    let mut s = StackedPlot::default();
    assert!(matches!(s.render(), Err(PlotError::Empty { .. })));
    s.panels.push(Panel::new(Axis::new("y"), vec![]));
    assert!(matches!(s.render(), Err(PlotError::Empty { .. })));

    let mut b = bode();
    b.series[0].line.as_mut().map(|r| r.phase_deg.pop());
    assert!(matches!(b.render(), Err(PlotError::LengthMismatch { .. })));
    let mut b = bode();
    b.series[1].points = None;
    assert!(matches!(b.render(), Err(PlotError::Empty { .. })));

    let sc = ScatterPlot::default();
    assert!(matches!(sc.render(), Err(PlotError::Empty { .. })));
    let sc = ScatterPlot {
        groups: vec![ScatterGroup {
            points: vec![ScatterPoint::new(f64::NAN, 1.0, true)],
            ..ScatterGroup::default()
        }],
        ..ScatterPlot::default()
    };
    assert!(matches!(sc.render(), Err(PlotError::NoFinitePoint { .. })));

    let mut h = ramp_heat_map();
    h.z[3].pop();
    assert!(matches!(h.render(), Err(PlotError::LengthMismatch { .. })));
    let mut h = ramp_heat_map();
    h.z = vec![vec![f64::NAN; 4]; 3];
    assert!(matches!(h.render(), Err(PlotError::NoFinitePoint { .. })));
    let mut h = ramp_heat_map();
    h.z.clear();
    assert!(matches!(h.render(), Err(PlotError::Empty { .. })));
    let mut h = ramp_heat_map();
    h.z_limit = Some(0.0);
    assert!(matches!(h.render(), Err(PlotError::InvalidOption { .. })));
    let mut h = ramp_heat_map();
    h.x_range = (1.0, -1.0);
    assert!(matches!(h.render(), Err(PlotError::InvalidRange { .. })));
    let mut h = ramp_heat_map();
    h.marks[0].x = f64::INFINITY;
    assert!(matches!(h.render(), Err(PlotError::InvalidOption { .. })));
}

#[test]
fn every_kind_renders_with_defaults_and_degenerate_data() {
    // Single points and constant series must not panic and must still decode.
    let one = LinePlot {
        series: vec![Series::new("one", vec![3.0], vec![3.0]).marker(Marker::default())],
        ..LinePlot::default()
    };
    let r: Rendered = one.render().expect("single point");
    let img = Image::decode(&r.png);
    assert_eq!((img.w, img.h), (960, 640));
    assert!(img.any_near(expected_px(&r.panels[0], 3.0, 3.0), 2, bluish));

    let single_cell = HeatMap {
        z: vec![vec![0.5]],
        ..HeatMap::default()
    };
    let img = Image::decode(&plot::heat_map(&single_cell).expect("1x1 heat map"));
    assert_eq!((img.w, img.h), (960, 640));
}

#[test]
fn x_marks_cross_every_panel_and_skip_outside_the_range() {
    let t: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
    let wave: Vec<f64> = t.iter().map(|v| (v * 0.7).sin()).collect();
    let panel = || {
        Panel::new(
            Axis::new("y"),
            vec![Series::new("", t.clone(), wave.clone())],
        )
    };
    let mark = XMark {
        color: Rgb::RED,
        style: LineStyle::Solid,
        ..XMark::new(4.0, "event")
    };
    let far = XMark::new(20.0, "after the end");
    let plot = StackedPlot {
        canvas: Canvas::new(600, 500),
        x_axis: Axis::new("t (s)").range(0.0, 10.0),
        panels: vec![panel(), panel()],
        x_marks: vec![mark, far],
    };
    let r = plot.render().expect("renders");
    let img = Image::decode(&r.png);
    for f in &r.panels {
        let x = expected_px(f, 4.0, 0.0).0;
        let hits = (1..10)
            .filter(|k| {
                let y = f.area.top_px + (f.area.bottom_px - f.area.top_px) * *k as f64 / 10.0;
                img.any_near((x, y), 1, reddish)
            })
            .count();
        assert!(hits >= 8, "mark at 4 s across the panel: {hits}");
        let x6 = expected_px(f, 6.0, 0.0).0;
        assert!(!img.any_near((x6, (f.area.top_px + f.area.bottom_px) / 2.0), 3, reddish));
    }
}

#[test]
fn a_legend_without_room_outside_is_left_out_not_an_error() {
    // Small canvas, no free corner, a long label: the plot renders, without the legend.
    let x: Vec<f64> = (0..=200).map(|i| i as f64 * 0.05).collect();
    let y: Vec<f64> = x.iter().map(|v| 5.0 + 4.9 * (v * 9.0).sin()).collect();
    let plot = LinePlot {
        canvas: Canvas::new(260, 160),
        x_axis: Axis::new("x").range(0.0, 10.0),
        y_axis: Axis::new("y").range(0.0, 10.0),
        series: vec![
            Series::new("a rather long legend label for this canvas", x, y).color(Rgb::RED),
        ],
        legend: LegendPosition::Auto,
    };
    let r = plot.render().expect("renders without its legend");
    let img = Image::decode(&r.png);
    assert_eq!((img.w, img.h), (260, 160));
    let a = r.panels[0].area;
    assert!(
        img.count_in((a.right_px + 2.0, a.top_px, 260.0, a.bottom_px), dark) == 0,
        "no legend text beside the plot"
    );
}
