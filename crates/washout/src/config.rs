//! The S.01 configuration as it is written in `config/washout/s01.toml`: the seed's units with
//! the unit in every key. [`S01Config::validate`] names the field and what it expects;
//! [`S01Config::params`] converts to SI once, so the step never sees feet or degrees.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::units::{DEG_TO_RAD, FT_TO_M};

/// Why a configuration was refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// The TOML text did not parse into the expected structure (unknown key, missing key,
    /// wrong type).
    #[error("washout config does not parse: {0}")]
    Parse(String),
    /// A value is impossible.
    #[error("washout config: `{field}` = {value}: expected {expected}")]
    Invalid {
        /// Dotted path of the key, as written in the TOML file.
        field: String,
        /// The offending value.
        value: f64,
        /// What the field must be.
        expected: String,
    },
    /// The tick length given to the washout is unusable.
    #[error(
        "washout tick length dt_s = {0}: expected a finite value in [0.0001, 0.05] s (20 Hz to 10 kHz)"
    )]
    BadTick(f64),
}

/// Three values, one per translational axis.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Xyz<T> {
    /// Longitudinal (forward).
    pub x: T,
    /// Lateral (right).
    pub y: T,
    /// Vertical (down).
    pub z: T,
}

impl<T> Xyz<T> {
    /// The axes in x, y, z order, with their names for error messages.
    pub fn named(&self) -> [(&'static str, &T); 3] {
        [("x", &self.x), ("y", &self.y), ("z", &self.z)]
    }
}

/// Three values, one per rotational axis.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Rpy<T> {
    /// Roll.
    pub roll: T,
    /// Pitch.
    pub pitch: T,
    /// Yaw.
    pub yaw: T,
}

impl<T> Rpy<T> {
    /// The axes in roll, pitch, yaw order, with their names for error messages.
    pub fn named(&self) -> [(&'static str, &T); 3] {
        [
            ("roll", &self.roll),
            ("pitch", &self.pitch),
            ("yaw", &self.yaw),
        ]
    }
}

/// One translational channel (Table VI).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TranslationalAxisConfig {
    /// w_H1 of the first high-pass section.
    pub highpass_omega_1_radps: f64,
    /// w_H2 of the second high-pass section.
    pub highpass_omega_2_radps: f64,
    /// z_H1.
    pub highpass_zeta_1: f64,
    /// z_H2.
    pub highpass_zeta_2: f64,
    /// K_j, the washout gain.
    pub gain: f64,
    /// w_D of the second-order washout loop.
    pub washout_omega_radps: f64,
    /// z_D.
    pub washout_zeta: f64,
    /// K_N, gain of the high-passed acceleration into the loop.
    pub washout_input_gain: f64,
    /// K_E, drift-correction gain (1/s).
    pub drift_correction_gain_per_s: f64,
    /// K_O, drive gain.
    pub drive_gain: f64,
    /// Software acceleration limit (Table VI).
    pub acceleration_limit_ftps2: f64,
    /// Software velocity limit (Table VI).
    pub velocity_limit_ftps: f64,
    /// Software position limit (Table VI).
    pub position_limit_ft: f64,
}

/// Residual tilt (Table VI) and its rate limit.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TiltConfig {
    /// w_LX (pitch tilt from x).
    pub x_omega_radps: f64,
    /// K_LLX.
    pub x_gain: f64,
    /// w_LY (roll tilt from y).
    pub y_omega_radps: f64,
    /// K_LLY.
    pub y_gain: f64,
    /// w_LZ: must be 0.
    pub z_omega_radps: f64,
    /// K_LLZ: must be 0.
    pub z_gain: f64,
    /// Tilt-rate limit.
    pub rate_limit_degps: f64,
}

