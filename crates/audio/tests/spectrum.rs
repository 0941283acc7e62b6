//! The synthesizer against independent references: its spectrum (a Hann-windowed Goertzel
//! evaluation, written here, not the crate's code), the blade-pass frequency N x blades / 60,
//! the configured levels, and closed-form bounds on the sample-to-sample step.

use audio::{SoundConfig, SoundInput, Synth};
use std::f64::consts::{PI, TAU};

const SHIPPED: &str = include_str!("../../../config/sound/learjet23.toml");
const FS: u32 = 48_000;
const TICK_S: f64 = 0.005;

fn shipped() -> SoundConfig {
    SoundConfig::from_toml_str(SHIPPED, "config/sound/learjet23.toml").unwrap()
}

/// Only the engines' tones: every noise source and event sound at -200 dB.
fn tones_only() -> SoundConfig {
    let mut c = shipped();
    c.engines.jet_noise.level_at_100_pct_db = -200.0;
    c.wind.level_at_reference_db = -200.0;
    c.gear.down_level_at_reference_db = -200.0;
    c.gear.transit_level_at_reference_db = -200.0;
    c
}

fn cruise(rpm_l: f64, rpm_r: f64) -> SoundInput {
    SoundInput {
        t_s: 0.0,
        rpm_left_pct: rpm_l,
        rpm_right_pct: rpm_r,
        flaps_deg: 0.0,
        gear_pos: 0.0,
        alpha_rad: 0.05,
        alpha_ind_rad: 0.05,
        tas_mps: 60.0,
        qbar_pa: 2144.0,
    }
}

/// Render `seconds` of sound from ticks every 5 ms made by `tick(t_s)`, after a settling second
/// of the first tick's state; returns (left, right).
fn render(
    cfg: &SoundConfig,
    seconds: f64,
    mut tick: impl FnMut(f64) -> SoundInput,
) -> (Vec<f64>, Vec<f64>) {
    let mut s = Synth::new(cfg, FS).unwrap();
    let per_tick = (TICK_S * FS as f64) as usize;
    let settle = (1.0 / TICK_S) as usize;
    let ticks = (seconds / TICK_S).round() as usize;
    let (mut l, mut r) = (Vec::new(), Vec::new());
    for k in 0..settle + ticks {
        let t = k as f64 * TICK_S;
        let first = tick(0.0);
        let input = if k < settle {
            SoundInput { t_s: t, ..first }
        } else {
            SoundInput {
                t_s: t,
                ..tick((k - settle) as f64 * TICK_S)
            }
        };
        s.update(&input);
        for _ in 0..per_tick {
            let [a, b] = s.next_frame();
            if k >= settle {
                l.push(a);
                r.push(b);
            }
        }
    }
    (l, r)
}

/// A Hann-windowed segment, evaluated at any frequency by the Goertzel recursion.
struct Spectrum {
    xw: Vec<f64>,
    wsum: f64,
}

impl Spectrum {
    fn new(x: &[f64]) -> Spectrum {
        let n = x.len();
        let w: Vec<f64> = (0..n)
            .map(|i| 0.5 - 0.5 * (TAU * i as f64 / n as f64).cos())
            .collect();
        Spectrum {
            xw: x.iter().zip(&w).map(|(v, w)| v * w).collect(),
            wsum: w.iter().sum(),
        }
    }

    /// Amplitude of the component at `f_hz` (the DTFT at exactly that frequency, so no
    /// scalloping; the window's coherent gain removed).
    fn amplitude(&self, f_hz: f64) -> f64 {
        let w = TAU * f_hz / FS as f64;
        let coeff = 2.0 * w.cos();
        let (mut s1, mut s2) = (0.0, 0.0);
        for v in &self.xw {
            let s0 = v + coeff * s1 - s2;
            s2 = s1;
            s1 = s0;
        }
        let re = s1 - s2 * w.cos();
        let im = s2 * w.sin();
        2.0 * re.hypot(im) / self.wsum
    }

