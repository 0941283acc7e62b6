//! Writes one PNG of each plot kind into the directory given as the first argument:
//! `cargo run -p plot --example gallery -- /tmp/gallery`.
//!
//! The data are synthetic but shaped like wakesim's: a washout high-pass Bode plot, a wake
//! encounter time history, hazard scatter data with a boundary, and the rolling moment of a
//! vortex pair over lateral/vertical offset.

use std::f64::consts::PI;
use std::path::PathBuf;

use plot::{
    Axis, BodePlot, BodeSeries, Canvas, FrequencyResponse, HeatMap, LegendPosition, LinePlot,
    LineStyle, Mark, Marker, MarkerShape, Panel, Rgb, ScatterGroup, ScatterPlot, ScatterPoint,
    Series, StackedPlot, XMark,
};

/// Second-order high-pass s²/(s² + 2ζωs + ω²) cascaded with a first-order s/(s + ω₁):
/// gain (dB) and phase (deg) at `w_radps`.
fn washout(w_radps: f64) -> (f64, f64) {
    let (wn, zeta, w1) = (1.0, 0.7, 0.3);
    // Complex arithmetic by hand: H = (jw)^2 / ((jw)^2 + 2 zeta wn jw + wn^2) * jw / (jw + w1).
    let (re2, im2) = (wn * wn - w_radps * w_radps, 2.0 * zeta * wn * w_radps);
    let mag2 = w_radps * w_radps / re2.hypot(im2);
    let ph2 = PI - im2.atan2(re2);
    let mag1 = w_radps / w_radps.hypot(w1);
    let ph1 = PI / 2.0 - w_radps.atan2(w1);
    (20.0 * (mag2 * mag1).log10(), (ph2 + ph1).to_degrees())
}

fn bode() -> BodePlot {
    let dense: Vec<f64> = (0..=300)
        .map(|i| 10f64.powf(-2.0 + 4.0 * i as f64 / 300.0))
        .collect();
    let (g, p): (Vec<f64>, Vec<f64>) = dense.iter().map(|&w| washout(w)).unzip();
    let measured: Vec<f64> = (0..13)
        .map(|i| 10f64.powf(-1.5 + 0.25 * i as f64))
        .collect();
    let (mg, mp): (Vec<f64>, Vec<f64>) = measured
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let (g, p) = washout(w);
            // Deterministic "measurement" scatter and a little lag from the motion base.
            let wobble = ((i * 7919) % 13) as f64 / 13.0 - 0.5;
            (g + 0.8 * wobble, p - 6.0 * w.min(3.0) + 3.0 * wobble)
        })
        .unzip();
    BodePlot {
        canvas: Canvas::new(900, 680).title("Roll washout: S.01 motion base"),
        series: vec![
            BodeSeries {
                name: "Analytic washout".to_string(),
                color: Some(Rgb::BLUE),
                line: Some(FrequencyResponse {
                    frequency: dense.clone(),
                    gain_db: g,
                    phase_deg: p,
                }),
                ..BodeSeries::default()
            },
            BodeSeries {
                name: "Measured cab response".to_string(),
                color: Some(Rgb::RED),
                points: Some(FrequencyResponse {
                    frequency: measured,
                    gain_db: mg,
                    phase_deg: mp,
                }),
                marker: Marker::filled(MarkerShape::Square),
                ..BodeSeries::default()
            },
        ],
        ..BodePlot::default()
    }
}

