//! Sustained specific force and the zero-input case.

mod common;

use common::{Driver, G, config};
use washout::{MotionCommand, MotionInput, MotionOutput, format_motion_row};

fn forward_force(a_mps2: f64) -> MotionInput {
    let mut i = MotionInput::level(0);
    i.specific_force_mps2[0] = a_mps2;
    i
}

/// Sustained forward specific force `a`: the cab comes back to neutral, the pitch tilt
/// settles to asin(K_X a / g) and its rate never exceeds the limit.
fn sustained(a: f64, dt: f64) -> (Vec<MotionOutput>, f64) {
    let c = config();
    let mut d = Driver::new(&c, dt);
    let ticks = (400.0 / dt) as usize;
    let outs: Vec<MotionOutput> = (0..ticks).map(|_| d.step(forward_force(a), None)).collect();
    let rate_limit = c.tilt.rate_limit_degps.to_radians();
    (outs, rate_limit)
}

#[test]
fn sustained_one_mps2_returns_to_neutral_and_tilts_to_asin() {
    for dt in [0.02, 0.01, 0.002] {
        let (outs, rate_limit) = sustained(1.0, dt);
        let c = config();
        let last = outs.last().expect("ran");
        assert!(
            last.position_m[0].abs() < 1e-3,
            "dt {dt}: A_S x = {} m",
            last.position_m[0]
        );
        assert!(
            last.cab_position_m[0].abs() < 1e-3,
            "dt {dt}: cab x = {} m",
            last.cab_position_m[0]
        );
        assert!(
            last.velocity_mps[0].abs() < 1e-4,
            "dt {dt}: drive {} m/s",
            last.velocity_mps[0]
        );
        let expected = (c.translational.x.gain * 1.0 / G).asin() * c.tilt.x_gain;
        assert!(
            (last.pitch_tilt_rad - expected).abs() < 1e-9,
            "dt {dt}: tilt {} vs {expected}",
            last.pitch_tilt_rad
        );
        assert!(
            (last.angle_rad[1] - expected).abs() < 1e-9,
            "pitch command is the tilt"
        );
        // The cab did move (the onset cue) before washing out.
        let peak = outs.iter().map(|o| o.position_m[0]).fold(0.0_f64, f64::max);
        assert!(
            peak > 0.05,
            "dt {dt}: the onset cue moved the cab only {peak} m"
        );
        for w in outs.windows(2) {
            let rate = (w[1].pitch_tilt_rad - w[0].pitch_tilt_rad) / dt;
            assert!(
                rate.abs() <= rate_limit * (1.0 + 1e-9),
                "dt {dt}: tilt rate {rate} rad/s"
            );
            assert!(w[1].rate_radps[1].abs() <= rate_limit * (1.0 + 1e-9));
        }
    }
}

#[test]
fn strong_sustained_force_is_tilt_rate_limited_and_still_settles() {
    let dt = 0.01;
    let a = 6.0;
    let (outs, rate_limit) = sustained(a, dt);
    let c = config();
    let limited = outs
        .iter()
        .filter(|o| o.limited.has(washout::LimitFlags::PITCH_TILT_RATE))
        .count();
    assert!(
        limited > 100,
        "the tilt-rate limit should act for a 6 m/s^2 step ({limited} ticks)"
    );
    let mut max_rate = 0.0_f64;
    for w in outs.windows(2) {
        max_rate = max_rate.max(((w[1].pitch_tilt_rad - w[0].pitch_tilt_rad) / dt).abs());
    }
    assert!(
        max_rate <= rate_limit * (1.0 + 1e-9) && max_rate > 0.99 * rate_limit,
        "max tilt rate {max_rate}"
    );
    let last = outs.last().expect("ran");
    let expected = (c.translational.x.gain * a / G).asin();
    assert!(
        (last.pitch_tilt_rad - expected).abs() < 1e-9,
        "tilt {} vs {expected}",
        last.pitch_tilt_rad
    );
    assert!(last.position_m[0].abs() < 1e-3 && last.cab_position_m[0].abs() < 1e-3);
}

