//! Pacing logic against the fake clock: schedule, catch-up, slips, reset, pause, statistics.
//! No assertion here depends on the wall clock.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use pacing::{
    Clock, FakeClock, LoopControl, Pacer, PacerConfig, PacingError, RunOutcome, run_fixed_rate,
};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

fn cfg(rate_hz: u32, max_catchup_steps: u32) -> PacerConfig {
    PacerConfig {
        rate_hz,
        max_catchup_steps,
    }
}

fn period(rate_hz: u32) -> Duration {
    Duration::from_nanos(1_000_000_000 / u64::from(rate_hz))
}

/// One loop iteration as the simulator does it: read the clock, poll, work, sleep.
fn iterate(clock: &FakeClock, pacer: &mut Pacer, work: Duration) -> u32 {
    let n = pacer.poll(clock.now());
    clock.advance(work);
    clock.sleep_until(pacer.next_deadline());
    n
}

#[test]
fn one_hour_at_200_hz_has_no_drift() {
    let clock = FakeClock::starting_at(Duration::from_secs(17));
    let t0 = clock.now();
    let mut pacer = Pacer::new(cfg(200, 4), t0).expect("valid config");
    let end = t0 + Duration::from_secs(3600);
    let mut steps = 0_u64;
    while clock.now() < end {
        let n = iterate(&clock, &mut pacer, Duration::from_micros(800));
        assert_eq!(n, 1, "steady state runs exactly one step per wake-up");
        steps += u64::from(n);
    }
    assert_eq!(steps, 720_000);
    assert_eq!(pacer.steps_run(), 720_000);
    assert_eq!(pacer.slips(), 0);
    // On-time wake-ups: zero lateness throughout.
    assert_eq!(pacer.lateness().max(), Some(Duration::ZERO));
    // The schedule is still exactly on the absolute grid after an hour.
    assert_eq!(pacer.next_deadline(), end);
}

#[test]
fn one_hour_with_random_jitter_below_dt_has_no_drift() {
    let dt = period(200);
    let work = Duration::from_micros(500);
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let end = Duration::from_secs(3600);
    let mut steps = 0_u64;
    let mut max_jitter = Duration::ZERO;
    // Jitter plus work stays below one period, so every wake-up is before the next deadline.
    let jitter_span_ns = (dt - work).as_nanos() as u64;
    while clock.now() < end {
        let j = Duration::from_nanos(rng.next_u64() % jitter_span_ns);
        max_jitter = max_jitter.max(j);
        clock.inject_stall(j);
        steps += u64::from(iterate(&clock, &mut pacer, work));
    }
    // The first deadline (t=0) is met on time; the loop ends with the first wake-up at or
    // after one hour, whose deadline is exactly one hour.
    assert_eq!(steps, 720_000);
    assert_eq!(pacer.slips(), 0);
    assert_eq!(pacer.next_deadline(), end);
    assert!(pacer.lateness().max().expect("samples") <= max_jitter);
}

#[test]
fn rate_with_fractional_nanosecond_period_keeps_exact_count() {
    // 300 Hz: 3,333,333.33 ns per step; an accumulated integer period would lose 0.33 ns a
    // step (1.2 ms per hour). The absolute schedule does not.
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(300, 4), clock.now()).expect("valid config");
    let end = Duration::from_secs(3600);
    let mut steps = 0_u64;
    while clock.now() < end {
        steps += u64::from(iterate(&clock, &mut pacer, Duration::ZERO));
    }
    assert_eq!(steps, 300 * 3600);
    assert_eq!(pacer.next_deadline(), end);
}

#[test]
fn short_stall_is_caught_up_on_schedule() {
    // 12 ms late at 200 Hz: deadlines d, d+5, d+10 are due, three steps, within the bound.
    let dt = period(200);
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    let mut counts = Vec::new();
    for i in 0..2000 {
        if i == 1000 {
            clock.inject_stall(Duration::from_millis(12));
        }
        counts.push(iterate(&clock, &mut pacer, Duration::ZERO));
    }
    let expected_burst = (12_000_000 / dt.as_nanos() as u32) + 1;
    assert_eq!(expected_burst, 3);
    assert_eq!(counts.iter().filter(|&&n| n == expected_burst).count(), 1);
    assert_eq!(pacer.slips(), 0);
    // Nothing was lost: the schedule is where it would be without the stall.
    let total: u64 = counts.iter().map(|&n| u64::from(n)).sum();
    let elapsed = clock.now().as_nanos() as u64;
    assert_eq!(total, elapsed / dt.as_nanos() as u64);
    assert_eq!(pacer.lateness().max(), Some(Duration::from_millis(12)));
}

