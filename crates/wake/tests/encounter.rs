//! Encounter geometry: target-point repositioning, entry angles and freeze (kinematic tests).

mod common;

use common::{
    SEED000_TOML, SEED001_TOML, TRANSPORT_TOML, assert_close, encounter, generators,
    isa_density_kgpm3,
};
use glam::DVec3;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use wake::{
    EncounterConfig, EncounterState, EncounterStatus, VortexSide, entry_angles_rad, frame_for_entry,
};

const DT: f64 = 1.0 / 120.0;

fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// Velocity of a point mass with track `heading` and flight-path angle `gamma` (up positive).
fn velocity(speed: f64, heading: f64, gamma: f64) -> DVec3 {
    DVec3::new(
        gamma.cos() * heading.cos(),
        gamma.cos() * heading.sin(),
        -gamma.sin(),
    ) * speed
}

/// Closest distance between the segment `a -> b` and the chosen core's axis (sampled finely,
/// independent of the crate's bookkeeping).
fn segment_min_core_distance(enc: &EncounterState, a: DVec3, b: DVec3) -> f64 {
    (0..=20)
        .map(|i| enc.core_distance_m(a + (b - a) * (i as f64 / 20.0)))
        .fold(f64::INFINITY, f64::min)
}

struct Outcome {
    min_core_distance_m: f64,
    freeze_angles_rad: (f64, f64),
    frozen_at_s: f64,
    freeze_ttg_s: f64,
    centre_at_freeze: DVec3,
    centre_at_end: DVec3,
}

/// Fly a point mass; before the freeze its velocity wanders (heading and path angle follow
/// first-order Gauss-Markov deviations of RMS `wander_deg` deg with a 5 s time constant, speed
/// likewise in m/s), after it the velocity is constant. Stops 3 s after the target point, or
/// fails after `t_max` s.
#[allow(clippy::too_many_arguments)]
fn fly(
    enc: &mut EncounterState,
    start: DVec3,
    speed: f64,
    heading: f64,
    gamma: f64,
    wander_deg: f64,
    seed: u64,
    t_max: f64,
) -> Outcome {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut pos = start;
    let (mut d_spd, mut d_hdg, mut d_gam) = (0.0, 0.0, 0.0);
    let mut min_d = f64::INFINITY;
    let mut freeze_angles = (f64::NAN, f64::NAN);
    let mut frozen_at = f64::NAN;
    let mut freeze_ttg = f64::NAN;
    let mut centre_at_freeze = DVec3::NAN;
    let tau = 5.0;
    let a = (-DT / tau).exp();
    // Uniform(-1, 1) has variance 1/3.
    let kick = (3.0 * (1.0 - a * a)).sqrt();
    let wander = |x: &mut f64, rms: f64, rng: &mut ChaCha8Rng| {
        *x = a * *x + rms * kick * (2.0 * uniform(rng) - 1.0)
    };
    let mut tick = 0u64;
    loop {
        let t = tick as f64 * DT;
        assert!(
            t < t_max,
            "no encounter within {t_max} s (status {:?})",
            enc.status()
        );
        let vel = velocity(speed + d_spd, heading + d_hdg, gamma + d_gam);
        let was_frozen = enc.is_frozen();
        let status = enc.update(tick, t, pos, vel).unwrap();
        if !was_frozen && enc.is_frozen() {
            let frame = enc.field().unwrap().frame();
            freeze_angles = entry_angles_rad(frame, vel);
            frozen_at = t;
            freeze_ttg = enc.time_to_go_s().unwrap();
            centre_at_freeze = enc.field().unwrap().centre_ned_m();
            assert_eq!(status, EncounterStatus::Frozen);
            assert_eq!(enc.freeze_velocity_ned_mps(), Some(vel));
        }
        if !enc.is_frozen() {
            wander(&mut d_hdg, wander_deg.to_radians(), &mut rng);
            wander(&mut d_gam, wander_deg.to_radians(), &mut rng);
            wander(&mut d_spd, wander_deg, &mut rng);
        }
        let next = pos + velocity(speed + d_spd, heading + d_hdg, gamma + d_gam) * DT;
        if enc.is_frozen() {
            min_d = min_d.min(segment_min_core_distance(enc, pos, next));
            if enc.time_to_go_s().unwrap() < -3.0 {
                break;
            }
        }
        pos = next;
        tick += 1;
    }
    Outcome {
        min_core_distance_m: min_d,
        freeze_angles_rad: freeze_angles,
        frozen_at_s: frozen_at,
        freeze_ttg_s: freeze_ttg,
        centre_at_freeze,
        centre_at_end: enc.field().unwrap().centre_ned_m(),
    }
}

