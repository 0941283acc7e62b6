//! Encounter geometry (seed 001 figure 5) with target-point repositioning.
//!
//! An encounter is a vortex pair, a chosen core (left or right), entry angles `psi_wv`, `theta_wv`
//! (the direction of the c.g. velocity relative to the vortex axis: the yaw-then-pitch Euler
//! angles from vortex axes to wind axes, with the pair wings-level) and a target point where the
//! c.g. is to pass, offset from the chosen core's centre (zero by default). Until the freeze point
//! the pair is moved every tick so that the c.g.'s current velocity ray points at the target point
//! and the axis keeps the entry angles to that velocity; then the pair is frozen in inertial space
//! (after which it only moves by its own transport model, if one is enabled).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::error::{
    ConfigError, WakeError, check_finite, check_finite_vec, finite, non_negative, positive,
};
use crate::pair::{PairSpec, VortexPair, VortexSide, WakeFrame, WindField};
use crate::profile::{CoreModel, Truncation};
use crate::strength::GeneratorCatalog;
use crate::transport::{DecayModel, Evolution, Transport};

/// Freeze point when the config names none: 2 s before the target point.
///
/// Why 2 s: on the seed 001 approach (about 59 m/s) the c.g. is then 118 m from the target
/// point, and at the Table V entry angles (7 to 15 deg) 14 to 31 m from the core axis, at or
/// beyond the 21.3 m edge of the truncated field, so the vortex is hardly felt yet; over 2 s the
/// path dispersion of a trimmed aircraft (residual accelerations of a few hundredths of g) stays
/// well under a metre, so the core is met; and a pilot who reacts (0.3-0.5 s) once the vortex is
/// felt still changes the path relative to a vortex that no longer follows him.
pub const DEFAULT_FREEZE_TIME_TO_GO_S: f64 = 2.0;

/// Core model of an encounter config (Lamb-Oseen sizes are derived from the strength).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum CoreConfig {
    /// Seed 001 eq. 1 with `eps = eddy_viscosity_ratio * Gamma0`. The age is `age_s`, or the one
    /// that puts the peak at `peak_radius_m`, or (neither given) the encounter's wake age.
    LambOseen {
        /// `eps / Gamma0` (seed 001: 0.0002).
        eddy_viscosity_ratio: f64,
        /// Vortex age `tau`, s.
        #[serde(default)]
        age_s: Option<f64>,
        /// Radius of peak tangential speed, m (sets `tau`).
        #[serde(default)]
        peak_radius_m: Option<f64>,
    },
    /// Seed 000 eq. 3.
    BurnhamHallock {
        /// Core radius (peak radius), m.
        core_radius_m: f64,
    },
    /// Seed 000 eq. 2.
    Gaussian {
        /// Gaussian radius `a`, m.
        core_radius_m: f64,
    },
    /// Solid-body core, potential outside.
    Rankine {
        /// Core radius, m.
        core_radius_m: f64,
    },
}

/// The `[encounter]` table of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncounterConfig {
    /// `false`: no encounter at all (seed 001 mixed such runs in); the other keys are ignored.
    #[serde(default = "default_true")]
    pub enabled: bool,
    /// The core the target point belongs to, seen from behind the generator.
    #[serde(default)]
    pub vortex: VortexSide,
    /// Circulation given directly, m^2/s (exclusive with `generator`).
    #[serde(default)]
    pub gamma0_m2ps: Option<f64>,
    /// Generator preset name in `config/wake/generators.toml`; the strength follows by Joukowski
    /// at the density given when the encounter is built.
    #[serde(default)]
    pub generator: Option<String>,
    /// Spacing of the core axes, m (default with a generator: its observed or `pi b / 4` value).
    #[serde(default)]
    pub spacing_m: Option<f64>,
    /// Core model.
    #[serde(default)]
    pub core: Option<CoreConfig>,
    /// Seed 001 truncation (absent: untruncated, exact potential far field).
    #[serde(default)]
    pub truncation: Option<Truncation>,
    /// Time evolution (default: stationary, as in the seeds).
    #[serde(default)]
    pub evolution: Evolution,
    /// Wake age at the start of the run, s (exclusive with `separation_m`).
    #[serde(default)]
    pub wake_age_s: Option<f64>,
    /// Distance behind the generator; wake age = separation / generator speed, m.
    #[serde(default)]
    pub separation_m: Option<f64>,
    /// Generator speed for `separation_m` when no generator preset is named, m/s.
    #[serde(default)]
    pub generator_speed_mps: Option<f64>,
    /// Azimuth of the c.g. velocity relative to the vortex axis, deg (positive: to the right).
    #[serde(default)]
    pub psi_wv_deg: Option<f64>,
    /// Elevation of the c.g. velocity relative to the vortex axis, deg (positive: up).
    #[serde(default)]
    pub theta_wv_deg: Option<f64>,
    /// Target point minus core centre along the wake frame's right axis, m.
    #[serde(default)]
    pub target_offset_right_m: f64,
    /// Target point minus core centre along the wake frame's down axis, m.
    #[serde(default)]
    pub target_offset_down_m: f64,
    /// Height of the target point above the runway, m (exclusive with `encounter_time_s`).
    #[serde(default)]
    pub encounter_height_m: Option<f64>,
    /// Run time at which the c.g. is to reach the target point, s (seed 000 style).
    #[serde(default)]
    pub encounter_time_s: Option<f64>,
    /// Freeze when the time to go to the target point drops to this, s (default 2 s).
    #[serde(default)]
    pub freeze_time_to_go_s: Option<f64>,
    /// Freeze when the distance to go along the velocity drops to this, m.
    #[serde(default)]
    pub freeze_distance_to_go_m: Option<f64>,
    /// How the pair is placed on the freeze tick (default `predicted_path`).
    #[serde(default)]
    pub freeze_aim: FreezeAim,
    /// `predicted_path`: a predicted miss below this ends the correction, m (default 0.1 m,
    /// about twice what the per-tick sampling resolves; each further correction costs one more
    /// prediction of about 2 s of flight).
    #[serde(default = "default_freeze_aim_tolerance_m")]
    pub freeze_aim_tolerance_m: f64,
    /// `predicted_path`: at most this many predictions (default 5). Each one but the last is
    /// followed by a correction and checked by the next; with 1 the single correction is applied
    /// unchecked (cheap: for sweeps whose pilot model moves the controls after the freeze anyway).
    #[serde(default = "default_freeze_aim_max_predictions")]
    pub freeze_aim_max_predictions: u32,
}