fn stall_and_count(stall: Duration, max_catchup: u32) -> (Vec<u32>, Pacer, FakeClock) {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, max_catchup), clock.now()).expect("valid config");
    let mut counts = Vec::new();
    for i in 0..400 {
        if i == 200 {
            clock.inject_stall(stall);
        }
        counts.push(iterate(&clock, &mut pacer, Duration::ZERO));
    }
    (counts, pacer, clock)
}

#[test]
fn stall_of_50_ms_runs_bounded_catchup_then_slips() {
    let dt_ns = period(200).as_nanos() as u64;
    let stall = Duration::from_millis(50);
    let (counts, pacer, _) = stall_and_count(stall, 4);
    let due = stall.as_nanos() as u64 / dt_ns + 1; // 11 deadlines at or before the wake-up
    assert_eq!(counts.iter().copied().max(), Some(4));
    assert_eq!(counts.iter().filter(|&&n| n > 1).count(), 1);
    assert_eq!(pacer.slips(), 1);
    assert_eq!(pacer.steps_dropped(), due - 4);
    // After the slip, it is back to one step per period.
    let burst_at = counts.iter().position(|&n| n == 4).expect("burst");
    assert!(counts[burst_at + 1..].iter().all(|&n| n == 1));
}

#[test]
fn stall_of_2_s_runs_bounded_catchup_then_slips() {
    let dt_ns = period(200).as_nanos() as u64;
    let stall = Duration::from_secs(2);
    let (counts, pacer, clock) = stall_and_count(stall, 4);
    let due = stall.as_nanos() as u64 / dt_ns + 1;
    assert_eq!(counts.iter().copied().max(), Some(4));
    assert_eq!(pacer.slips(), 1);
    assert_eq!(pacer.steps_dropped(), due - 4);
    // Steps run + steps dropped account for every deadline of the wall time elapsed.
    let elapsed_steps = clock.now().as_nanos() as u64 / dt_ns;
    assert_eq!(pacer.steps_run() + pacer.steps_dropped(), elapsed_steps);
    let s = pacer.summary();
    assert_eq!(s.slips, 1);
    assert!((s.lateness_max_ms - 2000.0).abs() < 1e-9);
}

#[test]
fn every_long_stall_counts_one_slip() {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    for i in 0..1000 {
        if i % 100 == 50 {
            clock.inject_stall(Duration::from_millis(100));
        }
        let n = iterate(&clock, &mut pacer, Duration::ZERO);
        assert!(n <= 4);
    }
    assert_eq!(pacer.slips(), 10);
}

#[test]
fn catchup_bound_of_one_never_runs_two_steps() {
    let (counts, pacer, _) = stall_and_count(Duration::from_millis(7), 1);
    assert!(counts.iter().all(|&n| n <= 1));
    assert_eq!(pacer.slips(), 1);
    assert_eq!(pacer.steps_dropped(), 1);
}

#[test]
fn reset_rebases_origin_and_causes_no_burst() {
    let dt = period(200);
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    for _ in 0..100 {
        iterate(&clock, &mut pacer, Duration::ZERO);
    }
    // The app spends 3 s loading the next run without polling, then resets.
    clock.advance(Duration::from_secs(3));
    let t_reset = clock.now();
    pacer.reset(t_reset);
    assert_eq!(pacer.next_deadline(), t_reset);
    let mut counts = Vec::new();
    for _ in 0..100 {
        counts.push(iterate(&clock, &mut pacer, Duration::ZERO));
    }
    assert!(counts.iter().all(|&n| n == 1), "{counts:?}");
    assert_eq!(pacer.slips(), 0);
    assert_eq!(pacer.next_deadline(), t_reset + dt * 100);
    assert_eq!(pacer.summary().resets, 1);
}