fn seed001(psi: f64, theta: f64, side: VortexSide, height: f64) -> EncounterConfig {
    let mut c = encounter(SEED001_TOML);
    c.psi_wv_deg = Some(psi);
    c.theta_wv_deg = Some(theta);
    c.vortex = side;
    c.encounter_height_m = Some(height);
    c
}

/// Start on a 3 deg glide path 60 s before reaching `height`.
fn glide_start(height: f64, speed: f64) -> DVec3 {
    let g = 3.0_f64.to_radians();
    DVec3::new(0.0, 0.0, -(height + 60.0 * speed * g.sin()))
}

#[test]
fn straight_point_mass_meets_the_core_at_the_entry_angles() {
    let speed = 59.0;
    let glide = -3.0_f64.to_radians();
    let mut worst: f64 = 0.0;
    for (psi, theta) in [
        (7.0, 0.0),
        (-7.0, 0.0),
        (15.0, 0.0),
        (-15.0, 0.0),
        (7.0, -7.0),
        (-10.0, -10.0),
        (10.0, -10.0),
    ] {
        for side in [VortexSide::Left, VortexSide::Right] {
            let cfg = seed001(psi, theta, side, 91.44);
            let mut enc = EncounterState::new(&cfg, None, 1.225).unwrap();
            let o = fly(
                &mut enc,
                glide_start(91.44, speed),
                speed,
                1.2,
                glide,
                0.0,
                0,
                150.0,
            );
            assert!(
                o.min_core_distance_m < 1.0,
                "{psi}/{theta} {side:?}: missed by {}",
                o.min_core_distance_m
            );
            worst = worst.max(o.min_core_distance_m);
            assert!(
                o.min_core_distance_m < 0.2,
                "{psi}/{theta}: {}",
                o.min_core_distance_m
            );
            assert_close(
                o.freeze_angles_rad.0,
                psi.to_radians(),
                1e-9,
                "psi at freeze",
            );
            assert!(
                (o.freeze_angles_rad.1 - theta.to_radians()).abs() < 1e-9,
                "theta at freeze"
            );
            // Default-style freeze 2 s before the target point (first tick at or below 2 s).
            assert!(
                o.freeze_ttg_s <= 2.0 && o.freeze_ttg_s > 2.0 - 1.5 * DT,
                "{}",
                o.freeze_ttg_s
            );
            // Stationary pair: frozen in inertial space.
            assert_eq!(o.centre_at_freeze, o.centre_at_end);
            assert!((o.frozen_at_s - 58.0).abs() < 0.05, "{}", o.frozen_at_s);
        }
    }
    eprintln!("straight point mass: worst closest approach to the core axis {worst:.4} m");
}

#[test]
fn wandering_point_mass_still_meets_the_core() {
    let speed = 59.0;
    let glide = -3.0_f64.to_radians();
    let mut worst: f64 = 0.0;
    for seed in 0..24u64 {
        let (psi, theta) =
            [(7.0, 0.0), (-15.0, 0.0), (7.0, -7.0), (-10.0, -10.0)][(seed % 4) as usize];
        let side = if seed % 2 == 0 {
            VortexSide::Right
        } else {
            VortexSide::Left
        };
        let cfg = seed001(
            psi,
            theta,
            side,
            [30.48, 61.0, 91.44, 152.4][(seed / 6) as usize],
        );
        let mut enc = EncounterState::new(&cfg, None, 1.225).unwrap();
        let h = cfg.encounter_height_m.unwrap();
        let o = fly(
            &mut enc,
            glide_start(h, speed),
            speed,
            0.3 * seed as f64,
            glide,
            0.5,
            seed,
            150.0,
        );
        assert!(
            o.min_core_distance_m < 1.0,
            "seed {seed}: missed by {}",
            o.min_core_distance_m
        );
        worst = worst.max(o.min_core_distance_m);
        assert!(
            (o.freeze_angles_rad.0 - psi.to_radians()).abs() < 1e-9,
            "seed {seed} psi"
        );
        assert!(
            (o.freeze_angles_rad.1 - theta.to_radians()).abs() < 1e-9,
            "seed {seed} theta"
        );
    }
    eprintln!("wandering point mass: worst closest approach to the core axis {worst:.4} m");
    assert!(worst < 0.2, "{worst}");
}