/// Default of `freeze_aim_max_predictions`.
pub const DEFAULT_FREEZE_AIM_MAX_PREDICTIONS: u32 = 5;

fn default_freeze_aim_max_predictions() -> u32 {
    DEFAULT_FREEZE_AIM_MAX_PREDICTIONS
}

/// Default of `freeze_aim_tolerance_m`, m.
pub const DEFAULT_FREEZE_AIM_TOLERANCE_M: f64 = 0.1;

fn default_freeze_aim_tolerance_m() -> f64 {
    DEFAULT_FREEZE_AIM_TOLERANCE_M
}

/// How the frozen pair is aimed.
///
/// The seed's repositioning points the c.g.'s *current velocity* at the target point. Over the
/// seconds to go, rates left by the pilot's last inputs bend the path and the wake itself pushes
/// the aircraft, so the core is missed by metres. With `predicted_path` the simulation that
/// owns the aircraft flies it ahead from the freeze tick with the controls held (wake, turbulence
/// and gusts included), and shifts the frozen pair across its axis until that predicted path
/// passes through the target point (`EncounterState::correct_aim`). The wake crate only moves
/// the pair; the prediction is the caller's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FreezeAim {
    /// Correct the frozen placement so the predicted path meets the target point.
    #[default]
    PredictedPath,
    /// Seed 001: the current velocity ray only.
    VelocityRay,
}

fn default_true() -> bool {
    true
}

impl EncounterConfig {
    /// A config meaning "no encounter".
    pub fn none() -> Self {
        Self {
            enabled: false,
            vortex: VortexSide::Right,
            gamma0_m2ps: None,
            generator: None,
            spacing_m: None,
            core: None,
            truncation: None,
            evolution: Evolution::default(),
            wake_age_s: None,
            separation_m: None,
            generator_speed_mps: None,
            psi_wv_deg: None,
            theta_wv_deg: None,
            target_offset_right_m: 0.0,
            target_offset_down_m: 0.0,
            encounter_height_m: None,
            encounter_time_s: None,
            freeze_time_to_go_s: None,
            freeze_distance_to_go_m: None,
            freeze_aim: FreezeAim::default(),
            freeze_aim_tolerance_m: DEFAULT_FREEZE_AIM_TOLERANCE_M,
            freeze_aim_max_predictions: DEFAULT_FREEZE_AIM_MAX_PREDICTIONS,
        }
    }

