//! Handling of the Learjet model about the approach trim: control signs, rates, modes.
mod common;
use common::*;
use flight::linear::linearize;
use flight::{Aircraft, Outputs, PilotControls, TickInputs, trim};

fn fly(
    rate_hz: f64,
    seconds: f64,
    mut controls: impl FnMut(f64, &PilotControls) -> PilotControls,
) -> Vec<Outputs> {
    let p = learjet();
    let t = trim(&p, &approach_request()).unwrap();
    let mut ac = Aircraft::new(p, t.state, t.systems, 1.0 / rate_hz, 0.0);
    let n = (seconds * rate_hz).round() as usize;
    (0..n)
        .map(|_| {
            let c = controls(ac.t_s(), &t.controls);
            ac.step(&c, &TickInputs::default())
        })
        .collect()
}

#[test]
fn trimmed_aircraft_holds_its_state_with_the_controls_held() {
    let out = fly(200.0, 30.0, |_, c| *c);
    let first = &out[0];
    let last = out.last().unwrap();
    assert!(
        (last.theta_rad - first.theta_rad).abs() < 0.002,
        "pitch drift"
    );
    assert!(last.phi_rad.abs() < 1e-9 && last.beta_rad.abs() < 1e-9);
    let gamma = (-last.vel_ned_mps.z / last.vel_ned_mps.truncate().length())
        .atan()
        .to_degrees();
    // Density rises 1 % over the 100 m descended: the path flattens slightly (a weak phugoid).
    assert!((gamma + 3.0).abs() < 0.15, "flight path {gamma}");
}

fn response(f: impl Fn(&mut PilotControls)) -> Outputs {
    *fly(200.0, 2.0, |t, c| {
        let mut c = *c;
        if t >= 0.5 {
            f(&mut c);
        }
        c
    })
    .last()
    .unwrap()
}

#[test]
fn right_wheel_rolls_right() {
    let o = response(|c| c.wheel = 0.5);
    assert!(
        o.phi_rad > 0.05 && o.omega_body_radps.x > 0.0,
        "phi {}",
        o.phi_rad
    );
    let o = response(|c| c.wheel = -0.5);
    assert!(o.phi_rad < -0.05);
}

#[test]
fn column_back_pitches_up() {
    let o = response(|c| c.column = 0.3);
    let base = response(|_| {});
    assert!(
        o.theta_rad > base.theta_rad + 0.02,
        "theta {} vs {}",
        o.theta_rad,
        base.theta_rad
    );
}

#[test]
fn right_pedal_yaws_right() {
    let o = response(|c| c.pedals = 0.3);
    assert!(
        o.omega_body_radps.z > 0.0 && o.psi_rad > 0.0,
        "r {}",
        o.omega_body_radps.z
    );
}

#[test]
fn more_throttle_speeds_up_or_climbs() {
    let base = fly(200.0, 20.0, |_, c| *c);
    let more = fly(200.0, 20.0, |t, c| {
        let mut c = *c;
        if t > 1.0 {
            c.throttle_left = 0.9;
            c.throttle_right = 0.9;
        }
        c
    });
    let (b, m) = (base.last().unwrap(), more.last().unwrap());
    // Total energy height gained.
    let e = |o: &Outputs| o.h_m + o.tas_mps * o.tas_mps / (2.0 * 9.80665);
    assert!(e(m) > e(b) + 20.0, "energy {} vs {}", e(m), e(b));
    // The approach holds the high 70s (thrust ~ rpm^2 above idle); 0.9 throttle is 95 %.
    assert!(m.rpm_pct[0] > 90.0 && b.rpm_pct[0] < 85.0);
}

#[test]
fn approach_runs_in_the_high_70s_percent_rpm() {
    // About 30 % of full thrust is n^k = (0.3 - f_idle)/(1 - f_idle) of a turbojet's rpm range
    // above idle (k = 2): high 70s percent, where the linear law it replaced gave 65 %.
    let p = learjet();
    let t = trim(&p, &approach_request()).unwrap();
    let e = p.data.engines.as_ref().unwrap();
    let frac = flight::model::thrust_fraction(&p, t.rpm_pct);
    let n = ((frac - e.idle_thrust_fraction) / (1.0 - e.idle_thrust_fraction))
        .powf(1.0 / e.thrust_rpm_exponent);
    let expected = e.idle_rpm_pct + n * (e.max_rpm_pct - e.idle_rpm_pct);
    assert!(
        (t.rpm_pct - expected).abs() < 1e-9,
        "{} vs {expected}",
        t.rpm_pct
    );
    assert!(t.rpm_pct > 75.0 && t.rpm_pct < 85.0, "rpm {}", t.rpm_pct);
}