#[test]
fn without_reset_the_same_gap_is_a_slip() {
    // The contrast case, showing what reset() prevents.
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    for _ in 0..100 {
        iterate(&clock, &mut pacer, Duration::ZERO);
    }
    clock.advance(Duration::from_secs(3));
    assert_eq!(iterate(&clock, &mut pacer, Duration::ZERO), 4);
    assert_eq!(pacer.slips(), 1);
}

#[test]
fn pause_runs_no_steps_and_resume_has_no_burst() {
    let dt = period(200);
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    let mut steps = 0_u64;
    for _ in 0..200 {
        steps += u64::from(iterate(&clock, &mut pacer, Duration::ZERO));
    }
    pacer.pause(clock.now());
    let paused_at = clock.now();
    let mut wakeups = 0;
    while clock.now() < paused_at + Duration::from_secs(10) {
        assert_eq!(iterate(&clock, &mut pacer, Duration::ZERO), 0);
        wakeups += 1;
    }
    // The paused loop still woke at the step rate (to read inputs).
    assert_eq!(wakeups, 2000);
    pacer.resume(clock.now());
    let resumed_at = clock.now();
    for _ in 0..200 {
        let n = iterate(&clock, &mut pacer, Duration::ZERO);
        assert_eq!(n, 1);
        steps += u64::from(n);
    }
    assert_eq!(steps, 400);
    assert_eq!(pacer.slips(), 0);
    assert_eq!(pacer.next_deadline(), resumed_at + dt * 200);
    assert_eq!(pacer.summary().pauses, 1);
}

#[test]
fn stall_during_pause_is_not_caught_up() {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    iterate(&clock, &mut pacer, Duration::ZERO);
    pacer.pause(clock.now());
    clock.inject_stall(Duration::from_secs(5));
    iterate(&clock, &mut pacer, Duration::ZERO);
    pacer.resume(clock.now());
    assert_eq!(iterate(&clock, &mut pacer, Duration::ZERO), 1);
    assert_eq!(pacer.slips(), 0);
}

#[test]
fn early_wakeup_runs_nothing() {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    assert_eq!(pacer.poll(clock.now()), 1);
    clock.advance(Duration::from_millis(4));
    assert_eq!(pacer.poll(clock.now()), 0);
    clock.advance(Duration::from_millis(1));
    assert_eq!(pacer.poll(clock.now()), 1);
    // A time before the schedule origin (a clock handed in from elsewhere) is harmless.
    let mut later = Pacer::new(cfg(200, 4), Duration::from_secs(100)).expect("valid config");
    assert_eq!(later.poll(Duration::from_secs(1)), 0);
}

#[test]
fn lateness_percentiles_from_injected_latencies() {
    // Wake-ups late by 0, 10, 20, ... 990 us (cycled): a known discrete uniform distribution.
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    pacer.poll(clock.now()); // first step exactly on time
    let mut expected = vec![0_u64];
    for i in 0..10_000_u64 {
        let late_us = (i % 100) * 10;
        clock.inject_stall(Duration::from_micros(late_us));
        clock.sleep_until(pacer.next_deadline());
        assert_eq!(pacer.poll(clock.now()), 1);
        expected.push(late_us * 1000);
    }
    expected.sort_unstable();
    let s = pacer.summary();
    let exact = |q: f64| {
        let rank = ((q * expected.len() as f64).ceil() as usize).clamp(1, expected.len());
        expected[rank - 1] as f64 / 1e6
    };
    assert!((s.lateness_p50_ms - exact(0.5)).abs() <= exact(0.5) / 32.0);
    assert!((s.lateness_p99_ms - exact(0.99)).abs() <= exact(0.99) / 32.0);
    assert!((s.lateness_max_ms - 0.99).abs() < 1e-12);
    let mean = expected.iter().sum::<u64>() as f64 / expected.len() as f64 / 1e6;
    assert!((s.lateness_mean_ms - mean).abs() < 1e-6);
    assert_eq!(s.lateness_samples, 10_001);
}

