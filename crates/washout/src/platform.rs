//! The platform model used when no hardware reports its position (sheet section 6):
//! translational velocity servos as first-order lags, rotational position servos as
//! second-order systems. Exact ZOH discretization: the commands are held over each tick, as
//! a D/A converter holds them for real servos.

use crate::config::{ConfigError, Params, S01Config, TransParams};
use crate::linalg::Discrete;

/// Translational and rotational servo models of the motion base.
#[derive(Debug, Clone, PartialEq)]
pub struct PlatformModel {
    trans: Discrete<2, 1>,
    rot: Discrete<2, 1>,
    /// Per translational axis: [velocity m/s, position m].
    trans_state: [[f64; 2]; 3],
    /// Per rotational axis: [angle rad, rate rad/s].
    rot_state: [[f64; 2]; 3],
}

impl PlatformModel {
    /// Build from a configuration for a tick of `dt_s`.
    pub fn new(config: &S01Config, dt_s: f64) -> Result<Self, ConfigError> {
        config.validate()?;
        crate::config::check_dt(dt_s)?;
        Ok(Self::from_params(&config.params(), dt_s))
    }

    pub(crate) fn from_params(p: &Params, dt_s: f64) -> Self {
        let tau = p.platform_lag_s;
        let trans = Discrete::zoh(
            &[[-1.0 / tau, 0.0], [1.0, 0.0]],
            &[[1.0 / tau], [0.0]],
            dt_s,
        );
        let wn = p.servo_omega_radps;
        let z = p.servo_zeta;
        let rot = Discrete::zoh(
            &[[0.0, 1.0], [-wn * wn, -2.0 * z * wn]],
            &[[0.0], [wn * wn]],
            dt_s,
        );
        Self {
            trans,
            rot,
            trans_state: [[0.0; 2]; 3],
            rot_state: [[0.0; 2]; 3],
        }
    }

    /// Cab positions (m), x forward, y right, z down.
    pub fn position_m(&self) -> [f64; 3] {
        [
            self.trans_state[0][1],
            self.trans_state[1][1],
            self.trans_state[2][1],
        ]
    }

    /// Cab velocities (m/s).
    pub fn velocity_mps(&self) -> [f64; 3] {
        [
            self.trans_state[0][0],
            self.trans_state[1][0],
            self.trans_state[2][0],
        ]
    }

    /// Cab angles roll, pitch, yaw (rad).
    pub fn angle_rad(&self) -> [f64; 3] {
        [
            self.rot_state[0][0],
            self.rot_state[1][0],
            self.rot_state[2][0],
        ]
    }

    /// Cab angular rates (rad/s).
    pub fn rate_radps(&self) -> [f64; 3] {
        [
            self.rot_state[0][1],
            self.rot_state[1][1],
            self.rot_state[2][1],
        ]
    }

    /// Advance one tick with the velocity commands (m/s) and angle commands (rad) held.
    pub fn step(&mut self, velocity_cmd_mps: [f64; 3], angle_cmd_rad: [f64; 3]) {
        for i in 0..3 {
            self.trans_state[i] = self
                .trans
                .step(&self.trans_state[i], &[velocity_cmd_mps[i]]);
            self.rot_state[i] = self.rot.step(&self.rot_state[i], &[angle_cmd_rad[i]]);
        }
    }
}

/// The S.01 drive law with drift correction (sheet 1.3):
/// `V = K_O (A_S' + K_E (A_S - x_measured))`.
pub fn drive_velocity(
    p: &TransParams,
    desired_position_m: f64,
    desired_velocity_mps: f64,
    measured_position_m: f64,
) -> f64 {
    p.drive_gain
        * (desired_velocity_mps + p.drift_gain_per_s * (desired_position_m - measured_position_m))
}
