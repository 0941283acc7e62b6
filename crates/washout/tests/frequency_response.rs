//! Small-signal frequency response of every linear channel against the sheet's transfer
//! functions (washout-s01.md), from 0.05 to 20 rad/s at 50, 100, 200 and 500 Hz.
//!
//! The washout is driven through its public `step` with a held (per-tick) multisine, one
//! aircraft input at a time, and gain and phase are read by DFT at the drive frequencies
//! over a whole number of periods after the slow modes have settled. The reference is the
//! exact zero-order-hold equivalent of the sheet's continuous transfer function (Poisson
//! sum, `Tf::zoh_response`), because a held input sampled at the ticks is what any discrete
//! motion system sees: against the bare continuous response the strictly proper channels
//! would show the hold's half-sample delay (11.5 deg at 20 rad/s and 50 Hz). The transfer
//! functions are written out here from the sheet, independently of `washout::tf`.

mod common;

use common::{G, MultiDft, config, errors, multisine};
use washout::tf::{Complex, Tf};
use washout::{Mode, MotionInput, S01Config};

fn hp2(w: f64, z: f64) -> Tf {
    Tf::new(&[0.0, 0.0, 1.0], &[w * w, 2.0 * z * w, 1.0])
}

fn s_pow(n: usize) -> Tf {
    let mut c = vec![0.0; n + 1];
    c[n] = 1.0;
    Tf::new(&c, &[1.0])
}

/// The sheet's channels for one configuration, written from washout-s01.md.
struct Sheet {
    c: S01Config,
}

impl Sheet {
    fn trans(&self, i: usize) -> &washout::config::TranslationalAxisConfig {
        [
            &self.c.translational.x,
            &self.c.translational.y,
            &self.c.translational.z,
        ][i]
    }

    fn rot(&self, i: usize) -> &washout::config::RotationalAxisConfig {
        [
            &self.c.rotational.roll,
            &self.c.rotational.pitch,
            &self.c.rotational.yaw,
        ][i]
    }

    fn hp4_t(&self, i: usize) -> Tf {
        let a = self.trans(i);
        hp2(a.highpass_omega_1_radps, a.highpass_zeta_1)
            .mul(&hp2(a.highpass_omega_2_radps, a.highpass_zeta_2))
    }

    /// Sheet 1: A_S / a = K K_N HP4 / (s^2 + 2 z_D w_D s + w_D^2).
    fn position(&self, i: usize) -> Tf {
        let a = self.trans(i);
        let wd = a.washout_omega_radps;
        self.hp4_t(i).mul(&Tf::new(
            &[a.gain * a.washout_input_gain],
            &[wd * wd, 2.0 * a.washout_zeta * wd, 1.0],
        ))
    }

    /// Sheet 1.3 with x_meas = 0: V = K_O (s + K_E) A_S.
    fn drive(&self, i: usize) -> Tf {
        let a = self.trans(i);
        self.position(i).mul(&Tf::new(
            &[a.drive_gain * a.drift_correction_gain_per_s, a.drive_gain],
            &[1.0],
        ))
    }

    /// Sheet 2: tilt = sign K_LL LP1(w_L) K (1 - HP4) a / g (linearised asin).
    fn tilt(&self, i: usize) -> Tf {
        let a = self.trans(i);
        let (w, k, sign) = if i == 0 {
            (self.c.tilt.x_omega_radps, self.c.tilt.x_gain, 1.0)
        } else {
            (self.c.tilt.y_omega_radps, self.c.tilt.y_gain, -1.0)
        };
        let h = self.hp4_t(i);
        let one_minus = Tf {
            num: h.den.add(&h.num.scale(-1.0)),
            den: h.den.clone(),
        };
        one_minus.mul(&Tf::new(&[sign * k * a.gain * w / G], &[w, 1.0]))
    }

    /// Sheet 3: angle / angular acceleration = K HP4 / (s (s + w_E)) (roll_hf / phi_ac
    /// = K HP4 s / (s + w_E) with pdot = s^2 phi_ac).
    fn angle(&self, j: usize) -> Tf {
        let r = self.rot(j);
        hp2(r.highpass_omega_1_radps, r.highpass_zeta_1)
            .mul(&hp2(r.highpass_omega_2_radps, r.highpass_zeta_2))
            .mul(&Tf::new(&[r.gain], &[0.0, r.centring_omega_radps, 1.0]))
    }

