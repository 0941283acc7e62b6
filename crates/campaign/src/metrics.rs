//! Encounter metrics of a run: the seed 001 correlation parameters (maximum bank angle, roll
//! rate and vortex-induced roll acceleration, against encounter altitude), the roll-control ratio
//! of the flight tests, height loss and the lowest height.
//!
//! The definitions live once, in `sim::metrics::EncounterMetrics`, accumulated by `Sim::step`.
//! Unmanned runs read them from the simulation; piloted runs, flown elsewhere, get the same
//! accumulator replayed over their recorded `timeseries.csv`.

use crate::error::{CampaignError, Result};
use serde::{Deserialize, Serialize};
use sim::metrics::{EncounterMetrics, MetricInputs};
use sim::{Scenario, Sim, ils};

/// The metrics of one run. A quantity of the vortex is None when the vortex was never felt
/// (`vortex_met` false): such a run says nothing about the upset, and is left out of every fit
/// and count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Height of the c.g. where it passed closest to the chosen core, m.
    pub encounter_h_m: Option<f64>,
    /// The wake acted on the airframe at some tick of the run.
    pub vortex_met: bool,
    /// Largest |bank| after the vortex was first felt, recovery included, deg.
    pub max_bank_deg: Option<f64>,
    /// Largest |roll rate| after the vortex was first felt, deg/s.
    pub max_roll_rate_dps: Option<f64>,
    /// Largest roll acceleration of the vortex moments alone, deg/s^2.
    pub max_wake_roll_accel_dps2: Option<f64>,
    /// Largest induced rolling-moment coefficient over the full-aileron one.
    pub roll_control_ratio: Option<f64>,
    /// Largest drop below the glide path after the vortex was first felt, m.
    pub alt_loss_m: Option<f64>,
    /// Lowest c.g. height of the run, m (None for a run of no ticks).
    pub min_h_m: Option<f64>,
    /// From the first wake contact until |bank| is back within the campaign's wings-level band
    /// (`[timing] settle_bank_deg`, the band the end rules call "the upset is over") for the
    /// rest of the run, s; 0 when it never left it; None when the vortex was never felt or the
    /// run ended outside the band.
    #[serde(default)]
    pub time_to_wings_level_s: Option<f64>,
}

impl Metrics {
    pub fn from_sim(m: &EncounterMetrics) -> Metrics {
        let felt = m.first_wake_t_s.is_some();
        Metrics {
            encounter_h_m: m.encounter_h_m,
            vortex_met: felt,
            max_bank_deg: felt.then_some(m.max_bank_deg),
            max_roll_rate_dps: felt.then_some(m.max_roll_rate_dps),
            max_wake_roll_accel_dps2: felt.then_some(m.max_wake_roll_accel_dps2),
            roll_control_ratio: felt.then_some(m.roll_control_ratio),
            alt_loss_m: felt.then_some(m.alt_loss_m),
            min_h_m: m.min_h_m.is_finite().then_some(m.min_h_m),
            time_to_wings_level_s: if felt { m.time_to_wings_level_s } else { None },
        }
    }
}

/// The metrics of a recorded run, from its resolved `scenario.toml` and `timeseries.csv`: the
/// simulation's own accumulator fed from the recorded columns. A decimated time series gives
/// the extremes of the rows it kept.
pub fn metrics_from_timeseries(
    scenario: &Scenario,
    timeseries_csv: &str,
    origin: &str,
) -> Result<Metrics> {
    let mut sim = Sim::new(scenario.clone())?;
    let mut lines = timeseries_csv.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        return Err(CampaignError::row(origin, 1, "header", "the file is empty"));
    };
    let names: Vec<&str> = header.split(',').collect();
    let col = |name: &str| {
        names.iter().position(|n| *n == name).ok_or_else(|| {
            CampaignError::row(
                origin,
                1,
                name,
                "column missing (record the run with this version)",
            )
        })
    };
    let idx = [
        col("t_s")?,
        col("h_m")?,
        col("along_runway_m")?,
        col("core_dist_m")?,
        col("phi_rad")?,
        col("p_radps")?,
        col("wake_l_n_m")?,
        col("wake_m_n_m")?,
        col("wake_n_n_m")?,
        col("wake_fx_n")?,
        col("wake_fy_n")?,
        col("wake_fz_n")?,
        col("wake_cl")?,
        col("flaps_deg")?,
    ];
    let mut acc =
        EncounterMetrics::with_wings_level_band(scenario.metrics.map(|m| m.wings_level_bank_deg));
    let inertia_inv = sim.params.inertia_inv;
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != names.len() {
            return Err(CampaignError::row(
                origin,
                i + 1,
                "row",
                format!(
                    "{} fields where the header has {}",
                    fields.len(),
                    names.len()
                ),
            ));
        }
        let mut v = [0.0; 14];
        for (k, &j) in idx.iter().enumerate() {
            v[k] = sim::record::parse_cell(fields[j]).ok_or_else(|| {
                CampaignError::row(
                    origin,
                    i + 1,
                    names[j],
                    format!("`{}` is not a number", fields[j]),
                )
            })?;
            // Only the distance to a core may be empty (no wake); an empty cell elsewhere is
            // a damaged file.
            if v[k].is_nan() && names[j] != "core_dist_m" {
                return Err(CampaignError::row(
                    origin,
                    i + 1,
                    names[j],
                    "empty: expected a number",
                ));
            }
        }
        let [
            t_s,
            h_m,
            along_m,
            core_m,
            phi,
            p,
            l,
            m,
            n,
            fx,
            fy,
            fz,
            wake_cl,
            flaps,
        ] = v;
        let moment = glam::DVec3::new(l, m, n);
        sim.aircraft.systems.flaps_deg = flaps;
        acc.add(&MetricInputs {
            t_s,
            h_m,
            below_path_m: ils::glidepath_height_m(&sim.scenario.runway, along_m) - h_m,
            // Empty without a wake (-1 in recordings from before empty cells).
            core_dist_m: if core_m.is_nan() || core_m < 0.0 {
                f64::INFINITY
            } else {
                core_m
            },
            wake_active: [l, m, n, fx, fy, fz].iter().any(|x| *x != 0.0),
            bank_deg: phi.to_degrees(),
            roll_rate_dps: p.to_degrees(),
            wake_roll_accel_dps2: (inertia_inv * moment).x.to_degrees(),
            wake_cl,
            aileron_max_cl: sim.aileron_max_cl(),
        });
    }
    Ok(Metrics::from_sim(&acc))
}