    /// Frequency of the largest component between `lo` and `hi`: a search at one bin, refined
    /// at a quarter bin round the best.
    fn peak(&self, lo: f64, hi: f64) -> f64 {
        let bin = FS as f64 / self.xw.len() as f64;
        let best = |from: f64, to: f64, step: f64| {
            let mut b = (from, 0.0);
            let mut f = from;
            while f <= to {
                let a = self.amplitude(f);
                if a > b.1 {
                    b = (f, a);
                }
                f += step;
            }
            b.0
        };
        let coarse = best(lo, hi, bin);
        best(coarse - bin, coarse + bin, bin / 4.0)
    }
}

fn amplitude(x: &[f64], f_hz: f64) -> f64 {
    Spectrum::new(x).amplitude(f_hz)
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

fn blade_pass_hz(cfg: &SoundConfig, rpm_pct: f64) -> f64 {
    // N (rev/min) x blades / 60, N from the configured shaft speed at 100 %.
    let n_rpm = cfg.engines.shaft_hz_at_100_pct * 60.0 * rpm_pct / 100.0;
    n_rpm * cfg.engines.tones[0].order as f64 / 60.0
}

#[test]
fn the_whine_peak_is_at_the_blade_pass_frequency_of_the_rpm() {
    let cfg = shipped();
    let n = 16_384;
    let bin = FS as f64 / n as f64;
    for rpm in [53.0, 66.0, 77.0, 90.0, 100.0] {
        let (l, r) = render(&cfg, 0.5, |_| cruise(rpm, rpm));
        let want = blade_pass_hz(&cfg, rpm);
        for (side, x) in [("left", &l), ("right", &r)] {
            let got = Spectrum::new(&x[..n]).peak(0.8 * want, 1.2 * want);
            assert!(
                (got - want).abs() <= bin,
                "{side} at {rpm} %: peak {got:.1} Hz, blade pass {want:.1} Hz (bin {bin:.2} Hz)"
            );
        }
    }
}

#[test]
fn the_tone_levels_are_the_configured_levels_at_the_rpm() {
    let cfg = tones_only();
    let master = 10f64.powf(cfg.output.master_level_db / 20.0);
    let t = &cfg.engines.tones[0];
    for rpm in [60.0, 100.0] {
        let (l, _) = render(&cfg, 0.5, |_| cruise(rpm, 0.0));
        let got = amplitude(&l, blade_pass_hz(&cfg, rpm));
        let want = master
            * 10f64.powf(t.level_at_100_pct_db / 20.0)
            * (rpm / 100.0f64).powf(t.level_rpm_exponent);
        assert!(
            (db(got) - db(want)).abs() < 0.3,
            "{rpm} %: {:.2} dB, configured {:.2} dB",
            db(got),
            db(want)
        );
    }
}

#[test]
fn only_the_left_engine_running_is_heard_left_and_only_through_the_cross_feed_right() {
    let mut cfg = shipped();
    cfg.wind.level_at_reference_db = -200.0;
    let (l, r) = render(&cfg, 0.5, |_| cruise(85.0, 0.0));
    let f = blade_pass_hz(&cfg, 85.0);
    let ratio = db(amplitude(&r, f)) - db(amplitude(&l, f));
    assert!(
        (ratio - cfg.output.cross_feed_db).abs() < 0.3,
        "whine right/left {ratio:.2} dB, cross-feed {} dB",
        cfg.output.cross_feed_db
    );
    let total = db(rms(&r)) - db(rms(&l));
    assert!(total < -10.0, "right channel only {total:.1} dB below left");
    // And the mirror image.
    let (l, r) = render(&cfg, 0.5, |_| cruise(0.0, 85.0));
    assert!(db(rms(&l)) - db(rms(&r)) < -10.0);
    // Both engines at the same rpm: the other engine's tone, through the cross-feed, adds in
    // power (1 + c^2), as two engines' tones do, not in amplitude (1 + c) as one signal's copy.
    let one = amplitude(&render(&cfg, 0.5, |_| cruise(85.0, 0.0)).0, f);
    let both = amplitude(&render(&cfg, 0.5, |_| cruise(85.0, 85.0)).0, f);
    let c = 10f64.powf(cfg.output.cross_feed_db / 20.0);
    let gain = db(both) - db(one);
    assert!(
        (gain - 10.0 * (1.0 + c * c).log10()).abs() < 0.1,
        "the second engine adds {gain:.2} dB"
    );
}

#[test]
fn the_level_rises_with_rpm() {
    let cfg = shipped();
    let mut last = 0.0;
    // The engines alone (no airflow noise): their sound grows at every step.
    for rpm in [53.0, 65.0, 77.0, 88.0, 100.0] {
        let (l, _) = render(&cfg, 0.5, |_| SoundInput {
            qbar_pa: 0.0,
            ..cruise(rpm, rpm)
        });
        let level = rms(&l);
        assert!(level > last * 1.1, "{rpm} %: RMS {level} not above {last}");
        last = level;
    }
}

#[test]
fn the_jet_noise_has_its_configured_level() {
    let mut cfg = shipped();
    for t in &mut cfg.engines.tones {
        t.level_at_100_pct_db = -200.0;
    }
    cfg.wind.level_at_reference_db = -200.0;
    let (l, _) = render(&cfg, 4.0, |_| cruise(100.0, 100.0));
    let c = 10f64.powf(cfg.output.cross_feed_db / 20.0);
    // Two independent bands, one through the cross-feed: powers add.
    let want = cfg.output.master_level_db
        + cfg.engines.jet_noise.level_at_100_pct_db
        + 10.0 * (1.0 + c * c).log10()
        - db(2f64.sqrt());
    let got = db(rms(&l));
    assert!(
        (got - want).abs() < 0.5,
        "{got:.2} dB, configured {want:.2} dB"
    );
}

#[test]
fn the_wind_noise_goes_as_the_dynamic_pressure() {
    let mut cfg = shipped();
    for t in &mut cfg.engines.tones {
        t.level_at_100_pct_db = -200.0;
    }
    cfg.engines.jet_noise.level_at_100_pct_db = -200.0;
    let at = |qbar: f64| {
        let (l, _) = render(&cfg, 3.0, |_| SoundInput {
            qbar_pa: qbar,
            ..cruise(0.0, 0.0)
        });
        db(rms(&l))
    };
    let (a, b) = (at(1000.0), at(2000.0));
    assert!(
        (b - a - db(2.0)).abs() < 0.5,
        "doubling the dynamic pressure: {:.2} dB",
        b - a
    );
}

fn stall_input(alpha_ind_rad: f64) -> SoundInput {
    SoundInput {
        alpha_ind_rad,
        ..cruise(77.0, 77.0)
    }
}

#[test]
fn the_stick_shaker_sounds_above_the_stall_warning_alpha_and_not_below() {
    // Without the noise bands, whose floor at the rattle's frequency would hide the "not".
    let cfg = tones_only();
    let sw = &cfg.stall_warning;
    let master = 10f64.powf(cfg.output.master_level_db / 20.0);
    // The raised-cosine shake has mean 1/2: the rattle carrier at half the configured peak.
    let full = master * 10f64.powf(sw.level_db / 20.0) * 0.5;
    for flaps in [0.0, 20.0, 38.0] {
        let threshold = sw.alpha_flaps_up_deg
            + (sw.alpha_flaps_reference_deg - sw.alpha_flaps_up_deg) * flaps
                / sw.flaps_reference_deg;
        for (d_deg, on) in [(-0.2, false), (0.2, true)] {
            let alpha = (threshold + d_deg).to_radians();
            let (l, _) = render(&cfg, 1.0, |_| SoundInput {
                flaps_deg: flaps,
                ..stall_input(alpha)
            });
            let a = amplitude(&l, sw.rattle_hz);
            if on {
                assert!(
                    (db(a) - db(full)).abs() < 0.5,
                    "flaps {flaps}, {d_deg:+} deg: rattle {:.1} dB, expected {:.1} dB",
                    db(a),
                    db(full)
                );
            } else {
                assert!(
                    db(a) < db(full) - 60.0,
                    "flaps {flaps}, {d_deg:+} deg below: rattle {:.1} dB",
                    db(a)
                );
            }
        }
    }
}

#[test]
fn the_stall_warning_holds_through_its_hysteresis_and_follows_its_alpha_source() {
    let mut cfg = shipped();
    let thr = cfg.stall_warning.alpha_flaps_up_deg;
    let h = cfg.stall_warning.hysteresis_deg;
    let mut s = Synth::new(&cfg, FS).unwrap();
    let at = |deg: f64, t: f64| SoundInput {
        t_s: t,
        ..stall_input(f64::to_radians(deg))
    };
    s.update(&at(thr + 0.1, 0.0));
    assert!(s.stall_warning_on());
    s.update(&at(thr - 0.5 * h, 0.005));
    assert!(s.stall_warning_on(), "inside the hysteresis band it holds");
    s.update(&at(thr - 1.5 * h, 0.01));
    assert!(!s.stall_warning_on());
    s.update(&at(thr - 0.5 * h, 0.015));
    assert!(
        !s.stall_warning_on(),
        "and comes back only above the threshold"
    );
    // The true angle of attack when the configuration says so: the indicated one is ignored.
    cfg.stall_warning.alpha_source = audio::AlphaSource::True;
    let mut s = Synth::new(&cfg, FS).unwrap();
    s.update(&SoundInput {
        alpha_rad: (thr + 0.1).to_radians(),
        alpha_ind_rad: 0.0,
        ..cruise(77.0, 77.0)
    });
    assert!(s.stall_warning_on());
}

/// A closed-form bound on |y[n+1] - y[n]| of a sum of continuous tones a_i sin(phi_i):
/// sum of (a_i dphi_i + |da_i|); a phase jump or an unsmoothed level step would exceed it.
#[test]
fn no_clicks_across_an_rpm_ramp_and_an_rpm_step() {
    let cfg = tones_only();
    let fs = FS as f64;
    let master = 10f64.powf(cfg.output.master_level_db / 20.0);
    let k_smooth = 1.0 - (-1.0 / (cfg.output.smoothing_tau_s * fs)).exp();
    let c = 10f64.powf(cfg.output.cross_feed_db / 20.0);
    let bound: f64 = cfg
        .engines
        .tones
        .iter()
        .map(|t| {
            let peak = 10f64.powf(t.level_at_100_pct_db / 20.0);
            let f_max = cfg.engines.shaft_hz_at_100_pct * t.order as f64;
            // Level a x^k: at most k per unit change of x; x moves at most k_smooth x 0.47 a sample.
            let da = peak * t.level_rpm_exponent * k_smooth * 0.47;
            peak * TAU * f_max / fs + da
        })
        .sum::<f64>()
        * master
        * (1.0 + c);
    // A ramp 53 -> 100 % over 2 s, then a step back to 53 % in one tick, both engines apart.
    let (l, r) = render(&cfg, 3.0, |t| {
        let ramp = 53.0 + 47.0 * (t / 2.0).min(1.0);
        let rpm = if t < 2.5 { ramp } else { 53.0 };
        cruise(rpm, 100.0 + 53.0 - rpm)
    });
    for (side, x) in [("left", &l), ("right", &r)] {
        let step = x
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(
            step <= bound,
            "{side}: largest step {step:.5} above the bound {bound:.5}"
        );
        // The bound is tight enough to mean something: the tones do come close to it.
        assert!(step > 0.3 * bound, "{side}: {step:.5} vs {bound:.5}");
    }
}

#[test]
fn the_stall_warning_starts_and_stops_without_a_click() {
    let mut cfg = tones_only();
    for t in &mut cfg.engines.tones {
        t.level_at_100_pct_db = -200.0;
    }
    let fs = FS as f64;
    let sw = &cfg.stall_warning;
    let master = 10f64.powf(cfg.output.master_level_db / 20.0);
    let peak = master * 10f64.powf(sw.level_db / 20.0);
    let k_attack = 1.0 - (-1.0 / (sw.attack_s * fs)).exp();
    // y = p e m sin(r): |dy| <= p (|de| + |dm| + |d sin|), each at its largest slope.
    let bound = peak * (k_attack + PI * sw.shaker_hz / fs + TAU * sw.rattle_hz / fs);
    let thr = sw.alpha_flaps_up_deg;
    let (l, _) = render(&cfg, 2.0, |t| {
        let on = (0.5..1.2).contains(&t);
        stall_input(f64::to_radians(if on { thr + 1.0 } else { thr - 1.0 }))
    });
    let step = l
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    assert!(step <= bound, "largest step {step:.6}, bound {bound:.6}");
    assert!(rms(&l) > 0.01 * peak, "and it did sound");
}

#[test]
fn the_same_ticks_give_the_same_samples_and_another_seed_other_noise() {
    let cfg = shipped();
    let ticks = |t: f64| SoundInput {
        gear_pos: (t / 3.0).min(1.0),
        flaps_deg: 3.0 * t,
        ..cruise(60.0 + 10.0 * t, 70.0)
    };
    let bits = |cfg: &SoundConfig| {
        let (l, r) = render(cfg, 2.0, ticks);
        l.iter()
            .zip(&r)
            .flat_map(|(a, b)| [audio::to_i16(*a), audio::to_i16(*b)])
            .collect::<Vec<i16>>()
    };
    let a = bits(&cfg);
    assert_eq!(a, bits(&cfg));
    let mut other = cfg.clone();
    other.noise_seed += 1;
    assert_ne!(a, bits(&other));
}

/// Only the sounds of the gear and flaps: engines at 0 rpm and no airflow noise, so what is
/// heard is what moves (the dynamic pressure still scales the gear rumble).
fn quiet_cab() -> SoundConfig {
    let mut c = shipped();
    c.wind.level_at_reference_db = -200.0;
    c
}

#[test]
fn the_gear_rumbles_in_transit_and_thumps_when_it_locks() {
    let cfg = quiet_cab();
    let transit_s = 6.0;
    let gear = |t: f64| SoundInput {
        gear_pos: ((t - 1.0) / transit_s).clamp(0.0, 1.0),
        ..cruise(0.0, 0.0)
    };
    let (l, _) = render(&cfg, 9.0, gear);
    let window = |from_s: f64, len_s: f64| {
        let a = (from_s * FS as f64) as usize;
        &l[a..a + (len_s * FS as f64) as usize]
    };
    let up = rms(window(0.0, 0.9));
    let moving = rms(window(3.0, 2.0));
    let down = rms(window(8.0, 1.0));
    assert!(up < 1e-6, "gear up and locked, no engines: silent ({up})");
    let g = &cfg.gear;
    let want = g.transit_level_at_reference_db - g.down_level_at_reference_db;
    assert!(
        db(moving) - db(down) > 0.5 * want,
        "in transit {:.1} dB, down and locked {:.1} dB",
        db(moving),
        db(down)
    );
    // The lock at 7 s: a thump at its frequency against the same run without one.
    let mut no_thump = cfg.clone();
    no_thump.gear.lock_thump_level_db = -200.0;
    let (l2, _) = render(&no_thump, 9.0, gear);
    let a = (7.0 * FS as f64) as usize;
    let n = (0.3 * FS as f64) as usize;
    let with = amplitude(&l[a..a + n], g.lock_thump_hz);
    let without = amplitude(&l2[a..a + n], g.lock_thump_hz);
    assert!(
        db(with) - db(without) > 10.0,
        "thump {:.1} dB, none {:.1} dB",
        db(with),
        db(without)
    );
    let before = amplitude(&l[a - n..a], g.lock_thump_hz);
    assert!(db(with) - db(before) > 10.0, "no thump before the lock");
}

#[test]
fn the_flaps_whine_while_they_move_and_not_when_they_stop() {
    let cfg = quiet_cab();
    let f = cfg.flaps.motion_tone_hz;
    // 0 -> 20 deg at 3 deg/s from 1 s: moving 1 .. 7.67 s.
    let (l, _) = render(&cfg, 10.0, |t| SoundInput {
        flaps_deg: (3.0 * (t - 1.0)).clamp(0.0, 20.0),
        ..cruise(0.0, 0.0)
    });
    let seg = |from_s: f64| {
        let a = (from_s * FS as f64) as usize;
        amplitude(&l[a..a + FS as usize / 2], f)
    };
    let master = 10f64.powf(cfg.output.master_level_db / 20.0);
    let want = master * 10f64.powf(cfg.flaps.motion_tone_level_db / 20.0);
    let moving = seg(4.0);
    assert!(
        (db(moving) - db(want)).abs() < 1.0,
        "moving: {:.1} dB, configured {:.1} dB",
        db(moving),
        db(want)
    );
    assert!(db(seg(0.2)) < db(want) - 40.0, "before they move");
    assert!(db(seg(9.0)) < db(want) - 40.0, "after they stop");
}

#[test]
fn a_sample_rate_outside_the_range_is_refused() {
    let cfg = shipped();
    assert!(Synth::new(&cfg, 4_000).is_err());
    assert!(Synth::new(&cfg, 8_000).is_ok());
}