/// One rotational channel (Table VI, eq. A1).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RotationalAxisConfig {
    /// w_H1.
    pub highpass_omega_1_radps: f64,
    /// w_H2.
    pub highpass_omega_2_radps: f64,
    /// z_H1.
    pub highpass_zeta_1: f64,
    /// z_H2.
    pub highpass_zeta_2: f64,
    /// K_i.
    pub gain: f64,
    /// w_E, centring of the leaky angle integrator.
    pub centring_omega_radps: f64,
    /// Software angular-rate limit.
    pub rate_limit_radps: f64,
    /// Software angle limit.
    pub angle_limit_rad: f64,
    /// Feed-forward coefficient of the angle rate (eq. A1: 0.1515 s for roll).
    pub feedforward_rate_gain_s: f64,
    /// Feed-forward coefficient of the angular acceleration (eq. A1: 0.003673 s^2 for roll).
    pub feedforward_accel_gain_s2: f64,
}

/// Hardware envelope of one translational axis (Table I).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TranslationalEnvelope {
    /// Displacement limit.
    pub position_ft: f64,
    /// Velocity limit.
    pub velocity_ftps: f64,
    /// Acceleration limit.
    pub acceleration_ftps2: f64,
}

/// Hardware envelope of one rotational axis (Table I).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RotationalEnvelope {
    /// Displacement limit.
    pub angle_deg: f64,
    /// Rate limit.
    pub rate_radps: f64,
    /// Angular acceleration limit.
    pub acceleration_radps2: f64,
}

/// The Table I envelope.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeConfig {
    /// x, y, z.
    pub translational: Xyz<TranslationalEnvelope>,
    /// roll, pitch, yaw.
    pub rotational: Rpy<RotationalEnvelope>,
}

/// Platform model used when no hardware reports its position.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformConfig {
    /// Time constant of the translational velocity servos.
    pub translational_lag_s: f64,
    /// Natural frequency of the rotational position servos.
    pub rotational_omega_radps: f64,
    /// Damping of the rotational position servos.
    pub rotational_zeta: f64,
}

/// Modes and the return to neutral.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModesConfig {
    /// Duration of the engage ramp.
    pub engage_ramp_s: f64,
    /// How long a pause holds the stopped cab before it returns to neutral.
    pub pause_hold_s: f64,
    /// Natural frequency of the critically damped return to neutral.
    pub return_omega_radps: f64,
    /// Fraction of the software velocity and acceleration limits a return may use.
    pub return_limit_fraction: f64,
    /// Input older than this many ticks is a fault.
    pub stale_input_ticks: u64,
    /// Position tolerance of "at neutral".
    pub neutral_position_tolerance_m: f64,
    /// Velocity tolerance of "at neutral".
    pub neutral_velocity_tolerance_mps: f64,
    /// Angle tolerance of "at neutral".
    pub neutral_angle_tolerance_rad: f64,
    /// Rate tolerance of "at neutral".
    pub neutral_rate_tolerance_radps: f64,
}

/// Plausibility bounds of the input.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InputConfig {
    /// Finite specific-force components beyond this are saturated (and flagged).
    pub max_specific_force_mps2: f64,
    /// Finite body rates beyond this are saturated (and flagged).
    pub max_body_rate_radps: f64,
    /// Finite body angular accelerations beyond this are saturated (and flagged).
    pub max_body_acceleration_radps2: f64,
    /// Measured platform position this far from the platform model is a fault.
    pub max_feedback_error_m: f64,
}

/// The whole S.01 configuration (`config/washout/s01.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct S01Config {
    /// Translational channels.
    pub translational: Xyz<TranslationalAxisConfig>,
    /// Residual tilt.
    pub tilt: TiltConfig,
    /// Rotational channels.
    pub rotational: Rpy<RotationalAxisConfig>,
    /// Hardware envelope.
    pub envelope: EnvelopeConfig,
    /// Platform model.
    pub platform: PlatformConfig,
    /// Modes.
    pub modes: ModesConfig,
    /// Input plausibility.
    pub input: InputConfig,
}

/// Collects checks with the field path, so each message names the key as written in TOML.
struct Checker {
    prefix: String,
}

