//! Cost of the synthesizer: one tick (5 ms at 200 Hz, 240 frames at 48 kHz) of the full model,
//! what the live audio callback does per tick and `wakesim sound` per row. Real time needs it well
//! under 5 ms.

use audio::{SoundConfig, SoundInput, Synth};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench_tick(c: &mut Criterion) {
    let cfg = SoundConfig::from_toml_str(
        include_str!("../../../config/sound/learjet23.toml"),
        "learjet23.toml",
    )
    .expect("the shipped model");
    let mut synth = Synth::new(&cfg, 48_000).expect("rate");
    let mut out = vec![0f32; 480];
    let mut t = 0.0;
    c.bench_function("synth_one_tick_240_frames_48khz", |b| {
        b.iter(|| {
            t += 0.005;
            synth.update(&SoundInput {
                t_s: t,
                rpm_left_pct: 77.0,
                rpm_right_pct: 78.0,
                flaps_deg: 20.0,
                gear_pos: 1.0,
                alpha_rad: 0.06,
                alpha_ind_rad: 0.06,
                tas_mps: 62.0,
                qbar_pa: 2300.0,
            });
            synth.render_f32(&mut out, 2);
            black_box(&out);
        });
    });
}

criterion_group!(benches, bench_tick);
criterion_main!(benches);