    /// Sheet 5 / eq. A1: command = angle (1 + c1 s + c2 s^2).
    fn command(&self, j: usize) -> Tf {
        let r = self.rot(j);
        self.angle(j).mul(&Tf::new(
            &[1.0, r.feedforward_rate_gain_s, r.feedforward_accel_gain_s2],
            &[1.0],
        ))
    }

    /// Sheet 6: rotational servo w_n^2 / (s^2 + 2 z w_n s + w_n^2).
    fn servo(&self) -> Tf {
        let wn = self.c.platform.rotational_omega_radps;
        Tf::new(
            &[wn * wn],
            &[wn * wn, 2.0 * self.c.platform.rotational_zeta * wn, 1.0],
        )
    }

    /// Sheet 6: velocity servo lag and integration, cab x / V = 1 / (s (tau s + 1)).
    fn velocity_servo(&self) -> Tf {
        Tf::new(&[1.0], &[0.0, 1.0, self.c.platform.translational_lag_s])
    }
}

const RECORD_S: f64 = 125.6;
const SETTLE_S: f64 = 250.0;
const BINS: [u32; 10] = [1, 2, 4, 8, 16, 32, 64, 128, 256, 399];

/// Output columns recorded per tick (index into the DFT signals after the input at 0).
#[derive(Clone, Copy)]
enum Sig {
    Pos(usize),
    Vel(usize),
    Acc(usize),
    Angle(usize),
    Rate(usize),
    RollWashout,
    RollTilt,
    PitchTilt,
    CabPos(usize),
    CabAngle(usize),
}

fn value(o: &washout::MotionOutput, s: Sig) -> f64 {
    match s {
        Sig::Pos(i) => o.position_m[i],
        Sig::Vel(i) => o.velocity_mps[i],
        Sig::Acc(i) => o.acceleration_mps2[i],
        Sig::Angle(i) => o.angle_rad[i],
        Sig::Rate(i) => o.rate_radps[i],
        Sig::RollWashout => o.roll_washout_rad,
        Sig::RollTilt => o.roll_tilt_rad,
        Sig::PitchTilt => o.pitch_tilt_rad,
        Sig::CabPos(i) => o.cab_position_m[i],
        Sig::CabAngle(i) => o.cab_angle_rad[i],
    }
}

/// A channel check: output signal over a reference signal (the input, or another output
/// for the platform), against a transfer function.
struct Check {
    name: String,
    out: Sig,
    /// None: over the aircraft input.
    over: Option<Sig>,
    tf: Tf,
    /// The output is the centred second difference (x[k+1] - 2 x[k] + x[k-1]) / dt^2 of the
    /// signal whose transfer function is `tf`: its response is the sampled one times
    /// (2 cos(w dt) - 2) / dt^2 (the exported acceleration is defined so).
    second_difference: bool,
}