    /// Check the config on its own (generator names are checked when built against a catalog).
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !self.enabled {
            return Ok(());
        }
        let f = |k: &str| format!("encounter.{k}");
        match (&self.gamma0_m2ps, &self.generator) {
            (Some(g), None) => positive(&f("gamma0_m2ps"), *g)?,
            (None, Some(_)) => {}
            (Some(_), Some(_)) => {
                return Err(ConfigError::new(
                    f("gamma0_m2ps"),
                    "either gamma0_m2ps or generator, not both",
                    "both",
                ));
            }
            (None, None) => {
                return Err(ConfigError::new(
                    f("gamma0_m2ps"),
                    "gamma0_m2ps or generator",
                    "neither",
                ));
            }
        }
        match self.spacing_m {
            Some(s) => positive(&f("spacing_m"), s)?,
            None if self.generator.is_none() => {
                return Err(ConfigError::new(
                    f("spacing_m"),
                    "a spacing (needed without a generator)",
                    "none",
                ));
            }
            None => {}
        }
        if self.wake_age_s.is_some() && self.separation_m.is_some() {
            return Err(ConfigError::new(
                f("wake_age_s"),
                "either wake_age_s or separation_m, not both",
                "both",
            ));
        }
        if let Some(a) = self.wake_age_s {
            non_negative(&f("wake_age_s"), a)?;
        }
        if let Some(s) = self.separation_m {
            non_negative(&f("separation_m"), s)?;
            match self.generator_speed_mps {
                Some(v) => positive(&f("generator_speed_mps"), v)?,
                None if self.generator.is_none() => {
                    return Err(ConfigError::new(
                        f("generator_speed_mps"),
                        "a generator speed (separation_m without a generator)",
                        "none",
                    ));
                }
                None => {}
            }
        } else if let Some(v) = self.generator_speed_mps {
            positive(&f("generator_speed_mps"), v)?;
        }
        let has_wake_age = self.wake_age_s.is_some() || self.separation_m.is_some();
        let core = self
            .core
            .ok_or_else(|| ConfigError::new(f("core"), "a [encounter.core] table", "none"))?;
        let mut core_age = false;
        match core {
            CoreConfig::LambOseen {
                eddy_viscosity_ratio,
                age_s,
                peak_radius_m,
            } => {
                positive(&f("core.eddy_viscosity_ratio"), eddy_viscosity_ratio)?;
                match (age_s, peak_radius_m) {
                    (Some(_), Some(_)) => {
                        return Err(ConfigError::new(
                            f("core.age_s"),
                            "either age_s or peak_radius_m, not both",
                            "both",
                        ));
                    }
                    (Some(a), None) => positive(&f("core.age_s"), a)?,
                    (None, Some(r)) => positive(&f("core.peak_radius_m"), r)?,
                    (None, None) if !has_wake_age => {
                        return Err(ConfigError::new(
                            f("core.age_s"),
                            "age_s or peak_radius_m (or an encounter wake_age_s / separation_m)",
                            "none",
                        ));
                    }
                    (None, None) => {}
                }
                core_age = true;
            }
            CoreConfig::BurnhamHallock { core_radius_m }
            | CoreConfig::Gaussian { core_radius_m }
            | CoreConfig::Rankine { core_radius_m } => {
                positive(&f("core.core_radius_m"), core_radius_m)?
            }
        }
        if let Some(t) = self.truncation {
            t.validate(&f("truncation"))?;
        }
        self.evolution.validate(&f("evolution"))?;
        if self.evolution.core_aging && !core_age {
            return Err(ConfigError::new(
                f("evolution.core_aging"),
                "false unless the core is lamb_oseen",
                "true",
            ));
        }
        if self.evolution.decay != DecayModel::None && !has_wake_age && !core_age {
            return Err(ConfigError::new(
                f("wake_age_s"),
                "a wake age (wake_age_s or separation_m) for the decay model",
                "none",
            ));
        }
        for (key, v) in [
            ("psi_wv_deg", self.psi_wv_deg),
            ("theta_wv_deg", self.theta_wv_deg),
        ] {
            match v {
                Some(a) if a.is_finite() && a.abs() < 90.0 => {}
                Some(a) => {
                    return Err(ConfigError::new(f(key), "an angle within (-90, 90) deg", a));
                }
                None => return Err(ConfigError::new(f(key), "an entry angle in deg", "none")),
            }
        }
        positive(&f("freeze_aim_tolerance_m"), self.freeze_aim_tolerance_m)?;
        if !(1..=20).contains(&self.freeze_aim_max_predictions) {
            return Err(ConfigError::new(
                f("freeze_aim_max_predictions"),
                "a whole number from 1 to 20",
                self.freeze_aim_max_predictions,
            ));
        }
        finite(&f("target_offset_right_m"), self.target_offset_right_m)?;
        finite(&f("target_offset_down_m"), self.target_offset_down_m)?;
        match (self.encounter_height_m, self.encounter_time_s) {
            (Some(h), None) => positive(&f("encounter_height_m"), h)?,
            (None, Some(t)) => non_negative(&f("encounter_time_s"), t)?,
            (Some(_), Some(_)) => {
                return Err(ConfigError::new(
                    f("encounter_height_m"),
                    "either encounter_height_m or encounter_time_s, not both",
                    "both",
                ));
            }
            (None, None) => {
                return Err(ConfigError::new(
                    f("encounter_height_m"),
                    "encounter_height_m or encounter_time_s",
                    "neither",
                ));
            }
        }
        match (self.freeze_time_to_go_s, self.freeze_distance_to_go_m) {
            (Some(_), Some(_)) => {
                return Err(ConfigError::new(
                    f("freeze_time_to_go_s"),
                    "either freeze_time_to_go_s or freeze_distance_to_go_m, not both",
                    "both",
                ));
            }
            (Some(t), None) => non_negative(&f("freeze_time_to_go_s"), t)?,
            (None, Some(d)) => non_negative(&f("freeze_distance_to_go_m"), d)?,
            (None, None) => {}
        }
        if self.evolution.transport == Transport::GroundEffect
            && let Some(h) = self.encounter_height_m
            && h + self.target_offset_down_m <= 0.0
        {
            return Err(ConfigError::new(
                f("target_offset_down_m"),
                "a core above the runway (encounter_height_m - offset > 0) for ground effect",
                self.target_offset_down_m,
            ));
        }
        Ok(())
    }

    /// Resolve strength, spacing, core and age into a pair description. `air_density_kgpm3` is
    /// used only with a generator preset (Joukowski); `None` if the encounter is disabled.
    pub fn pair_spec(
        &self,
        catalog: Option<&GeneratorCatalog>,
        air_density_kgpm3: f64,
    ) -> Result<Option<PairSpec>, WakeError> {
        if !self.enabled {
            return Ok(None);
        }
        self.validate()?;
        let generator = match &self.generator {
            Some(name) => {
                let cat = catalog.ok_or_else(|| WakeError::UnknownGenerator(name.clone()))?;
                cat.validate()?;
                Some((cat.get(name)?, cat.gravity_mps2))
            }
            None => None,
        };
        let gamma0_m2ps = match (self.gamma0_m2ps, generator) {
            (Some(g), _) => g,
            (None, Some((g, gravity))) => g.circulation_m2ps(gravity, air_density_kgpm3)?,
            (None, None) => {
                return Err(ConfigError::new(
                    "encounter.gamma0_m2ps",
                    "gamma0_m2ps or generator",
                    "neither",
                )
                .into());
            }
        };
        let spacing_m = match (self.spacing_m, generator) {
            (Some(s), _) => s,
            (None, Some((g, _))) => g.vortex_spacing_m(),
            (None, None) => {
                return Err(ConfigError::new("encounter.spacing_m", "a spacing", "none").into());
            }
        };
        let wake_age_s = match (self.wake_age_s, self.separation_m) {
            (Some(a), _) => Some(a),
            (None, Some(sep)) => {
                let speed = self
                    .generator_speed_mps
                    .or(generator.map(|(g, _)| g.speed_mps))
                    .ok_or_else(|| {
                        ConfigError::new(
                            "encounter.generator_speed_mps",
                            "a generator speed",
                            "none",
                        )
                    })?;
                Some(sep / speed)
            }
            (None, None) => None,
        };
        // Validation guarantees a core table.
        let core_cfg = self
            .core
            .ok_or_else(|| ConfigError::new("encounter.core", "a core table", "none"))?;
        let core = match core_cfg {
            CoreConfig::LambOseen {
                eddy_viscosity_ratio,
                age_s,
                peak_radius_m,
            } => {
                let eps = eddy_viscosity_ratio * gamma0_m2ps;
                let tau = match (age_s, peak_radius_m, wake_age_s) {
                    (Some(a), _, _) => a,
                    (None, Some(r), _) => CoreModel::lamb_oseen_age_for_peak_radius_s(eps, r),
                    (None, None, Some(a)) => a,
                    (None, None, None) => {
                        return Err(ConfigError::new(
                            "encounter.core.age_s",
                            "a Lamb-Oseen age",
                            "none",
                        )
                        .into());
                    }
                };
                positive("encounter.core.age_s (resolved)", tau)?;
                CoreModel::LambOseen {
                    eddy_viscosity_m2ps: eps,
                    age_s: tau,
                }
            }
            CoreConfig::BurnhamHallock { core_radius_m } => {
                CoreModel::BurnhamHallock { core_radius_m }
            }
            CoreConfig::Gaussian { core_radius_m } => CoreModel::Gaussian { core_radius_m },
            CoreConfig::Rankine { core_radius_m } => CoreModel::Rankine { core_radius_m },
        };
        let initial_age_s = match (wake_age_s, core) {
            (Some(a), _) => a,
            (None, CoreModel::LambOseen { age_s, .. }) => age_s,
            (None, _) => 0.0,
        };
        let spec = PairSpec {
            gamma0_m2ps,
            spacing_m,
            core,
            truncation: self.truncation,
            evolution: self.evolution,
            initial_age_s,
        };
        spec.validate()?;
        Ok(Some(spec))
    }
}

