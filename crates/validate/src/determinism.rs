//! Determinism: the same inputs and seed give the same bits, however a run is flown (recorded and
//! replayed from its inputs file, on any vector instruction set, alone or in any order with other
//! runs as sweep shards fly them).

use crate::check::{Check, Group};
use campaign::RunSetup;
use sim::{InputSchedule, Sim};

/// Fly `name` for `seconds` with the pilot model's stand-in (a doublet on every axis), returning
/// the recorded inputs and the time series as text.
fn fly_recorded(name: &str, seconds: f64) -> Result<(String, String), String> {
    let sc = sim::presets::scenario(name).map_err(|e| e.to_string())?;
    let mut s = Sim::new(sc).map_err(|e| e.to_string())?;
    let dt = s.dt_s();
    let trim = s.trim_controls();
    let mut inputs = sim::inputs::recorded_header();
    let mut ts = sim::record::header();
    let n = (seconds / dt).round() as u64;
    for tick in 0..n {
        let t = tick as f64 * dt;
        let mut c = trim;
        // A doublet on wheel and column: 2 s each way, from 2 s.
        let d = if (2.0..4.0).contains(&t) {
            0.3
        } else if (4.0..6.0).contains(&t) {
            -0.3
        } else {
            0.0
        };
        c.wheel += d;
        c.column += 0.5 * d;
        sim::inputs::recorded_row(&mut inputs, tick, t, &c);
        let sample = s.step(&c);
        sim::record::row(&mut ts, &sample);
    }
    Ok((inputs, ts))
}

/// Replay a recorded inputs file through the replay path (parse, play per tick).
fn replay(name: &str, inputs: &str) -> Result<String, String> {
    let sc = sim::presets::scenario(name).map_err(|e| e.to_string())?;
    let sched = InputSchedule::parse(inputs, "inputs.csv").map_err(|e| e.to_string())?;
    let mut s = Sim::new(sc).map_err(|e| e.to_string())?;
    let dt = s.dt_s();
    let trim = s.trim_controls();
    let n = sched.span_ticks(dt).map_err(|e| e.to_string())?;
    let mut player = sched.player(dt);
    let mut ts = sim::record::header();
    for tick in 0..n {
        let c = player.controls(tick, &trim);
        let sample = s.step(&c);
        sim::record::row(&mut ts, &sample);
    }
    Ok(ts)
}

fn first_difference(a: &str, b: &str) -> String {
    match a.lines().zip(b.lines()).position(|(x, y)| x != y) {
        Some(i) => format!("first difference at line {}", i + 1),
        None if a.len() == b.len() => "identical".into(),
        None => format!("lengths differ ({} and {} bytes)", a.len(), b.len()),
    }
}

pub fn checks() -> Vec<Check> {
    let mut v = Vec::new();
    let g = Group::Determinism;
    let name = "table5-g1500-r15-300ft";
    let flown = fly_recorded(name, 30.0);
    let (ok, measured) = match &flown {
        Ok((inputs, ts)) => match replay(name, inputs) {
            Ok(r) => (r == *ts, first_difference(ts, &r)),
            Err(e) => (false, e),
        },
        Err(e) => (false, e.clone()),
    };
    v.push(Check::holds(
        "determinism.replay",
        g,
        "a Table V encounter (30 s, doublets) replayed from its recorded inputs file",
        "the brief: the same inputs and seed give byte-identical outputs",
        "byte-identical timeseries.csv",
        measured,
        ok,
    ));
    // The dispatched vector copy against the baseline (SSE2) copy of the hot loops.
    let dispatched = flown.map(|(_, ts)| ts);
    simd_dispatch::set_baseline_only(true);
    let baseline = fly_recorded(name, 30.0).map(|(_, ts)| ts);
    simd_dispatch::set_baseline_only(false);
    let (ok, measured) = match (&dispatched, &baseline) {
        (Ok(a), Ok(b)) => (a == b, first_difference(a, b)),
        (Err(e), _) | (_, Err(e)) => (false, e.clone()),
    };
    v.push(Check::holds(
        "determinism.instruction_sets",
        g,
        &format!(
            "the same encounter on {} and on the baseline instruction set",
            simd_dispatch::isa_name()
        ),
        "IEEE operations only, no fused multiply-add (docs/performance.md)",
        "byte-identical timeseries.csv",
        measured,
        ok,
    ));
    // Sweep shards: a run's result does not depend on which runs were flown before it.
    let (ok, measured) = match shard_order() {
        Ok((n, diff)) => (diff == 0, format!("{diff} of {n} rows differ")),
        Err(e) => (false, e),
    };
    v.push(Check::holds(
        "determinism.shards",
        g,
        "campaign runs flown in order and in reverse order (as different shards fly them)",
        "the brief: shards against one machine give the same results",
        "identical results.csv rows",
        measured,
        ok,
    ));
    v
}

/// Fly the first runs of the shipped Table V campaign forwards and backwards; count rows that
/// differ.
fn shard_order() -> Result<(usize, usize), String> {
    let setup = RunSetup::embedded(
        sim::presets::TABLE5_CAMPAIGN_TOML,
        "config/campaigns/table5.toml",
    )
    .map_err(|e| e.to_string())?;
    let plans: Vec<_> = setup.plans.iter().take(4).copied().collect();
    let fly = |p: &campaign::RunPlan| {
        campaign::fly_unmanned(&setup, p, None)
            .map(|r| campaign::results::row(&r))
            .map_err(|e| e.to_string())
    };
    let fwd: Vec<String> = plans.iter().map(fly).collect::<Result<_, _>>()?;
    let mut rev: Vec<String> = plans.iter().rev().map(fly).collect::<Result<_, _>>()?;
    rev.reverse();
    Ok((
        fwd.len(),
        fwd.iter().zip(&rev).filter(|(a, b)| a != b).count(),
    ))
}
