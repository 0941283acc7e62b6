//! `wakesim plot RUN_DIR --out FILE.png`: time histories of a recorded run in the style of the
//! seeds' figure 6 (bank, rates, angles of attack and sideslip true and indicated, the control
//! surfaces, load factors, wake rolling moment, height), so a run can be looked at without
//! other tools. `--air-data` plots the air data system instead, as seed 000 figure 6c does: the
//! 6-DOF (true) alpha, beta, static and dynamic pressure beside the computed (indicated) ones,
//! with the vanes' bare point samples. Both name the scenario, its seed and the condition
//! flown, and mark the first wake contact (the first recorded row with a wake load).

use crate::configs::read_text;
use crate::motion_cmd::write_atomic;
use crate::timeseries::{Timeseries, TimeseriesRows};
use anyhow::{Context, Result, bail};
use std::path::Path;

/// The columns the time-history figure draws (read from the recording, nothing else is kept).
const TIME_HISTORY_COLUMNS: &[&str] = &[
    "phi_rad",
    "p_radps",
    "q_radps",
    "r_radps",
    "alpha_rad",
    "alpha_ind_rad",
    "beta_rad",
    "beta_ind_rad",
    "elevator_rad",
    "aileron_rad",
    "rudder_rad",
    "nz_g",
    "ny_g",
    "wake_cl",
    "h_m",
];

/// The columns the air-data figure draws.
const AIR_DATA_COLUMNS: &[&str] = &[
    "alpha_rad",
    "alpha_ind_rad",
    "alpha_point_rad",
    "beta_rad",
    "beta_ind_rad",
    "beta_point_rad",
    "p_static_pa",
    "p_static_ind_pa",
    "qbar_pa",
    "qbar_ind_pa",
    "vane_source",
    "vane_isolated",
];

