//! The flight director of the ADI: an ILS approach mode computing the pitch and bank commands
//! that the two command bars show. Pure: inputs in, bar commands out, so the law is tested
//! without a renderer and the app can compute it from live or recorded ticks alike.
//!
//! Pitch: glideslope deviation -> vertical-speed correction about the path's own descent rate
//! -> flight-path error -> pitch change. Bank: localizer deviation -> track change towards the
//! course (an intercept angle) -> track error -> bank command -> bank change. Gains and limits
//! come from `config/cockpit/flight_director.toml` ([`FlightDirectorConfig`]).

use serde::Deserialize;

use crate::config::ConfigError;

const FPM_PER_MPS: f64 = 60.0 / 0.3048;

/// The pitch channel's gains and limits.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FdPitchConfig {
    /// Vertical-speed correction per dot of glideslope deviation, ft/min per dot.
    pub gs_gain_fpm_per_dot: f64,
    /// Largest vertical-speed correction, ft/min.
    pub max_vs_correction_fpm: f64,
    /// Pitch change per flight-path error, deg/deg.
    pub path_gain: f64,
    /// Largest commanded pitch change, deg.
    pub max_pitch_change_deg: f64,
    /// Commanded attitude limits, deg.
    pub min_pitch_deg: f64,
    pub max_pitch_deg: f64,
}

/// The lateral channel's gains and limits.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FdLateralConfig {
    /// Track change towards the course per dot of localizer deviation, deg per dot.
    pub loc_gain_deg_per_dot: f64,
    /// Largest intercept angle, deg.
    pub max_intercept_deg: f64,
    /// Bank per track error, deg/deg.
    pub track_gain: f64,
    /// Largest commanded bank, deg.
    pub max_bank_deg: f64,
}

/// When the bars are shown.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FdValidityConfig {
    /// The pitch bar is shown while |glideslope deviation| is at most this, dots.
    pub gs_full_scale_dots: f64,
    /// The bank bar is shown while |localizer deviation| is at most this, dots.
    pub loc_full_scale_dots: f64,
}

/// `config/cockpit/flight_director.toml`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightDirectorConfig {
    pub pitch: FdPitchConfig,
    pub lateral: FdLateralConfig,
    pub validity: FdValidityConfig,
}

fn bad(field: &'static str, expected: &'static str, value: f64) -> ConfigError {
    ConfigError {
        field,
        value: value.to_string(),
        expected,
    }
}

impl FlightDirectorConfig {
    /// Every gain and limit finite and of the right sign; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let p = &self.pitch;
        let l = &self.lateral;
        let v = &self.validity;
        let positive = [
            ("pitch.gs_gain_fpm_per_dot", p.gs_gain_fpm_per_dot),
            ("pitch.max_vs_correction_fpm", p.max_vs_correction_fpm),
            ("pitch.path_gain", p.path_gain),
            ("pitch.max_pitch_change_deg", p.max_pitch_change_deg),
            ("lateral.loc_gain_deg_per_dot", l.loc_gain_deg_per_dot),
            ("lateral.max_intercept_deg", l.max_intercept_deg),
            ("lateral.track_gain", l.track_gain),
            ("lateral.max_bank_deg", l.max_bank_deg),
            ("validity.gs_full_scale_dots", v.gs_full_scale_dots),
            ("validity.loc_full_scale_dots", v.loc_full_scale_dots),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(bad(field, "a finite number > 0", value));
            }
        }
        if l.max_intercept_deg >= 90.0 {
            return Err(bad(
                "lateral.max_intercept_deg",
                "less than 90 deg",
                l.max_intercept_deg,
            ));
        }
        if l.max_bank_deg >= 90.0 {
            return Err(bad(
                "lateral.max_bank_deg",
                "less than 90 deg",
                l.max_bank_deg,
            ));
        }
        if !(p.min_pitch_deg.is_finite() && p.min_pitch_deg > -90.0) {
            return Err(bad(
                "pitch.min_pitch_deg",
                "a finite angle above -90 deg",
                p.min_pitch_deg,
            ));
        }
        if !(p.max_pitch_deg.is_finite()
            && p.max_pitch_deg > p.min_pitch_deg
            && p.max_pitch_deg < 90.0)
        {
            return Err(bad(
                "pitch.max_pitch_deg",
                "a finite angle above pitch.min_pitch_deg and below 90 deg",
                p.max_pitch_deg,
            ));
        }
        Ok(())
    }
}

/// What the flight director reads (SI, radians).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FdInputs {
    /// Glideslope deviation, dots, positive above the path.
    pub gs_dev_dots: f64,
    /// Localizer deviation, dots, positive right of the course.
    pub loc_dev_dots: f64,
    /// Ground track minus the localizer course, rad (positive: tracking right of the course).
    pub track_error_rad: f64,
    /// Vertical speed, m/s, positive climbing (inertial: a flight director does not use the
    /// lagging IVSI).
    pub vertical_speed_mps: f64,
    /// Ground speed, m/s.
    pub ground_speed_mps: f64,
    /// The glide path's angle, deg (positive: a descending path).
    pub glideslope_deg: f64,
    /// Bank, rad, positive right wing down.
    pub bank_rad: f64,
    /// Pitch attitude, rad, positive nose up.
    pub pitch_rad: f64,
}

