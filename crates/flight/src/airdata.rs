//! Air data system (seed 000 section 5): sensors at their positions see the local flow,
//! wake included; an inverse model gives sensor readings, a forward model (as an air data
//! computer does) recovers indicated free-stream values, with vane mistrack logic.
//!
//! Sensors: two angle-of-attack vanes, one either side of the nose, and a pitot-static probe.
//! The inverse model turns the local flow at each sensor (c.g. air velocity, rotation, wake) into
//! what the sensor reads: vane angle = upwash factor x local angle of attack plus a sideslip term
//! of opposite sign on the two sides (cross-flow round the nose), pitot total pressure, static
//! pressure with a position-error Cp. The forward model undoes the position errors and the
//! kinematic terms with the measured rates, computes airspeed, altitude and vertical speed, and
//! monitors the two vanes. Derivation: `docs/interaction.md`.

use crate::atmosphere::{
    Air, G0_MPS2, GAMMA_AIR, cas_from_impact_pressure_mps, isentropic_pressure_ratio,
    pressure_altitude_m,
};
use crate::config::AircraftDataError;
use crate::params::{DEG, KT_MPS, Params, ft3};
use crate::strip::ned_from_body_matrix;
use crate::wind::WindField;
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// Sensor positions and air data computer settings (`[air_data]` in the aircraft file).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AirDataConfig {
    /// Left and right angle-of-attack vanes, body axes from the c.g., ft.
    pub left_vane_position_ft: [f64; 3],
    pub right_vane_position_ft: [f64; 3],
    /// Pitot-static probe, body axes from the c.g., ft.
    pub pitot_position_ft: [f64; 3],
    /// Vane upwash factor (local/free-stream angle of attack) from the fuselage nose: position error.
    pub vane_upwash_factor: f64,
    /// Right-vane reading per radian of sideslip (cross-flow round the nose); the left vane reads
    /// the opposite. Nonzero: the indicated sideslip comes from the difference of the vanes.
    pub vane_sideslip_sensitivity: f64,
    /// Static-port pressure coefficient (position error), per unit dynamic pressure.
    pub static_port_cp: f64,
    /// Two vanes disagreeing by more than this are a mistrack.
    pub vane_mistrack_threshold_deg: f64,
    /// A mistrack lasting this long isolates the vane that disagrees with the model estimate.
    pub vane_mistrack_persistence_s: f64,
    /// Time constant of the vertical-speed derivative filter, s.
    pub vertical_speed_filter_tau_s: f64,
}

fn check(field: &str, v: f64, ok: bool, expected: &str) -> Result<(), AircraftDataError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(AircraftDataError {
            field: field.to_string(),
            value: format!("{v}"),
            expected: expected.to_string(),
        })
    }
}

impl AirDataConfig {
    /// Reject values no air data system can have, naming the field.
    pub fn validate(&self) -> Result<(), AircraftDataError> {
        for (f, pos) in [
            ("air_data.left_vane_position_ft", self.left_vane_position_ft),
            (
                "air_data.right_vane_position_ft",
                self.right_vane_position_ft,
            ),
            ("air_data.pitot_position_ft", self.pitot_position_ft),
        ] {
            for v in pos {
                check(f, v, true, "finite [x, y, z] positions")?;
            }
        }
        check(
            "air_data.vane_upwash_factor",
            self.vane_upwash_factor,
            self.vane_upwash_factor > 0.0,
            "a positive factor",
        )?;
        check(
            "air_data.vane_sideslip_sensitivity",
            self.vane_sideslip_sensitivity,
            self.vane_sideslip_sensitivity.abs() > 1e-3,
            "a nonzero sensitivity (sideslip is read from the vane difference)",
        )?;
        check(
            "air_data.static_port_cp",
            self.static_port_cp,
            self.static_port_cp.abs() < 0.5,
            "a pressure coefficient with magnitude below 0.5",
        )?;
        check(
            "air_data.vane_mistrack_threshold_deg",
            self.vane_mistrack_threshold_deg,
            self.vane_mistrack_threshold_deg > 0.0,
            "a positive angle",
        )?;
        check(
            "air_data.vane_mistrack_persistence_s",
            self.vane_mistrack_persistence_s,
            self.vane_mistrack_persistence_s >= 0.0,
            "zero or a positive time",
        )?;
        check(
            "air_data.vertical_speed_filter_tau_s",
            self.vertical_speed_filter_tau_s,
            self.vertical_speed_filter_tau_s > 0.0,
            "a positive time constant",
        )?;
        Ok(())
    }
}