#[test]
fn time_based_seed000_case() {
    let cfg = encounter(SEED000_TOML);
    let cat = generators();
    let rho = isa_density_kgpm3(4500.0);
    let mut enc = EncounterState::new(&cfg, Some(&cat), rho).unwrap();
    let g = enc.field();
    assert!(g.is_none(), "not placed before the first update");
    // Follower at 4.5 km, 209.7 m/s in a 5 deg climb.
    let start = DVec3::new(0.0, 0.0, -4500.0);
    let v = velocity(209.7, 0.0, 5.0_f64.to_radians());
    let status = enc.update(0, 0.0, start, v).unwrap();
    assert_eq!(status, EncounterStatus::Frozen, "placed once at the start");
    let pair = enc.field().unwrap();
    assert_close(pair.gamma_m2ps(), 505.0, 5e-3, "Joukowski strength");
    let target = enc.target_ned_m().unwrap();
    assert!(
        (target - (start + v * 2.0)).length() < 1e-9,
        "target 2 s ahead"
    );
    let (psi, theta) = entry_angles_rad(pair.frame(), v);
    assert!(psi.abs() < 1e-12 && (theta - 5.0_f64.to_radians()).abs() < 1e-12);
    // Core axis horizontal (the leader flies level): the 5 deg climb is the entry elevation.
    assert!(pair.frame().axis_ned.z.abs() < 1e-12);
    let mut min_d = f64::INFINITY;
    let mut t_min = 0.0;
    for tick in 1..=400u64 {
        let t = tick as f64 * 0.01;
        let p = start + v * t;
        enc.update(tick, t, p, v).unwrap();
        let d = enc.core_distance_m(p);
        if d < min_d {
            min_d = d;
            t_min = t;
        }
    }
    assert!(min_d < 1e-6, "{min_d}");
    assert!((t_min - 2.0).abs() < 0.011, "core reached at {t_min} s");
}

#[test]
fn transport_options_keep_the_encounter_and_move_the_pair_after_freeze() {
    let cat = generators();
    let mut cfg = encounter(TRANSPORT_TOML);
    cfg.validate().unwrap();
    for transport in ["mutual_induction", "ground_effect"] {
        cfg.evolution.transport = toml::from_str::<toml::Value>(&format!("x = \"{transport}\""))
            .unwrap()
            .get("x")
            .unwrap()
            .clone()
            .try_into()
            .unwrap();
        let mut enc = EncounterState::new(&cfg, Some(&cat), 1.225).unwrap();
        let speed = 59.0;
        let h = cfg.encounter_height_m.unwrap();
        let o = fly(
            &mut enc,
            glide_start(h, speed),
            speed,
            2.0,
            -3.0_f64.to_radians(),
            0.5,
            11,
            150.0,
        );
        assert!(
            o.min_core_distance_m < 1.0,
            "{transport}: missed by {}",
            o.min_core_distance_m
        );
        assert!(
            o.min_core_distance_m < 0.2,
            "{transport}: {}",
            o.min_core_distance_m
        );
        let sunk = o.centre_at_end.z - o.centre_at_freeze.z;
        eprintln!(
            "{transport}: closest approach {:.4} m, pair sank {sunk:.2} m after the freeze",
            o.min_core_distance_m
        );
        assert!(
            sunk > 0.5,
            "{transport}: the pair descends after the freeze ({sunk} m)"
        );
        let pair = enc.field().unwrap();
        assert!(
            pair.gamma_m2ps() < 0.95 * 314.0,
            "decayed: {}",
            pair.gamma_m2ps()
        );
        if transport == "ground_effect" {
            assert!(pair.spacing_m() > 25.6, "ground effect spreads the cores");
        }
    }
}

#[test]
fn target_offset_sets_the_miss_distance() {
    let mut cfg = seed001(15.0, 0.0, VortexSide::Right, 91.44);
    cfg.target_offset_down_m = 3.0;
    let mut enc = EncounterState::new(&cfg, None, 1.225).unwrap();
    let o = fly(
        &mut enc,
        glide_start(91.44, 59.0),
        59.0,
        0.0,
        -3.0_f64.to_radians(),
        0.0,
        0,
        150.0,
    );
    // theta = 0: the velocity has no component along the wake-down axis, so the c.g. passes
    // exactly 3 m below the core axis.
    assert!(
        (o.min_core_distance_m - 3.0).abs() < 0.02,
        "{}",
        o.min_core_distance_m
    );
    let t = enc.target_ned_m().unwrap();
    assert_close(
        enc.core_distance_m(t),
        3.0,
        1e-9,
        "target 3 m from the axis",
    );
}

