//! The seed 001 hazard analysis (figures 7 to 13) from rated or unmanned runs, the hazard
//! boundary the data support, time histories in the style of figure 6, and a Markdown report.
//!
//! The boundary (seed 001: "one containing no hazardous encounters; and one in which an
//! encounter is likely to be hazardous", nearly linear in altitude from 200 to 500 ft) is fitted
//! as the highest straight line in (altitude, max bank) with no hazardous run below it, judged at
//! the hazardous runs' mean altitude: the supporting line of the lower convex hull of the
//! hazardous runs there. It is the largest upset with no hazardous run, as a function of
//! altitude, and it moves only when a hazardous run at a smaller upset appears.
//!
//! Pure: takes runs and time-history texts, returns the report text and PNG bytes.

use crate::config::CriterionMetric;
use crate::config::{FT_M, FlightRules};
use crate::error::{CampaignError, Result};
use crate::hazard::{HazardAssessment, HazardClass, Outcome};
use crate::runner::RunResult;
use plot::{
    Axis, Canvas, LegendPosition, LineStyle, MarkerShape, Panel, Rgb, ScatterGroup, ScatterPlot,
    ScatterPoint, Series, StackedPlot, XMark,
};
use std::fmt::Write;

/// Altitude range of the seed's boundary, ft.
pub const BOUNDARY_RANGE_FT: (f64, f64) = (200.0, 500.0);

/// Runs this fraction of the range beyond either end still count for the boundary.
pub const RANGE_MARGIN: f64 = 0.05;

/// A run as the analysis sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisRun {
    /// Which data set it belongs to (a pilot's name, or "pilot model").
    pub source: String,
    pub result: RunResult,
    /// Rated by a pilot (question 3), or classified by the campaign's criteria (unmanned).
    pub rated: bool,
}

impl AnalysisRun {
    pub fn hazardous(&self) -> bool {
        self.result.hazard == HazardClass::Hazardous
    }
    pub fn h_ft(&self) -> f64 {
        self.result.encounter_height_m() / FT_M
    }
}

/// A point of a boundary fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub h_ft: f64,
    pub value: f64,
    pub hazardous: bool,
}

/// A fitted boundary `value(h) = at_lo + slope (h - lo)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryFit {
    pub lo_ft: f64,
    pub hi_ft: f64,
    /// Boundary value at `lo_ft`.
    pub at_lo: f64,
    /// Change per ft.
    pub slope_per_ft: f64,
    /// Hazardous and non-hazardous runs within the altitude range.
    pub hazardous: usize,
    pub nonhazardous: usize,
    /// Non-hazardous runs at or below the boundary (the ones it separates).
    pub nonhazardous_below: usize,
    /// All hazardous runs at one altitude: the slope is not determined (level line).
    pub level_only: bool,
}

impl BoundaryFit {
    pub fn at(&self, h_ft: f64) -> f64 {
        self.at_lo + self.slope_per_ft * (h_ft - self.lo_ft)
    }
    pub fn at_hi(&self) -> f64 {
        self.at(self.hi_ft)
    }
}

/// The highest line in `[lo, hi]` with no hazardous point below it, judged at the hazardous
/// points' mean altitude (the lower convex hull's supporting line there). None without a
/// hazardous point in range.
pub fn fit_boundary(points: &[Point], lo_ft: f64, hi_ft: f64) -> Option<BoundaryFit> {
    // Encounter altitudes scatter a few ft about the nominal ones (the c.g. meets the core a
    // little above or below the target point): a run at a nominal end altitude counts.
    let margin = RANGE_MARGIN * (hi_ft - lo_ft);
    let in_range =
        |p: &&Point| p.h_ft >= lo_ft - margin && p.h_ft <= hi_ft + margin && p.value.is_finite();
    let mut hz: Vec<(f64, f64)> = points
        .iter()
        .filter(in_range)
        .filter(|p| p.hazardous)
        .map(|p| (p.h_ft, p.value))
        .collect();
    if hz.is_empty() {
        return None;
    }
    let mean_h = hz.iter().map(|p| p.0).sum::<f64>() / hz.len() as f64;
    hz.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    hz.dedup_by(|b, a| a.0 == b.0); // keep the lowest value at each altitude
    // Lower convex hull (Andrew's monotone chain).
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for p in hz {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            let cross = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
            if cross <= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    let slope_of = |a: (f64, f64), b: (f64, f64)| (b.1 - a.1) / (b.0 - a.0);
    let (anchor, slope, level_only) = if hull.len() == 1 {
        (hull[0], 0.0, true)
    } else {
        let k = hull
            .windows(2)
            .position(|w| mean_h >= w[0].0 && mean_h <= w[1].0)
            .unwrap_or(0);
        let (a, b) = (hull[k], hull[k + 1]);
        let eps = 1e-9 * (hi_ft - lo_ft).abs().max(1.0);
        if (mean_h - b.0).abs() < eps && k + 2 < hull.len() {
            // At a vertex any slope between its edges supports the hull: take their mean.
            (b, 0.5 * (slope_of(a, b) + slope_of(b, hull[k + 2])), false)
        } else if (mean_h - a.0).abs() < eps && k > 0 {
            (a, 0.5 * (slope_of(hull[k - 1], a) + slope_of(a, b)), false)
        } else {
            (a, slope_of(a, b), false)
        }
    };
    let at_lo = anchor.1 + slope * (lo_ft - anchor.0);
    let fit = BoundaryFit {
        lo_ft,
        hi_ft,
        at_lo,
        slope_per_ft: slope,
        hazardous: 0,
        nonhazardous: 0,
        nonhazardous_below: 0,
        level_only,
    };
    let mut f = fit;
    for p in points.iter().filter(in_range) {
        if p.hazardous {
            f.hazardous += 1;
        } else {
            f.nonhazardous += 1;
            if p.value <= fit.at(p.h_ft) {
                f.nonhazardous_below += 1;
            }
        }
    }
    Some(f)
}

/// A figure of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name (`fig07_bank_vfr.png`).
    pub name: String,
    pub caption: String,
    pub png: Vec<u8>,
}