impl Checker {
    fn new(prefix: &str) -> Self {
        Self {
            prefix: prefix.to_string(),
        }
    }

    fn err(&self, name: &str, value: f64, expected: &str) -> ConfigError {
        ConfigError::Invalid {
            field: format!("{}{}", self.prefix, name),
            value,
            expected: expected.to_string(),
        }
    }

    fn positive(&self, name: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(self.err(name, value, "a finite value > 0"))
        }
    }

    fn non_negative(&self, name: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(self.err(name, value, "a finite value >= 0"))
        }
    }

    fn at_most(&self, name: &str, value: f64, max: f64, what: &str) -> Result<(), ConfigError> {
        if value <= max {
            Ok(())
        } else {
            Err(self.err(name, value, &format!("at most {max} ({what})")))
        }
    }
}

impl S01Config {
    /// Parse TOML text and validate it.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let config: S01Config =
            toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        config.validate()?;
        Ok(config)
    }

    /// Refuse impossible values; the error names the key and what it expects.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (name, axis) in self.translational.named() {
            let c = Checker::new(&format!("translational.{name}."));
            c.positive("highpass_omega_1_radps", axis.highpass_omega_1_radps)?;
            c.positive("highpass_omega_2_radps", axis.highpass_omega_2_radps)?;
            c.positive("highpass_zeta_1", axis.highpass_zeta_1)?;
            c.positive("highpass_zeta_2", axis.highpass_zeta_2)?;
            c.non_negative("gain", axis.gain)?;
            c.positive("washout_omega_radps", axis.washout_omega_radps)?;
            c.positive("washout_zeta", axis.washout_zeta)?;
            c.non_negative("washout_input_gain", axis.washout_input_gain)?;
            c.non_negative(
                "drift_correction_gain_per_s",
                axis.drift_correction_gain_per_s,
            )?;
            c.positive("drive_gain", axis.drive_gain)?;
            c.positive("acceleration_limit_ftps2", axis.acceleration_limit_ftps2)?;
            c.positive("velocity_limit_ftps", axis.velocity_limit_ftps)?;
            c.positive("position_limit_ft", axis.position_limit_ft)?;
        }
        for (name, env) in self.envelope.translational.named() {
            let c = Checker::new(&format!("envelope.translational.{name}."));
            c.positive("position_ft", env.position_ft)?;
            c.positive("velocity_ftps", env.velocity_ftps)?;
            c.positive("acceleration_ftps2", env.acceleration_ftps2)?;
        }
        for (name, env) in self.envelope.rotational.named() {
            let c = Checker::new(&format!("envelope.rotational.{name}."));
            c.positive("angle_deg", env.angle_deg)?;
            c.at_most(
                "angle_deg",
                env.angle_deg,
                80.0,
                "the Euler-rate conversion needs |pitch| well below 90 deg",
            )?;
            c.positive("rate_radps", env.rate_radps)?;
            c.positive("acceleration_radps2", env.acceleration_radps2)?;
        }
        // Software limits (Table VI) must lie inside the hardware envelope (Table I).
        let tr = &self.translational;
        let te = &self.envelope.translational;
        for ((name, axis), (_, env)) in tr.named().into_iter().zip(te.named()) {
            let c = Checker::new(&format!("translational.{name}."));
            let what = format!("inside envelope.translational.{name}");
            c.at_most(
                "acceleration_limit_ftps2",
                axis.acceleration_limit_ftps2,
                env.acceleration_ftps2,
                &what,
            )?;
            c.at_most(
                "velocity_limit_ftps",
                axis.velocity_limit_ftps,
                env.velocity_ftps,
                &what,
            )?;
            c.at_most(
                "position_limit_ft",
                axis.position_limit_ft,
                env.position_ft,
                &what,
            )?;
        }
        let rr = &self.rotational;
        let re = &self.envelope.rotational;
        for ((name, axis), (_, env)) in rr.named().into_iter().zip(re.named()) {
            let c = Checker::new(&format!("rotational.{name}."));
            c.positive("highpass_omega_1_radps", axis.highpass_omega_1_radps)?;
            c.positive("highpass_omega_2_radps", axis.highpass_omega_2_radps)?;
            c.positive("highpass_zeta_1", axis.highpass_zeta_1)?;
            c.positive("highpass_zeta_2", axis.highpass_zeta_2)?;
            c.non_negative("gain", axis.gain)?;
            c.non_negative("centring_omega_radps", axis.centring_omega_radps)?;
            c.positive("rate_limit_radps", axis.rate_limit_radps)?;
            c.positive("angle_limit_rad", axis.angle_limit_rad)?;
            c.non_negative("feedforward_rate_gain_s", axis.feedforward_rate_gain_s)?;
            c.non_negative("feedforward_accel_gain_s2", axis.feedforward_accel_gain_s2)?;
            let what = format!("inside envelope.rotational.{name}");
            c.at_most(
                "rate_limit_radps",
                axis.rate_limit_radps,
                env.rate_radps,
                &what,
            )?;
            c.at_most(
                "angle_limit_rad",
                axis.angle_limit_rad,
                env.angle_deg * DEG_TO_RAD,
                &what,
            )?;
        }
        let c = Checker::new("tilt.");
        c.non_negative("x_omega_radps", self.tilt.x_omega_radps)?;
        c.non_negative("x_gain", self.tilt.x_gain)?;
        c.non_negative("y_omega_radps", self.tilt.y_omega_radps)?;
        c.non_negative("y_gain", self.tilt.y_gain)?;
        if self.tilt.z_omega_radps != 0.0 {
            return Err(c.err(
                "z_omega_radps",
                self.tilt.z_omega_radps,
                "0 (the vertical axis has no residual tilt)",
            ));
        }
        if self.tilt.z_gain != 0.0 {
            return Err(c.err(
                "z_gain",
                self.tilt.z_gain,
                "0 (the vertical axis has no residual tilt)",
            ));
        }
        c.positive("rate_limit_degps", self.tilt.rate_limit_degps)?;

        let c = Checker::new("platform.");
        c.positive("translational_lag_s", self.platform.translational_lag_s)?;
        c.positive(
            "rotational_omega_radps",
            self.platform.rotational_omega_radps,
        )?;
        c.positive("rotational_zeta", self.platform.rotational_zeta)?;

        let m = &self.modes;
        let c = Checker::new("modes.");
        c.positive("engage_ramp_s", m.engage_ramp_s)?;
        c.non_negative("pause_hold_s", m.pause_hold_s)?;
        c.positive("return_omega_radps", m.return_omega_radps)?;
        c.positive("return_limit_fraction", m.return_limit_fraction)?;
        c.at_most(
            "return_limit_fraction",
            m.return_limit_fraction,
            1.0,
            "a fraction of the limits",
        )?;
        if m.stale_input_ticks == 0 {
            return Err(c.err("stale_input_ticks", 0.0, "an integer >= 1"));
        }
        c.positive(
            "neutral_position_tolerance_m",
            m.neutral_position_tolerance_m,
        )?;
        c.positive(
            "neutral_velocity_tolerance_mps",
            m.neutral_velocity_tolerance_mps,
        )?;
        c.positive("neutral_angle_tolerance_rad", m.neutral_angle_tolerance_rad)?;
        c.positive(
            "neutral_rate_tolerance_radps",
            m.neutral_rate_tolerance_radps,
        )?;

        let c = Checker::new("input.");
        c.positive(
            "max_specific_force_mps2",
            self.input.max_specific_force_mps2,
        )?;
        c.positive("max_body_rate_radps", self.input.max_body_rate_radps)?;
        c.positive(
            "max_body_acceleration_radps2",
            self.input.max_body_acceleration_radps2,
        )?;
        c.positive("max_feedback_error_m", self.input.max_feedback_error_m)?;
        Ok(())
    }

    /// Convert to SI. Call after [`S01Config::validate`] (the constructors do).
    pub fn params(&self) -> Params {
        let tr = |a: &TranslationalAxisConfig,
                  env: &TranslationalEnvelope,
                  tilt: (f64, f64, f64)| TransParams {
            hp_omega_radps: [a.highpass_omega_1_radps, a.highpass_omega_2_radps],
            hp_zeta: [a.highpass_zeta_1, a.highpass_zeta_2],
            gain: a.gain,
            washout_omega_radps: a.washout_omega_radps,
            washout_zeta: a.washout_zeta,
            loop_gain: a.washout_input_gain,
            drift_gain_per_s: a.drift_correction_gain_per_s,
            drive_gain: a.drive_gain,
            accel_limit_mps2: a.acceleration_limit_ftps2 * FT_TO_M,
            vel_limit_mps: a.velocity_limit_ftps * FT_TO_M,
            pos_limit_m: a.position_limit_ft * FT_TO_M,
            env_accel_mps2: env.acceleration_ftps2 * FT_TO_M,
            env_vel_mps: env.velocity_ftps * FT_TO_M,
            env_pos_m: env.position_ft * FT_TO_M,
            tilt_omega_radps: tilt.0,
            tilt_gain: tilt.1,
            tilt_sign: tilt.2,
        };
        let t = &self.tilt;
        let te = &self.envelope.translational;
        let rot = |a: &RotationalAxisConfig, env: &RotationalEnvelope| RotParams {
            hp_omega_radps: [a.highpass_omega_1_radps, a.highpass_omega_2_radps],
            hp_zeta: [a.highpass_zeta_1, a.highpass_zeta_2],
            gain: a.gain,
            centring_omega_radps: a.centring_omega_radps,
            rate_limit_radps: a.rate_limit_radps,
            angle_limit_rad: a.angle_limit_rad,
            ff_rate_s: a.feedforward_rate_gain_s,
            ff_accel_s2: a.feedforward_accel_gain_s2,
            env_angle_rad: env.angle_deg * DEG_TO_RAD,
            env_rate_radps: env.rate_radps,
            env_accel_radps2: env.acceleration_radps2,
        };
        let re = &self.envelope.rotational;
        let m = &self.modes;
        Params {
            trans: [
                // x drives pitch tilt (nose up for forward acceleration): sign +1.
                tr(
                    &self.translational.x,
                    &te.x,
                    (t.x_omega_radps, t.x_gain, 1.0),
                ),
                // y drives roll tilt (roll left for positive f_y): sign -1.
                tr(
                    &self.translational.y,
                    &te.y,
                    (t.y_omega_radps, t.y_gain, -1.0),
                ),
                tr(&self.translational.z, &te.z, (0.0, 0.0, 1.0)),
            ],
            rot: [
                rot(&self.rotational.roll, &re.roll),
                rot(&self.rotational.pitch, &re.pitch),
                rot(&self.rotational.yaw, &re.yaw),
            ],
            tilt_rate_limit_radps: t.rate_limit_degps * DEG_TO_RAD,
            platform_lag_s: self.platform.translational_lag_s,
            servo_omega_radps: self.platform.rotational_omega_radps,
            servo_zeta: self.platform.rotational_zeta,
            engage_ramp_s: m.engage_ramp_s,
            pause_hold_s: m.pause_hold_s,
            return_omega_radps: m.return_omega_radps,
            return_fraction: m.return_limit_fraction,
            stale_ticks: m.stale_input_ticks,
            neutral_pos_m: m.neutral_position_tolerance_m,
            neutral_vel_mps: m.neutral_velocity_tolerance_mps,
            neutral_angle_rad: m.neutral_angle_tolerance_rad,
            neutral_rate_radps: m.neutral_rate_tolerance_radps,
            max_specific_force_mps2: self.input.max_specific_force_mps2,
            max_body_rate_radps: self.input.max_body_rate_radps,
            max_body_accel_radps2: self.input.max_body_acceleration_radps2,
            max_feedback_error_m: self.input.max_feedback_error_m,
        }
    }
}

