//! `timeseries.csv`: one row per output tick, every column named with its unit. The column list
//! is defined once, here, as (name, accessor) pairs, so header and rows cannot drift apart.

use flight::Outputs;

/// Everything one tick reports: the aircraft's outputs plus what the scenario adds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    pub out: Outputs,
    pub gs_dev_dots: f64,
    pub loc_dev_dots: f64,
    /// Along-runway distance from the threshold, m (negative before it).
    pub along_runway_m: f64,
    pub right_of_centreline_m: f64,
    /// Induced rolling, pitching, yawing moment coefficients of the wake (body axes; S, b, c-bar).
    pub wake_coeffs: glam::DVec3,
    /// Distance of the c.g. from the chosen vortex core's axis, m (infinite without a wake).
    pub core_dist_m: f64,
    pub vortex_frozen: bool,
    pub turb_aileron_rad: f64,
    pub turb_elevator_rad: f64,
    /// Dryden gust at the c.g., NED, m/s.
    pub gust_ned_mps: glam::DVec3,
    /// The vortex pair's cores (left, right) and axis direction, NED, when a wake is placed:
    /// for the smoke-marked cores of the cockpit view.
    pub vortex_cores_ned_m: Option<[glam::DVec3; 2]>,
    pub vortex_axis_ned: glam::DVec3,
    /// The air data system's readings (indicated values).
    pub air_data: flight::airdata::AirDataOutput,
    /// The motion washout's output for this tick (None when the scenario has no washout data).
    pub motion: Option<washout::MotionOutput>,
}

type Col = (&'static str, fn(&Sample) -> f64);

/// A quantity that does not apply to a tick (the distance to a core, the cores themselves,
/// without a wake): an empty cell in `timeseries.csv`, a null in `timeseries.parquet`, NaN in
/// memory. Never a number that could be read as a value.
pub const NONE: f64 = f64::NAN;

fn b(x: bool) -> f64 {
    if x { 1.0 } else { 0.0 }
}

/// The columns that are non-zero exactly on the rows where the wake acts on the airframe.
pub const WAKE_LOAD_COLUMNS: [&str; 6] = [
    "wake_l_n_m",
    "wake_m_n_m",
    "wake_n_n_m",
    "wake_fx_n",
    "wake_fy_n",
    "wake_fz_n",
];

/// Time (`t_s`) of the first row of a recorded time series on which the wake acts on the
/// airframe (a wake load is non-zero: the tick the encounter metrics count from, as finely as
/// the output rate records it). `None` when it never does or a column is missing.
pub fn first_wake_contact_s<'a, S: AsRef<str>>(
    names: &[S],
    rows: impl IntoIterator<Item = &'a [f64]>,
) -> Option<f64> {
    let at = |n: &str| names.iter().position(|c| c.as_ref() == n);
    let t = at("t_s")?;
    let loads: Vec<usize> = WAKE_LOAD_COLUMNS
        .iter()
        .map(|n| at(n))
        .collect::<Option<_>>()?;
    rows.into_iter()
        .find(|r| {
            loads
                .iter()
                .any(|&k| r.get(k).is_some_and(|v| v.is_finite() && *v != 0.0))
        })
        .and_then(|r| r.get(t).copied())
}

