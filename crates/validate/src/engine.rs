//! The CJ610 engine model as flown: approach rpm, spool-up from flight idle, and the spool time
//! constants near idle and near full rpm, measured by stepping the simulated aircraft.

use crate::check::{Check, Group};
use crate::trim::{params_at_weight, request};
use flight::model::thrust_fraction;
use flight::{Aircraft, Params, TickInputs, trim};
use std::sync::Arc;

const SHEET: &str = "shared/reference/learjet-data.md";
const RATE_HZ: f64 = 200.0;

/// rpm history of the left engine after the throttles jump from one rpm to another,
/// 200 Hz, starting from the approach trim with the engines settled at `from_pct`.
fn spool(p: &Arc<Params>, from_pct: f64, to_pct: f64, seconds: f64) -> Vec<(f64, f64)> {
    let t = trim(p, &request(120.0, -3.0, 40.0, true)).expect("approach trims");
    let mut systems = t.systems;
    systems.rpm_pct = [from_pct, from_pct];
    let mut ac = Aircraft::new(p.clone(), t.state, systems, 1.0 / RATE_HZ, 0.0);
    let mut c = t.controls;
    let thr = flight::model::throttle_for_rpm(p, to_pct);
    c.throttle_left = thr;
    c.throttle_right = thr;
    let n = (seconds * RATE_HZ).round() as usize;
    // The engines update at the start of each tick: the rpm an output reports is the one the
    // tick flew with, reached at the tick's time plus one step.
    (0..n)
        .map(|_| {
            let o = ac.step(&c, &TickInputs::default());
            (o.t_s + 1.0 / RATE_HZ, o.rpm_pct[0])
        })
        .collect()
}

/// First time at which `f(rpm)` reaches `level`, interpolated between ticks.
fn first_crossing(h: &[(f64, f64)], f: impl Fn(f64) -> f64, level: f64) -> Option<f64> {
    let mut prev = (0.0, f(h.first()?.1));
    for &(t, rpm) in h {
        let v = f(rpm);
        if v >= level {
            let (t0, v0) = prev;
            return Some(if v > v0 {
                t0 + (t - t0) * (level - v0) / (v - v0)
            } else {
                t
            });
        }
        prev = (t, v);
    }
    None
}

/// Time constant of a small rpm step at `rpm_pct`: the time to 63.2 % of the step.
fn small_step_tau_s(p: &Arc<Params>, rpm_pct: f64) -> f64 {
    let step = 1.0;
    let h = spool(p, rpm_pct, rpm_pct + step, 10.0);
    let level = rpm_pct + step * (1.0 - (-1.0f64).exp());
    first_crossing(&h, |r| r, level).unwrap_or(f64::NAN)
}

pub fn checks() -> Vec<Check> {
    let p = Arc::new(params_at_weight(None));
    let e = p
        .data
        .engines
        .as_ref()
        .expect("the embedded Learjet has engines");
    let mut out = Vec::new();
    match trim(&p, &request(120.0, -3.0, 40.0, true)) {
        Ok(t) => out.push(
            Check::range(
                "engine.approach_rpm",
                Group::Engine,
                "approach trim rpm (120 KIAS, flaps 40, gear down, -3 deg)",
                "issue 'Encounter results a researcher can trust' sec. 6; turbojet thrust ~ rpm^2 \
                 (JSBSim FGTurbine, FAA-H-8083-3)",
                t.rpm_pct,
                75.0,
                85.0,
                "%",
            )
            .with_note(&format!(
                "Thrust fraction {:.3} of full. A turbojet's thrust grows steeply with rpm, so \
                 a third of full thrust sits in the high 70s to 80s percent, not at the 65 % a \
                 linear law gave. [E] band.",
                thrust_fraction(&p, t.rpm_pct)
            )),
        ),
        Err(err) => out.push(Check::holds(
            "engine.approach_rpm",
            Group::Engine,
            "approach trim rpm",
            SHEET,
            "a trim",
            err.to_string(),
            false,
        )),
    }
    let h = spool(&p, e.idle_rpm_pct, e.max_rpm_pct, 15.0);
    let t95 = first_crossing(&h, |r| thrust_fraction(&p, r), 0.95).unwrap_or(f64::NAN);
    out.push(
        Check::range(
            "engine.idle_to_95_thrust",
            Group::Engine,
            "flight idle to 95 % thrust after the throttles are slammed open",
            "learjet-data.md: flight idle to ~95 % thrust in ~5 s [E]; 14 CFR 33.73(b): not \
             over 5 s (not read here)",
            t95,
            4.0,
            5.0,
            "s",
        )
        .with_note(
            "At most the certification limit; not much less, since an engine of the CJ610's \
             era needs about that long (the sheet's ~5 s).",
        ),
    );
    let tau_hi = small_step_tau_s(&p, 90.0);
    out.push(Check::range(
        "engine.spool_tau_90",
        Group::Engine,
        "spool time constant, 1 % rpm step at 90 % rpm",
        "learjet-data.md: ~1.0-1.5 s above 85 % rpm [E]",
        tau_hi,
        1.0,
        1.5,
        "s",
    ));
    let tau_lo = small_step_tau_s(&p, e.idle_rpm_pct + 1.0);
    out.push(Check::range(
        "engine.spool_tau_idle",
        Group::Engine,
        "spool time constant, 1 % rpm step just above idle",
        "learjet-data.md: ~3-4 s near idle [E]",
        tau_lo,
        3.0,
        4.0,
        "s",
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_interpolates_between_samples() {
        let h = [(0.1, 0.0), (0.2, 1.0), (0.3, 2.0)];
        let t = first_crossing(&h, |x| x, 1.5).unwrap();
        assert!((t - 0.25).abs() < 1e-12, "{t}");
        assert!(first_crossing(&h, |x| x, 3.0).is_none());
    }

    #[test]
    fn a_small_step_at_constant_tau_takes_one_time_constant() {
        // The spool table is flat above 100 %: a step from 100 % to 101 % commands beyond the
        // top of the throttle, so take 98 -> 99 % where tau varies by 1.3 % across the step.
        let p = Arc::new(params_at_weight(None));
        let tau_table = p
            .data
            .engines
            .as_ref()
            .unwrap()
            .spool_tau_table_pct_s
            .eval(98.5);
        let tau = small_step_tau_s(&p, 98.0);
        assert!((tau / tau_table - 1.0).abs() < 0.02, "{tau} vs {tau_table}");
    }
}