/// One translational channel in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct TransParams {
    /// w_H1, w_H2.
    pub hp_omega_radps: [f64; 2],
    /// z_H1, z_H2.
    pub hp_zeta: [f64; 2],
    /// K_j.
    pub gain: f64,
    /// w_D.
    pub washout_omega_radps: f64,
    /// z_D.
    pub washout_zeta: f64,
    /// K_N.
    pub loop_gain: f64,
    /// K_E.
    pub drift_gain_per_s: f64,
    /// K_O.
    pub drive_gain: f64,
    /// Table VI acceleration limit.
    pub accel_limit_mps2: f64,
    /// Table VI velocity limit.
    pub vel_limit_mps: f64,
    /// Table VI position limit.
    pub pos_limit_m: f64,
    /// Table I acceleration.
    pub env_accel_mps2: f64,
    /// Table I velocity.
    pub env_vel_mps: f64,
    /// Table I displacement.
    pub env_pos_m: f64,
    /// w_L of the tilt this axis drives (0: none).
    pub tilt_omega_radps: f64,
    /// K_LL.
    pub tilt_gain: f64,
    /// +1 (x -> pitch) or -1 (y -> roll).
    pub tilt_sign: f64,
}

/// One rotational channel in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct RotParams {
    /// w_H1, w_H2.
    pub hp_omega_radps: [f64; 2],
    /// z_H1, z_H2.
    pub hp_zeta: [f64; 2],
    /// K_i.
    pub gain: f64,
    /// w_E.
    pub centring_omega_radps: f64,
    /// Table VI rate limit.
    pub rate_limit_radps: f64,
    /// Table VI angle limit.
    pub angle_limit_rad: f64,
    /// Feed-forward rate coefficient.
    pub ff_rate_s: f64,
    /// Feed-forward acceleration coefficient.
    pub ff_accel_s2: f64,
    /// Table I angle.
    pub env_angle_rad: f64,
    /// Table I rate.
    pub env_rate_radps: f64,
    /// Table I angular acceleration.
    pub env_accel_radps2: f64,
}