#[test]
fn distance_freeze_rule() {
    let mut cfg = seed001(7.0, -7.0, VortexSide::Left, 61.0);
    cfg.freeze_time_to_go_s = None;
    cfg.freeze_distance_to_go_m = Some(200.0);
    let mut enc = EncounterState::new(&cfg, None, 1.225).unwrap();
    let o = fly(
        &mut enc,
        glide_start(61.0, 59.0),
        59.0,
        0.0,
        -3.0_f64.to_radians(),
        0.0,
        0,
        150.0,
    );
    assert!(o.freeze_ttg_s * 59.0 <= 200.0 && o.freeze_ttg_s * 59.0 > 200.0 - 1.5 * 59.0 * DT);
    assert!(o.min_core_distance_m < 0.2);
}

#[test]
fn holding_no_encounter_and_bad_input() {
    // Level flight never reaches the encounter height: the pair is not placed.
    let cfg = seed001(7.0, 0.0, VortexSide::Right, 91.44);
    let mut enc = EncounterState::new(&cfg, None, 1.225).unwrap();
    let s = enc
        .update(
            0,
            0.0,
            DVec3::new(0.0, 0.0, -300.0),
            DVec3::new(60.0, 0.0, 0.0),
        )
        .unwrap();
    assert_eq!(s, EncounterStatus::Holding);
    assert!(enc.field().is_none());
    let mut out = [DVec3::ONE; 3];
    enc.wind_ned_mps(&[DVec3::ZERO; 3], &mut out);
    assert_eq!(out, [DVec3::ZERO; 3]);
    assert!(enc.core_distance_m(DVec3::ZERO).is_infinite());
    // Zero velocity: holding, no panic.
    assert_eq!(
        enc.update(1, 0.1, DVec3::new(0.0, 0.0, -300.0), DVec3::ZERO)
            .unwrap(),
        EncounterStatus::Holding
    );
    // Bad input is an error, not a panic.
    assert!(enc.update(2, f64::NAN, DVec3::ZERO, DVec3::X).is_err());
    assert!(
        enc.update(2, 0.2, DVec3::splat(f64::NAN), DVec3::X)
            .is_err()
    );
    assert!(
        enc.update(2, 0.05, DVec3::ZERO, DVec3::X).is_err(),
        "time runs backwards"
    );
    assert!(
        enc.update(0, 0.3, DVec3::ZERO, DVec3::X).is_err(),
        "tick runs backwards"
    );
    // No encounter at all.
    let mut none = EncounterState::new(&EncounterConfig::none(), None, 1.225).unwrap();
    assert_eq!(
        none.update(0, 0.0, DVec3::ZERO, DVec3::X).unwrap(),
        EncounterStatus::NoEncounter
    );
    assert!(!none.is_frozen());
    let mut out = [DVec3::ONE; 2];
    none.wind_ned_mps(&[DVec3::ZERO; 2], &mut out);
    assert_eq!(out, [DVec3::ZERO; 2]);
    assert!(!none.reaches(DVec3::ZERO, 100.0));
}

#[test]
fn entry_frame_solves_the_euler_angles_for_any_path() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..2000 {
        let u = velocity(
            1.0,
            6.0 * uniform(&mut rng),
            (uniform(&mut rng) - 0.5) * 0.6,
        );
        let psi = (uniform(&mut rng) - 0.5) * 1.0;
        let theta = (uniform(&mut rng) - 0.5) * 0.6;
        let f = frame_for_entry(u, psi, theta).unwrap();
        let (p, t) = entry_angles_rad(&f, u);
        assert!(
            (p - psi).abs() < 1e-9 && (t - theta).abs() < 1e-9,
            "{psi} {theta} -> {p} {t}"
        );
        assert_eq!(f.right_ned.z, 0.0);
    }
    assert!(frame_for_entry(DVec3::Z, 0.1, 0.1).is_none());
    assert!(frame_for_entry(DVec3::ZERO, 0.1, 0.1).is_none());
}

#[test]
fn same_inputs_same_field() {
    let run = || {
        let cfg = encounter(TRANSPORT_TOML);
        let mut enc = EncounterState::new(&cfg, Some(&generators()), 1.2).unwrap();
        fly(
            &mut enc,
            glide_start(30.48, 59.0),
            59.0,
            0.4,
            -0.05,
            0.5,
            99,
            150.0,
        );
        let p = enc.field().unwrap();
        (
            p.centre_ned_m(),
            p.spacing_m(),
            p.gamma_m2ps(),
            enc.freeze_tick(),
        )
    };
    assert_eq!(run(), run());
}