/// Where the target point is, each tick before the freeze.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AimMode {
    /// Where the current velocity ray reaches this height above the runway, m.
    Height(f64),
    /// `V (t_enc - t)` ahead of the c.g. along the current velocity; the run time `t_enc`, s.
    Time(f64),
}

/// When to freeze the pair in inertial space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FreezeRule {
    /// Time to go to the target point at or below this, s.
    TimeToGo(f64),
    /// Distance to go along the velocity at or below this, m.
    DistanceToGo(f64),
}

/// What the last `update` did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EncounterStatus {
    /// No encounter in this run.
    NoEncounter,
    /// The pair was repositioned this tick.
    Tracking,
    /// The target could not be aimed at this tick (zero velocity, or the velocity ray does not
    /// reach the encounter height): the pair stays where it was.
    Holding,
    /// The pair is frozen in inertial space.
    Frozen,
}

/// The encounter geometry of one resolved config.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EncounterGeometry {
    /// The core the target point belongs to.
    pub side: VortexSide,
    /// Entry azimuth, rad.
    pub psi_wv_rad: f64,
    /// Entry elevation, rad.
    pub theta_wv_rad: f64,
    /// Target point minus core centre in wake axes (0, right, down), m.
    pub target_offset_wake_m: DVec3,
    /// Target point rule.
    pub aim: AimMode,
    /// Freeze rule.
    pub freeze: FreezeRule,
}