#[test]
fn flight_idle_to_95_percent_thrust_in_about_5_s() {
    // Learjet data sheet: flight idle to ~95 % thrust in ~5 s; 14 CFR 33.73(b) allows 5 s.
    let p = learjet();
    let t = trim(&p, &approach_request()).unwrap();
    let mut systems = t.systems;
    let idle = p.data.engines.as_ref().unwrap().idle_rpm_pct;
    systems.rpm_pct = [idle, idle];
    let rate_hz = 200.0;
    let mut ac = Aircraft::new(p.clone(), t.state, systems, 1.0 / rate_hz, 0.0);
    let mut c = t.controls;
    c.throttle_left = 1.0;
    c.throttle_right = 1.0;
    let mut t95 = None;
    let mut t50 = None;
    for _ in 0..(10.0 * rate_hz) as usize {
        let o = ac.step(&c, &TickInputs::default());
        let f = flight::model::thrust_fraction(&p, o.rpm_pct[0]);
        // The tick's rpm is reached one step after its start.
        let at = o.t_s + 1.0 / rate_hz;
        if t50.is_none() && f >= 0.5 {
            t50 = Some(at);
        }
        if f >= 0.95 {
            t95 = Some(at);
            break;
        }
    }
    let (t50, t95) = (t50.unwrap(), t95.expect("reaches 95 % thrust"));
    assert!(t95 > 4.5 && t95 <= 5.0, "idle to 95 % thrust in {t95} s");
    // Half thrust comes late: the slow spool near idle and thrust ~ rpm^2 together.
    assert!(t50 > 2.0 && t50 < 3.0, "idle to 50 % thrust in {t50} s");
}

#[test]
fn rates_100_and_400_hz_agree() {
    // A doublet on all three axes: the trajectories of a fourth-order integrator at 100 and
    // 400 Hz agree to a few centimetres and hundredths of a degree (stated in docs/model.md).
    let ctl = |t: f64, c: &PilotControls| {
        let mut c = *c;
        if (1.0..2.0).contains(&t) {
            c.wheel = 0.4;
            c.column = 0.1;
            c.pedals = 0.1;
        } else if (2.0..3.0).contains(&t) {
            c.wheel = -0.4;
            c.column = -0.1;
            c.pedals = -0.1;
        }
        c
    };
    let a = fly(100.0, 10.0, ctl);
    let b = fly(400.0, 10.0, ctl);
    let (la, lb) = (a.last().unwrap(), b.last().unwrap());
    // Both end at t = 10 - dt; compare the state one 100 Hz step before the end.
    let a_end = &a[a.len() - 1];
    let b_end = b
        .iter()
        .find(|o| o.tick as f64 / 400.0 >= a_end.t_s - 1e-9)
        .unwrap();
    assert!(
        (a_end.pos_ned_m - b_end.pos_ned_m).length() < 0.05,
        "pos diff {}",
        (a_end.pos_ned_m - b_end.pos_ned_m).length()
    );
    assert!((a_end.phi_rad - b_end.phi_rad).abs().to_degrees() < 0.05);
    assert!((a_end.theta_rad - b_end.theta_rad).abs().to_degrees() < 0.05);
    let _ = (la, lb);
}

#[test]
fn modes_are_classical_and_the_yaw_damper_damps_the_dutch_roll() {
    let p = learjet();
    let mut req = approach_request();
    req.yaw_damper_on = false;
    let off = linearize(&p, &trim(&p, &req).unwrap());
    req.yaw_damper_on = true;
    let on = linearize(&p, &trim(&p, &req).unwrap());
    for m in &off.modes {
        println!("YD off {:18} {:?}", m.name, m);
    }
    for m in &on.modes {
        println!("YD on  {:18} {:?}", m.name, m);
    }
    let get = |l: &flight::linear::Linearization, n: &str| {
        l.modes
            .iter()
            .find(|m| m.name == n)
            .cloned()
            .unwrap_or_else(|| panic!("no {n}"))
    };
    let sp = get(&off, "short period");
    let ph = get(&off, "phugoid");
    assert!(sp.wn_radps.unwrap() > 1.0 && sp.zeta.unwrap() > 0.3);
    assert!(ph.period_s.unwrap() > 15.0 && ph.period_s.unwrap() < 60.0);
    let dr_off = get(&off, "Dutch roll");
    let dr_on = get(&on, "Dutch roll");
    assert!(
        dr_on.zeta.unwrap() > dr_off.zeta.unwrap() + 0.05,
        "{} vs {}",
        dr_on.zeta.unwrap(),
        dr_off.zeta.unwrap()
    );
    let roll = get(&off, "roll subsidence");
    assert!(roll.time_constant_s.unwrap() > 0.1 && roll.time_constant_s.unwrap() < 2.0);
    assert!(get(&off, "spiral").eigenvalue.re.abs() < 0.1);
}