/// A boundary the data support.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportedBoundary {
    pub label: String,
    pub rules: FlightRules,
    /// Rated runs (else unmanned, classified by the campaign's criteria).
    pub rated: bool,
    pub fit: Option<BoundaryFit>,
}

impl SupportedBoundary {
    /// One line of text.
    pub fn describe(&self) -> String {
        match &self.fit {
            None => format!(
                "{}: no hazardous run between 200 and 500 ft: no boundary",
                self.label
            ),
            Some(f) => format!(
                "{}: max bank {:.1} deg at {:.0} ft to {:.1} deg at {:.0} ft ({:+.2} deg per 100 ft{}), from {} hazardous and {} non-hazardous runs ({} of them below it)",
                self.label,
                f.at_lo,
                f.lo_ft,
                f.at_hi(),
                f.hi_ft,
                100.0 * f.slope_per_ft,
                if f.level_only {
                    ", all hazardous runs at one altitude: slope not determined"
                } else {
                    ""
                },
                f.hazardous,
                f.nonhazardous,
                f.nonhazardous_below
            ),
        }
    }
}

/// The report: Markdown, figures, boundaries.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub markdown: String,
    pub figures: Vec<Figure>,
    pub boundaries: Vec<SupportedBoundary>,
}

/// A time history to draw: a label and a `timeseries.csv` text.
pub struct History {
    pub name: String,
    /// The figure's caption: the title and the condition in one line.
    pub label: String,
    /// The figure's title (campaign, run, seed) and subtitle (the condition flown).
    pub title: String,
    pub subtitle: String,
    pub timeseries_csv: String,
}

const SHAPES: [MarkerShape; 5] = [
    MarkerShape::Circle,
    MarkerShape::Square,
    MarkerShape::Diamond,
    MarkerShape::TriangleUp,
    MarkerShape::TriangleDown,
];

fn pt(h: f64, v: Option<f64>, hazardous: bool) -> Option<ScatterPoint> {
    v.filter(|x| x.is_finite())
        .map(|v| ScatterPoint::new(h, v, hazardous))
}

fn render(figure: &str, p: &ScatterPlot) -> Result<Vec<u8>> {
    plot::scatter_plot(p).map_err(|source| CampaignError::Plot {
        figure: figure.to_string(),
        source,
    })
}

fn boundary_series(
    name: &str,
    f: impl Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    color: Rgb,
    style: LineStyle,
) -> Series {
    let xs: Vec<f64> = (0..=30).map(|i| lo + (hi - lo) * i as f64 / 30.0).collect();
    let ys = xs.iter().map(|h| f(*h)).collect();
    Series::new(name, xs, ys)
        .color(color)
        .style(style)
        .width(2.0)
}

fn key_f(x: f64) -> i64 {
    (x * 10.0).round() as i64
}

/// Scatter of one metric against altitude, one group per data set, hazardous filled.
fn altitude_scatter(
    runs: &[&AnalysisRun],
    metric: fn(&RunResult) -> Option<f64>,
    y_label: &str,
    title: &str,
    boundaries: Vec<Series>,
) -> ScatterPlot {
    let mut sources: Vec<&str> = runs.iter().map(|r| r.source.as_str()).collect();
    sources.sort();
    sources.dedup();
    let groups = sources
        .iter()
        .enumerate()
        .map(|(i, s)| ScatterGroup {
            name: s.to_string(),
            shape: SHAPES[i % SHAPES.len()],
            points: runs
                .iter()
                .filter(|r| r.source == *s)
                .filter_map(|r| pt(r.h_ft(), metric(&r.result), r.hazardous()))
                .collect(),
            ..ScatterGroup::default()
        })
        .collect();
    ScatterPlot {
        canvas: Canvas::new(900, 620).title(title),
        x_axis: Axis::new("Encounter altitude (ft)")
            .range(0.0, 600.0)
            .tick_step(100.0),
        y_axis: Axis::new(y_label),
        groups,
        boundaries,
        filled_label: "Hazardous".into(),
        hollow_label: "Not hazardous".into(),
        legend: LegendPosition::Auto,
    }
}

/// The unmanned runs' metric figures: criterion metric, file stem, axis label, what.
const UNMANNED_METRICS: &[(Option<CriterionMetric>, &str, &str, &str)] = &[
    (
        Some(CriterionMetric::MaxBankDeg),
        "unmanned_max_bank",
        "Maximum bank angle, |φ|max (deg)",
        "maximum bank angle",
    ),
    (
        Some(CriterionMetric::MaxRollRateDps),
        "unmanned_max_roll_rate",
        "Maximum roll rate, |p|max (deg/s)",
        "maximum roll rate",
    ),
    (
        Some(CriterionMetric::RollControlRatio),
        "unmanned_roll_control_ratio",
        "Roll control ratio (induced / full-aileron Cl)",
        "roll control ratio",
    ),
    (
        Some(CriterionMetric::AltLossM),
        "unmanned_alt_loss",
        "Height lost below the glide path (m)",
        "height lost",
    ),
    (
        Some(CriterionMetric::MinHM),
        "unmanned_min_height",
        "Lowest c.g. height (m)",
        "lowest height",
    ),
    (
        None,
        "unmanned_time_to_wings_level",
        "Time to wings level after the first contact (s)",
        "time to wings level",
    ),
];

/// Getters in the order of [`UNMANNED_METRICS`].
const UNMANNED_GETTERS: [fn(&RunResult) -> Option<f64>; 6] = [
    bank,
    roll_rate,
    roll_control_ratio,
    alt_loss,
    min_height,
    time_to_wings_level,
];

fn time_to_wings_level(r: &RunResult) -> Option<f64> {
    r.metrics.time_to_wings_level_s
}

fn roll_control_ratio(r: &RunResult) -> Option<f64> {
    r.metrics.roll_control_ratio
}
fn alt_loss(r: &RunResult) -> Option<f64> {
    r.metrics.alt_loss_m
}
fn min_height(r: &RunResult) -> Option<f64> {
    r.metrics.min_h_m
}

