//! What the pilot sees, built from a tick's named values: the same function feeds the live
//! cockpit (from the sim thread's samples) and `wakesim render` (from a recorded
//! `timeseries.csv`), so a rendered frame is exactly what the pilot saw at that moment.

use cockpit::{
    CockpitState, FdInputs, FlightDirectorConfig, GearPosition, Runway, VortexCore, flight_director,
};
use glam::{DQuat, DVec3, EulerRot};
use sim::Scenario;
use sim::record::{COLUMNS, Sample};

/// Values of one tick by column name (`timeseries.csv` names).
pub trait Columns {
    fn get(&self, name: &str) -> Option<f64>;
}

impl Columns for Sample {
    fn get(&self, name: &str) -> Option<f64> {
        COLUMNS.iter().find(|c| c.0 == name).map(|c| (c.1)(self))
    }
}

/// Static parts of the view: runway and the pilot's eye position.
pub struct ViewSetup {
    pub runway: Runway,
    pub eye_body_m: DVec3,
    pub runway_elevation_m: f64,
    pub aileron_trim_limit_rad: f64,
    pub ifr: bool,
    pub smoke: bool,
    /// The glide path's angle, deg, and the ADI's flight director (command bars).
    pub glideslope_deg: f64,
    pub flight_director: FlightDirectorConfig,
}

impl ViewSetup {
    pub fn new(
        sc: &Scenario,
        ifr: bool,
        smoke: bool,
        flight_director: FlightDirectorConfig,
    ) -> ViewSetup {
        let (eye, trim_lim) = match &sc.aircraft_data {
            Some(a) => (
                DVec3::new(
                    a.geometry.pilot_eye_x_ft,
                    a.geometry.pilot_eye_y_ft,
                    a.geometry.pilot_eye_z_ft,
                ) * 0.3048,
                a.controls.aileron_trim_limit_deg.to_radians(),
            ),
            None => (DVec3::ZERO, 1.0),
        };
        let r = &sc.runway;
        ViewSetup {
            runway: Runway {
                threshold_ned_m: DVec3::ZERO,
                heading_rad: r.heading_deg.to_radians(),
                length_m: r.length_m,
                width_m: r.width_m,
            },
            eye_body_m: eye,
            runway_elevation_m: r.elevation_m,
            aileron_trim_limit_rad: trim_lim.max(1e-9),
            ifr,
            smoke,
            glideslope_deg: r.glideslope_deg,
            flight_director,
        }
    }

    /// The cockpit state of one tick. Instruments read the indicated (air data) values when the
    /// tick has them, the true values otherwise.
    /// With `smoke`, the vortex cores of the tick are drawn as smoke tubes.
    pub fn state(&self, c: &dyn Columns, status: String) -> CockpitState {
        let g = |n: &str| c.get(n).unwrap_or(0.0);
        let axis = DVec3::new(g("vortex_axis_n"), g("vortex_axis_e"), g("vortex_axis_d"));
        let vortex_cores = if self.smoke && axis.length() > 0.5 {
            [
                ("core_left_n_m", "core_left_e_m", "core_left_d_m"),
                ("core_right_n_m", "core_right_e_m", "core_right_d_m"),
            ]
            .iter()
            .map(|(n, e, d)| VortexCore {
                point_ned_m: DVec3::new(g(n), g(e), g(d)),
                direction_ned: axis,
            })
            .collect()
        } else {
            Vec::new()
        };
        let ind = |ind: &str, truth: &str| c.get(ind).unwrap_or_else(|| g(truth));
        let (phi, theta, psi) = (g("phi_rad"), g("theta_rad"), g("psi_rad"));
        let q = DQuat::from_euler(EulerRot::ZYX, psi, theta, phi);
        let cg = DVec3::new(g("north_m"), g("east_m"), -g("h_m"));
        let (p, qq, r) = (g("p_radps"), g("q_radps"), g("r_radps"));
        let psi_dot = (qq * phi.sin() + r * phi.cos()) / theta.cos().max(1e-3);
        let gear_pos = g("gear_pos");
        let alt_m = c
            .get("altitude_ind_m")
            .unwrap_or(self.runway_elevation_m + g("h_m"));
        let vs_mps = c.get("vs_ind_mps").unwrap_or(-g("vd_mps"));
        let _ = p;
        // The flight director flies inertial vertical speed and ground track, as FD computers
        // do, not the lagging IVSI.
        let (vn, ve) = (g("vn_mps"), g("ve_mps"));
        let fd = flight_director(
            &self.flight_director,
            &FdInputs {
                gs_dev_dots: g("gs_dev_dots"),
                loc_dev_dots: g("loc_dev_dots"),
                track_error_rad: ve.atan2(vn) - self.runway.heading_rad,
                vertical_speed_mps: -g("vd_mps"),
                ground_speed_mps: vn.hypot(ve),
                glideslope_deg: self.glideslope_deg,
                bank_rad: phi,
                pitch_rad: theta,
            },
        );
        CockpitState {
            sim_time_s: g("t_s"),
            eye_ned_m: cg + q * self.eye_body_m,
            ned_from_body: q,
            runway: self.runway,
            alpha_ind_rad: ind("alpha_ind_rad", "alpha_rad"),
            ias_ind_kt: ind("ias_ind_kt", "ias_kt"),
            turn_rate_radps: psi_dot,
            lateral_specific_force_g: g("ny_g"),
            baro_altitude_ft: alt_m / 0.3048,
            vertical_speed_fpm: vs_mps / 0.3048 * 60.0,
            nz_g: g("nz_g"),
            heading_rad: psi,
            course_rad: self.runway.heading_rad,
            loc_dev_dots: g("loc_dev_dots"),
            gs_dev_dots: g("gs_dev_dots"),
            stabilizer_deg: g("stabilizer_rad").to_degrees(),
            aileron_trim_norm: (g("aileron_trim_rad") / self.aileron_trim_limit_rad)
                .clamp(-1.0, 1.0),
            rpm_left_pct: g("rpm_left_pct"),
            rpm_right_pct: g("rpm_right_pct"),
            flaps_deg: g("flaps_deg"),
            gear: if gear_pos >= 1.0 {
                GearPosition::Down
            } else if gear_pos <= 0.0 {
                GearPosition::Up
            } else {
                GearPosition::Transit
            },
            flight_director: fd,
            ifr: self.ifr,
            vortex_cores,
            smoke: self.smoke,
            status_text: status,
        }
    }
}