fn time_history() -> StackedPlot {
    let t: Vec<f64> = (0..=1200).map(|i| i as f64 * 0.025).collect();
    let upset = |t: f64, lag: f64, amp: f64| {
        let u = t - 8.0 - lag;
        if u < 0.0 {
            0.0
        } else {
            amp * (-u / 3.0).exp() * (1.3 * u).sin()
        }
    };
    let phi_f: Vec<f64> = t.iter().map(|&t| upset(t, 0.0, 38.0)).collect();
    let phi_s: Vec<f64> = t.iter().map(|&t| upset(t, 0.4, 33.0)).collect();
    let deriv = |v: &[f64]| -> Vec<f64> {
        (0..v.len())
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(v.len() - 1));
                (v[b] - v[a]) / ((b - a) as f64 * 0.025)
            })
            .collect()
    };
    let p_f = deriv(&phi_f);
    let p_s = deriv(&phi_s);
    let alt = |phi: &[f64], h0: f64| -> Vec<f64> {
        let mut h = h0;
        phi.iter()
            .map(|ph| {
                h -= 0.025 * (7.0 + 0.25 * ph.abs());
                h
            })
            .collect()
    };
    let h_f = alt(&phi_f, 400.0);
    let h_s = alt(&phi_s, 400.0);
    let da_f: Vec<f64> = phi_f.iter().map(|v| -0.3 * v).collect();
    let da_s: Vec<f64> = phi_s.iter().map(|v| -0.28 * v).collect();
    let pair = |f: Vec<f64>, s: Vec<f64>| {
        vec![
            Series::new("Flight", t.clone(), f).color(Rgb::BLACK),
            Series::new("Simulation", t.clone(), s)
                .color(Rgb::RED)
                .style(LineStyle::Dashed),
        ]
    };
    StackedPlot {
        canvas: Canvas::new(900, 900).title("Wake vortex encounter, Learjet behind B-727"),
        x_axis: Axis::new("Time, t (s)").margin_pct(0.0),
        panels: vec![
            Panel::new(Axis::new("Bank angle, φ (deg)"), pair(phi_f, phi_s)),
            Panel {
                legend: LegendPosition::Hidden,
                ..Panel::new(Axis::new("Roll rate, p (deg/s)"), pair(p_f, p_s))
            },
            Panel {
                legend: LegendPosition::Hidden,
                ..Panel::new(Axis::new("Altitude, h (ft)"), pair(h_f, h_s))
            },
            Panel {
                legend: LegendPosition::Hidden,
                ..Panel::new(Axis::new("Aileron, δa (deg)"), pair(da_f, da_s))
            },
        ],
        x_marks: vec![XMark::new(8.0, "vortex entry, 8 s")],
    }
}

fn scatter() -> ScatterPlot {
    let boundary = |alt_ft: f64| 12.0 + 0.055 * alt_ft;
    let group = |name: &str, shape, seed: usize| {
        let points = (0..14)
            .map(|i| {
                let k = (i * 37 + seed * 11) % 29;
                let alt = 120.0 + 55.0 * i as f64 + 7.0 * seed as f64;
                let bank = boundary(alt) * (0.45 + 1.1 * k as f64 / 29.0);
                ScatterPoint::new(alt, bank, bank > boundary(alt))
            })
            .collect();
        ScatterGroup {
            name: name.to_string(),
            shape,
            points,
            ..ScatterGroup::default()
        }
    };
    let bx: Vec<f64> = vec![200.0, 900.0];
    let by: Vec<f64> = bx.iter().map(|&a| boundary(a)).collect();
    ScatterPlot {
        canvas: Canvas::new(900, 640)
            .title("Encounter hazard: maximum bank angle vs encounter altitude, VFR"),
        x_axis: Axis::new("Encounter altitude (ft)").range(0.0, 1000.0),
        y_axis: Axis::new("Maximum bank angle, |φ|max (deg)"),
        groups: vec![
            group("Γ₀ = 1000 ft²/s", MarkerShape::Circle, 1),
            group("Γ₀ = 1500 ft²/s", MarkerShape::Square, 2),
            group("Γ₀ = 2000 ft²/s", MarkerShape::TriangleUp, 3),
        ],
        boundaries: vec![Series::new("Hazard boundary", bx, by).width(2.5)],
        filled_label: "Hazardous".to_string(),
        hollow_label: "Not hazardous".to_string(),
        legend: LegendPosition::UpperLeft,
    }
}

