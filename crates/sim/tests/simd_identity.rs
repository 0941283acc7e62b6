//! The vectorized hot loops (wake field, strip kernel) give the same bits whichever instruction
//! set runs them: whole encounters flown with the detected one (AVX2 or AVX-512 where the CPU
//! has them) and with the baseline one give identical outputs at every tick.
//!
//! One test in its own binary: it switches a process-wide setting, which no other test sees.

use sim::scenario::InteractionModel;
use sim::{Scenario, Sim};

mod common;
use common::resolved;

/// Every tick's outputs, as text (Rust prints each f64 so that it reads back to the same bits).
fn fly(sc: &Scenario, ticks: u64) -> Vec<String> {
    let mut sim = Sim::new(sc.clone()).unwrap();
    let trim = sim.trim_controls();
    (0..ticks)
        .map(|_| format!("{:?} {:?}", sim.step(&trim), sim.aircraft.state))
        .collect()
}

#[test]
fn encounters_fly_to_the_same_bits_on_every_instruction_set() {
    let mut table5 = resolved(include_str!(
        "../../../config/scenarios/table5-g1500-r15-300ft.toml"
    ));
    // Close in, so the core is met inside the flown ticks (about 15 s at 200 Hz).
    table5.initial.distance_to_threshold_m = 2400.0;
    let seed000 = resolved(include_str!(
        "../../../config/scenarios/seed000-trailing.toml"
    ));
    let mut seed000_strip = seed000.clone();
    seed000_strip.interaction = InteractionModel::Strip;
    let cases = [
        ("table5 strip", table5, 3_600),
        ("seed000 box", seed000, 800),
        ("seed000 strip", seed000_strip, 800),
    ];
    let detected = simd_dispatch::isa_name();
    for (name, sc, ticks) in cases {
        simd_dispatch::set_baseline_only(false);
        let fast = fly(&sc, ticks);
        simd_dispatch::set_baseline_only(true);
        let base = fly(&sc, ticks);
        simd_dispatch::set_baseline_only(false);
        assert!(
            fast.iter().any(|s| s.contains("vortex_frozen: true")),
            "{name}: the flown ticks should reach the freeze"
        );
        for (i, (a, b)) in fast.iter().zip(&base).enumerate() {
            assert_eq!(
                a, b,
                "{name}: tick {i} differs between {detected} and baseline"
            );
        }
    }
}