/// `correct_aim` moves the frozen pair and its target across the axis only, only on the freeze
/// tick, and without a jump: the pair drifts the shift over the time to go at the freeze.
#[test]
fn aim_correction_drifts_the_frozen_pair_across_its_axis_over_the_time_to_go() {
    let cfg = seed001(15.0, 0.0, VortexSide::Right, 91.44);
    let mut enc = EncounterState::new(&cfg, None, 1.225).unwrap();
    let speed = 59.0;
    let g = -3.0_f64.to_radians();
    let vel = DVec3::new(speed * g.cos(), 0.0, -speed * g.sin());
    let mut p = glide_start(91.44, speed);
    let dt = 0.005;
    // Not frozen yet: refused.
    enc.update(0, 0.0, p, vel).unwrap();
    assert!(enc.correct_aim(DVec3::new(0.0, 1.0, 0.0)).is_err());
    let mut tick = 0;
    while !enc.is_frozen() {
        tick += 1;
        p += vel * dt;
        enc.update(tick, tick as f64 * dt, p, vel).unwrap();
    }
    let ttg = enc.time_to_go_s().unwrap();
    let pair = enc.field().unwrap().clone();
    let target = enc.target_ned_m().unwrap();
    let axis = pair.frame().axis_ned;
    // A shift with a component along the axis: only the cross part is taken.
    let shift = pair.frame().right_ned * 2.0 + pair.frame().down_ned * -1.0 + axis * 5.0;
    enc.correct_aim(shift).unwrap();
    let cross = shift - axis * shift.dot(axis);
    assert!((enc.aim_correction_ned_m() - cross).length() < 1e-12);
    assert!((enc.target_ned_m().unwrap() - target - cross).length() < 1e-12);
    // No jump on the freeze tick: the field is where it was.
    assert_eq!(enc.field().unwrap().centre_ned_m(), pair.centre_ned_m());
    assert!((enc.aim_drift_velocity_ned_mps() - cross / ttg).length() < 1e-12);
    // A non-finite shift is refused and changes nothing.
    assert!(enc.correct_aim(DVec3::new(f64::NAN, 0.0, 0.0)).is_err());
    let t_freeze = tick as f64 * dt;
    let mut fly_to = |enc: &mut EncounterState, t: f64| -> f64 {
        while (tick as f64) * dt < t - 1e-9 {
            tick += 1;
            p += vel * dt;
            enc.update(tick, tick as f64 * dt, p, vel).unwrap();
        }
        tick as f64 * dt
    };
    let moved = |enc: &EncounterState| enc.field().unwrap().centre_ned_m() - pair.centre_ned_m();
    let t_half = fly_to(&mut enc, t_freeze + 0.5 * ttg);
    let half = moved(&enc);
    let share = (t_half - t_freeze) / ttg;
    assert!(
        (half - cross * share).length() < 1e-9,
        "{half} vs {}",
        cross * share
    );
    // Too late once the pair has evolved.
    assert!(enc.correct_aim(DVec3::new(0.0, 1.0, 0.0)).is_err());
    fly_to(&mut enc, t_freeze + ttg + 0.5);
    let end = moved(&enc);
    assert!((end - cross).length() < 1e-9, "{end} vs {cross}");
    assert_eq!(enc.aim_drift_velocity_ned_mps(), DVec3::ZERO);
    assert_eq!(enc.field().unwrap().frame(), pair.frame());
}

#[test]
fn freeze_aim_keys_parse_and_bad_values_are_named() {
    let mut c = encounter(SEED001_TOML);
    assert_eq!(c.freeze_aim, wake::FreezeAim::PredictedPath);
    c.freeze_aim_max_predictions = 0;
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("freeze_aim_max_predictions"), "{e}");
    let mut c = encounter(SEED001_TOML);
    c.freeze_aim_tolerance_m = -1.0;
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("freeze_aim_tolerance_m"), "{e}");
    let text = SEED001_TOML.replacen(
        "[encounter]\n",
        "[encounter]\nfreeze_aim = \"velocity_ray\"\n",
        1,
    );
    assert_eq!(encounter(&text).freeze_aim, wake::FreezeAim::VelocityRay);
}