/// The wake frame whose axis makes the entry angles with the velocity direction `u_ned`, with the
/// pair wings-level (its right axis horizontal). `None` for a zero or vertical velocity.
///
/// Exact when `|sin(flight path)| <= sqrt(cos^2 theta cos^2 psi + sin^2 theta)` (every Table V
/// angle on any plausible path); beyond that no wings-level pair makes the angles and the nearest
/// axis elevation is used.
pub fn frame_for_entry(u_ned: DVec3, psi_wv_rad: f64, theta_wv_rad: f64) -> Option<WakeFrame> {
    let u = u_ned.try_normalize()?;
    if u.x.hypot(u.y) < 1e-12 {
        return None;
    }
    // Velocity in wake axes: yaw psi, then pitch theta from the axis.
    let (sp, cp) = psi_wv_rad.sin_cos();
    let (st, ct) = theta_wv_rad.sin_cos();
    let (u1, u2, u3) = (ct * cp, ct * sp, -st);
    // Axis elevation g solves sin(g) u1 - cos(g) u3 = -u.z (z row of the NED rotation).
    let a = u1;
    let b = -u3;
    let r = a.hypot(b);
    if r < 1e-12 {
        return None;
    }
    let g = (-u.z / r).clamp(-1.0, 1.0).asin() - b.atan2(a);
    let (sg, cg) = g.sin_cos();
    // Horizontal heading of the velocity in a frame of heading 0 and elevation g.
    let wx = cg * u1 + sg * u3;
    let wy = u2;
    let heading = u.y.atan2(u.x) - wy.atan2(wx);
    Some(WakeFrame::from_heading_elevation(heading, g))
}

/// Entry angles `(psi, theta)` of velocity `v_ned` relative to a wake frame, rad.
pub fn entry_angles_rad(frame: &WakeFrame, v_ned: DVec3) -> (f64, f64) {
    let w = frame.wake_from_ned(v_ned.normalize_or_zero());
    (w.y.atan2(w.x), (-w.z).clamp(-1.0, 1.0).asin())
}

/// Prediction sub-step cap per tick before the freeze: a coarse look-ahead, redone every tick.
const TRACKING_PREDICTION_MAX_SUBSTEPS: u32 = 16;
/// Prediction sub-step cap on the freeze tick: with the default 2 s to go this is the 0.05 s
/// sub-step of `step`, so the frozen pair's own motion brings the core to the target to ~1e-9 m.
const FINAL_PREDICTION_MAX_SUBSTEPS: u32 = 256;

/// The run-time encounter: the pair, the repositioning and the freeze.
#[derive(Debug, Clone, PartialEq)]
pub struct EncounterState {
    geometry: Option<EncounterGeometry>,
    pair: Option<VortexPair>,
    placed: bool,
    frozen: bool,
    freeze_tick: Option<u64>,
    freeze_time_s: Option<f64>,
    freeze_velocity_ned_mps: Option<DVec3>,
    predicted_shift_ned_m: DVec3,
    aim_correction_ned_m: DVec3,
    /// How much of `aim_correction_ned_m` the pair has drifted so far.
    aim_drifted_ned_m: DVec3,
    /// Drift of the aim correction: from the freeze time over this many seconds.
    aim_drift_s: f64,
    target_ned_m: Option<DVec3>,
    time_to_go_s: Option<f64>,
    distance_to_go_m: Option<f64>,
    last_t_s: Option<f64>,
    last_tick: Option<u64>,
    status: EncounterStatus,
}

impl EncounterState {
    /// A run without an encounter: the field is zero everywhere.
    pub fn none() -> Self {
        Self {
            geometry: None,
            pair: None,
            placed: false,
            frozen: false,
            freeze_tick: None,
            freeze_time_s: None,
            freeze_velocity_ned_mps: None,
            predicted_shift_ned_m: DVec3::ZERO,
            aim_correction_ned_m: DVec3::ZERO,
            aim_drifted_ned_m: DVec3::ZERO,
            aim_drift_s: 0.0,
            target_ned_m: None,
            time_to_go_s: None,
            distance_to_go_m: None,
            last_t_s: None,
            last_tick: None,
            status: EncounterStatus::NoEncounter,
        }
    }