/// The columns of `timeseries.csv`, in order.
pub const COLUMNS: &[Col] = &[
    ("t_s", |s| s.out.t_s),
    ("tick", |s| s.out.tick as f64),
    ("north_m", |s| s.out.pos_ned_m.x),
    ("east_m", |s| s.out.pos_ned_m.y),
    ("h_m", |s| s.out.h_m),
    ("along_runway_m", |s| s.along_runway_m),
    ("right_of_centreline_m", |s| s.right_of_centreline_m),
    ("vn_mps", |s| s.out.vel_ned_mps.x),
    ("ve_mps", |s| s.out.vel_ned_mps.y),
    ("vd_mps", |s| s.out.vel_ned_mps.z),
    ("phi_rad", |s| s.out.phi_rad),
    ("theta_rad", |s| s.out.theta_rad),
    ("psi_rad", |s| s.out.psi_rad),
    ("p_radps", |s| s.out.omega_body_radps.x),
    ("q_radps", |s| s.out.omega_body_radps.y),
    ("r_radps", |s| s.out.omega_body_radps.z),
    ("pdot_radps2", |s| s.out.omega_dot_body_radps2.x),
    ("qdot_radps2", |s| s.out.omega_dot_body_radps2.y),
    ("rdot_radps2", |s| s.out.omega_dot_body_radps2.z),
    ("alpha_rad", |s| s.out.alpha_rad),
    ("beta_rad", |s| s.out.beta_rad),
    ("tas_mps", |s| s.out.tas_mps),
    ("ias_kt", |s| s.out.ias_kt),
    ("mach", |s| s.out.mach),
    ("nz_g", |s| s.out.nz_g),
    ("ny_g", |s| s.out.ny_g),
    ("fx_pilot_mps2", |s| s.out.f_pilot_body_mps2.x),
    ("fy_pilot_mps2", |s| s.out.f_pilot_body_mps2.y),
    ("fz_pilot_mps2", |s| s.out.f_pilot_body_mps2.z),
    ("elevator_rad", |s| s.out.elevator_rad),
    ("aileron_rad", |s| s.out.aileron_rad),
    ("rudder_rad", |s| s.out.rudder_rad),
    ("stabilizer_rad", |s| s.out.stabilizer_rad),
    ("aileron_trim_rad", |s| s.out.aileron_trim_rad),
    ("spoilers", |s| s.out.spoilers),
    ("throttle_left", |s| s.out.throttle[0]),
    ("throttle_right", |s| s.out.throttle[1]),
    ("rpm_left_pct", |s| s.out.rpm_pct[0]),
    ("rpm_right_pct", |s| s.out.rpm_pct[1]),
    ("thrust_left_n", |s| s.out.thrust_n[0]),
    ("thrust_right_n", |s| s.out.thrust_n[1]),
    ("flaps_deg", |s| s.out.flaps_deg),
    ("gear_pos", |s| s.out.gear_pos),
    ("gear_down", |s| b(s.out.gear_pos >= 1.0)),
    ("yaw_damper_on", |s| b(s.out.yaw_damper_on)),
    ("cl", |s| s.out.diag.coeffs.cl),
    ("cd", |s| s.out.diag.coeffs.cd),
    ("gs_dev_dots", |s| s.gs_dev_dots),
    ("loc_dev_dots", |s| s.loc_dev_dots),
    ("wake_cl", |s| s.wake_coeffs.x),
    ("wake_cm", |s| s.wake_coeffs.y),
    ("wake_cn", |s| s.wake_coeffs.z),
    ("wake_l_n_m", |s| s.out.diag.wake.moment_body_nm.x),
    ("wake_m_n_m", |s| s.out.diag.wake.moment_body_nm.y),
    ("wake_n_n_m", |s| s.out.diag.wake.moment_body_nm.z),
    ("wake_fx_n", |s| s.out.diag.wake.force_body_n.x),
    ("wake_fy_n", |s| s.out.diag.wake.force_body_n.y),
    ("wake_fz_n", |s| s.out.diag.wake.force_body_n.z),
    ("core_dist_m", |s| {
        if s.core_dist_m.is_finite() {
            s.core_dist_m
        } else {
            NONE
        }
    }),
    ("vortex_frozen", |s| b(s.vortex_frozen)),
    ("turb_aileron_rad", |s| s.turb_aileron_rad),
    ("turb_elevator_rad", |s| s.turb_elevator_rad),
    ("alpha_ind_rad", |s| s.air_data.alpha_ind_rad),
    ("beta_ind_rad", |s| s.air_data.beta_ind_rad),
    ("ias_ind_kt", |s| s.air_data.ias_ind_kt),
    ("altitude_ind_m", |s| s.air_data.altitude_ind_m),
    ("vs_ind_mps", |s| s.air_data.vs_ind_mps),
    ("vane_left_rad", |s| s.air_data.left_vane.vane_angle_rad),
    ("vane_right_rad", |s| s.air_data.right_vane.vane_angle_rad),
    ("vane_mistrack", |s| b(s.air_data.mistrack)),
    ("vane_isolated", |s| match s.air_data.isolated_vane {
        None => 0.0,
        Some(flight::airdata::Vane::Left) => 1.0,
        Some(flight::airdata::Vane::Right) => 2.0,
    }),
    ("vane_source", |s| match s.air_data.source {
        flight::airdata::AngleSource::BothVanes => 0.0,
        flight::airdata::AngleSource::OneVane(flight::airdata::Vane::Left) => 1.0,
        flight::airdata::AngleSource::OneVane(flight::airdata::Vane::Right) => 2.0,
        flight::airdata::AngleSource::Reference => 3.0,
    }),
    ("alpha_point_rad", |s| s.air_data.alpha_point_rad),
    ("beta_point_rad", |s| s.air_data.beta_point_rad),
    ("alpha_ref_rad", |s| s.air_data.reference_alpha_rad),
    ("beta_ref_rad", |s| s.air_data.reference_beta_rad),
    ("p_static_pa", |s| s.out.diag.air.pressure_pa),
    ("p_static_ind_pa", |s| s.air_data.static_pressure_ind_pa),
    ("qbar_pa", |s| s.out.diag.qbar_pa),
    ("qbar_ind_pa", |s| s.air_data.qbar_ind_pa),
    ("core_left_north_m", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |c| c[0].x)
    }),
    ("core_left_east_m", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |c| c[0].y)
    }),
    ("core_left_down_m", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |c| c[0].z)
    }),
    ("core_right_north_m", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |c| c[1].x)
    }),
    ("core_right_east_m", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |c| c[1].y)
    }),
    ("core_right_down_m", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |c| c[1].z)
    }),
    ("vortex_axis_north", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |_| s.vortex_axis_ned.x)
    }),
    ("vortex_axis_east", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |_| s.vortex_axis_ned.y)
    }),
    ("vortex_axis_down", |s| {
        s.vortex_cores_ned_m.map_or(NONE, |_| s.vortex_axis_ned.z)
    }),
    ("gust_north_mps", |s| s.gust_ned_mps.x),
    ("gust_east_mps", |s| s.gust_ned_mps.y),
    ("gust_down_mps", |s| s.gust_ned_mps.z),
];

pub fn header() -> String {
    let mut s = COLUMNS.iter().map(|c| c.0).collect::<Vec<_>>().join(",");
    s.push('\n');
    s
}

/// Append one row ([`NONE`] as an empty cell).
pub fn row(out: &mut String, s: &Sample) {
    for (i, (_, f)) in COLUMNS.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let v = f(s);
        if !v.is_nan() {
            push_f64(out, v);
        }
    }
    out.push('\n');
}

/// Read one cell of `timeseries.csv`: an empty cell is [`NONE`]; None when it is not a number.
pub fn parse_cell(text: &str) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return Some(NONE);
    }
    t.parse::<f64>().ok().filter(|v| !v.is_nan())
}

/// The shortest text that reads back to the same bits (so rows are exact and identical on every
/// platform): plain for ordinary magnitudes, scientific for tiny or huge ones, which plain
/// notation would write with hundreds of digits.
pub fn push_f64(out: &mut String, v: f64) {
    use std::fmt::Write;
    let a = v.abs();
    if v == 0.0 || (1e-5..1e16).contains(&a) || !v.is_finite() {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}