/// One of the two angle-of-attack vanes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vane {
    Left,
    Right,
}

impl Vane {
    fn index(self) -> usize {
        match self {
            Vane::Left => 0,
            Vane::Right => 1,
        }
    }
}

/// A vane fault injected for tests and failure studies.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub enum VaneFailure {
    #[default]
    None,
    /// The vane reads this much above the truth.
    Bias { bias_rad: f64 },
    /// The vane is frozen at this vane angle.
    Stuck { vane_angle_rad: f64 },
}

/// Independent free-stream flow angles the vane monitor compares against (e.g. inertial
/// velocity less the wind estimate, or a lift-model estimate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowAngles {
    pub alpha_rad: f64,
    pub beta_rad: f64,
}

/// What the air data system needs once per tick.
#[derive(Clone, Copy)]
pub struct AirDataInput<'a> {
    pub pos_ned_m: DVec3,
    pub ned_from_body: DQuat,
    /// Velocity of the c.g. through the undisturbed air (uniform wind removed), body axes, m/s.
    pub air_vel_body_mps: DVec3,
    /// Body rates p, q, r, rad/s: the flow at the sensors, and the rate gyros the computer reads.
    pub omega_body_radps: DVec3,
    /// Ambient air at the c.g. (the total-temperature probe is taken as perfect).
    pub air: Air,
    /// The non-uniform field (the wake), if any.
    pub field: Option<&'a dyn WindField>,
    /// Independent estimate for the vane monitor; None holds the last values the vanes agreed on.
    pub reference: Option<FlowAngles>,
    pub dt_s: f64,
}

/// One vane, as the sensor and as the computer sees it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VaneReading {
    /// True local angle of attack at the vane (rotation and wake included), rad.
    pub local_alpha_rad: f64,
    /// True local sideslip at the vane, rad.
    pub local_beta_rad: f64,
    /// What the vane reads: position error, sideslip term, failure, rad.
    pub vane_angle_rad: f64,
    /// The computer's free-stream angle of attack from this vane alone (position error and the
    /// kinematic term removed; the sideslip term is still in it), rad.
    pub corrected_alpha_rad: f64,
}

/// The indicated values and the monitor's state after one tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AirDataOutput {
    pub alpha_ind_rad: f64,
    pub beta_ind_rad: f64,
    /// Indicated (calibrated) airspeed from impact pressure, kt.
    pub ias_ind_kt: f64,
    /// Pressure altitude (1013.25 hPa) from the corrected static pressure, m.
    pub altitude_ind_m: f64,
    /// Filtered derivative of the pressure altitude, m/s, positive up.
    pub vs_ind_mps: f64,
    pub mach_ind: f64,
    /// True airspeed from the indicated Mach and the ambient temperature, m/s.
    pub tas_ind_mps: f64,
    /// Pitot total pressure and static-port pressure as sensed, Pa.
    pub total_pressure_pa: f64,
    pub static_pressure_pa: f64,
    pub left_vane: VaneReading,
    pub right_vane: VaneReading,
    /// The two vanes disagree (beyond the reference sideslip's split) by more than the threshold.
    pub mistrack: bool,
    /// The vane taken out of service after a persistent mistrack (latched until cleared).
    pub isolated_vane: Option<Vane>,
    /// False when one vane is isolated: sideslip then comes from the reference (or is held).
    pub beta_from_vanes: bool,
}