fn bank(r: &RunResult) -> Option<f64> {
    r.metrics.max_bank_deg
}
fn roll_rate(r: &RunResult) -> Option<f64> {
    r.metrics.max_roll_rate_dps
}
/// Maximum bank for ordering; a run that never met its vortex sorts first.
fn bank_or_min(r: &AnalysisRun) -> f64 {
    r.result.metrics.max_bank_deg.unwrap_or(f64::NEG_INFINITY)
}
fn roll_accel(r: &RunResult) -> Option<f64> {
    r.metrics.max_wake_roll_accel_dps2
}

/// Group runs by a key into scatter groups of (x, y) with a label per key.
fn grouped(
    runs: &[&AnalysisRun],
    key: impl Fn(&AnalysisRun) -> (i64, String),
    x: fn(&AnalysisRun) -> Option<f64>,
    y: fn(&AnalysisRun) -> Option<f64>,
) -> Vec<ScatterGroup> {
    let mut keys: Vec<(i64, String)> = runs.iter().map(|r| key(r)).collect();
    keys.sort();
    keys.dedup();
    keys.iter()
        .enumerate()
        .map(|(i, (k, label))| ScatterGroup {
            name: label.clone(),
            shape: SHAPES[i % SHAPES.len()],
            points: runs
                .iter()
                .filter(|r| key(r).0 == *k)
                .filter_map(|r| match (x(r), y(r)) {
                    (Some(a), Some(b)) if a.is_finite() && b.is_finite() => {
                        Some(ScatterPoint::new(a, b, r.hazardous()))
                    }
                    _ => None,
                })
                .collect(),
            ..ScatterGroup::default()
        })
        .filter(|g| !g.points.is_empty())
        .collect()
}

fn angle_key(r: &AnalysisRun) -> (i64, String) {
    let e = r.result.plan.encounter.expect("encounter runs only");
    (
        key_f(e.psi_wv_deg) * 10_000 + key_f(e.theta_wv_deg),
        format!("psi/theta {:+}/{:+} deg", e.psi_wv_deg, e.theta_wv_deg),
    )
}

fn strength_key(r: &AnalysisRun) -> (i64, String) {
    let e = r.result.plan.encounter.expect("encounter runs only");
    (
        key_f(e.gamma0_m2ps),
        format!(
            "Gamma0 {:.1} m^2/s ({:.0} ft^2/s)",
            e.gamma0_m2ps,
            e.gamma0_m2ps / (FT_M * FT_M)
        ),
    )
}

/// The |entry angle| pair flown at the most strengths, and the strength flown at the most angle
/// pairs (seed 001 figures 8 and 11: "restricted to a single encounter angle for varying
/// circulation strength and vice versa"). Angles are taken without the sign of psi.
fn constant_sets(runs: &[&AnalysisRun]) -> (Option<(i64, i64)>, Option<i64>) {
    use std::collections::BTreeMap;
    let mut by_angle: BTreeMap<(i64, i64), Vec<i64>> = BTreeMap::new();
    let mut by_strength: BTreeMap<i64, Vec<(i64, i64)>> = BTreeMap::new();
    for r in runs {
        if let Some(e) = r.result.plan.encounter {
            let a = (key_f(e.psi_wv_deg.abs()), key_f(e.theta_wv_deg));
            let g = key_f(e.gamma0_m2ps);
            by_angle.entry(a).or_default().push(g);
            by_strength.entry(g).or_default().push(a);
        }
    }
    let best_angle = by_angle.into_iter().map(|(a, mut gs)| {
        gs.sort();
        gs.dedup();
        (gs.len(), a)
    });
    let best_angle = best_angle
        .max_by_key(|(n, a)| (*n, std::cmp::Reverse(*a)))
        .map(|(_, a)| a);
    let best_strength = by_strength
        .into_iter()
        .map(|(g, mut a)| {
            a.sort();
            a.dedup();
            (a.len(), g)
        })
        .max_by_key(|(n, g)| (*n, std::cmp::Reverse(*g)))
        .map(|(_, g)| g);
    (best_angle, best_strength)
}

/// Time history in the style of seed 001 figure 6(a) (lateral characteristics).
pub fn time_history_png(h: &History) -> Result<Vec<u8>> {
    let mut lines = h.timeseries_csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|c| *c == n)
            .ok_or_else(|| CampaignError::row(&h.name, 1, n, "column missing in timeseries.csv"))
    };
    let deg = 57.295_779_513_082_32;
    let names = [
        ("t_s", 1.0),
        ("phi_rad", deg),
        ("p_radps", deg),
        ("r_radps", deg),
        ("beta_rad", deg),
        ("aileron_rad", deg),
        ("elevator_rad", deg),
        ("rudder_rad", deg),
        ("h_m", 1.0 / FT_M),
    ];
    let idx: Vec<usize> = names.iter().map(|(n, _)| col(n)).collect::<Result<_>>()?;
    // The wake loads, for the first contact; a recording without them gets no mark.
    let loads: Option<Vec<usize>> = sim::record::WAKE_LOAD_COLUMNS
        .iter()
        .map(|n| header.iter().position(|c| c == n))
        .collect();
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut contact_s: Option<f64> = None;
    for (i, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        for (k, (&j, (n, scale))) in idx.iter().zip(names.iter()).enumerate() {
            let v = f
                .get(j)
                .and_then(|x| x.parse::<f64>().ok())
                .ok_or_else(|| CampaignError::row(&h.name, i + 2, *n, "not a number"))?;
            data[k].push(v * scale);
        }
        // The same test as `sim::record::first_wake_contact_s`: a wake load is non-zero.
        if contact_s.is_none()
            && let Some(loads) = &loads
            && loads.iter().any(|&j| {
                f.get(j)
                    .and_then(|x| x.parse::<f64>().ok())
                    .is_some_and(|v| v.is_finite() && v != 0.0)
            })
        {
            contact_s = data[0].last().copied();
        }
    }
    let t = data[0].clone();
    let panel = |k: usize, label: &str| {
        Panel::new(
            Axis::new(label),
            vec![Series::new("", t.clone(), data[k].clone()).color(Rgb::BLACK)],
        )
    };
    let controls = Panel::new(
        Axis::new("controls (deg)"),
        vec![
            Series::new("δa aileron", t.clone(), data[5].clone()).color(Rgb::BLACK),
            Series::new("δe elevator", t.clone(), data[6].clone()).color(Rgb::BLUE),
            Series::new("δr rudder", t.clone(), data[7].clone()).color(Rgb::ORANGE),
        ],
    );
    let p = StackedPlot {
        canvas: Canvas::new(900, 1100)
            .title(h.title.clone())
            .subtitle(h.subtitle.clone()),
        x_axis: Axis::new("Time, t (s)").margin_pct(0.0),
        panels: vec![
            panel(1, "φ (deg)"),
            panel(2, "p (deg/s)"),
            panel(3, "r (deg/s)"),
            panel(4, "β (deg)"),
            controls,
            panel(8, "h (ft)"),
        ],
        x_marks: contact_s
            .map(|t| vec![XMark::new(t, format!("first wake contact, {t:.2} s"))])
            .unwrap_or_default(),
    };
    plot::stacked_time_history(&p).map_err(|source| CampaignError::Plot {
        figure: h.name.clone(),
        source,
    })
}

