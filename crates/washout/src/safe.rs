//! SAFE, the six-axis frequency evaluation of seed Appendix A, as a pure function: each
//! channel is driven by a sum of sinusoids (about a minute of record after a settling
//! time), and gain and phase at each drive frequency come from the DFT of input and output
//! at exactly that frequency (the record holds a whole number of periods of every drive
//! frequency, so the bins do not leak). Variants: washout alone, washout with the platform
//! model, each with and without roll feed-forward, and the platform model alone (the seed's
//! figure 15). Each row carries the analytic (continuous) transfer function for comparison.
//!
//! Unlike the seed's hardware run, which drove all six axes at once, each axis is driven on
//! its own, so cross-couplings (gravity compensation) cannot leak into another axis' bins.

use thiserror::Error;

use crate::config::{ConfigError, S01Config};
use crate::platform::{PlatformModel, drive_velocity};
use crate::tf::{self, Complex, Tf};
use crate::types::{Mode, MotionCommand, MotionInput};
use crate::washout::Washout;

/// A motion axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SafeChannel {
    /// Longitudinal.
    X,
    /// Lateral.
    Y,
    /// Vertical.
    Z,
    /// Roll.
    Roll,
    /// Pitch.
    Pitch,
    /// Yaw.
    Yaw,
}

impl SafeChannel {
    /// All six, in order.
    pub const ALL: [SafeChannel; 6] = [
        SafeChannel::X,
        SafeChannel::Y,
        SafeChannel::Z,
        SafeChannel::Roll,
        SafeChannel::Pitch,
        SafeChannel::Yaw,
    ];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            SafeChannel::X => "x",
            SafeChannel::Y => "y",
            SafeChannel::Z => "z",
            SafeChannel::Roll => "roll",
            SafeChannel::Pitch => "pitch",
            SafeChannel::Yaw => "yaw",
        }
    }

    fn index(self) -> usize {
        match self {
            SafeChannel::X | SafeChannel::Roll => 0,
            SafeChannel::Y | SafeChannel::Pitch => 1,
            SafeChannel::Z | SafeChannel::Yaw => 2,
        }
    }

    fn is_rotational(self) -> bool {
        matches!(
            self,
            SafeChannel::Roll | SafeChannel::Pitch | SafeChannel::Yaw
        )
    }
}

/// What is measured between which signals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SafeVariant {
    /// Aircraft input to washout command, no feed-forward.
    Washout,
    /// Aircraft input to washout command with feed-forward (rotational channels only).
    WashoutFeedForward,
    /// Aircraft input to platform-model cab motion, no feed-forward.
    WashoutPlatform,
    /// Aircraft input to platform-model cab motion with feed-forward (rotational only).
    WashoutPlatformFeedForward,
    /// Command to platform-model cab motion, without washout (seed figure 15).
    Platform,
}

impl SafeVariant {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            SafeVariant::Washout => "washout",
            SafeVariant::WashoutFeedForward => "washout_ff",
            SafeVariant::WashoutPlatform => "washout_platform",
            SafeVariant::WashoutPlatformFeedForward => "washout_platform_ff",
            SafeVariant::Platform => "platform",
        }
    }
}

/// How to run SAFE.
#[derive(Debug, Clone, PartialEq)]
pub struct SafeSpec {
    /// Tick length (s).
    pub dt_s: f64,
    /// Time driven before the record starts, for the washout's slow modes to settle (s).
    pub settle_s: f64,
    /// Record length (s); the base frequency is 2 pi / record.
    pub record_s: f64,
    /// Drive frequencies as multiples of the base frequency (distinct, > 0).
    pub bins: Vec<u32>,
    /// Amplitude of each sinusoid of the translational inputs (m/s^2).
    pub translational_amplitude_mps2: f64,
    /// Amplitude of each sinusoid of the rotational inputs (rad/s^2).
    pub rotational_amplitude_radps2: f64,
    /// Amplitude of each sinusoid of the platform-only position commands (m).
    pub platform_position_amplitude_m: f64,
    /// Amplitude of each sinusoid of the platform-only angle commands (rad).
    pub platform_angle_amplitude_rad: f64,
}