/// Newton steps of the static source error correction, from the uncorrected static pressure:
/// its error is about |Cp| q, and each step squares the relative error, so three steps reach
/// rounding for any |Cp| < 0.2 (six fixed-point passes, the earlier method, left 1e-9 Pa and
/// cost twice the `pow` calls).
const SSEC_NEWTON_STEPS: usize = 3;

/// The air data system of one aircraft, with its filter and monitor state.
#[derive(Debug, Clone)]
pub struct AirData {
    cfg: AirDataConfig,
    vane_pos_body_m: [DVec3; 2],
    pitot_pos_body_m: DVec3,
    reach_radius_m: f64,
    failures: [VaneFailure; 2],
    isolated: Option<Vane>,
    mistrack_s: f64,
    /// Last indicated (alpha, beta) while the vanes agreed.
    agreed: Option<(f64, f64)>,
    prev_altitude_m: Option<f64>,
    vs_mps: f64,
}

/// Side sign of a vane: the sideslip term is `+sensitivity * beta` on the right vane.
const SIDE: [f64; 2] = [-1.0, 1.0];

impl AirData {
    pub fn new(p: &Params) -> Result<AirData, AircraftDataError> {
        let cfg = p.data.air_data.clone();
        cfg.validate()?;
        let vane_pos_body_m = [
            ft3(cfg.left_vane_position_ft),
            ft3(cfg.right_vane_position_ft),
        ];
        let pitot_pos_body_m = ft3(cfg.pitot_position_ft);
        let reach_radius_m = vane_pos_body_m[0]
            .length()
            .max(vane_pos_body_m[1].length())
            .max(pitot_pos_body_m.length());
        Ok(AirData {
            cfg,
            vane_pos_body_m,
            pitot_pos_body_m,
            reach_radius_m,
            failures: [VaneFailure::None; 2],
            isolated: None,
            mistrack_s: 0.0,
            agreed: None,
            prev_altitude_m: None,
            vs_mps: 0.0,
        })
    }

    /// Inject (or clear, with `VaneFailure::None`) a vane fault.
    pub fn set_vane_failure(&mut self, vane: Vane, failure: VaneFailure) {
        self.failures[vane.index()] = failure;
    }

    pub fn vane_failure(&self, vane: Vane) -> VaneFailure {
        self.failures[vane.index()]
    }

    pub fn isolated_vane(&self) -> Option<Vane> {
        self.isolated
    }

    /// Put an isolated vane back in service (a maintenance reset).
    pub fn clear_isolation(&mut self) {
        self.isolated = None;
        self.mistrack_s = 0.0;
    }

    /// Forget the filter and monitor history (new run, reposition), starting the vertical-speed
    /// filter at a known value. Injected failures stay.
    pub fn reset(&mut self, vertical_speed_mps: f64) {
        self.isolated = None;
        self.mistrack_s = 0.0;
        self.agreed = None;
        self.prev_altitude_m = None;
        self.vs_mps = if vertical_speed_mps.is_finite() {
            vertical_speed_mps
        } else {
            0.0
        };
    }

    /// Kinematic terms of one vane, (alpha, beta): the flow angles its motion about the c.g.
    /// adds, `(p y - q x)/V` and `(r x - p z)/V`, from the measured rates.
    fn kinematic(&self, i: usize, omega: DVec3, tas_mps: f64) -> (f64, f64) {
        let r = self.vane_pos_body_m[i];
        if tas_mps > 1.0 {
            (
                (omega.x * r.y - omega.y * r.x) / tas_mps,
                (omega.z * r.x - omega.x * r.z) / tas_mps,
            )
        } else {
            (0.0, 0.0)
        }
    }

