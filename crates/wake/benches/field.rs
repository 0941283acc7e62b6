//! Cost of the wake field queries the flight model makes every step (budget: 5 us per aircraft
//! step in total), and of the encounter and turbulence updates.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use std::hint::black_box;
use wake::turbulence::{
    DrydenConfig, DrydenTurbulence, Severity, SineTurbulence, SineTurbulenceConfig, TurbulenceLevel,
};
use wake::{
    CoreModel, EncounterConfig, EncounterState, Evolution, PairSpec, Transport, Truncation,
    VortexPair, VortexSide,
};

const GAMMA: f64 = 139.4;

fn pair(truncated: bool) -> VortexPair {
    let spec = PairSpec {
        gamma0_m2ps: GAMMA,
        spacing_m: 25.6,
        core: CoreModel::lamb_oseen(GAMMA, 0.0002, 7.14),
        truncation: truncated.then_some(Truncation {
            model_radius_m: 10.668,
            zero_radius_m: 21.336,
        }),
        evolution: Evolution::default(),
        initial_age_s: 7.14,
    };
    VortexPair::new(
        spec,
        DVec3::new(0.0, 0.0, -91.44),
        DVec3::new(1.0, 0.1, -0.05),
    )
    .unwrap()
}

/// 60 control points like the Learjet strip layout (40 wing strips, 12 horizontal-tail strips,
/// 6 fin strips, 2 fuselage points) around `cg`, wings along the pair's right axis.
fn aircraft_points(p: &VortexPair, cg: DVec3) -> Vec<DVec3> {
    let f = p.frame();
    let mut pts = Vec::with_capacity(60);
    for i in 0..40 {
        let y = -5.18 + 10.36 * (i as f64 + 0.5) / 40.0;
        pts.push(cg + f.right_ned * y);
    }
    for i in 0..12 {
        let y = -2.2 + 4.4 * (i as f64 + 0.5) / 12.0;
        pts.push(cg - f.axis_ned * 5.7 + f.right_ned * y - f.down_ned * 2.0);
    }
    for i in 0..6 {
        pts.push(cg - f.axis_ned * 4.7 - f.down_ned * (0.4 + 0.3 * i as f64));
    }
    pts.push(cg + f.axis_ned * 3.0);
    pts.push(cg - f.axis_ned * 3.0);
    pts
}

fn bench_field(c: &mut Criterion) {
    let truncated = pair(true);
    let core = truncated.core_ned_m(VortexSide::Right);
    let near = aircraft_points(&truncated, core + truncated.frame().right_ned * 1.5);
    let far = aircraft_points(&truncated, core + truncated.frame().right_ned * 120.0);
    let mut out = vec![DVec3::ZERO; 60];

    c.bench_function("truncated_lamb_oseen_pair_60_points_at_core", |b| {
        b.iter(|| truncated.wind_ned_mps(black_box(&near), black_box(&mut out)))
    });
    let full = pair(false);
    c.bench_function("untruncated_lamb_oseen_pair_60_points_at_core", |b| {
        b.iter(|| full.wind_ned_mps(black_box(&near), black_box(&mut out)))
    });
    c.bench_function("truncated_pair_60_points_all_outside_field", |b| {
        b.iter(|| truncated.wind_ned_mps(black_box(&far), black_box(&mut out)))
    });
    // The strip model's query: the same 60 points (padded to 64) as body-axes offsets from the
    // c.g., answered in body axes, on the detected instruction set and on the baseline one.
    let cg = core + truncated.frame().right_ned * 1.5;
    let rel: Vec<DVec3> = near
        .iter()
        .map(|p| *p - cg)
        .chain(std::iter::repeat_n(DVec3::ZERO, 4))
        .collect();
    let ned_from_body = glam::DMat3::IDENTITY;
    let (px, py, pz): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        rel.iter().map(|p| p.x).collect(),
        rel.iter().map(|p| p.y).collect(),
        rel.iter().map(|p| p.z).collect(),
    );
    let radius = rel.iter().map(|p| p.length()).fold(0.0, f64::max);
    let (mut ox, mut oy, mut oz) = (vec![0.0; 64], vec![0.0; 64], vec![0.0; 64]);
    for (name, baseline) in [
        ("rigid_body_query_64_points_at_core", false),
        ("rigid_body_query_64_points_at_core_baseline_isa", true),
    ] {
        simd_dispatch::set_baseline_only(baseline);
        c.bench_function(name, |b| {
            b.iter(|| {
                truncated.wind_rigid_mps(
                    black_box(cg),
                    &ned_from_body,
                    [&px, &py, &pz],
                    radius,
                    [&mut ox, &mut oy, &mut oz],
                )
            })
        });
    }
    simd_dispatch::set_baseline_only(false);
    let cg_far = core + truncated.frame().right_ned * 120.0;
    c.bench_function("far_field_early_out_bounding_test", |b| {
        b.iter(|| black_box(truncated.reaches(black_box(cg_far), black_box(6.0))))
    });
}