impl SafeSpec {
    /// About a minute of record (64 s) after 150 s of settling, twelve frequencies from
    /// about 0.1 to 20 rad/s, amplitudes small enough that no limit acts.
    pub fn seed_like(dt_s: f64) -> Self {
        Self {
            dt_s,
            settle_s: 150.0,
            record_s: 64.0,
            bins: vec![1, 2, 3, 5, 8, 13, 20, 32, 50, 80, 128, 204],
            translational_amplitude_mps2: 0.05,
            rotational_amplitude_radps2: 0.01,
            platform_position_amplitude_m: 0.01,
            platform_angle_amplitude_rad: 0.005,
        }
    }

    /// Base frequency of the record (rad/s).
    pub fn base_omega_radps(&self) -> f64 {
        2.0 * std::f64::consts::PI / (self.record_ticks() as f64 * self.dt_s)
    }

    fn record_ticks(&self) -> u64 {
        (self.record_s / self.dt_s).round() as u64
    }

    fn settle_ticks(&self) -> u64 {
        (self.settle_s / self.dt_s).round() as u64
    }
}

/// One line of the SAFE table.
#[derive(Debug, Clone, PartialEq)]
pub struct SafeRow {
    /// Axis.
    pub channel: SafeChannel,
    /// Configuration variant.
    pub variant: SafeVariant,
    /// Drive frequency (rad/s).
    pub freq_radps: f64,
    /// Measured gain (dB, output units per input unit).
    pub gain_db: f64,
    /// Measured phase (deg, (-180, 180]).
    pub phase_deg: f64,
    /// Gain of the analytic continuous transfer function (dB).
    pub analytic_gain_db: f64,
    /// Phase of the analytic continuous transfer function (deg).
    pub analytic_phase_deg: f64,
}

/// The SAFE table.
#[derive(Debug, Clone, PartialEq)]
pub struct SafeReport {
    /// Tick length used (s).
    pub dt_s: f64,
    /// All rows: channel-major, then variant, then frequency.
    pub rows: Vec<SafeRow>,
}

impl SafeReport {
    /// CSV header of [`SafeReport::csv_row`].
    pub const CSV_HEADER: &'static str =
        "channel,variant,freq_radps,gain_db,phase_deg,analytic_gain_db,analytic_phase_deg";

    /// One CSV line (no newline).
    pub fn csv_row(row: &SafeRow) -> String {
        format!(
            "{},{},{},{},{},{},{}",
            row.channel.name(),
            row.variant.name(),
            row.freq_radps,
            row.gain_db,
            row.phase_deg,
            row.analytic_gain_db,
            row.analytic_phase_deg
        )
    }

    /// Rows of one channel and variant, by frequency.
    pub fn series(&self, channel: SafeChannel, variant: SafeVariant) -> Vec<&SafeRow> {
        self.rows
            .iter()
            .filter(|r| r.channel == channel && r.variant == variant)
            .collect()
    }
}

/// Why SAFE could not run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SafeError {
    /// The configuration or tick was refused.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The run description is unusable.
    #[error("SAFE spec: {0}")]
    Spec(String),
}

/// The analytic transfer function of a channel and variant (`None` for combinations SAFE
/// does not produce: feed-forward variants of translational channels).
pub fn analytic(config: &S01Config, channel: SafeChannel, variant: SafeVariant) -> Option<Tf> {
    let p = config.params();
    let i = channel.index();
    if channel.is_rotational() {
        let r = &p.rot[i];
        let servo = tf::rotational_servo(&p);
        Some(match variant {
            SafeVariant::Washout => tf::rotational_angle(r, false),
            SafeVariant::WashoutFeedForward => tf::rotational_angle(r, true),
            SafeVariant::WashoutPlatform => tf::rotational_angle(r, false).mul(&servo),
            SafeVariant::WashoutPlatformFeedForward => tf::rotational_angle(r, true).mul(&servo),
            SafeVariant::Platform => servo,
        })
    } else {
        let t = &p.trans[i];
        match variant {
            SafeVariant::Washout => Some(tf::translational_position(t)),
            SafeVariant::WashoutPlatform => {
                Some(tf::translational_position(t).mul(&tf::translational_platform(t, &p)))
            }
            SafeVariant::Platform => Some(tf::translational_platform(t, &p)),
            SafeVariant::WashoutFeedForward | SafeVariant::WashoutPlatformFeedForward => None,
        }
    }
}

/// Sum of sinusoids with Schroeder phases (low crest factor) and its time derivative.
struct Drive {
    omegas: Vec<f64>,
    phases: Vec<f64>,
    amplitude: f64,
}