    /// Sensor readings (inverse model) and indicated values (forward model) for one tick.
    pub fn update(&mut self, input: &AirDataInput) -> AirDataOutput {
        let ned_from_body = ned_from_body_matrix(input.ned_from_body);
        let body_from_ned = ned_from_body.transpose();
        let points = [
            input.pos_ned_m + ned_from_body * self.vane_pos_body_m[0],
            input.pos_ned_m + ned_from_body * self.vane_pos_body_m[1],
            input.pos_ned_m + ned_from_body * self.pitot_pos_body_m,
        ];
        let mut wind = [DVec3::ZERO; 3];
        if let Some(field) = input.field
            && field.reaches(input.pos_ned_m, self.reach_radius_m)
        {
            field.wind_ned_mps(&points, &mut wind);
        }
        let w = input.omega_body_radps;
        let v = input.air_vel_body_mps;
        let air = &input.air;
        let k_up = self.cfg.vane_upwash_factor;
        let k_beta = self.cfg.vane_sideslip_sensitivity;

        // Inverse model: the vanes.
        let mut vanes = [VaneReading::default(); 2];
        for (i, reading) in vanes.iter_mut().enumerate() {
            let r = self.vane_pos_body_m[i];
            let u = v + w.cross(r) - body_from_ned * wind[i];
            let speed = u.length();
            let alpha_l = u.z.atan2(u.x);
            let beta_l = if speed > 0.0 {
                (u.y / speed).clamp(-1.0, 1.0).asin()
            } else {
                0.0
            };
            let healthy = k_up * alpha_l + SIDE[i] * k_beta * beta_l;
            reading.local_alpha_rad = alpha_l;
            reading.local_beta_rad = beta_l;
            reading.vane_angle_rad = match self.failures[i] {
                VaneFailure::None => healthy,
                VaneFailure::Bias { bias_rad } => healthy + bias_rad,
                VaneFailure::Stuck { vane_angle_rad } => vane_angle_rad,
            };
        }

        // Inverse model: the pitot-static probe, at its own height in the ambient pressure field.
        let u_p = v + w.cross(self.pitot_pos_body_m) - body_from_ned * wind[2];
        let dz_down_m = (ned_from_body * self.pitot_pos_body_m).z;
        let p_amb = air.pressure_pa + air.density_kgpm3 * G0_MPS2 * dz_down_m;
        let mach_p = u_p.length() / air.speed_of_sound_mps;
        let exponent = GAMMA_AIR / (GAMMA_AIR - 1.0);
        let p_total =
            p_amb * isentropic_pressure_ratio(1.0 + 0.5 * (GAMMA_AIR - 1.0) * mach_p * mach_p);
        let cp = self.cfg.static_port_cp;
        let p_static = p_amb + cp * 0.5 * GAMMA_AIR * p_amb * mach_p * mach_p;

        // Forward model: static source error correction by fixed point on p = p_s - Cp q(p).
        let mach_from = |p: f64| {
            let ratio = (p_total / p).max(1.0);
            (2.0 / (GAMMA_AIR - 1.0) * (ratio.powf(1.0 / exponent) - 1.0)).sqrt()
        };
        // Solve g(p) = p - p_s + Cp (gamma/2) p M(p)^2 = 0, M^2 = 2/(gamma-1) (R^a - 1),
        // R = p_t/p, a = 1/exponent; d(p M^2)/dp = M^2 - 2/(gamma-1) a R^a.
        let mut p_est = p_static;
        for _ in 0..SSEC_NEWTON_STEPS {
            let ratio = p_total / p_est;
            let (m2, dpm2) = if ratio > 1.0 {
                let ra = ratio.powf(1.0 / exponent);
                let m2 = 2.0 / (GAMMA_AIR - 1.0) * (ra - 1.0);
                (m2, m2 - 2.0 / (GAMMA_AIR - 1.0) / exponent * ra)
            } else {
                (0.0, 0.0)
            };
            let g = p_est - p_static + cp * 0.5 * GAMMA_AIR * p_est * m2;
            let dg = 1.0 + cp * 0.5 * GAMMA_AIR * dpm2;
            p_est -= g / dg;
        }
        let mach_ind = mach_from(p_est);
        let tas_ind = mach_ind * air.speed_of_sound_mps;
        let ias_kt = cas_from_impact_pressure_mps(p_total - p_est) / KT_MPS;
        let altitude_m = pressure_altitude_m(p_est);

        // Forward model: angles. Each vane's corrected alpha still holds its sideslip split
        // `side * (K_beta/K) * (beta + kinematic beta)`.
        let mut kin_beta = [0.0; 2];
        for (i, reading) in vanes.iter_mut().enumerate() {
            let (kin_a, kin_b) = self.kinematic(i, w, tas_ind);
            reading.corrected_alpha_rad = reading.vane_angle_rad / k_up - kin_a;
            kin_beta[i] = kin_b;
        }
        let split = k_beta / k_up;
        let vanes_alpha = 0.5 * (vanes[0].corrected_alpha_rad + vanes[1].corrected_alpha_rad);
        let vanes_beta = (vanes[1].corrected_alpha_rad - vanes[0].corrected_alpha_rad)
            / (2.0 * split)
            - 0.5 * (kin_beta[0] + kin_beta[1]);
        // With no history (first tick, after a reset) the vanes are taken to agree.
        let (held_alpha, held_beta) = self.agreed.unwrap_or((vanes_alpha, vanes_beta));
        let (ref_alpha, ref_beta) = match input.reference {
            Some(r) => (r.alpha_rad, r.beta_rad),
            None => (held_alpha, held_beta),
        };
        let disagreement = vanes[1].corrected_alpha_rad
            - vanes[0].corrected_alpha_rad
            - split * (2.0 * ref_beta + kin_beta[0] + kin_beta[1]);
        let mistrack = disagreement.abs() > self.cfg.vane_mistrack_threshold_deg * DEG;
        let dt = if input.dt_s.is_finite() && input.dt_s > 0.0 {
            input.dt_s
        } else {
            0.0
        };
        if mistrack {
            self.mistrack_s += dt;
            if self.isolated.is_none() && self.mistrack_s >= self.cfg.vane_mistrack_persistence_s {
                // Isolate the vane whose free-stream angle of attack (its sideslip split taken
                // out with the reference sideslip) strays farther from the reference.
                let stray = |i: usize| {
                    (vanes[i].corrected_alpha_rad
                        - SIDE[i] * split * (ref_beta + kin_beta[i])
                        - ref_alpha)
                        .abs()
                };
                self.isolated = Some(if stray(0) > stray(1) {
                    Vane::Left
                } else {
                    Vane::Right
                });
            }
        } else {
            self.mistrack_s = 0.0;
        }

        let (alpha_ind, beta_ind, beta_from_vanes) = match self.isolated {
            None => (vanes_alpha, vanes_beta, true),
            Some(bad) => {
                let good = 1 - bad.index();
                (
                    vanes[good].corrected_alpha_rad
                        - SIDE[good] * split * (ref_beta + kin_beta[good]),
                    ref_beta,
                    false,
                )
            }
        };
        // The held values freeze while the vanes disagree, so that a sudden fault stays visible
        // against them; once a vane is out they follow the good one.
        if !mistrack || self.isolated.is_some() {
            self.agreed = Some((alpha_ind, beta_ind));
        }

        // Vertical speed: backward-Euler derivative with a first-order lag, once per tick.
        if dt > 0.0 && altitude_m.is_finite() {
            if let Some(h_prev) = self.prev_altitude_m {
                let tau = self.cfg.vertical_speed_filter_tau_s;
                let rate = (altitude_m - h_prev) / dt;
                self.vs_mps += (rate - self.vs_mps) * dt / (tau + dt);
            }
            self.prev_altitude_m = Some(altitude_m);
        }

        AirDataOutput {
            alpha_ind_rad: alpha_ind,
            beta_ind_rad: beta_ind,
            ias_ind_kt: ias_kt,
            altitude_ind_m: altitude_m,
            vs_ind_mps: self.vs_mps,
            mach_ind,
            tas_ind_mps: tas_ind,
            total_pressure_pa: p_total,
            static_pressure_pa: p_static,
            left_vane: vanes[0],
            right_vane: vanes[1],
            mistrack,
            isolated_vane: self.isolated,
            beta_from_vanes,
        }
    }
}
