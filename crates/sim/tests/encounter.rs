//! Wake encounters through the whole simulation: target-point repositioning with a real
//! aircraft, the Table V encounter's response, the seed 000 case, determinism with turbulence.

use flight::PilotControls;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use sim::{Scenario, Sim};

mod common;
use common::resolved;

const TABLE5: &str = include_str!("../../../config/scenarios/table5-g1500-r15-300ft.toml");
const SEED000: &str = include_str!("../../../config/scenarios/seed000-trailing.toml");

/// The Table V scenario started 2.4 km out, so the 300 ft encounter comes about 15 s in.
fn short_table5() -> Scenario {
    let mut sc = resolved(TABLE5);
    sc.initial.distance_to_threshold_m = 2400.0;
    sc
}

fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Closest approaches to the chosen core over 200 runs with random inputs before the freeze and
/// the controls centred and held after it. `loads`: false switches the wake's push off (a
/// 0.001 m^2/s pair), which measures the repositioning itself.
fn target_point_misses(loads: bool, aim: wake::FreezeAim) -> Vec<f64> {
    let mut misses = Vec::new();
    let mut predictions = Vec::new();
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for run in 0..200 {
        let mut sc = short_table5();
        sc.encounter.as_mut().unwrap().freeze_aim = aim;
        if !loads {
            sc.encounter.as_mut().unwrap().gamma0_m2ps = Some(0.001);
        }
        let mut sim = Sim::new(sc).unwrap();
        let trim = sim.trim_controls();
        // Random piecewise-constant pilot inputs until the freeze, then controls held.
        let mut c = trim;
        let mut min_d = f64::INFINITY;
        let mut held: Option<PilotControls> = None;
        for tick in 0..(40 * 200) {
            if !sim.encounter.is_frozen() {
                if tick % 100 == 0 {
                    c = PilotControls {
                        wheel: 0.15 * (2.0 * uniform(&mut rng) - 1.0),
                        column: trim.column + 0.08 * (2.0 * uniform(&mut rng) - 1.0),
                        pedals: 0.1 * (2.0 * uniform(&mut rng) - 1.0),
                        ..trim
                    };
                }
            } else if held.is_none() {
                // From the freeze on the pilot holds the controls where they are.
                held = Some(c);
            }
            let s = sim.step(&held.unwrap_or(c));
            if s.core_dist_m.is_finite() {
                min_d = min_d.min(s.core_dist_m);
            }
            // Past the target by a few seconds: done.
            if sim.encounter.is_frozen() && s.core_dist_m > 40.0 && min_d < 40.0 {
                break;
            }
        }
        assert!(held.is_some(), "run {run}: the vortex never froze");
        misses.push(min_d);
        if let Some(a) = sim.aim {
            predictions.push((a.predictions, a.predicted_ticks, a.uncorrected_miss_m));
        }
    }
    misses.sort_by(f64::total_cmp);
    let p = |q: f64| misses[((misses.len() - 1) as f64 * q) as usize];
    println!(
        "closest approach to the core over {} runs (wake loads {}, aim {aim:?}): min {:.3} m, median {:.3} m, p95 {:.3} m, max {:.3} m",
        misses.len(),
        if loads { "on" } else { "off" },
        misses[0],
        p(0.5),
        p(0.95),
        misses[misses.len() - 1]
    );
    if !predictions.is_empty() {
        let n = predictions.len() as f64;
        let max_pred = predictions.iter().map(|p| p.0).max().unwrap_or(0);
        let mean_ticks = predictions.iter().map(|p| p.1 as f64).sum::<f64>() / n;
        let max_ticks = predictions.iter().map(|p| p.1).max().unwrap_or(0);
        let worst_uncorrected = predictions.iter().map(|p| p.2).fold(0.0, f64::max);
        println!(
            "  predicted-path aim: up to {max_pred} predictions, {mean_ticks:.0} ticks on average (max {max_ticks}), uncorrected predicted miss up to {worst_uncorrected:.2} m"
        );
    }
    misses
}

#[test]
fn target_point_repositioning_meets_the_core() {
    // The criterion: over 200 runs with random inputs before the freeze and the
    // controls held after it, the c.g. passes within 1 m of the chosen core's axis: with the
    // wake's loads off (the geometry alone) and on (the wake pushing the aircraft on the way in).
    for loads in [false, true] {
        let m = target_point_misses(loads, wake::FreezeAim::PredictedPath);
        assert!(
            m[m.len() - 1] < 1.0,
            "wake loads {loads}: worst miss {} m",
            m[m.len() - 1]
        );
    }
    // The seed's velocity-ray aim alone, for comparison (docs/wake.md): the residual rates of
    // the random inputs bend the path by metres in the last 2 s.
    let m = target_point_misses(false, wake::FreezeAim::VelocityRay);
    assert!(m[m.len() / 2] < 2.0, "median miss {} m", m[m.len() / 2]);
    assert!(
        m[m.len() - 1] > 1.0,
        "the velocity ray alone met every core: the comparison no longer shows anything"
    );
}