/// Analyse runs: figures 7 to 13, boundaries, the unmanned runs' metrics against height, time
/// histories, report. `assessment` holds the criteria that classified the unmanned runs (listed
/// with their sources) and seed 001's boundary (drawn dashed for comparison).
pub fn analyze(
    runs: &[AnalysisRun],
    assessment: Option<&HazardAssessment>,
    histories: &[History],
) -> Result<Report> {
    let campaign_boundary = assessment.map(|a| &a.seed_boundary);
    // Encounter runs whose vortex was felt: a run that never met its vortex has no upset to
    // rate or fit (it is counted apart in the report).
    let enc: Vec<&AnalysisRun> = runs
        .iter()
        .filter(|r| r.result.plan.encounter.is_some() && r.result.metrics.vortex_met)
        .collect();
    if enc.is_empty() {
        return Err(CampaignError::Mismatch(
            "analyze: no encounter runs in the inputs".into(),
        ));
    }
    let (lo, hi) = BOUNDARY_RANGE_FT;
    let of = |rules: FlightRules| -> Vec<&AnalysisRun> {
        enc.iter()
            .copied()
            .filter(|r| r.result.plan.rules == rules)
            .collect()
    };
    let (vfr, ifr) = (of(FlightRules::Vfr), of(FlightRules::Ifr));
    let points = |set: &[&AnalysisRun], rated: bool| -> Vec<Point> {
        set.iter()
            .filter(|r| r.rated == rated)
            .filter_map(|r| {
                Some(Point {
                    h_ft: r.h_ft(),
                    value: r.result.metrics.max_bank_deg?,
                    hazardous: r.hazardous(),
                })
            })
            .collect()
    };
    // Boundaries are fitted to pilot ratings only: an unmanned run's class comes from fixed
    // criteria (bank, roll control, height), so a boundary fitted to it would restate them.
    let mut boundaries = Vec::new();
    for (rules, set) in [(FlightRules::Vfr, &vfr), (FlightRules::Ifr, &ifr)] {
        for rated in [true] {
            let pts = points(set, rated);
            if pts.is_empty() {
                continue;
            }
            boundaries.push(SupportedBoundary {
                label: format!(
                    "{} {} runs",
                    rules.as_str().to_uppercase(),
                    if rated { "rated" } else { "unmanned" }
                ),
                rules,
                rated,
                fit: fit_boundary(&pts, lo, hi),
            });
        }
    }
    let drawn = |rules: FlightRules| -> Vec<Series> {
        let mut v = Vec::new();
        for b in boundaries.iter().filter(|b| b.rules == rules) {
            if let Some(f) = b.fit {
                let color = if b.rated {
                    Rgb::BLACK
                } else {
                    Rgb(0x20, 0x60, 0xc0)
                };
                v.push(boundary_series(
                    &format!("boundary, {}", b.label),
                    |h| f.at(h),
                    lo,
                    hi,
                    color,
                    LineStyle::Solid,
                ));
            }
        }
        if let Some(cb) = campaign_boundary {
            let h0 = cb.cfg.altitude_ft[0].min(lo);
            let h1 = cb.cfg.altitude_ft[cb.cfg.altitude_ft.len() - 1].max(hi);
            let xs: Vec<f64> = (0..=40).map(|i| h0 + (h1 - h0) * i as f64 / 40.0).collect();
            let ys: Vec<f64> = xs
                .iter()
                .map(|h| cb.allowed_bank_deg(h * FT_M, rules).unwrap_or(f64::NAN))
                .collect();
            let label = match rules {
                FlightRules::Vfr => "seed 001 boundary (fig. 7, values [E]; for comparison)",
                FlightRules::Ifr => {
                    "seed 001 VFR boundary x IFR scale (the seed's \"no greater than 50 %\")"
                }
            };
            v.push(
                Series::new(label, xs, ys)
                    .color(Rgb(0x99, 0x99, 0x99))
                    .style(LineStyle::Dashed)
                    .width(1.5),
            );
        }
        v
    };
    let mut figures = Vec::new();
    let mut add = |name: &str, caption: &str, plot: ScatterPlot| -> Result<()> {
        if plot.groups.iter().all(|g| g.points.is_empty()) {
            return Ok(());
        }
        figures.push(Figure {
            name: name.to_string(),
            caption: caption.to_string(),
            png: render(name, &plot)?,
        });
        Ok(())
    };
    if !vfr.is_empty() {
        add(
            "fig07_bank_vfr.png",
            "Figure 7: maximum bank angle against encounter altitude, all entry conditions, VFR; filled: hazardous",
            altitude_scatter(
                &vfr,
                bank,
                "Maximum bank angle, |φ|max (deg)",
                "Encounter hazard: maximum bank angle and altitude, VFR",
                drawn(FlightRules::Vfr),
            ),
        )?;
        let (angle, strength) = constant_sets(&vfr);
        if let Some((psi, theta)) = angle {
            let set: Vec<&AnalysisRun> = vfr
                .iter()
                .copied()
                .filter(|r| {
                    r.result.plan.encounter.is_some_and(|e| {
                        key_f(e.psi_wv_deg.abs()) == psi && key_f(e.theta_wv_deg) == theta
                    })
                })
                .collect();
            let mut p = altitude_scatter(
                &set,
                bank,
                "Maximum bank angle, |φ|max (deg)",
                &format!(
                    "Constant encounter angle |psi|/theta {}/{} deg, VFR",
                    psi as f64 / 10.0,
                    theta as f64 / 10.0
                ),
                drawn(FlightRules::Vfr),
            );
            p.groups = grouped(
                &set,
                strength_key,
                |r| Some(r.h_ft()),
                |r| r.result.metrics.max_bank_deg,
            );
            add(
                "fig08a_bank_constant_angle_vfr.png",
                "Figure 8(a): maximum bank angle against altitude at constant encounter angle, strengths apart, VFR",
                p,
            )?;
        }
        if let Some(g) = strength {
            let set: Vec<&AnalysisRun> = vfr
                .iter()
                .copied()
                .filter(|r| {
                    r.result
                        .plan
                        .encounter
                        .is_some_and(|e| key_f(e.gamma0_m2ps) == g)
                })
                .collect();
            let mut p = altitude_scatter(
                &set,
                bank,
                "Maximum bank angle, |φ|max (deg)",
                &format!("Constant vortex strength {:.1} m^2/s, VFR", g as f64 / 10.0),
                drawn(FlightRules::Vfr),
            );
            p.groups = grouped(
                &set,
                angle_key,
                |r| Some(r.h_ft()),
                |r| r.result.metrics.max_bank_deg,
            );
            add(
                "fig08b_bank_constant_strength_vfr.png",
                "Figure 8(b): maximum bank angle against altitude at constant vortex strength, entry angles apart, VFR",
                p,
            )?;
        }
        add(
            "fig09_roll_rate_vfr.png",
            "Figure 9: maximum roll rate against encounter altitude, VFR",
            altitude_scatter(
                &vfr,
                roll_rate,
                "Maximum roll rate, |p|max (deg/s)",
                "Encounter hazard: maximum roll rate and altitude, VFR",
                vec![],
            ),
        )?;
        add(
            "fig10_roll_accel_vfr.png",
            "Figure 10: maximum roll acceleration due to the vortex against encounter altitude, VFR",
            altitude_scatter(
                &vfr,
                roll_accel,
                "Maximum vortex roll acceleration (deg/s²)",
                "Encounter hazard: vortex roll acceleration and altitude, VFR",
                vec![],
            ),
        )?;
        let xa = |r: &AnalysisRun| r.result.metrics.max_wake_roll_accel_dps2;
        let yb = |r: &AnalysisRun| r.result.metrics.max_bank_deg;
        let fig11 = |title: &str, groups: Vec<ScatterGroup>| ScatterPlot {
            canvas: Canvas::new(900, 620).title(title),
            x_axis: Axis::new("Maximum vortex roll acceleration (deg/s²)"),
            y_axis: Axis::new("Maximum bank angle, |φ|max (deg)"),
            groups,
            boundaries: vec![],
            filled_label: "Hazardous".into(),
            hollow_label: "Not hazardous".into(),
            legend: LegendPosition::Auto,
        };
        if let Some(g) = strength {
            let set: Vec<&AnalysisRun> = vfr
                .iter()
                .copied()
                .filter(|r| {
                    r.result
                        .plan
                        .encounter
                        .is_some_and(|e| key_f(e.gamma0_m2ps) == g)
                })
                .collect();
            add(
                "fig11a_bank_vs_accel_constant_strength.png",
                "Figure 11(a): maximum bank angle against vortex roll acceleration at constant vortex strength",
                fig11(
                    &format!("Constant vortex strength {:.1} m^2/s", g as f64 / 10.0),
                    grouped(&set, angle_key, xa, yb),
                ),
            )?;
        }
        if let Some((psi, theta)) = angle {
            let set: Vec<&AnalysisRun> = vfr
                .iter()
                .copied()
                .filter(|r| {
                    r.result.plan.encounter.is_some_and(|e| {
                        key_f(e.psi_wv_deg.abs()) == psi && key_f(e.theta_wv_deg) == theta
                    })
                })
                .collect();
            add(
                "fig11b_bank_vs_accel_constant_angle.png",
                "Figure 11(b): maximum bank angle against vortex roll acceleration at constant encounter angle",
                fig11(
                    &format!(
                        "Constant encounter angle |psi|/theta {}/{} deg",
                        psi as f64 / 10.0,
                        theta as f64 / 10.0
                    ),
                    grouped(&set, strength_key, xa, yb),
                ),
            )?;
            let p = altitude_scatter(
                &set,
                roll_accel,
                "Maximum vortex roll acceleration (deg/s²)",
                &format!(
                    "Encounter hazard: altitude and vortex roll acceleration at |psi|/theta {}/{} deg, VFR",
                    psi as f64 / 10.0,
                    theta as f64 / 10.0
                ),
                vec![],
            );
            add(
                "fig12_roll_accel_constant_angle_vfr.png",
                "Figure 12: encounter hazard against altitude and vortex roll acceleration at constant encounter angle, VFR",
                p,
            )?;
        }
    }
    if !ifr.is_empty() {
        add(
            "fig13_bank_ifr.png",
            "Figure 13: maximum bank angle against encounter altitude, all entry conditions, IFR",
            altitude_scatter(
                &ifr,
                bank,
                "Maximum bank angle, |φ|max (deg)",
                "Encounter hazard: maximum bank angle and altitude, IFR",
                drawn(FlightRules::Ifr),
            ),
        )?;
    }
    for (rules, set) in [(FlightRules::Vfr, &vfr), (FlightRules::Ifr, &ifr)] {
        let unmanned: Vec<&AnalysisRun> = set.iter().copied().filter(|r| !r.rated).collect();
        if unmanned.is_empty() {
            continue;
        }
        let r = rules.as_str();
        let ru = r.to_uppercase();
        for (metric, file, y_label, what) in UNMANNED_METRICS {
            let mut lines = Vec::new();
            if *metric == Some(CriterionMetric::MaxBankDeg) {
                lines = drawn(rules)
                    .into_iter()
                    .filter(|s| s.name.starts_with("seed"))
                    .collect();
            }
            if let (Some(m), Some(a)) = (metric, assessment) {
                for c in a.criteria.criteria.iter().filter(|c| c.metric == *m) {
                    if let Some(t) = c.at_least.or(c.at_most) {
                        lines.push(
                            Series::new(
                                format!("criterion: {}", c.name),
                                vec![0.0, 600.0],
                                vec![t, t],
                            )
                            .color(Rgb(0xc0, 0x30, 0x30))
                            .style(LineStyle::Dashed)
                            .width(1.5),
                        );
                    }
                }
            }
            let getter = UNMANNED_GETTERS[UNMANNED_METRICS
                .iter()
                .position(|x| x.1 == *file)
                .unwrap_or(0)];
            add(
                &format!("{file}_{r}.png"),
                &format!(
                    "Unmanned runs, {ru}: {what} against encounter altitude; filled: hazardous by the campaign's criteria"
                ),
                altitude_scatter(
                    &unmanned,
                    getter,
                    y_label,
                    &format!("Pilot model: {what} and altitude, {ru}"),
                    lines,
                ),
            )?;
        }
    }
    for h in histories {
        figures.push(Figure {
            name: h.name.clone(),
            caption: format!("Time history (seed 001 figure 6 style): {}", h.label),
            png: time_history_png(h)?,
        });
    }
    let markdown = report_markdown(runs, &enc, &boundaries, assessment, &figures);
    Ok(Report {
        markdown,
        figures,
        boundaries,
    })
}