/// Drive aircraft input `input` (0..3: a_x, a_y, a_z; 3..6: pdot, qdot, rdot) and check.
fn run(c: &S01Config, dt: f64, input: usize, checks: &[Check]) -> Vec<String> {
    let mut drv = common::Driver::new(c, dt);
    let w0 = 2.0 * std::f64::consts::PI / RECORD_S;
    let omegas: Vec<f64> = BINS.iter().map(|b| f64::from(*b) * w0).collect();
    let amplitude = if input < 3 { 0.02 } else { 0.005 };
    let settle = (SETTLE_S / dt).round() as u64;
    let record = (RECORD_S / dt).round() as u64;
    assert!(
        ((record as f64) * dt - RECORD_S).abs() < 1e-9,
        "record must be whole ticks"
    );
    // Signals: 0 = input, then each check's output, then each check's reference.
    let mut dft = MultiDft::new(&omegas, 1 + 2 * checks.len());
    let feedback = [0.0; 3];
    let mut values = vec![0.0; 1 + 2 * checks.len()];
    for tick in 0..settle + record {
        let t = tick as f64 * dt;
        let u = multisine(&omegas, amplitude, t);
        let mut inp = MotionInput::level(0);
        if input < 3 {
            inp.specific_force_mps2[input] += u;
        } else {
            inp.body_accel_radps2[input - 3] = u;
        }
        // Translational runs hold the measured position at zero (so V / a is a pure
        // channel); rotational runs use the platform model (gravity compensation moves the
        // cab sideways, which a frozen measurement would report as a tracking fault).
        let o = drv.step(inp, if input < 3 { Some(&feedback) } else { None });
        assert!(
            o.limited.0 == 0,
            "a limit acted at tick {tick}: {:#x}",
            o.limited.0
        );
        assert!(
            matches!(o.mode, Mode::Engage | Mode::Active),
            "mode {:?} at tick {tick}, faults {:#x}",
            o.mode,
            o.faults.0
        );
        if tick >= settle {
            values[0] = u;
            for (k, ch) in checks.iter().enumerate() {
                values[1 + 2 * k] = value(&o, ch.out);
                values[2 + 2 * k] = ch.over.map(|s| value(&o, s)).unwrap_or(u);
            }
            dft.add((tick - settle) as f64 * dt, &values);
        }
    }
    let mut failures = Vec::new();
    for (k, ch) in checks.iter().enumerate() {
        let h = dft.ratio(1 + 2 * k, 2 + 2 * k);
        let (mut worst_db, mut worst_deg) = (0.0_f64, 0.0_f64);
        for (w, got) in omegas.iter().zip(&h) {
            let want: Complex = if ch.second_difference {
                // (2 cos(w dt) - 2) / dt^2 on the sampled position response.
                let d2 = (2.0 * (w * dt).cos() - 2.0) / (dt * dt);
                ch.tf
                    .zoh_response(*w, dt)
                    .expect("proper transfer function")
                    .scale(d2)
            } else {
                ch.tf
                    .zoh_response(*w, dt)
                    .expect("proper transfer function")
            };
            let (db, deg) = errors(*got, want);
            worst_db = worst_db.max(db.abs());
            worst_deg = worst_deg.max(deg.abs());
            if db.abs() > 0.1 || deg.abs() > 1.0 {
                failures.push(format!(
                    "{} at {:.0} Hz, {w:.4} rad/s: {db:+.4} dB, {deg:+.4} deg (got {:.4} dB {:.2} deg, want {:.4} dB {:.2} deg)",
                    ch.name,
                    1.0 / dt,
                    got.gain_db(),
                    got.phase_deg(),
                    want.gain_db(),
                    want.phase_deg()
                ));
            }
        }
        println!(
            "{:>28} @ {:>4.0} Hz: worst {:.2e} dB, {:.2e} deg",
            ch.name,
            1.0 / dt,
            worst_db,
            worst_deg
        );
    }
    failures
}