fn encounter_cfg(transport: Transport) -> EncounterConfig {
    let mut cfg = EncounterConfig::none();
    cfg.enabled = true;
    cfg.gamma0_m2ps = Some(GAMMA);
    cfg.spacing_m = Some(25.6);
    cfg.core = Some(wake::CoreConfig::LambOseen {
        eddy_viscosity_ratio: 0.0002,
        age_s: None,
        peak_radius_m: Some(1.0),
    });
    cfg.truncation = Some(Truncation {
        model_radius_m: 10.668,
        zero_radius_m: 21.336,
    });
    cfg.psi_wv_deg = Some(7.0);
    cfg.theta_wv_deg = Some(-7.0);
    cfg.encounter_height_m = Some(61.0);
    cfg.evolution.transport = transport;
    cfg
}

fn bench_encounter(c: &mut Criterion) {
    let g = 3.0_f64.to_radians();
    let vel = DVec3::new(59.0 * g.cos(), 0.0, 59.0 * g.sin());
    for (name, transport) in [
        (
            "encounter_update_tracking_stationary",
            Transport::Stationary,
        ),
        (
            "encounter_update_tracking_ground_effect_30s_to_go",
            Transport::GroundEffect,
        ),
    ] {
        let cfg = encounter_cfg(transport);
        let mut enc = EncounterState::new(&cfg, None, 1.225).unwrap();
        // 30 s to go: 1770 m along a 3 deg path above 61 m.
        let cg = DVec3::new(0.0, 0.0, -(61.0 + 30.0 * vel.z));
        let mut tick = 0u64;
        c.bench_function(name, |b| {
            b.iter(|| {
                tick += 1;
                // Same state every call (time advances, position fixed): the cost of one aim.
                black_box(
                    enc.update(tick, tick as f64 * 1e-9, black_box(cg), black_box(vel))
                        .unwrap(),
                )
            })
        });
    }
}

fn bench_turbulence(c: &mut Criterion) {
    let d: DrydenConfig =
        toml::from_str(include_str!("../../../config/turbulence/dryden.toml")).unwrap();
    let mut gust = DrydenTurbulence::new(&d, Severity::Moderate, 10.36, 1).unwrap();
    c.bench_function("dryden_step", |b| {
        b.iter(|| {
            black_box(
                gust.step(1.0 / 120.0, black_box(60.0), black_box(100.0))
                    .unwrap(),
            )
        })
    });
    let t: SineTurbulenceConfig =
        toml::from_str(include_str!("../../../config/turbulence/table4.toml")).unwrap();
    let sines = SineTurbulence::new(&t, TurbulenceLevel::High, 1).unwrap();
    c.bench_function("table4_inputs", |b| {
        b.iter(|| black_box(sines.inputs_rad(black_box(12.3))))
    });
}

criterion_group!(benches, bench_field, bench_encounter, bench_turbulence);
criterion_main!(benches);