/// Every number the step uses, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// x, y, z.
    pub trans: [TransParams; 3],
    /// roll, pitch, yaw.
    pub rot: [RotParams; 3],
    /// Tilt-rate limit.
    pub tilt_rate_limit_radps: f64,
    /// Velocity-servo lag.
    pub platform_lag_s: f64,
    /// Rotational servo natural frequency.
    pub servo_omega_radps: f64,
    /// Rotational servo damping.
    pub servo_zeta: f64,
    /// Engage ramp duration.
    pub engage_ramp_s: f64,
    /// Pause hold duration.
    pub pause_hold_s: f64,
    /// Return-to-neutral natural frequency.
    pub return_omega_radps: f64,
    /// Fraction of the limits used by a return.
    pub return_fraction: f64,
    /// Staleness threshold in ticks.
    pub stale_ticks: u64,
    /// Neutral tolerances.
    pub neutral_pos_m: f64,
    /// Neutral tolerances.
    pub neutral_vel_mps: f64,
    /// Neutral tolerances.
    pub neutral_angle_rad: f64,
    /// Neutral tolerances.
    pub neutral_rate_radps: f64,
    /// Input plausibility.
    pub max_specific_force_mps2: f64,
    /// Input plausibility.
    pub max_body_rate_radps: f64,
    /// Input plausibility.
    pub max_body_accel_radps2: f64,
    /// Feedback tracking tolerance.
    pub max_feedback_error_m: f64,
}

/// Accept tick lengths from 20 Hz to 10 kHz (here, beside the error, so the washout, the
/// platform model and the safety checks share it without importing each other).
pub(crate) fn check_dt(dt_s: f64) -> Result<(), ConfigError> {
    if dt_s.is_finite() && (1e-4..=0.05).contains(&dt_s) {
        Ok(())
    } else {
        Err(ConfigError::BadTick(dt_s))
    }
}