    /// Build from a config; `catalog` resolves `generator`, `air_density_kgpm3` is the density
    /// for Joukowski (ignored when `gamma0_m2ps` is given).
    pub fn new(
        cfg: &EncounterConfig,
        catalog: Option<&GeneratorCatalog>,
        air_density_kgpm3: f64,
    ) -> Result<Self, WakeError> {
        let Some(spec) = cfg.pair_spec(catalog, air_density_kgpm3)? else {
            return Ok(Self::none());
        };
        // Validated: both angles and one aim rule are present.
        let psi = cfg.psi_wv_deg.unwrap_or(0.0).to_radians();
        let theta = cfg.theta_wv_deg.unwrap_or(0.0).to_radians();
        let aim = match (cfg.encounter_height_m, cfg.encounter_time_s) {
            (Some(h), _) => AimMode::Height(h),
            (None, Some(t)) => AimMode::Time(t),
            (None, None) => {
                return Err(ConfigError::new(
                    "encounter.encounter_height_m",
                    "an aim rule",
                    "none",
                )
                .into());
            }
        };
        let freeze = match (cfg.freeze_time_to_go_s, cfg.freeze_distance_to_go_m) {
            (_, Some(d)) => FreezeRule::DistanceToGo(d),
            (Some(t), None) => FreezeRule::TimeToGo(t),
            (None, None) => FreezeRule::TimeToGo(DEFAULT_FREEZE_TIME_TO_GO_S),
        };
        let geometry = EncounterGeometry {
            side: cfg.vortex,
            psi_wv_rad: psi,
            theta_wv_rad: theta,
            target_offset_wake_m: DVec3::new(
                0.0,
                cfg.target_offset_right_m,
                cfg.target_offset_down_m,
            ),
            aim,
            freeze,
        };
        Self::from_parts(spec, geometry)
    }

    /// Build from a resolved pair and geometry.
    pub fn from_parts(spec: PairSpec, geometry: EncounterGeometry) -> Result<Self, WakeError> {
        // Parked until the first update places it; the field reads zero until then.
        let pair = VortexPair::new(spec, DVec3::ZERO, DVec3::X)?;
        let mut s = Self::none();
        s.geometry = Some(geometry);
        s.pair = Some(pair);
        s.status = EncounterStatus::Holding;
        Ok(s)
    }