/// Level flight gives exactly +0.0 everywhere, through engage, active, pause and re-engage.
#[test]
fn zero_input_gives_bitwise_zero_forever() {
    let c = config();
    for dt in [0.02, 0.01, 0.001] {
        let mut d = Driver::new(&c, dt);
        let n = (600.0 / dt) as u64;
        for k in 0..n {
            let cmd = match k {
                0 => MotionCommand::Engage,
                k if k == n / 3 => MotionCommand::Pause,
                k if k == n / 2 => MotionCommand::Engage,
                _ => MotionCommand::None,
            };
            let out = d.step_cmd(MotionInput::level(0), cmd);
            for (col, v) in washout::csv::output_values(&out).iter().enumerate().skip(1) {
                assert_eq!(v.to_bits(), 0, "dt {dt} tick {k}: column {col} = {v:e}");
            }
            assert_eq!(out.limited.0, 0, "tick {k}");
            assert!(out.faults.is_empty());
        }
        // The row text is all zeros too.
        let row = format_motion_row(&d.w.step(
            d.tick,
            &MotionInput::level(d.tick),
            None,
            MotionCommand::None,
        ));
        assert!(row.split(',').skip(1).all(|f| f == "0"), "{row}");
    }
}

/// Gravity compensation (sheet 4): a pure high-frequency roll or pitch enters the
/// translational loop as A_S''_y = +g sin(roll_hf), A_S''_x = -g sin(pitch_hf), so the
/// pilot feels no false lateral / longitudinal force from the rotation. The drift
/// correction uses the platform model, so A_S' = V / K_O - K_E (A_S - cab). The exported
/// acceleration is the centred second difference of the commanded positions, which spans the
/// two ticks around tick k: it must equal the loop's acceleration with the mean of the two held
/// compensation inputs, (a_gc[k] + a_gc[k-1]) / 2 - 2 z_D w_D A_S' - w_D^2 A_S, to the O(dt^2)
/// of the difference (1e-5 of the cue measured, held to 1e-4). The tilt is not compensated.
#[test]
fn gravity_compensation_cancels_the_false_cue_of_cab_rotation() {
    let c = config();
    let p = c.params();
    let dt = 0.01;
    for (axis, sign, trans) in [(0usize, 1.0, 1usize), (1, -1.0, 0)] {
        let t = &p.trans[trans];
        let mut d = Driver::new(&c, dt);
        for _ in 0..400 {
            d.step(MotionInput::level(0), None); // through the engage ramp
        }
        let mut worst = 0.0_f64;
        let mut peak = 0.0_f64;
        let mut a_gc_prev = 0.0;
        for k in 0..300 {
            let mut i = MotionInput::level(0);
            // A smooth one-second doublet (a step would make the feed-forward kick).
            let pulse = 2.0 * (std::f64::consts::TAU * k as f64 * dt).sin();
            i.body_accel_radps2[axis] = if k < 100 { pulse } else { 0.0 };
            let o = d.step(i, None);
            assert_eq!(o.limited.0, 0);
            assert_eq!(o.mode, washout::Mode::Active);
            let hf_angle = if axis == 0 {
                o.roll_washout_rad
            } else {
                o.angle_rad[1]
            };
            let a_gc = sign * G * hf_angle.sin();
            let x = o.position_m[trans];
            let v = o.velocity_mps[trans] / t.drive_gain
                - t.drift_gain_per_s * (x - o.cab_position_m[trans]);
            let wd = t.washout_omega_radps;
            let want = 0.5 * (a_gc + a_gc_prev) - 2.0 * t.washout_zeta * wd * v - wd * wd * x;
            worst = worst.max((o.acceleration_mps2[trans] - want).abs());
            peak = peak.max(a_gc.abs());
            a_gc_prev = a_gc;
        }
        assert!(
            peak > 0.2,
            "axis {axis}: the manoeuvre tilts the cab ({peak} m/s^2 of gravity)"
        );
        println!("axis {axis}: residual {worst:.3e} m/s^2 of a {peak:.3} m/s^2 cue");
        assert!(
            worst < 1e-4 * peak,
            "axis {axis}: residual {worst} m/s^2 of {peak}"
        );
    }
    // Sustained lateral force: roll tilt but no compensating lateral acceleration.
    let mut d = Driver::new(&c, dt);
    let mut last = None;
    for _ in 0..20000 {
        let mut i = MotionInput::level(0);
        i.specific_force_mps2[1] = 1.0;
        last = Some(d.step(i, None));
    }
    let o = last.expect("ran");
    assert!(
        o.roll_tilt_rad < -0.05,
        "rolled left for positive f_y: {}",
        o.roll_tilt_rad
    );
    assert!(
        o.acceleration_mps2[1].abs() < 1e-6,
        "tilt is not compensated: {}",
        o.acceleration_mps2[1]
    );
}