fn report_markdown(
    runs: &[AnalysisRun],
    enc: &[&AnalysisRun],
    boundaries: &[SupportedBoundary],
    assessment: Option<&HazardAssessment>,
    figures: &[Figure],
) -> String {
    let cb = assessment.map(|a| &a.seed_boundary);
    let mut s = String::new();
    let _ = writeln!(s, "# Wake-vortex encounter hazard analysis\n");
    let rated = runs.iter().filter(|r| r.rated).count();
    let not_met = runs
        .iter()
        .filter(|r| r.result.plan.encounter.is_some() && !r.result.metrics.vortex_met)
        .count();
    let _ = writeln!(
        s,
        "{} runs ({} with an encounter that met its vortex, {} planned encounters whose vortex was never felt and that are left out of every figure, fit and count), {} rated by pilots (question 3 of the seed 001 Appendix B questionnaire), {} unmanned (pilot model, classified by the campaign's criteria, below).\n",
        runs.len(),
        enc.len(),
        not_met,
        rated,
        runs.len() - rated
    );
    let _ = writeln!(s, "## Hazard boundaries the data support\n");
    let _ = writeln!(
        s,
        "The highest straight line in (encounter altitude, maximum bank angle) between 200 and 500 ft with no hazardous run below it (see `docs/research.md`).\n"
    );
    for b in boundaries {
        let _ = writeln!(s, "- {}", b.describe());
    }
    if let Some(a) = assessment {
        let unmanned: Vec<&&AnalysisRun> = enc.iter().filter(|r| !r.rated).collect();
        let _ = writeln!(s, "\n## How unmanned runs are classified\n");
        let _ = writeln!(
            s,
            "A pilot-model run has no opinion. It is hazardous when it meets any of these criteria (the campaign file's `[hazard_criteria]`), each independent of this campaign's results and named with its source; flight rules and height do not enter. No boundary is fitted to unmanned runs.\n"
        );
        let _ = writeln!(
            s,
            "| criterion | rule | source | unmanned runs meeting it |"
        );
        let _ = writeln!(s, "|---|---|---|---|");
        if !a.criteria.outcomes.is_empty() {
            let names: Vec<&str> = a.criteria.outcomes.iter().map(|o| o.as_str()).collect();
            let n = unmanned
                .iter()
                .filter(|r| a.criteria.outcomes.contains(&r.result.outcome))
                .count();
            let _ = writeln!(
                s,
                "| outcome | outcome is {} | {} | {} |",
                names.join(" or "),
                a.criteria.outcomes_source,
                n
            );
        }
        for c in &a.criteria.criteria {
            let n = unmanned
                .iter()
                .filter(|r| c.triggered(&r.result.metrics))
                .count();
            let _ = writeln!(s, "| {} | `{}` | {} | {} |", c.name, c.rule(), c.source, n);
        }
        let _ = writeln!(
            s,
            "\nTheir objective metrics (maximum bank, roll rate, roll control ratio, height lost, lowest height, time to wings level: from the first contact until |bank| stays within the end rules' settle band, `[timing] settle_bank_deg`) are plotted against encounter altitude below, with each criterion's threshold dashed red."
        );
    }
    if let Some(cb) = cb {
        let pairs: Vec<String> = cb
            .cfg
            .altitude_ft
            .iter()
            .zip(&cb.cfg.max_bank_deg)
            .map(|(h, b)| format!("{b} deg at {h} ft"))
            .collect();
        let _ = writeln!(
            s,
            "\n**Seed 001's boundary** (from its pilots' ratings, figure 7; the figure's numbers are not in the seed's text, so the campaign file's values are estimates of its shape): VFR {}, below {} ft every encounter hazardous, IFR x {}. It is drawn grey dashed on the maximum-bank figures for comparison and classifies nothing.",
            pairs.join(", "),
            cb.cfg.altitude_ft[0],
            cb.cfg.ifr_scale
        );
        let _ = writeln!(
            s,
            "\n**IFR.** Seed 001's IFR result is perceptual: almost every IFR encounter was rated hazardous and \"disorientation was the primary cause\"; the smallest IFR maximum bank at each altitude was about half the VFR boundary. The pilot model flies IFR with a longer delay and lower loop crossovers (`[ifr]` in the pilot file: `delay_add_s`, `crossover_scale`), reading the same attitude, rates and ILS deviations as in VFR. It has no visual scene, no vestibular or spatial-orientation model and no startle, so it cannot be disoriented: its IFR runs show only what a slower, looser loop does to the upset, and they are classified by the same criteria as VFR. The IFR factor {} drawn on the IFR figure is the seed's statement, imposed for comparison, not a finding of these runs.",
            cb.cfg.ifr_scale
        );
    }
    let vfr_rated = boundaries
        .iter()
        .find(|b| b.rated && b.rules == FlightRules::Vfr)
        .and_then(|b| b.fit);
    let ifr_rated: Vec<&AnalysisRun> = enc
        .iter()
        .copied()
        .filter(|r| r.rated && r.result.plan.rules == FlightRules::Ifr)
        .collect();
    if let Some(f) = vfr_rated
        && !ifr_rated.is_empty()
    {
        // Seed 001: the smallest IFR max bank at each altitude was about half the VFR boundary.
        let ratios: Vec<f64> = ifr_rated
            .iter()
            .filter(|r| {
                r.result.plan.nominal_height_ft >= 200.0 && r.result.plan.nominal_height_ft <= 500.0
            })
            .filter_map(|r| Some(r.result.metrics.max_bank_deg? / f.at(r.h_ft())))
            .collect();
        if let Some(min) = ratios.iter().copied().reduce(f64::min) {
            let _ = writeln!(
                s,
                "- Smallest IFR maximum bank relative to the VFR rated boundary: {min:.2} (seed 001: about 0.5)."
            );
        }
    }
    let _ = writeln!(s, "\n## Runs by altitude (encounter runs)\n");
    let _ = writeln!(
        s,
        "| rules | nominal altitude (ft) | runs | hazardous | smallest hazardous max bank (deg) | largest non-hazardous max bank (deg) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let mut keys: Vec<(FlightRules, i64)> = enc
        .iter()
        .map(|r| (r.result.plan.rules, key_f(r.result.plan.nominal_height_ft)))
        .collect();
    keys.sort();
    keys.dedup();
    for (rules, h) in keys {
        let set: Vec<&&AnalysisRun> = enc
            .iter()
            .filter(|r| r.result.plan.rules == rules && key_f(r.result.plan.nominal_height_ft) == h)
            .collect();
        let hz: Vec<f64> = set
            .iter()
            .filter(|r| r.hazardous())
            .filter_map(|r| r.result.metrics.max_bank_deg)
            .collect();
        let nh: Vec<f64> = set
            .iter()
            .filter(|r| !r.hazardous())
            .filter_map(|r| r.result.metrics.max_bank_deg)
            .collect();
        let fmt = |v: Option<f64>| v.map(|x| format!("{x:.1}")).unwrap_or_else(|| "-".into());
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            rules.as_str().to_uppercase(),
            h as f64 / 10.0,
            set.len(),
            hz.len(),
            fmt(hz.iter().copied().reduce(f64::min)),
            fmt(nh.iter().copied().reduce(f64::max))
        );
    }
    let _ = writeln!(s, "\n## Outcomes\n");
    let _ = writeln!(s, "| outcome | runs | hazardous |");
    let _ = writeln!(s, "|---|---|---|");
    for o in Outcome::ALL {
        let set: Vec<&AnalysisRun> = runs.iter().filter(|r| r.result.outcome == o).collect();
        if !set.is_empty() {
            let _ = writeln!(
                s,
                "| {} | {} | {} |",
                o.as_str(),
                set.len(),
                set.iter().filter(|r| r.hazardous()).count()
            );
        }
    }
    let _ = writeln!(s, "\n## Figures\n");
    for f in figures {
        let _ = writeln!(s, "### {}\n\n![{}]({})\n", f.caption, f.caption, f.name);
    }
    s
}