fn all_checks(c: &S01Config, dt: f64) -> Vec<String> {
    let sheet = Sheet { c: c.clone() };
    let s1 = s_pow(1);
    let mut failures = Vec::new();
    for i in 0..3 {
        let axis = ["x", "y", "z"][i];
        let mut checks = vec![
            Check {
                name: format!("{axis}: A_S / a"),
                out: Sig::Pos(i),
                over: None,
                tf: sheet.position(i),
                second_difference: false,
            },
            Check {
                name: format!("{axis}: V / a (x_meas = 0)"),
                out: Sig::Vel(i),
                over: None,
                tf: sheet.drive(i),
                second_difference: false,
            },
            Check {
                name: format!("{axis}: A_S'' / a"),
                out: Sig::Acc(i),
                over: None,
                tf: sheet.position(i),
                second_difference: true,
            },
            Check {
                name: format!("{axis}: cab / V (platform)"),
                out: Sig::CabPos(i),
                over: Some(Sig::Vel(i)),
                tf: sheet.velocity_servo(),
                second_difference: false,
            },
        ];
        if i == 0 {
            checks.push(Check {
                name: "x: pitch tilt / a".into(),
                out: Sig::PitchTilt,
                over: None,
                tf: sheet.tilt(0),
                second_difference: false,
            });
            checks.push(Check {
                name: "x: pitch / a".into(),
                out: Sig::Angle(1),
                over: None,
                tf: sheet.tilt(0),
                second_difference: false,
            });
            checks.push(Check {
                name: "x: pitch rate / a".into(),
                out: Sig::Rate(1),
                over: None,
                tf: sheet.tilt(0).mul(&s1),
                second_difference: false,
            });
        }
        if i == 1 {
            checks.push(Check {
                name: "y: roll tilt / a".into(),
                out: Sig::RollTilt,
                over: None,
                tf: sheet.tilt(1),
                second_difference: false,
            });
            checks.push(Check {
                name: "y: roll / a".into(),
                out: Sig::Angle(0),
                over: None,
                tf: sheet.tilt(1),
                second_difference: false,
            });
            checks.push(Check {
                name: "y: roll rate / a".into(),
                out: Sig::Rate(0),
                over: None,
                tf: sheet.tilt(1).mul(&s1),
                second_difference: false,
            });
        }
        failures.extend(run(c, dt, i, &checks));
    }
    for j in 0..3 {
        let axis = ["roll", "pitch", "yaw"][j];
        let mut checks = vec![
            Check {
                name: format!("{axis}: command / wdot"),
                out: Sig::Angle(j),
                over: None,
                tf: sheet.command(j),
                second_difference: false,
            },
            Check {
                name: format!("{axis}: rate / wdot"),
                out: Sig::Rate(j),
                over: None,
                tf: sheet.angle(j).mul(&s1),
                second_difference: false,
            },
            Check {
                name: format!("{axis}: cab / command (servo)"),
                out: Sig::CabAngle(j),
                over: Some(Sig::Angle(j)),
                tf: sheet.servo(),
                second_difference: false,
            },
        ];
        if j == 0 {
            checks.push(Check {
                name: "roll: roll_washout / pdot".into(),
                out: Sig::RollWashout,
                over: None,
                tf: sheet.angle(0),
                second_difference: false,
            });
        }
        failures.extend(run(c, dt, 3 + j, &checks));
    }
    failures
}

macro_rules! rate_test {
    ($name:ident, $hz:expr) => {
        #[test]
        fn $name() {
            let failures = all_checks(&config(), 1.0 / $hz);
            assert!(
                failures.is_empty(),
                "{} channel points out of tolerance:\n{}",
                failures.len(),
                failures.join("\n")
            );
        }
    };
}

rate_test!(every_linear_channel_matches_sheet_at_50_hz, 50.0);
rate_test!(every_linear_channel_matches_sheet_at_100_hz, 100.0);
rate_test!(every_linear_channel_matches_sheet_at_200_hz, 200.0);
rate_test!(every_linear_channel_matches_sheet_at_500_hz, 500.0);

/// The crate's analytic builders (used for SAFE tables and Bode plots) agree with the sheet
/// as written above.
#[test]
fn crate_transfer_functions_match_the_sheet() {
    let c = config();
    let p = c.params();
    let sheet = Sheet { c: c.clone() };
    let pairs: Vec<(Tf, Tf)> = vec![
        (
            washout::tf::translational_position(&p.trans[0]),
            sheet.position(0),
        ),
        (
            washout::tf::translational_position(&p.trans[1]),
            sheet.position(1),
        ),
        (
            washout::tf::translational_drive_velocity(&p.trans[2]),
            sheet.drive(2),
        ),
        (
            washout::tf::translational_acceleration(&p.trans[1]),
            sheet.position(1).mul(&s_pow(2)),
        ),
        (washout::tf::tilt(&p.trans[0]), sheet.tilt(0)),
        (washout::tf::tilt(&p.trans[1]), sheet.tilt(1)),
        (
            washout::tf::rotational_angle(&p.rot[0], true),
            sheet.command(0),
        ),
        (
            washout::tf::rotational_angle(&p.rot[1], false),
            sheet.angle(1),
        ),
        (
            washout::tf::rotational_rate(&p.rot[2]),
            sheet.angle(2).mul(&s_pow(1)),
        ),
        (washout::tf::rotational_servo(&p), sheet.servo()),
        (washout::tf::velocity_servo(&p), sheet.velocity_servo()),
    ];
    for (k, (a, b)) in pairs.iter().enumerate() {
        for w in [0.05, 0.3, 1.0, 5.0, 20.0] {
            let (db, deg) = errors(a.eval(w), b.eval(w));
            assert!(
                db.abs() < 1e-9 && deg.abs() < 1e-7,
                "pair {k} at {w}: {db} dB {deg} deg"
            );
        }
    }
}