/// Blend two ticks for display between sim ticks (the renderer runs at its own rate).
pub fn blend(a: &CockpitState, b: &CockpitState, t: f64) -> CockpitState {
    let t = t.clamp(0.0, 1.0);
    let mut s = b.clone();
    s.eye_ned_m = a.eye_ned_m.lerp(b.eye_ned_m, t);
    s.ned_from_body = a.ned_from_body.slerp(b.ned_from_body, t);
    s.sim_time_s = a.sim_time_s + (b.sim_time_s - a.sim_time_s) * t;
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    impl Columns for HashMap<&str, f64> {
        fn get(&self, name: &str) -> Option<f64> {
            HashMap::get(self, name).copied()
        }
    }

    fn setup() -> (ViewSetup, sim::Sim) {
        let sc = crate::configs::load_scenario(None).unwrap();
        let view = ViewSetup::new(
            &sc,
            false,
            false,
            crate::configs::flight_director().unwrap(),
        );
        (view, sim::Sim::new(sc).unwrap())
    }

    #[test]
    fn trimmed_on_the_beams_the_flight_director_bars_are_centred() {
        let (view, mut sim) = setup();
        let trim = sim.trim_controls();
        let s = sim.step(&trim);
        let fd = view.state(&s, String::new()).flight_director;
        let (p, b) = (fd.pitch_rad.unwrap(), fd.bank_rad.unwrap());
        assert!(
            p.to_degrees().abs() < 0.2,
            "pitch bar {} deg",
            p.to_degrees()
        );
        assert!(
            b.to_degrees().abs() < 0.2,
            "bank bar {} deg",
            b.to_degrees()
        );
    }

    #[test]
    fn flight_director_reads_the_tick_and_hides_beyond_full_scale() {
        let (view, _) = setup();
        let hdg = view.runway.heading_rad;
        let mut c: HashMap<&str, f64> = [
            ("gs_dev_dots", 1.0),
            ("loc_dev_dots", -1.0),
            ("vn_mps", 62.0 * hdg.cos()),
            ("ve_mps", 62.0 * hdg.sin()),
            ("vd_mps", 62.0 * 3f64.to_radians().tan()),
            ("psi_rad", hdg),
        ]
        .into_iter()
        .collect();
        let fd = view.state(&c, String::new()).flight_director;
        assert!(fd.pitch_rad.unwrap() < 0.0, "above the path: fly down");
        assert!(fd.bank_rad.unwrap() > 0.0, "left of course: fly right");
        c.insert("gs_dev_dots", 2.5);
        c.insert("loc_dev_dots", -3.0);
        assert_eq!(
            view.state(&c, String::new()).flight_director,
            cockpit::FdBars::default()
        );
    }
}