/// Rolling-moment coefficient of a straight wing (span b) in the field of a vortex pair,
/// by strip integration of the induced upwash (Lamb–Oseen cores).
fn rolling_moment_field() -> HeatMap {
    let (gamma, rc, sep, b) = (140.0, 1.5, 25.0, 10.4);
    let v_inf = 65.0;
    let upwash = |y: f64, z: f64| {
        let mut w = 0.0;
        for (yc, sign) in [(-sep / 2.0, 1.0), (sep / 2.0, -1.0)] {
            let (dy, dz) = (y - yc, z);
            let r2 = dy * dy + dz * dz;
            let vt = gamma / (2.0 * PI * r2.max(1e-9)) * (1.0 - (-r2 / (rc * rc)).exp());
            w += sign * vt * dy;
        }
        w
    };
    let (nx, ny) = (121, 61);
    let (x0, x1, y0, y1) = (-30.0, 30.0, -15.0, 15.0);
    let z: Vec<Vec<f64>> = (0..ny)
        .map(|j| {
            let zc = y0 + (y1 - y0) * j as f64 / (ny - 1) as f64;
            (0..nx)
                .map(|i| {
                    let yc = x0 + (x1 - x0) * i as f64 / (nx - 1) as f64;
                    let strips = 40;
                    let mut cl = 0.0;
                    for k in 0..strips {
                        let eta = -0.5 + (k as f64 + 0.5) / strips as f64;
                        let alpha = upwash(yc + eta * b, zc) / v_inf;
                        cl -= 2.0 * PI * alpha * eta / strips as f64;
                    }
                    cl * 0.5
                })
                .collect()
        })
        .collect();
    HeatMap {
        canvas: Canvas::new(960, 560).title("Vortex-induced rolling moment, B-727 wake"),
        x_label: "Lateral offset, y (m)".to_string(),
        y_label: "Vertical offset, z (m)".to_string(),
        x_range: (x0, x1),
        y_range: (y0, y1),
        z,
        z_label: "Rolling-moment coefficient, Cl".to_string(),
        equal_aspect: true,
        marks: vec![
            Mark::new(-sep / 2.0, 0.0, "Left core"),
            Mark::new(sep / 2.0, 0.0, "Right core"),
        ],
        ..HeatMap::default()
    }
}

fn line() -> LinePlot {
    let t: Vec<f64> = (0..=600).map(|i| i as f64 * 0.05).collect();
    let x: Vec<f64> = t
        .iter()
        .map(|&t| 1.8 * (-t / 6.0).exp() * (0.9 * t).sin() + 0.4 * (-t / 12.0).exp())
        .collect();
    let y: Vec<f64> = t
        .iter()
        .map(|&t| -1.2 * (-t / 4.0).exp() * (1.4 * t).sin())
        .collect();
    let n = t.len();
    LinePlot {
        canvas: Canvas::new(900, 560).title("Cab excursions during the encounter"),
        x_axis: Axis::new("Time, t (s)"),
        y_axis: Axis::new("Cab displacement (m)").range(-2.5, 2.5),
        series: vec![
            Series::new("Surge, x", t.clone(), x).color(Rgb::BLUE),
            Series::new("Sway, y", t.clone(), y).color(Rgb::RED),
            Series::new("Travel limit", vec![0.0, 30.0], vec![2.0, 2.0])
                .color(Rgb::GRAY)
                .style(LineStyle::Dashed)
                .width(1.25),
            Series::new("", vec![0.0, 30.0], vec![-2.0, -2.0])
                .color(Rgb::GRAY)
                .style(LineStyle::Dashed)
                .width(1.25),
            Series::new(
                "Samples every 2 s",
                t.iter().step_by(40).copied().collect(),
                vec![0.0; n.div_ceil(40)],
            )
            .color(Rgb::GREEN)
            .style(LineStyle::None)
            .marker(Marker::hollow(MarkerShape::Diamond)),
        ],
        legend: LegendPosition::Auto,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .ok_or("usage: gallery <output directory>")?,
    );
    std::fs::create_dir_all(&dir)?;
    let figures: [(&str, Vec<u8>); 5] = [
        ("bode.png", plot::bode_plot(&bode())?),
        (
            "time_history.png",
            plot::stacked_time_history(&time_history())?,
        ),
        ("scatter.png", plot::scatter_plot(&scatter())?),
        ("heat_map.png", plot::heat_map(&rolling_moment_field())?),
        ("line.png", plot::line_plot(&line())?),
    ];
    for (name, png) in figures {
        let path = dir.join(name);
        std::fs::write(&path, png)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