impl Drive {
    fn new(omegas: Vec<f64>, amplitude: f64) -> Self {
        let n = omegas.len() as f64;
        let phases = (0..omegas.len())
            .map(|i| -std::f64::consts::PI * (i * (i + 1)) as f64 / n)
            .collect();
        Self {
            omegas,
            phases,
            amplitude,
        }
    }

    fn value(&self, t: f64) -> f64 {
        self.omegas
            .iter()
            .zip(&self.phases)
            .map(|(w, ph)| (w * t + ph).sin())
            .sum::<f64>()
            * self.amplitude
    }

    fn derivative(&self, t: f64) -> f64 {
        self.omegas
            .iter()
            .zip(&self.phases)
            .map(|(w, ph)| w * (w * t + ph).cos())
            .sum::<f64>()
            * self.amplitude
    }
}

/// DFT accumulator at a set of frequencies.
struct Dft {
    omegas: Vec<f64>,
    sums: Vec<Complex>,
}

impl Dft {
    fn new(omegas: &[f64]) -> Self {
        Self {
            omegas: omegas.to_vec(),
            sums: vec![Complex::new(0.0, 0.0); omegas.len()],
        }
    }

    fn add(&mut self, t: f64, v: f64) {
        for (w, s) in self.omegas.iter().zip(self.sums.iter_mut()) {
            *s = *s + Complex::cis(-w * t).scale(v);
        }
    }
}

/// Run SAFE on a configuration.
pub fn evaluate(config: &S01Config, spec: &SafeSpec) -> Result<SafeReport, SafeError> {
    config.validate()?;
    crate::config::check_dt(spec.dt_s)?;
    if !(spec.settle_s.is_finite() && spec.settle_s >= 0.0) {
        return Err(SafeError::Spec(format!(
            "settle_s = {}: expected a finite value >= 0",
            spec.settle_s
        )));
    }
    if !(spec.record_s.is_finite() && spec.record_s >= 10.0 * spec.dt_s && spec.record_s <= 3600.0)
    {
        return Err(SafeError::Spec(format!(
            "record_s = {}: expected 10 ticks to 3600 s",
            spec.record_s
        )));
    }
    let amplitudes = [
        spec.translational_amplitude_mps2,
        spec.rotational_amplitude_radps2,
        spec.platform_position_amplitude_m,
        spec.platform_angle_amplitude_rad,
    ];
    if amplitudes.iter().any(|a| !(a.is_finite() && *a > 0.0)) {
        return Err(SafeError::Spec(
            "amplitudes must be finite and > 0".to_string(),
        ));
    }
    let nyquist_bin = spec.record_ticks() / 2;
    let mut bins = spec.bins.clone();
    bins.sort_unstable();
    bins.dedup();
    if bins.is_empty() || bins[0] == 0 || u64::from(bins[bins.len() - 1]) >= nyquist_bin {
        return Err(SafeError::Spec(format!(
            "bins must be distinct, > 0 and below the Nyquist bin {nyquist_bin}"
        )));
    }
    let w0 = spec.base_omega_radps();
    let omegas: Vec<f64> = bins.iter().map(|b| f64::from(*b) * w0).collect();

    let mut no_ff = config.clone();
    for axis in [
        &mut no_ff.rotational.roll,
        &mut no_ff.rotational.pitch,
        &mut no_ff.rotational.yaw,
    ] {
        axis.feedforward_rate_gain_s = 0.0;
        axis.feedforward_accel_gain_s2 = 0.0;
    }

    let mut rows = Vec::new();
    for channel in SafeChannel::ALL {
        let mut push = |variant: SafeVariant, h: &[Complex]| {
            let analytic_tf = analytic(config, channel, variant);
            for (w, hv) in omegas.iter().zip(h) {
                let a = analytic_tf
                    .as_ref()
                    .map(|t| t.eval(*w))
                    .unwrap_or(Complex::new(f64::NAN, f64::NAN));
                rows.push(SafeRow {
                    channel,
                    variant,
                    freq_radps: *w,
                    gain_db: hv.gain_db(),
                    phase_deg: hv.phase_deg(),
                    analytic_gain_db: a.gain_db(),
                    analytic_phase_deg: a.phase_deg(),
                });
            }
        };
        let (washout, cab) = run_washout(&no_ff, spec, channel, &omegas)?;
        push(SafeVariant::Washout, &washout);
        if channel.is_rotational() {
            let (washout_ff, cab_ff) = run_washout(config, spec, channel, &omegas)?;
            push(SafeVariant::WashoutFeedForward, &washout_ff);
            push(SafeVariant::WashoutPlatform, &cab);
            push(SafeVariant::WashoutPlatformFeedForward, &cab_ff);
        } else {
            push(SafeVariant::WashoutPlatform, &cab);
        }
        let platform = run_platform(config, spec, channel, &omegas)?;
        push(SafeVariant::Platform, &platform);
    }
    Ok(SafeReport {
        dt_s: spec.dt_s,
        rows,
    })
}