    /// Advance to tick `tick` at run time `t_s` with the c.g. at `cg_ned_m` moving at
    /// `vel_ned_mps` (inertial, NED). Before the freeze the pair is repositioned (its own state
    /// held at the configured values, its motion over the time to go predicted); from the freeze
    /// on it stays in inertial space and evolves by its transport and decay models.
    pub fn update(
        &mut self,
        tick: u64,
        t_s: f64,
        cg_ned_m: DVec3,
        vel_ned_mps: DVec3,
    ) -> Result<EncounterStatus, WakeError> {
        check_finite("t_s", t_s)?;
        check_finite_vec("cg_ned_m", cg_ned_m)?;
        check_finite_vec("vel_ned_mps", vel_ned_mps)?;
        if let Some(last) = self.last_t_s
            && t_s < last
        {
            return Err(WakeError::Input {
                what: "t_s",
                expected: "a time not before the last update",
                got: format!("{t_s}"),
            });
        }
        if let Some(last) = self.last_tick
            && tick < last
        {
            return Err(WakeError::Input {
                what: "tick",
                expected: "a tick not before the last update",
                got: format!("{tick}"),
            });
        }
        let dt = self.last_t_s.map_or(0.0, |last| t_s - last);
        self.last_t_s = Some(t_s);
        self.last_tick = Some(tick);
        let (Some(geom), Some(pair)) = (self.geometry, self.pair.as_mut()) else {
            self.status = EncounterStatus::NoEncounter;
            return Ok(self.status);
        };
        let speed = vel_ned_mps.length();
        if self.frozen {
            // Only the frozen pair evolves: before the freeze it is a virtual wake held at its
            // configured state (age, spacing, strength), so those describe the wake as met.
            pair.step(dt)?;
            // The aim correction's drift (see `correct_aim`).
            if self.aim_correction_ned_m != DVec3::ZERO {
                let since = t_s - self.freeze_time_s.unwrap_or(t_s);
                let share = if self.aim_drift_s > 0.0 {
                    (since / self.aim_drift_s).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let want = self.aim_correction_ned_m * share;
                pair.translate(want - self.aim_drifted_ned_m);
                self.aim_drifted_ned_m = want;
            }
            if let Some(target) = self.target_ned_m
                && speed > 0.0
            {
                let ttg = (target - cg_ned_m).dot(vel_ned_mps) / (speed * speed);
                self.time_to_go_s = Some(ttg);
                self.distance_to_go_m = Some(ttg * speed);
            }
            self.status = EncounterStatus::Frozen;
            return Ok(self.status);
        }

        let u = vel_ned_mps / speed;
        let aim = if speed > 0.0 {
            match geom.aim {
                AimMode::Height(h) => {
                    let s = (-h - cg_ned_m.z) / u.z;
                    if s.is_finite() && s >= 0.0 {
                        Some(s / speed)
                    } else {
                        None
                    }
                }
                AimMode::Time(t_enc) => Some((t_enc - t_s).max(0.0)),
            }
        } else {
            None
        };
        let frame = if speed > 0.0 {
            frame_for_entry(u, geom.psi_wv_rad, geom.theta_wv_rad)
        } else {
            None
        };
        let (Some(ttg), Some(frame)) = (aim, frame) else {
            self.status = EncounterStatus::Holding;
            self.time_to_go_s = None;
            self.distance_to_go_m = None;
            return Ok(self.status);
        };
        let target = cg_ned_m + vel_ned_mps * ttg;
        let core_at_target = target - frame.ned_from_wake(geom.target_offset_wake_m);
        let freeze_now = match geom.freeze {
            FreezeRule::TimeToGo(limit) => ttg <= limit,
            FreezeRule::DistanceToGo(limit) => ttg * speed <= limit,
        };
        self.predicted_shift_ned_m = Self::place_predicted(
            pair,
            geom.side,
            core_at_target,
            frame,
            ttg,
            self.predicted_shift_ned_m,
            freeze_now,
        )?;
        self.placed = true;
        self.target_ned_m = Some(target);
        self.time_to_go_s = Some(ttg);
        self.distance_to_go_m = Some(ttg * speed);
        if freeze_now {
            self.frozen = true;
            self.freeze_tick = Some(tick);
            self.freeze_time_s = Some(t_s);
            self.freeze_velocity_ned_mps = Some(vel_ned_mps);
            self.status = EncounterStatus::Frozen;
        } else {
            self.status = EncounterStatus::Tracking;
        }
        Ok(self.status)
    }

    /// Place the pair so that core `side` is at `core_ned_m` after `horizon_s` of its own
    /// evolution (for a stationary pair: now); returns the predicted motion of that core.
    ///
    /// Ground effect makes the motion depend on the height, so the placement is a fixed point.
    /// Before the freeze one coarse iteration per tick, warm-started from the previous tick's
    /// `shift_guess`, tracks it (the pair is re-placed every tick anyway); on the freeze tick
    /// (`final_placement`) it is iterated to convergence with fine sub-steps.
    fn place_predicted(
        pair: &mut VortexPair,
        side: VortexSide,
        core_ned_m: DVec3,
        frame: WakeFrame,
        horizon_s: f64,
        shift_guess: DVec3,
        final_placement: bool,
    ) -> Result<DVec3, WakeError> {
        let transport = pair.spec().evolution.transport;
        if transport == Transport::Stationary || horizon_s <= 0.0 {
            pair.place_core(side, core_ned_m, frame);
            return Ok(DVec3::ZERO);
        }
        let (iterations, max_substeps) = match (final_placement, transport) {
            (true, Transport::GroundEffect) => (4, FINAL_PREDICTION_MAX_SUBSTEPS),
            (true, _) => (1, FINAL_PREDICTION_MAX_SUBSTEPS),
            (false, _) => (1, TRACKING_PREDICTION_MAX_SUBSTEPS),
        };
        let mut shift = shift_guess;
        pair.place_core(side, core_ned_m - shift, frame);
        for _ in 0..iterations {
            let mut future = pair.clone();
            future.advance(horizon_s, max_substeps)?;
            shift = future.core_ned_m(side) - pair.core_ned_m(side);
            pair.place_core(side, core_ned_m - shift, frame);
        }
        Ok(shift)
    }

    /// Move the frozen pair (and its target point) by `shift_ned_m` across its axis: the
    /// caller's correction of the aim from a predicted path (see `FreezeAim`). The component
    /// along the axis is dropped, so the encounter's entry angles and timing are unchanged.
    ///
    /// The pair does not jump: from the freeze it drifts across its axis at a constant velocity
    /// and covers the shift over the time to go at the freeze (as a crosswind drifts a real
    /// wake), so the field the aircraft may already feel (at +-15 deg it is inside the other
    /// core's reach at the freeze) changes smoothly. Calls add up; only on the freeze tick,
    /// before the pair has evolved.
    pub fn correct_aim(&mut self, shift_ned_m: DVec3) -> Result<(), WakeError> {
        check_finite_vec("shift_ned_m", shift_ned_m)?;
        let on_freeze_tick = self.frozen && self.freeze_tick == self.last_tick;
        let pair = match self.pair.as_ref() {
            Some(p) if on_freeze_tick && p.elapsed_s() == 0.0 => p,
            _ => {
                return Err(WakeError::Input {
                    what: "correct_aim",
                    expected: "a call on the freeze tick, before the pair evolves",
                    got: format!("frozen = {}, tick {:?}", self.frozen, self.last_tick),
                });
            }
        };
        let axis = pair.frame().axis_ned;
        let shift = shift_ned_m - axis * shift_ned_m.dot(axis);
        self.aim_correction_ned_m += shift;
        self.aim_drift_s = self.time_to_go_s.unwrap_or(0.0).max(0.0);
        if let Some(t) = self.target_ned_m.as_mut() {
            *t += shift;
        }
        Ok(())
    }

    /// Velocity of the aim correction's drift, NED, m/s (zero without one, or once it is over).
    pub fn aim_drift_velocity_ned_mps(&self) -> DVec3 {
        if self.aim_drift_s > 0.0 && self.aim_drifted_ned_m != self.aim_correction_ned_m {
            self.aim_correction_ned_m / self.aim_drift_s
        } else {
            DVec3::ZERO
        }
    }

    /// The total `correct_aim` shift set on the freeze tick, NED, m (zero without one); the pair
    /// has drifted all of it by the time to go at the freeze.
    pub fn aim_correction_ned_m(&self) -> DVec3 {
        self.aim_correction_ned_m
    }

    /// The vortex pair, once placed (None: no encounter, or not yet placed).
    pub fn field(&self) -> Option<&VortexPair> {
        self.pair.as_ref().filter(|_| self.placed)
    }

    /// The resolved geometry (None: no encounter).
    pub fn geometry(&self) -> Option<&EncounterGeometry> {
        self.geometry.as_ref()
    }

    /// True once the pair is frozen in inertial space.
    pub fn is_frozen(&self) -> bool {
        self.frozen
    }

    /// Tick and run time of the freeze.
    pub fn freeze_tick(&self) -> Option<u64> {
        self.freeze_tick
    }

    /// Run time of the freeze, s.
    pub fn freeze_time_s(&self) -> Option<f64> {
        self.freeze_time_s
    }

    /// The c.g. velocity at the freeze, NED, m/s.
    pub fn freeze_velocity_ned_mps(&self) -> Option<DVec3> {
        self.freeze_velocity_ned_mps
    }

    /// Status of the last update.
    pub fn status(&self) -> EncounterStatus {
        self.status
    }

    /// Current target point (fixed after the freeze), NED, m.
    pub fn target_ned_m(&self) -> Option<DVec3> {
        self.target_ned_m
    }

    /// Time to go to the target point (after the freeze: to the closest approach along the
    /// current velocity), s.
    pub fn time_to_go_s(&self) -> Option<f64> {
        self.time_to_go_s
    }

    /// Distance to go along the velocity, m.
    pub fn distance_to_go_m(&self) -> Option<f64> {
        self.distance_to_go_m
    }

    /// Distance from a point to the chosen core's axis (infinite with no placed field), m.
    pub fn core_distance_m(&self, point_ned_m: DVec3) -> f64 {
        match (self.field(), self.geometry) {
            (Some(p), Some(g)) => p.distance_to_core_m(g.side, point_ned_m),
            _ => f64::INFINITY,
        }
    }

    /// Distance from a point to the nearer core axis (infinite with no placed field), m.
    pub fn distance_to_axes_m(&self, point_ned_m: DVec3) -> f64 {
        self.field()
            .map_or(f64::INFINITY, |p| p.distance_to_axes_m(point_ned_m))
    }

    /// Radius about each axis beyond which nothing is induced (0 with no field), m.
    pub fn influence_radius_m(&self) -> f64 {
        self.field().map_or(0.0, |p| p.influence_radius_m())
    }

    /// False when the field is exactly zero within `radius_m` of `centre_ned_m` (always false
    /// with no placed field).
    pub fn reaches(&self, centre_ned_m: DVec3, radius_m: f64) -> bool {
        self.field()
            .is_some_and(|p| p.reaches(centre_ned_m, radius_m))
    }

    /// Fill `out[i]` with the induced air velocity at `points_ned_m[i]` (NED, m/s); zero when
    /// there is no placed field.
    pub fn wind_ned_mps(&self, points_ned_m: &[DVec3], out: &mut [DVec3]) {
        match self.field() {
            Some(p) => p.wind_ned_mps(points_ned_m, out),
            None => out.iter_mut().for_each(|o| *o = DVec3::ZERO),
        }
    }

    /// `VortexPair::wind_rigid_mps` of the placed pair; zero when there is none.
    pub fn wind_rigid_mps(
        &self,
        origin_ned_m: DVec3,
        ned_from_body: &glam::DMat3,
        points_body_m: [&[f64]; 3],
        points_radius_m: f64,
        out_body_mps: [&mut [f64]; 3],
    ) {
        match self.field() {
            Some(p) => p.wind_rigid_mps(
                origin_ned_m,
                ned_from_body,
                points_body_m,
                points_radius_m,
                out_body_mps,
            ),
            None => out_body_mps.into_iter().for_each(|o| o.fill(0.0)),
        }
    }
}

impl WindField for EncounterState {
    fn wind_ned_mps(&self, points_ned_m: &[DVec3], out: &mut [DVec3]) {
        EncounterState::wind_ned_mps(self, points_ned_m, out);
    }

    fn reaches(&self, center_ned_m: DVec3, radius_m: f64) -> bool {
        EncounterState::reaches(self, center_ned_m, radius_m)
    }
}