/// Where a directory's runs came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DirKind {
    /// `wakesim sweep` / `merge` output: unmanned runs in `results.csv`.
    Sweep,
    /// `wakesim campaign fly` output: rated runs in `runs/*/result.json`.
    Session,
}

/// The runs of a directory and what is needed to draw their time histories.
pub struct LoadedDir {
    pub dir: std::path::PathBuf,
    pub kind: DirKind,
    pub setup: crate::runner::RunSetup,
    pub runs: Vec<AnalysisRun>,
    /// Session runs left out: answered by a script (`answered_by = "script"`), or answered for
    /// a pilot-model run in a session of before the pilot model stopped being asked. Their
    /// answers are not a pilot's rating, so no figure, fit or count uses them.
    pub not_rated_by_pilot: Vec<u64>,
}

impl LoadedDir {
    /// A line for the report about the runs left out, if any.
    pub fn left_out_note(&self) -> Option<String> {
        if self.not_rated_by_pilot.is_empty() {
            return None;
        }
        let list: Vec<String> = self.not_rated_by_pilot.iter().map(u64::to_string).collect();
        Some(format!(
            "{}: {} runs left out, their answers not a pilot's rating (answered by script, or a pilot-model run): run index {}",
            self.dir.display(),
            list.len(),
            list.join(", ")
        ))
    }
}