/// Drive one aircraft input of the washout; returns (washout command, cab) responses.
fn run_washout(
    config: &S01Config,
    spec: &SafeSpec,
    channel: SafeChannel,
    omegas: &[f64],
) -> Result<(Vec<Complex>, Vec<Complex>), SafeError> {
    let dt = spec.dt_s;
    let mut w = Washout::new(config, dt)?;
    let amplitude = if channel.is_rotational() {
        spec.rotational_amplitude_radps2
    } else {
        spec.translational_amplitude_mps2
    };
    let drive = Drive::new(omegas.to_vec(), amplitude);
    let (settle, record) = (spec.settle_ticks(), spec.record_ticks());
    let mut u_dft = Dft::new(omegas);
    let mut y_dft = Dft::new(omegas);
    let mut c_dft = Dft::new(omegas);
    let i = channel.index();
    for tick in 0..settle + record {
        let t = tick as f64 * dt;
        let u = drive.value(t);
        let mut input = MotionInput::level(tick);
        if channel.is_rotational() {
            input.body_accel_radps2[i] = u;
        } else {
            input.specific_force_mps2[i] += u;
        }
        let command = if tick == 0 {
            MotionCommand::Engage
        } else {
            MotionCommand::None
        };
        let out = w.step(tick, &input, None, command);
        if !matches!(out.mode, Mode::Engage | Mode::Active) {
            return Err(SafeError::Spec(format!(
                "the washout left active mode at tick {tick} ({})",
                out.mode.name()
            )));
        }
        if tick >= settle {
            let tr = (tick - settle) as f64 * dt;
            u_dft.add(tr, u);
            if channel.is_rotational() {
                y_dft.add(tr, out.angle_rad[i]);
                c_dft.add(tr, out.cab_angle_rad[i]);
            } else {
                y_dft.add(tr, out.position_m[i]);
                c_dft.add(tr, out.cab_position_m[i]);
            }
        }
    }
    let ratio = |d: &Dft| {
        d.sums
            .iter()
            .zip(&u_dft.sums)
            .map(|(y, u)| *y / *u)
            .collect::<Vec<_>>()
    };
    Ok((ratio(&y_dft), ratio(&c_dft)))
}

/// Drive the platform model alone with position or angle commands.
fn run_platform(
    config: &S01Config,
    spec: &SafeSpec,
    channel: SafeChannel,
    omegas: &[f64],
) -> Result<Vec<Complex>, SafeError> {
    let dt = spec.dt_s;
    let p = config.params();
    let mut model = PlatformModel::new(config, dt)?;
    let i = channel.index();
    let amplitude = if channel.is_rotational() {
        spec.platform_angle_amplitude_rad
    } else {
        spec.platform_position_amplitude_m
    };
    let drive = Drive::new(omegas.to_vec(), amplitude);
    let (settle, record) = (spec.settle_ticks(), spec.record_ticks());
    let mut u_dft = Dft::new(omegas);
    let mut y_dft = Dft::new(omegas);
    for tick in 0..settle + record {
        let t = tick as f64 * dt;
        let u = drive.value(t);
        let (y_now, mut v_cmd, mut a_cmd) = if channel.is_rotational() {
            (model.angle_rad()[i], [0.0; 3], [0.0; 3])
        } else {
            (model.position_m()[i], [0.0; 3], [0.0; 3])
        };
        if channel.is_rotational() {
            a_cmd[i] = u;
        } else {
            // The drive law with drift correction, desired velocity in closed form.
            v_cmd[i] = drive_velocity(&p.trans[i], u, drive.derivative(t), model.position_m()[i]);
        }
        if tick >= settle {
            let tr = (tick - settle) as f64 * dt;
            u_dft.add(tr, u);
            y_dft.add(tr, y_now);
        }
        model.step(v_cmd, a_cmd);
    }
    Ok(y_dft
        .sums
        .iter()
        .zip(&u_dft.sums)
        .map(|(y, u)| *y / *u)
        .collect())
}