/// The command bars: what to change, each `None` (bar hidden) without a valid signal.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FdBars {
    /// Commanded pitch change, rad: positive pull up (the horizontal bar above the symbol).
    pub pitch_rad: Option<f64>,
    /// Commanded bank change, rad: positive roll right (the vertical bar right of centre).
    pub bank_rad: Option<f64>,
}

/// `(a - b)` wrapped into (-pi, pi].
fn wrap_pi(a: f64) -> f64 {
    let t = a.rem_euclid(std::f64::consts::TAU);
    if t > std::f64::consts::PI {
        t - std::f64::consts::TAU
    } else {
        t
    }
}

/// The flight director's commands. Non-finite inputs give hidden bars, never a panic.
pub fn flight_director(cfg: &FlightDirectorConfig, i: &FdInputs) -> FdBars {
    let finite = |x: f64| x.is_finite();
    let p = &cfg.pitch;
    let l = &cfg.lateral;
    let gs_valid = finite(i.gs_dev_dots)
        && i.gs_dev_dots.abs() <= cfg.validity.gs_full_scale_dots
        && [
            i.vertical_speed_mps,
            i.ground_speed_mps,
            i.glideslope_deg,
            i.pitch_rad,
        ]
        .into_iter()
        .all(finite);
    let loc_valid = finite(i.loc_dev_dots)
        && i.loc_dev_dots.abs() <= cfg.validity.loc_full_scale_dots
        && finite(i.track_error_rad)
        && finite(i.bank_rad);
    let pitch_rad = gs_valid.then(|| {
        let gs = i.ground_speed_mps.max(1.0);
        let path_vs_mps = -gs * i.glideslope_deg.to_radians().tan();
        let correction_fpm = (-p.gs_gain_fpm_per_dot * i.gs_dev_dots)
            .clamp(-p.max_vs_correction_fpm, p.max_vs_correction_fpm);
        let vs_cmd = path_vs_mps + correction_fpm / FPM_PER_MPS;
        let path_error = vs_cmd.atan2(gs) - i.vertical_speed_mps.atan2(gs);
        let lim = p.max_pitch_change_deg.to_radians();
        let change = (p.path_gain * path_error).clamp(-lim, lim);
        let target = (i.pitch_rad + change)
            .clamp(p.min_pitch_deg.to_radians(), p.max_pitch_deg.to_radians());
        target - i.pitch_rad
    });
    let bank_rad = loc_valid.then(|| {
        let max_int = l.max_intercept_deg.to_radians();
        let track_cmd =
            (-l.loc_gain_deg_per_dot.to_radians() * i.loc_dev_dots).clamp(-max_int, max_int);
        let track_err = track_cmd - wrap_pi(i.track_error_rad);
        let max_bank = l.max_bank_deg.to_radians();
        let bank_cmd = (l.track_gain * track_err).clamp(-max_bank, max_bank);
        bank_cmd - i.bank_rad
    });
    FdBars {
        pitch_rad,
        bank_rad,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> FlightDirectorConfig {
        toml::from_str(include_str!("../../../config/cockpit/flight_director.toml"))
            .expect("the shipped flight director config parses")
    }

    /// On the glide path and the localizer, trimmed on the 3 deg path at 62 m/s.
    fn on_path() -> FdInputs {
        let gs = 62.0;
        FdInputs {
            gs_dev_dots: 0.0,
            loc_dev_dots: 0.0,
            track_error_rad: 0.0,
            vertical_speed_mps: -gs * 3f64.to_radians().tan(),
            ground_speed_mps: gs,
            glideslope_deg: 3.0,
            bank_rad: 0.0,
            pitch_rad: 1f64.to_radians(),
        }
    }

    #[test]
    fn shipped_config_is_valid() {
        assert_eq!(cfg().validate(), Ok(()));
    }

    #[test]
    fn on_the_beams_the_bars_are_centred() {
        let b = flight_director(&cfg(), &on_path());
        assert!(b.pitch_rad.unwrap().abs() < 1e-12, "{b:?}");
        assert!(b.bank_rad.unwrap().abs() < 1e-12, "{b:?}");
    }

    #[test]
    fn above_the_glideslope_commands_nose_down_and_below_nose_up() {
        let c = cfg();
        let above = flight_director(
            &c,
            &FdInputs {
                gs_dev_dots: 1.0,
                ..on_path()
            },
        );
        let below = flight_director(
            &c,
            &FdInputs {
                gs_dev_dots: -1.0,
                ..on_path()
            },
        );
        let a = above.pitch_rad.unwrap();
        let b = below.pitch_rad.unwrap();
        assert!(a < 0.0 && b > 0.0, "{a} {b}");
        // 250 ft/min at 62 m/s: atan(1.27 / 62) = 1.17 deg of path, path gain 1.
        let expected = (250.0 / FPM_PER_MPS / 62.0f64).atan().to_degrees();
        assert!(
            (a.to_degrees() + expected).abs() < 0.02,
            "{}",
            a.to_degrees()
        );
        // Descending faster than the path also asks for nose up.
        let sinking = flight_director(
            &c,
            &FdInputs {
                vertical_speed_mps: -6.0,
                ..on_path()
            },
        );
        assert!(sinking.pitch_rad.unwrap() > 0.0);
    }

    #[test]
    fn left_of_the_localizer_commands_roll_right_and_right_of_it_roll_left() {
        let c = cfg();
        let left = flight_director(
            &c,
            &FdInputs {
                loc_dev_dots: -1.0,
                ..on_path()
            },
        );
        let right = flight_director(
            &c,
            &FdInputs {
                loc_dev_dots: 1.0,
                ..on_path()
            },
        );
        assert!(left.bank_rad.unwrap() > 0.0, "{left:?}");
        assert!(right.bank_rad.unwrap() < 0.0, "{right:?}");
        // 15 deg of intercept x 2 deg/deg = 30, limited to 20 deg of bank.
        assert!((left.bank_rad.unwrap().to_degrees() - 20.0).abs() < 1e-9);
        // Already banked 20 deg right towards the course: nothing more to do.
        let banked = flight_director(
            &c,
            &FdInputs {
                loc_dev_dots: -1.0,
                bank_rad: 20f64.to_radians(),
                ..on_path()
            },
        );
        assert!(banked.bank_rad.unwrap().abs() < 1e-9);
        // Tracking 15 deg towards the course at one dot: the intercept is flown, wings level.
        let intercepting = flight_director(
            &c,
            &FdInputs {
                loc_dev_dots: -1.0,
                track_error_rad: 15f64.to_radians(),
                ..on_path()
            },
        );
        assert!(intercepting.bank_rad.unwrap().abs() < 1e-9);
        // A track error across north wraps: 359 deg right is 1 deg left.
        let wrapped = flight_director(
            &c,
            &FdInputs {
                track_error_rad: 359f64.to_radians(),
                ..on_path()
            },
        );
        assert!((wrapped.bank_rad.unwrap().to_degrees() - 2.0).abs() < 1e-9);
    }

    #[test]
    fn commands_are_limited() {
        let c = cfg();
        for dots in [-1.99, 1.99] {
            let b = flight_director(
                &c,
                &FdInputs {
                    gs_dev_dots: dots,
                    loc_dev_dots: dots,
                    vertical_speed_mps: -30.0 * dots.signum(),
                    ..on_path()
                },
            );
            let p = b.pitch_rad.unwrap().to_degrees();
            assert!((p.abs() - 5.0).abs() < 1e-9, "pitch {p}");
            let k = b.bank_rad.unwrap().to_degrees();
            assert!((k.abs() - 20.0).abs() < 1e-9, "bank {k}");
        }
        // The attitude limit: at 11 deg nose up, at most 1 deg more is asked for.
        let b = flight_director(
            &c,
            &FdInputs {
                gs_dev_dots: -1.9,
                pitch_rad: 11f64.to_radians(),
                vertical_speed_mps: -10.0,
                ..on_path()
            },
        );
        assert!((b.pitch_rad.unwrap().to_degrees() - 1.0).abs() < 1e-9);
        // Banked 60 deg left with the command at 20 deg right: 80 deg to roll.
        let b = flight_director(
            &c,
            &FdInputs {
                loc_dev_dots: -2.0,
                bank_rad: -60f64.to_radians(),
                ..on_path()
            },
        );
        assert!((b.bank_rad.unwrap().to_degrees() - 80.0).abs() < 1e-9);
    }

    #[test]
    fn beyond_full_scale_or_without_a_signal_the_bars_are_hidden() {
        let c = cfg();
        let b = flight_director(
            &c,
            &FdInputs {
                gs_dev_dots: 2.2,
                loc_dev_dots: 0.3,
                ..on_path()
            },
        );
        assert_eq!(b.pitch_rad, None);
        assert!(b.bank_rad.is_some());
        let b = flight_director(
            &c,
            &FdInputs {
                loc_dev_dots: -2.5,
                ..on_path()
            },
        );
        assert_eq!(b.bank_rad, None);
        assert!(b.pitch_rad.is_some());
        let b = flight_director(
            &c,
            &FdInputs {
                gs_dev_dots: f64::NAN,
                loc_dev_dots: f64::INFINITY,
                ..on_path()
            },
        );
        assert_eq!(b, FdBars::default());
    }

    #[test]
    fn bad_configs_name_the_key() {
        let mut c = cfg();
        c.lateral.max_bank_deg = -1.0;
        assert_eq!(c.validate().unwrap_err().field, "lateral.max_bank_deg");
        let mut c = cfg();
        c.pitch.max_pitch_deg = c.pitch.min_pitch_deg;
        assert_eq!(c.validate().unwrap_err().field, "pitch.max_pitch_deg");
        let text = include_str!("../../../config/cockpit/flight_director.toml")
            .replace("[pitch]\n", "[pitch]\nbogus = 1\n");
        let e = toml::from_str::<FlightDirectorConfig>(&text).unwrap_err();
        assert!(e.to_string().contains("bogus"), "{e}");
    }
}
