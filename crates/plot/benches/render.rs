//! Rendering cost of each plot kind at typical report sizes:
//! `cargo bench -p plot --bench render -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use plot::{
    Axis, BodePlot, BodeSeries, Canvas, FrequencyResponse, HeatMap, LinePlot, Mark, MarkerShape,
    Panel, ScatterGroup, ScatterPlot, ScatterPoint, Series, StackedPlot,
};

/// 60 s at 120 Hz, the simulator's step rate: the densest series a report plots.
fn time() -> Vec<f64> {
    (0..7200).map(|i| i as f64 / 120.0).collect()
}

fn wave(t: &[f64], k: f64, a: f64) -> Vec<f64> {
    t.iter()
        .map(|v| a * (-v / 20.0).exp() * (k * v).sin())
        .collect()
}

fn bench(c: &mut Criterion) {
    let t = time();
    let line = LinePlot {
        canvas: Canvas::new(960, 640).title("line"),
        x_axis: Axis::new("Time (s)"),
        y_axis: Axis::new("Bank angle (deg)"),
        series: vec![
            Series::new("a", t.clone(), wave(&t, 1.3, 30.0)),
            Series::new("b", t.clone(), wave(&t, 0.7, 20.0)),
        ],
        ..LinePlot::default()
    };
    c.bench_function("line_960x640_2x7200pts", |b| {
        b.iter(|| plot::line_plot(black_box(&line)))
    });

    let stacked = StackedPlot {
        canvas: Canvas::new(900, 900).title("stacked"),
        x_axis: Axis::new("Time (s)"),
        panels: (0..4)
            .map(|k| {
                Panel::new(
                    Axis::new(format!("panel {k} (unit)")),
                    vec![
                        Series::new("flight", t.clone(), wave(&t, 1.0 + k as f64 * 0.2, 10.0)),
                        Series::new("sim", t.clone(), wave(&t, 1.1 + k as f64 * 0.2, 9.0)),
                    ],
                )
            })
            .collect(),
        x_marks: vec![],
    };
    c.bench_function("stacked_900x900_4panels_8x7200pts", |b| {
        b.iter(|| plot::stacked_time_history(black_box(&stacked)))
    });

    let w: Vec<f64> = (0..=400)
        .map(|i| 10f64.powf(-2.0 + 4.0 * i as f64 / 400.0))
        .collect();
    let resp = FrequencyResponse {
        gain_db: w
            .iter()
            .map(|&w| 20.0 * (w / w.hypot(1.0)).log10())
            .collect(),
        phase_deg: w.iter().map(|&w| 90.0 - w.atan().to_degrees()).collect(),
        frequency: w,
    };
    let bode = BodePlot {
        canvas: Canvas::new(900, 680).title("bode"),
        series: vec![BodeSeries {
            name: "washout".to_string(),
            line: Some(resp.clone()),
            points: Some(resp),
            ..BodeSeries::default()
        }],
        ..BodePlot::default()
    };
    c.bench_function("bode_900x680_401pts_line_and_markers", |b| {
        b.iter(|| plot::bode_plot(black_box(&bode)))
    });

    let scatter = ScatterPlot {
        canvas: Canvas::new(900, 640).title("scatter"),
        x_axis: Axis::new("Encounter altitude (ft)"),
        y_axis: Axis::new("Max bank angle (deg)"),
        groups: (0..4)
            .map(|g| ScatterGroup {
                name: format!("group {g}"),
                shape: [
                    MarkerShape::Circle,
                    MarkerShape::Square,
                    MarkerShape::Diamond,
                    MarkerShape::TriangleUp,
                ][g],
                points: (0..100)
                    .map(|i| {
                        let x = ((i * 37 + g * 11) % 97) as f64 * 10.0;
                        let y = ((i * 53 + g * 7) % 89) as f64;
                        ScatterPoint::new(x, y, y > 0.05 * x + 10.0)
                    })
                    .collect(),
                ..ScatterGroup::default()
            })
            .collect(),
        boundaries: vec![Series::new("boundary", vec![0.0, 1000.0], vec![10.0, 60.0])],
        filled_label: "Hazardous".to_string(),
        hollow_label: "Not hazardous".to_string(),
        ..ScatterPlot::default()
    };
    c.bench_function("scatter_900x640_400pts", |b| {
        b.iter(|| plot::scatter_plot(black_box(&scatter)))
    });

    let (nx, ny) = (121, 61);
    let heat = HeatMap {
        canvas: Canvas::new(960, 560).title("heat map"),
        x_label: "y (m)".to_string(),
        y_label: "z (m)".to_string(),
        x_range: (-30.0, 30.0),
        y_range: (-15.0, 15.0),
        z: (0..ny)
            .map(|j| {
                (0..nx)
                    .map(|i| (i as f64 * 0.1).sin() * (j as f64 * 0.1).cos())
                    .collect()
            })
            .collect(),
        z_label: "Cl".to_string(),
        equal_aspect: true,
        marks: vec![
            Mark::new(-12.5, 0.0, "left core"),
            Mark::new(12.5, 0.0, "right core"),
        ],
        ..HeatMap::default()
    };
    c.bench_function("heat_map_960x560_121x61_bilinear", |b| {
        b.iter(|| plot::heat_map(black_box(&heat)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