/// Read a sweep or session directory (the kind is told by its files).
pub fn load_dir(dir: &std::path::Path) -> Result<LoadedDir> {
    use crate::session::{PROGRESS_FILE, rated_runs};
    use crate::sweep::{
        RESULTS_FILE, read_manifest, refuse_if_locked, require_complete, setup_from_dir,
        verified_rows,
    };
    let setup = setup_from_dir(dir)?;
    if dir.join(RESULTS_FILE).exists() {
        // A sweep still writing, or one that stopped short, would give figures and fits of
        // part of the matrix, biased towards the runs that finish first.
        refuse_if_locked(dir)?;
        let m = read_manifest(dir)?;
        let p = dir.join(RESULTS_FILE);
        let text = std::fs::read_to_string(&p).map_err(|e| CampaignError::io(&p, e))?;
        let parsed = verified_rows(&setup, &text, &p.display().to_string(), m.shard, true)?;
        require_complete(dir, &setup, m.shard, &parsed.rows)?;
        let runs = parsed
            .rows
            .into_iter()
            .map(|r| AnalysisRun {
                source: "pilot model".into(),
                result: r.result,
                rated: false,
            })
            .collect();
        Ok(LoadedDir {
            dir: dir.to_path_buf(),
            kind: DirKind::Sweep,
            setup,
            runs,
            not_rated_by_pilot: Vec::new(),
        })
    } else if dir.join(PROGRESS_FILE).exists() {
        // Only a pilot's ratings are ratings. A pilot-model run is an unmanned run (classified
        // by the campaign's criteria, as in a sweep). Answers from a script are neither: their
        // hazard came from the script, so the run is left out of every figure, fit and count.
        let mut runs = Vec::new();
        let mut not_rated_by_pilot = Vec::new();
        for r in rated_runs(dir)? {
            match &r.answers {
                None => runs.push(AnalysisRun {
                    source: "pilot model".into(),
                    result: r.result,
                    rated: false,
                }),
                Some(a) if r.is_pilot_rating() => runs.push(AnalysisRun {
                    source: format!("pilot {}", a.pilot),
                    result: r.result,
                    rated: true,
                }),
                Some(_) => not_rated_by_pilot.push(r.result.plan.index),
            }
        }
        Ok(LoadedDir {
            dir: dir.to_path_buf(),
            kind: DirKind::Session,
            setup,
            runs,
            not_rated_by_pilot,
        })
    } else {
        Err(CampaignError::Mismatch(format!(
            "{}: neither a sweep (results.csv) nor a campaign session (progress.json)",
            dir.display()
        )))
    }
}