fn fly(sc: Scenario, seconds: f64) -> (Sim, Vec<sim::record::Sample>) {
    let mut sim = Sim::new(sc).unwrap();
    let v = sim.fly_held_s(seconds);
    (sim, v)
}

#[test]
fn table5_encounter_excites_all_axes_roll_dominant() {
    let mut sc = short_table5();
    sc.turbulence = None;
    let (sim, v) = fly(sc, 25.0);
    let max =
        |f: &dyn Fn(&sim::record::Sample) -> f64| v.iter().map(|s| f(s).abs()).fold(0.0, f64::max);
    let roll = max(&|s| s.out.omega_dot_body_radps2.x);
    let pitch = max(&|s| s.out.omega_dot_body_radps2.y);
    let yaw = max(&|s| s.out.omega_dot_body_radps2.z);
    let cl = max(&|s| s.wake_coeffs.x);
    let cm = max(&|s| s.wake_coeffs.y);
    let cn = max(&|s| s.wake_coeffs.z);
    // Each induced moment over what its control can answer with (full deflection).
    let a = sim.params.data.aero.as_ref().unwrap();
    let lim = &sim.params.data.controls;
    let roll_ratio = cl / sim.aileron_max_cl();
    let pitch_ratio = cm / (a.cm_de_per_rad * lim.elevator_down_limit_deg.to_radians()).abs();
    let yaw_ratio = cn / (a.cn_dr_per_rad * lim.rudder_limit_deg.to_radians()).abs();
    let m = sim.metrics;
    println!(
        "max |pdot| {roll:.3}, |qdot| {pitch:.3}, |rdot| {yaw:.3} rad/s^2; max |wake Cl| {cl:.4}, |Cm| {cm:.4}, |Cn| {cn:.4}; over full control: roll {roll_ratio:.2}, pitch {pitch_ratio:.2}, yaw {yaw_ratio:.2}; {m:?}"
    );
    assert!(
        m.min_core_dist_m.unwrap() < 1.0,
        "core missed: {:?}",
        m.min_core_dist_m
    );
    assert!(roll > 0.5, "roll acceleration {roll}");
    assert!(pitch > 0.05 && yaw > 0.05, "pitch {pitch}, yaw {yaw}");
    // Roll dominant: by far the largest angular acceleration, and the largest attitude upset.
    // (Crossing the core's centre at 15 deg, the fuselage and tail stations ahead of and behind
    // the c.g. see the core on opposite sides: a brief pitching couple, docs/wake.md.)
    // Over the encounter itself: from the first wake load to 3 s later (afterwards the held
    // controls let the upset aircraft wander).
    let t0 = sim.metrics.first_wake_t_s.unwrap();
    let w: Vec<_> = v
        .iter()
        .filter(|s| s.out.t_s >= t0 && s.out.t_s <= t0 + 3.0)
        .collect();
    let dev = |f: &dyn Fn(&sim::record::Sample) -> f64| {
        let f0 = f(w[0]);
        w.iter()
            .map(|s| {
                let d = f(s) - f0;
                // Wrap angles (heading) to +-180 deg.
                (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
            })
            .map(f64::abs)
            .fold(0.0, f64::max)
            .to_degrees()
    };
    let bank = dev(&|s| s.out.phi_rad);
    let pitch_att = dev(&|s| s.out.theta_rad);
    let heading = dev(&|s| s.out.psi_rad);
    println!("attitude excursions: bank {bank:.1}, pitch {pitch_att:.1}, heading {heading:.1} deg");
    assert!(
        roll > 2.0 * pitch && roll > 2.0 * yaw,
        "roll acceleration not dominant"
    );
    assert!(
        bank > pitch_att && bank > 2.0 * heading,
        "roll upset not dominant"
    );
    assert!(m.max_bank_deg > 5.0, "bank {}", m.max_bank_deg);
    assert!(
        m.roll_control_ratio > 0.1,
        "roll control ratio {}",
        m.roll_control_ratio
    );
    // The vanes see the wake: indicated and true angle of attack part near the core.
    let split = max(&|s| s.air_data.alpha_ind_rad - s.out.alpha_rad).to_degrees();
    assert!(
        split > 0.5,
        "indicated alpha never left the true one: {split} deg"
    );
    let h = m.encounter_h_m.unwrap();
    assert!((h - 91.44).abs() < 6.0, "encounter height {h}");
}

#[test]
fn right_vortex_rolls_left_and_left_vortex_rolls_right_at_entry() {
    for (side, sign) in [("right", -1.0), ("left", 1.0)] {
        let text = TABLE5.replace("vortex = \"right\"", &format!("vortex = \"{side}\""));
        let mut sc = resolved(&text);
        sc.initial.distance_to_threshold_m = 2400.0;
        sc.turbulence = None;
        // Straight along the core: psi 0, so the aircraft sits in the core for a while.
        sc.encounter.as_mut().unwrap().psi_wv_deg = Some(0.0);
        let (_, v) = fly(sc, 20.0);
        let near: Vec<_> = v.iter().filter(|s| s.core_dist_m < 2.0).collect();
        assert!(!near.is_empty(), "{side}: never near the core");
        let mean_cl = near.iter().map(|s| s.wake_coeffs.x).sum::<f64>() / near.len() as f64;
        assert!(
            mean_cl * sign > 0.0,
            "{side} vortex: mean induced Cl {mean_cl}"
        );
    }
}

#[test]
fn seed000_case_gives_violent_lateral_excursions() {
    let (sim, v) = fly(resolved(SEED000), 6.0);
    let m = sim.metrics;
    let max = |f: &dyn Fn(&sim::record::Sample) -> f64| v.iter().map(f).fold(f64::MIN, f64::max);
    let min = |f: &dyn Fn(&sim::record::Sample) -> f64| v.iter().map(f).fold(f64::MAX, f64::min);
    let p = max(&|s| s.out.omega_body_radps.x.to_degrees().abs());
    let r = max(&|s| s.out.omega_body_radps.z.to_degrees().abs());
    let (bmin, bmax) = (
        min(&|s| s.out.beta_rad.to_degrees()),
        max(&|s| s.out.beta_rad.to_degrees()),
    );
    let ny = max(&|s| s.out.ny_g.abs());
    let t_core = v
        .iter()
        .min_by(|a, b| a.core_dist_m.total_cmp(&b.core_dist_m))
        .unwrap()
        .out
        .t_s;
    println!(
        "seed 000 case: core at {t_core:.2} s, max |p| {p:.1} deg/s, max |r| {r:.1} deg/s, beta {bmin:.2}..{bmax:.2} deg, max |ny| {ny:.2} g, {m:?}"
    );
    // Aimed at 2.0 s; the follower is thrown up and sideways on the way in and passes closest
    // a little earlier.
    assert!((t_core - 2.0).abs() < 0.4, "core met at {t_core} s");
    // Orders of magnitude of the seed's fighter (roll > 200 deg/s, yaw > 15 deg/s, beta -5..2.5,
    // |ny| > 1 g) for the heavier, slower, larger-span Learjet: see docs/wake.md.
    assert!(p > 50.0, "roll rate {p}");
    assert!(r > 3.0, "yaw rate {r}");
    assert!(bmax - bmin > 1.0, "sideslip range");
}

#[test]
fn turbulence_is_deterministic_per_seed() {
    let run = |seed: u64| {
        let mut sc = short_table5();
        sc.encounter = None;
        sc.sim.seed = seed;
        let (_, v) = fly(sc, 10.0);
        v.iter()
            .map(|s| (s.out.phi_rad, s.turb_aileron_rad))
            .collect::<Vec<_>>()
    };
    let a = run(5);
    let b = run(5);
    let c = run(6);
    assert!(
        a.iter()
            .zip(&b)
            .all(|(x, y)| x.0.to_bits() == y.0.to_bits() && x.1.to_bits() == y.1.to_bits())
    );
    assert!(
        a.iter().zip(&c).any(|(x, y)| x.1 != y.1),
        "different seeds gave the same turbulence"
    );
    assert!(a.iter().any(|x| x.1.abs() > 1e-3), "no turbulence input");
}

/// The first recorded row with a wake load (what `wakesim plot` and the campaign's time
/// histories mark) is the tick the encounter metrics count from, found independently from the
/// loads themselves; and the condition in the figures' titles names the scenario's values.
#[test]
fn first_wake_contact_in_the_recording_is_the_metrics_first_wake_tick() {
    let mut sc = short_table5();
    sc.turbulence = None;
    let condition = sc.condition();
    let e = sc.encounter.clone().unwrap();
    for part in [
        format!("Γ0 {:.1} m²/s", e.gamma0_m2ps.unwrap()),
        format!("{:.0} kt IAS", sc.initial.ias_kt),
        "calm air".to_string(),
        "strip interaction".to_string(),
    ] {
        assert!(condition.contains(&part), "{condition:?} names {part:?}");
    }
    let (sim, v) = fly(sc, 25.0);
    let names: Vec<&str> = sim::record::COLUMNS.iter().map(|(n, _)| *n).collect();
    let rows: Vec<Vec<f64>> = v
        .iter()
        .map(|s| sim::record::COLUMNS.iter().map(|(_, f)| f(s)).collect())
        .collect();
    let t = sim::record::first_wake_contact_s(&names, rows.iter().map(Vec::as_slice));
    let expected = sim.metrics.first_wake_t_s.expect("the wake is met");
    assert_eq!(t, Some(expected));
    // Before it, every wake load is zero; the recording without its load columns has none.
    let before = rows.iter().filter(|r| r[0] < expected).count();
    assert!(before > 100, "{before} rows before the contact");
    assert_eq!(
        sim::record::first_wake_contact_s(&names[..5], rows.iter().map(Vec::as_slice)),
        None
    );
}