pub fn plot_run(
    run_dir: &Path,
    out: &Path,
    from_s: Option<f64>,
    to_s: Option<f64>,
    air_data: bool,
) -> Result<()> {
    let path = run_dir.join("timeseries.csv");
    for (opt, v) in [("--from-s", from_s), ("--to-s", to_s)] {
        if let Some(v) = v.filter(|v| !v.is_finite()) {
            bail!("{opt} {v}: expected a time within the recording");
        }
    }
    // Streamed: only the drawn columns of the rows in the window are kept, so a recording of
    // any length plots in little memory.
    let keep = if air_data {
        AIR_DATA_COLUMNS
    } else {
        TIME_HISTORY_COLUMNS
    };
    let ts = Timeseries::collect(
        TimeseriesRows::open(&path)?,
        Some(keep),
        (
            from_s.unwrap_or(f64::NEG_INFINITY),
            to_s.unwrap_or(f64::INFINITY),
        ),
    )?;
    let col = |name: &str| -> Result<Vec<f64>> {
        let k = ts
            .names
            .iter()
            .position(|n| n == name)
            .with_context(|| format!("{}: no column `{name}`", path.display()))?;
        Ok(ts.rows.iter().map(|r| r[k]).collect())
    };
    let t = col("t_s")?;
    let (start, end) = ts.span_s;
    for (opt, v) in [("--from-s", from_s), ("--to-s", to_s)] {
        if let Some(v) = v.filter(|v| !(v.is_finite() && *v >= start && *v <= end)) {
            bail!("{opt} {v}: expected a time within the recording, {start} to {end} s");
        }
    }
    let (lo, hi) = (from_s.unwrap_or(start), to_s.unwrap_or(end));
    if lo >= hi {
        bail!("--from-s {lo} is not before --to-s {hi}: expected a window of positive length");
    }
    let keep: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= lo && t[i] <= hi).collect();
    if keep.len() < 2 {
        bail!("fewer than two samples between {lo} s and {hi} s");
    }
    let pick =
        |v: Vec<f64>, scale: f64| -> Vec<f64> { keep.iter().map(|&i| v[i] * scale).collect() };
    let x = pick(t.clone(), 1.0);
    let deg = 180.0 / std::f64::consts::PI;
    let series = |name: &str, col_name: &str, scale: f64| -> Result<plot::Series> {
        Ok(plot::Series::new(
            name,
            x.clone(),
            pick(col(col_name)?, scale),
        ))
    };
    let kpa = 1e-3;
    let out_side = plot::LegendPosition::Outside;
    let (panels, what) = if air_data {
        (
            vec![
                plot::Panel::new(
                    plot::Axis::new("α (deg)"),
                    vec![
                        series("α 6-DOF", "alpha_rad", deg)?,
                        series("α ADS", "alpha_ind_rad", deg)?,
                        series("α point samples", "alpha_point_rad", deg)?,
                    ],
                )
                .legend(out_side),
                plot::Panel::new(
                    plot::Axis::new("β (deg)"),
                    vec![
                        series("β 6-DOF", "beta_rad", deg)?,
                        series("β ADS", "beta_ind_rad", deg)?,
                        series("β point samples", "beta_point_rad", deg)?,
                    ],
                )
                .legend(out_side),
                plot::Panel::new(
                    plot::Axis::new("static pressure (kPa)"),
                    vec![
                        series("p 6-DOF", "p_static_pa", kpa)?,
                        series("p ADS", "p_static_ind_pa", kpa)?,
                    ],
                )
                .legend(out_side),
                plot::Panel::new(
                    plot::Axis::new("dynamic pressure (kPa)"),
                    vec![
                        series("q 6-DOF", "qbar_pa", kpa)?,
                        series("q ADS", "qbar_ind_pa", kpa)?,
                    ],
                )
                .legend(out_side),
                plot::Panel::new(
                    plot::Axis::new("vane source"),
                    vec![
                        series("0 both, 1 left, 2 right, 3 reference", "vane_source", 1.0)?,
                        series("isolated (1 left, 2 right)", "vane_isolated", 1.0)?,
                    ],
                )
                // Long labels: inside, where the steps leave a corner free.
                .legend(plot::LegendPosition::Auto),
            ],
            "Air data (6-DOF and ADS computed)",
        )
    } else {
        (time_history_panels(&series)?, "Time histories")
    };
    // The title names the scenario and its seed, the subtitle the condition flown; a run
    // directory without its scenario.toml is named by its path.
    let sc_path = run_dir.join("scenario.toml");
    let (title, subtitle) = if sc_path.is_file() {
        let sc = sim::Scenario::from_toml(&read_text(&sc_path)?, &sc_path.display().to_string())?;
        (
            format!("{what}: {}, seed {}", sc.name, sc.sim.seed),
            sc.condition(),
        )
    } else {
        (format!("{what}: {}", run_dir.display()), String::new())
    };
    // The first wake contact (of the whole recording), when it falls in the plotted window.
    let start_s = start;
    let x_marks = ts
        .first_wake_s
        .filter(|t| x.first().is_some_and(|a| t >= a) && x.last().is_some_and(|b| t <= b))
        .map(|t| {
            // An untruncated far field acts from the first tick: say so rather than call the
            // start a contact.
            let label = if t <= start_s {
                format!("wake loads from the start, {t:.2} s")
            } else {
                format!("first wake contact, {t:.2} s")
            };
            vec![plot::XMark::new(t, label)]
        })
        .unwrap_or_default();
    let height = if air_data { 1200 } else { 1500 };
    let fig = plot::StackedPlot {
        canvas: plot::Canvas::new(1000, height)
            .title(title)
            .subtitle(subtitle),
        x_axis: plot::Axis::new("time (s)").margin_pct(0.0),
        panels,
        x_marks,
    };
    let png = fig.render().context("plot")?.png;
    write_atomic(out, &png)?;
    outln!("wrote {}", out.display());
    Ok(())
}

/// The seed's figure 6 time histories, with the control surfaces.
fn time_history_panels(
    series: &dyn Fn(&str, &str, f64) -> Result<plot::Series>,
) -> Result<Vec<plot::Panel>> {
    let deg = 180.0 / std::f64::consts::PI;
    let panel = |label: &str, s: Vec<plot::Series>| {
        plot::Panel::new(plot::Axis::new(label), s).legend(plot::LegendPosition::Outside)
    };
    Ok(vec![
        panel("bank φ (deg)", vec![series("φ", "phi_rad", deg)?]),
        panel(
            "rates (deg/s)",
            vec![
                series("p", "p_radps", deg)?,
                series("q", "q_radps", deg)?,
                series("r", "r_radps", deg)?,
            ],
        ),
        panel(
            "α (deg)",
            vec![
                series("α true", "alpha_rad", deg)?,
                series("α indicated", "alpha_ind_rad", deg)?,
            ],
        ),
        panel(
            "β (deg)",
            vec![
                series("β true", "beta_rad", deg)?,
                series("β indicated", "beta_ind_rad", deg)?,
            ],
        ),
        panel(
            "surfaces (deg)",
            vec![
                series("δe elevator", "elevator_rad", deg)?,
                series("δa aileron", "aileron_rad", deg)?,
                series("δr rudder", "rudder_rad", deg)?,
            ],
        ),
        panel(
            "load factor (g)",
            vec![series("nz", "nz_g", 1.0)?, series("ny", "ny_g", 1.0)?],
        ),
        panel("wake Cl", vec![series("induced Cl", "wake_cl", 1.0)?]),
        panel("height (m)", vec![series("h", "h_m", 1.0)?]),
    ])
}