#[test]
fn config_is_validated_with_named_fields() {
    for (c, field) in [
        (cfg(49, 4), "rate_hz"),
        (cfg(1001, 4), "rate_hz"),
        (cfg(200, 0), "max_catchup_steps"),
    ] {
        match Pacer::new(c, Duration::ZERO) {
            Err(PacingError::InvalidConfig { field: f, .. }) => assert_eq!(f, field),
            other => panic!("expected an error for {field}, got {other:?}"),
        }
    }
    assert!(PacerConfig::default().validate().is_ok());
    assert!(cfg(50, 1).validate().is_ok());
    assert!(cfg(1000, 1000).validate().is_ok());
}

#[test]
fn summary_round_trips_through_json() {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(PacerConfig::default(), clock.now()).expect("valid config");
    for _ in 0..50 {
        clock.inject_stall(Duration::from_micros(150));
        iterate(&clock, &mut pacer, Duration::ZERO);
    }
    let s = pacer.summary();
    let json = serde_json::to_string(&s).expect("serializable");
    assert!(json.contains("\"lateness_p99_ms\""));
    let back: pacing::PacingSummary = serde_json::from_str(&json).expect("deserializable");
    assert_eq!(back, s);
}

#[test]
fn run_loop_paces_and_obeys_body_commands() {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    let stop = AtomicBool::new(false);
    let mut tick = 0_u64;
    let mut wakes = 0_u64;
    let mut paused_wakes = 0_u64;
    let outcome = run_fixed_rate(&clock, &mut pacer, &stop, |w| {
        wakes += 1;
        tick += u64::from(w.steps);
        if w.paused {
            paused_wakes += 1;
        }
        clock.advance(Duration::from_micros(300));
        match wakes {
            1000 => LoopControl::Pause,
            1200 => LoopControl::Resume,
            2000 => LoopControl::Stop,
            _ => LoopControl::Continue,
        }
    });
    assert_eq!(outcome, RunOutcome::Stopped);
    // Wakes 1..=1000 ran steps; 1001..=1200 were paused; 1201..=2000 ran again.
    assert_eq!(paused_wakes, 200);
    assert_eq!(tick, 1000 + 800);
    assert_eq!(pacer.slips(), 0);
}

#[test]
fn run_loop_reports_the_pacers_own_slip_count() {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    let stop = AtomicBool::new(false);
    let mut wakes = 0_u64;
    let mut seen = Vec::new();
    run_fixed_rate(&clock, &mut pacer, &stop, |w| {
        wakes += 1;
        seen.push(w.slips);
        // Two long stalls (each a slip) and one short one (caught up, no slip).
        if matches!(wakes, 100 | 300) {
            clock.inject_stall(Duration::from_millis(100));
        }
        if wakes == 200 {
            clock.inject_stall(Duration::from_millis(12));
        }
        if wakes == 400 {
            LoopControl::Stop
        } else {
            LoopControl::Continue
        }
    });
    // The wake-up after each long stall already counts it.
    assert_eq!(seen[99], 0);
    assert_eq!(seen[100], 1);
    assert_eq!(seen[299], 1);
    assert_eq!(seen[300], 2);
    assert_eq!(*seen.last().expect("wakes"), 2);
    assert_eq!(pacer.slips(), 2);
    assert_eq!(pacer.summary().slips, 2);
}

#[test]
fn run_loop_honours_stop_flag() {
    let clock = FakeClock::new();
    let mut pacer = Pacer::new(cfg(200, 4), clock.now()).expect("valid config");
    let stop = AtomicBool::new(true);
    let outcome = run_fixed_rate(&clock, &mut pacer, &stop, |_| LoopControl::Continue);
    assert_eq!(outcome, RunOutcome::StopFlag);
    assert_eq!(pacer.steps_run(), 0);
}

#[test]
fn config_deserializes_with_defaults_and_rejects_unknown_keys() {
    let c: PacerConfig = serde_json::from_str(r#"{ "rate_hz": 300 }"#).expect("valid");
    assert_eq!(c.rate_hz, 300);
    assert_eq!(
        c.max_catchup_steps,
        PacerConfig::default().max_catchup_steps
    );
    let e = serde_json::from_str::<PacerConfig>(r#"{ "rate": 300 }"#).expect_err("unknown key");
    assert!(e.to_string().contains("unknown field"), "{e}");
}