impl LoadedDir {
    /// The time history of run `index`: the recorded one of a session, or a sweep run flown
    /// again (runs are deterministic, so it is the run that gave the row).
    pub fn history(&self, index: u64) -> Result<Option<History>> {
        let Some(run) = self.runs.iter().find(|r| r.result.plan.index == index) else {
            return Ok(None);
        };
        let e = run.result.plan.encounter;
        let title = format!(
            "{}: run {} ({}), seed {}",
            self.setup.campaign.name, index, run.source, run.result.plan.seed
        );
        let subtitle = format!(
            "{}, {:.0} ft, {}, {} turbulence; max bank {}, {}",
            e.map(|e| format!(
                "Γ0 {:.1} m²/s, ψ/θ {:+}/{:+} deg, {} vortex",
                e.gamma0_m2ps,
                e.psi_wv_deg,
                e.theta_wv_deg,
                crate::config::vortex_str(e.vortex)
            ))
            .unwrap_or_else(|| "no encounter".into()),
            run.h_ft(),
            run.result.plan.rules.as_str().to_uppercase(),
            format!("{:?}", run.result.plan.turbulence).to_lowercase(),
            run.result
                .metrics
                .max_bank_deg
                .map(|b| format!("{b:.1} deg"))
                .unwrap_or_else(|| "- (vortex not met)".into()),
            if run.hazardous() {
                "hazardous"
            } else {
                "not hazardous"
            }
        );
        let label = format!("{title}: {subtitle}");
        let stem = self
            .dir
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let name = format!("fig06_{stem}_run{index:05}.png");
        let text = match self.kind {
            DirKind::Session => {
                let p = self
                    .dir
                    .join(crate::session::RUNS_DIR)
                    .join(format!("run-{index:05}"))
                    .join("timeseries.csv");
                std::fs::read_to_string(&p).map_err(|e| CampaignError::io(&p, e))?
            }
            DirKind::Sweep => {
                let plan = self.setup.plan(index).copied().ok_or_else(|| {
                    CampaignError::Mismatch(format!("run {index} is not in the campaign"))
                })?;
                let mut rec = crate::runner::Recording::new(4);
                let again = crate::runner::fly_unmanned(&self.setup, &plan, Some(&mut rec))?;
                if again != run.result {
                    return Err(CampaignError::Mismatch(format!(
                        "{}: run {index} flown again does not give its row: the results were made by another version",
                        self.dir.display()
                    )));
                }
                rec.timeseries_csv
            }
        };
        Ok(Some(History {
            name,
            label,
            title,
            subtitle,
            timeseries_csv: text,
        }))
    }

    /// Runs worth a time history: the smallest hazardous upset and the largest non-hazardous
    /// one between 200 and 500 ft (VFR, the two sides of the boundary), and the largest upset.
    pub fn default_histories(&self) -> Vec<u64> {
        let (lo, hi) = BOUNDARY_RANGE_FT;
        let vfr: Vec<&AnalysisRun> = self
            .runs
            .iter()
            .filter(|r| {
                r.result.plan.encounter.is_some()
                    && r.result.metrics.vortex_met
                    && r.result.plan.rules == FlightRules::Vfr
                    && r.h_ft() >= lo
                    && r.h_ft() <= hi
            })
            .collect();
        let by_bank =
            |a: &&&AnalysisRun, b: &&&AnalysisRun| bank_or_min(a).total_cmp(&bank_or_min(b));
        let mut out = Vec::new();
        if let Some(r) = vfr.iter().filter(|r| r.hazardous()).min_by(by_bank) {
            out.push(r.result.plan.index);
        }
        if let Some(r) = vfr.iter().filter(|r| !r.hazardous()).max_by(by_bank) {
            out.push(r.result.plan.index);
        }
        if let Some(r) = self
            .runs
            .iter()
            .filter(|r| r.result.plan.encounter.is_some())
            .filter(|r| r.result.metrics.max_bank_deg.is_some())
            .max_by(|a, b| bank_or_min(a).total_cmp(&bank_or_min(b)))
        {
            out.push(r.result.plan.index);
        }
        out.dedup();
        let mut seen = Vec::new();
        out.retain(|i| {
            if seen.contains(i) {
                false
            } else {
                seen.push(*i);
                true
            }
        });
        out
    }
}
