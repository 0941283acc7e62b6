//! The vortex pair's field: sign convention, superposition, bounding test, batch API.

mod common;

use common::assert_close;
use glam::DVec3;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::f64::consts::TAU;
use wake::{
    CoreModel, Evolution, PairSpec, Truncation, VortexPair, VortexProfile, VortexSide, WakeFrame,
    WindField,
};

const GAMMA: f64 = 139.4;
const SPACING: f64 = 25.6;
const TRUNC: Truncation = Truncation {
    model_radius_m: 10.668,
    zero_radius_m: 21.336,
};

fn spec(truncation: Option<Truncation>) -> PairSpec {
    PairSpec {
        gamma0_m2ps: GAMMA,
        spacing_m: SPACING,
        core: CoreModel::lamb_oseen(GAMMA, 0.0002, 7.0),
        truncation,
        evolution: Evolution::default(),
        initial_age_s: 7.0,
    }
}

/// Pair flying north at 100 m: right core to the east.
fn north_pair(truncation: Option<Truncation>) -> VortexPair {
    VortexPair::new(spec(truncation), DVec3::new(0.0, 0.0, -100.0), DVec3::X).unwrap()
}

fn unit_uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// Independent single-vortex velocity: speed from the profile, direction from the right-hand rule.
/// `sign = +1` rotates positively about `axis` (the left vortex), `-1` the right vortex.
fn single(
    profile: &VortexProfile,
    gamma: f64,
    core: DVec3,
    axis: DVec3,
    sign: f64,
    p: DVec3,
) -> DVec3 {
    let rel = p - core;
    let d = rel - axis * rel.dot(axis);
    let r = d.length();
    if r == 0.0 {
        return DVec3::ZERO;
    }
    axis.cross(d / r) * (sign * profile.tangential_speed_mps(gamma, r))
}

#[test]
fn frame_is_orthonormal_and_level() {
    for (h, e) in [(0.0, 0.0), (0.5, 0.05), (-2.0, -0.3), (3.0, 1.2)] {
        let f = WakeFrame::from_heading_elevation(h, e);
        assert!((f.axis_ned.length() - 1.0).abs() < 1e-15);
        assert!((f.right_ned.length() - 1.0).abs() < 1e-15);
        assert!(f.axis_ned.dot(f.right_ned).abs() < 1e-15);
        assert!((f.axis_ned.cross(f.right_ned) - f.down_ned).length() < 1e-15);
        assert_eq!(f.right_ned.z, 0.0, "right axis is horizontal");
        let g = WakeFrame::from_axis(f.axis_ned * 3.0).unwrap();
        assert!((g.right_ned - f.right_ned).length() < 1e-12);
    }
    assert!(WakeFrame::from_axis(DVec3::Z).is_err());
    assert!(WakeFrame::from_axis(DVec3::ZERO).is_err());
}

#[test]
fn downwash_between_upwash_outside() {
    let pair = north_pair(None);
    let centre = pair.centre_ned_m();
    let w = |east: f64| pair.velocity_at_ned_mps(centre + DVec3::new(0.0, east, 0.0));
    // Midpoint: both cores push down, 2 v(b/2), no sideways flow.
    let mid = w(0.0);
    let v_half = pair.profile().tangential_speed_mps(GAMMA, SPACING / 2.0);
    assert_close(mid.z, 2.0 * v_half, 1e-12, "midpoint downwash");
    assert!(mid.x.abs() < 1e-15 && mid.y.abs() < 1e-12);
    // Just inboard of the right core (to its left): downwash; outboard: upwash.
    assert!(
        w(SPACING / 2.0 - 0.5).z > 0.0,
        "inboard of right core: downwash"
    );
    assert!(
        w(SPACING / 2.0 + 0.5).z < 0.0,
        "outboard of right core: upwash"
    );
    assert!(
        w(-SPACING / 2.0 + 0.5).z > 0.0,
        "inboard of left core: downwash"
    );
    assert!(
        w(-SPACING / 2.0 - 0.5).z < 0.0,
        "outboard of left core: upwash"
    );
    // Right vortex turns counter-clockwise seen from behind: above it the flow goes to the left
    // (west), below it to the right (east).
    let right = pair.core_ned_m(VortexSide::Right);
    assert!(
        pair.velocity_at_ned_mps(right + DVec3::new(0.0, 0.0, -0.5))
            .y
            < 0.0
    );
    assert!(
        pair.velocity_at_ned_mps(right + DVec3::new(0.0, 0.0, 0.5))
            .y
            > 0.0
    );
    // Far outboard the flow is up on both sides and the field is symmetric.
    let a = w(40.0);
    let b = w(-40.0);
    assert!(a.z < 0.0 && b.z < 0.0);
    assert_close(a.z, b.z, 1e-12, "symmetry");
}

#[test]
fn superposition_of_two_single_vortices() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for trunc in [None, Some(TRUNC)] {
        let frame = WakeFrame::from_heading_elevation(0.7, 0.05);
        let mut pair = north_pair(trunc);
        pair.place(DVec3::new(100.0, -50.0, -80.0), frame);
        let prof = *pair.profile();
        let pts: Vec<DVec3> = (0..500)
            .map(|_| {
                let o = DVec3::new(
                    unit_uniform(&mut rng),
                    unit_uniform(&mut rng),
                    unit_uniform(&mut rng),
                ) * 2.0
                    - DVec3::ONE;
                pair.centre_ned_m() + o * DVec3::new(200.0, 40.0, 30.0)
            })
            .collect();
        let mut out = vec![DVec3::ZERO; pts.len()];
        pair.wind_ned_mps(&pts, &mut out);
        for (p, v) in pts.iter().zip(&out) {
            let expect = single(
                &prof,
                GAMMA,
                pair.core_ned_m(VortexSide::Right),
                frame.axis_ned,
                -1.0,
                *p,
            ) + single(
                &prof,
                GAMMA,
                pair.core_ned_m(VortexSide::Left),
                frame.axis_ned,
                1.0,
                *p,
            );
            assert!(
                (*v - expect).length() <= 1e-12 * (1.0 + expect.length()),
                "{p}: {v} vs {expect}"
            );
            // The induced flow has no component along the axes.
            assert!(v.dot(frame.axis_ned).abs() < 1e-12);
        }
    }
}

#[test]
fn points_on_the_axes_are_finite() {
    let pair = north_pair(Some(TRUNC));
    let right = pair.core_ned_m(VortexSide::Right);
    let v = pair.velocity_at_ned_mps(right);
    assert!(v.is_finite());
    // Only the left core acts there: downwash v(b) (the right core induces nothing on its axis).
    let expect = pair.profile().tangential_speed_mps(GAMMA, SPACING);
    assert_close(v.z, expect, 1e-12, "left core's downwash at the right axis");
    assert!(
        pair.velocity_at_ned_mps(right + DVec3::new(1e-300, 0.0, 0.0))
            .is_finite()
    );
    assert!(
        pair.velocity_at_ned_mps(right + DVec3::new(0.0, 1e-200, 0.0))
            .is_finite()
    );
}

#[test]
fn truncated_far_field_is_exactly_zero_and_bounding_test_agrees() {
    let pair = north_pair(Some(TRUNC));
    assert_eq!(pair.influence_radius_m(), 21.336);
    let right = pair.core_ned_m(VortexSide::Right);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..2000 {
        let o = DVec3::new(
            unit_uniform(&mut rng) - 0.5,
            unit_uniform(&mut rng) - 0.5,
            unit_uniform(&mut rng) - 0.5,
        ) * DVec3::new(500.0, 120.0, 120.0);
        let p = right + o;
        let d = pair.distance_to_axes_m(p);
        let independent = pair
            .distance_to_core_m(VortexSide::Right, p)
            .min(pair.distance_to_core_m(VortexSide::Left, p));
        assert_close(d, independent, 1e-12, "distance to axes");
        let v = pair.velocity_at_ned_mps(p);
        if d >= pair.influence_radius_m() {
            assert_eq!(v, DVec3::ZERO, "outside the truncated field at {d} m");
            assert!(!pair.reaches(p, 0.0));
        } else {
            assert!(pair.reaches(p, 0.0));
        }
    }
    // A body of radius 6 m whose centre is 25 m from the axes is skipped; at 20 m it is not.
    assert!(!pair.reaches(right + DVec3::new(0.0, 25.0 + 6.0, 0.0), 6.0));
    assert!(pair.reaches(right + DVec3::new(0.0, 20.0 + 6.0, 0.0), 6.0));
    // Untruncated: the field never vanishes and equals two potential vortices far away.
    let full = north_pair(None);
    assert!(full.influence_radius_m().is_infinite());
    let p = full.centre_ned_m() + DVec3::new(0.0, 1000.0, 0.0);
    let v = full.velocity_at_ned_mps(p);
    let pot = GAMMA / TAU * (1.0 / (1000.0 - SPACING / 2.0) - 1.0 / (1000.0 + SPACING / 2.0));
    assert_close(-v.z, pot, 1e-9, "potential far field");
}

#[test]
fn batch_api_handles_lengths_and_matches_single_queries() {
    let pair = north_pair(Some(TRUNC));
    let pts: Vec<DVec3> = (0..60)
        .map(|i| pair.centre_ned_m() + DVec3::new(0.0, 8.0 + 0.2 * i as f64, 1.0))
        .collect();
    let mut out = vec![DVec3::splat(9.0); 64];
    WindField::wind_ned_mps(&pair, &pts, &mut out);
    for (p, v) in pts.iter().zip(&out) {
        assert_eq!(*v, pair.velocity_at_ned_mps(*p));
    }
    assert!(
        out[60..].iter().all(|v| *v == DVec3::ZERO),
        "extra outputs zeroed"
    );
    let mut short = vec![DVec3::ZERO; 10];
    pair.wind_ned_mps(&pts, &mut short);
    assert_eq!(short[9], pair.velocity_at_ned_mps(pts[9]));
    assert!(pair.try_wind_ned_mps(&pts, &mut short).is_err());
    let mut exact = vec![DVec3::ZERO; 60];
    assert!(pair.try_wind_ned_mps(&pts, &mut exact).is_ok());
}

#[test]
fn rolling_sense_for_a_follower_on_each_core() {
    // A follower centred on the right core with wings along the right axis: left wing in
    // downwash, right wing in upwash (rolls left); on the left core the opposite.
    let pair = north_pair(Some(TRUNC));
    for (side, left_wing_down) in [(VortexSide::Right, true), (VortexSide::Left, false)] {
        let c = pair.core_ned_m(side);
        let lw = pair.velocity_at_ned_mps(c + DVec3::new(0.0, -4.0, 0.0)).z;
        let rw = pair.velocity_at_ned_mps(c + DVec3::new(0.0, 4.0, 0.0)).z;
        assert_eq!(lw > 0.0, left_wing_down, "{side:?}");
        assert_eq!(rw < 0.0, left_wing_down, "{side:?}");
    }
}

#[test]
fn bad_specs_are_rejected() {
    let mut s = spec(None);
    s.spacing_m = 0.0;
    let e = VortexPair::new(s, DVec3::ZERO, DVec3::X).unwrap_err();
    assert!(e.to_string().contains("spacing_m"), "{e}");
    let mut s = spec(None);
    s.gamma0_m2ps = f64::NAN;
    assert!(VortexPair::new(s, DVec3::ZERO, DVec3::X).is_err());
    assert!(VortexPair::new(spec(None), DVec3::splat(f64::NAN), DVec3::X).is_err());
    assert!(VortexPair::new(spec(None), DVec3::ZERO, DVec3::Z).is_err());
    let mut p = north_pair(None);
    assert!(p.step(-1.0).is_err());
    assert!(p.step(f64::INFINITY).is_err());
}

/// The strip model's rigid-body query equals the NED query rotated to body axes, for every core
/// model, with and without truncation, at points on an axis, in the cores, in the truncation
/// ramp and beyond it.
#[test]
fn rigid_body_query_matches_the_ned_query_rotated_to_body_axes() {
    let cores = [
        CoreModel::lamb_oseen(GAMMA, 0.0002, 7.0),
        CoreModel::BurnhamHallock { core_radius_m: 0.6 },
        CoreModel::Gaussian { core_radius_m: 0.9 },
        CoreModel::Rankine { core_radius_m: 1.1 },
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for core in cores {
        for truncation in [None, Some(TRUNC)] {
            let mut s = spec(truncation);
            s.core = core;
            let axis = DVec3::new(0.96, 0.2, 0.05);
            let pair = VortexPair::new(s, DVec3::new(10.0, -4.0, -90.0), axis).unwrap();
            let ned_from_body = glam::DMat3::from_quat(glam::DQuat::from_euler(
                glam::EulerRot::ZYX,
                0.4,
                -0.2,
                1.3,
            ));
            // Body origin on the right core's axis, so that point 0 sits exactly on it.
            let origin = pair.core_ned_m(VortexSide::Right);
            let mut pts = vec![DVec3::ZERO];
            for _ in 0..200 {
                let r = 30.0 * unit_uniform(&mut rng);
                let u = DVec3::new(
                    unit_uniform(&mut rng) - 0.5,
                    unit_uniform(&mut rng) - 0.5,
                    unit_uniform(&mut rng) - 0.5,
                )
                .normalize();
                pts.push(u * r - DVec3::new(0.0, SPACING * unit_uniform(&mut rng), 0.0));
            }
            let px: Vec<f64> = pts.iter().map(|p| p.x).collect();
            let py: Vec<f64> = pts.iter().map(|p| p.y).collect();
            let pz: Vec<f64> = pts.iter().map(|p| p.z).collect();
            let n = pts.len();
            let radius = pts.iter().map(|p| p.length()).fold(0.0, f64::max);
            let (mut ox, mut oy, mut oz) = (vec![9.0; n + 3], vec![9.0; n + 3], vec![9.0; n + 3]);
            pair.wind_rigid_mps(
                origin,
                &ned_from_body,
                [&px, &py, &pz],
                radius,
                [&mut ox, &mut oy, &mut oz],
            );
            let ned: Vec<DVec3> = pts.iter().map(|p| origin + ned_from_body * *p).collect();
            let mut want = vec![DVec3::ZERO; n];
            pair.wind_ned_mps(&ned, &mut want);
            let mut nonzero = 0;
            for i in 0..n {
                let w = ned_from_body.transpose() * want[i];
                let got = DVec3::new(ox[i], oy[i], oz[i]);
                assert!(
                    (got - w).length() <= 1e-12 * (1.0 + w.length()),
                    "{core:?} {truncation:?} point {i}: {got} vs {w}"
                );
                nonzero += usize::from(w.length() > 0.0);
            }
            assert!(nonzero > n / 4, "{core:?}: too few points in the field");
            assert!(
                ox[n..]
                    .iter()
                    .chain(&oy[n..])
                    .chain(&oz[n..])
                    .all(|v| *v == 0.0)
            );
        }
    }
}

/// The rigid-body query skips a vortex that cannot reach the body's sphere and the exponential
/// where it cannot matter: neither shortcut changes a bit of the result. A small body is placed
/// on a core, beside it (beyond the exponential's reach and in the truncation ramp), between the
/// cores and far from both, and the query with its true radius is compared with the query told
/// nothing (an infinite radius: every region evaluated at every point).
#[test]
fn rigid_body_query_shortcuts_change_no_bit() {
    let cores = [
        CoreModel::lamb_oseen(GAMMA, 0.0002, 7.0),
        CoreModel::Gaussian { core_radius_m: 0.9 },
        CoreModel::BurnhamHallock { core_radius_m: 0.6 },
        CoreModel::Rankine { core_radius_m: 1.1 },
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let pts: Vec<DVec3> = (0..70)
        .map(|_| {
            DVec3::new(
                unit_uniform(&mut rng) - 0.5,
                unit_uniform(&mut rng) - 0.5,
                unit_uniform(&mut rng) - 0.5,
            ) * 6.0
        })
        .collect();
    let radius = pts.iter().map(|p| p.length()).fold(0.0, f64::max);
    let px: Vec<f64> = pts.iter().map(|p| p.x).collect();
    let py: Vec<f64> = pts.iter().map(|p| p.y).collect();
    let pz: Vec<f64> = pts.iter().map(|p| p.z).collect();
    let n = pts.len();
    let ned_from_body =
        glam::DMat3::from_quat(glam::DQuat::from_euler(glam::EulerRot::ZYX, 0.3, 0.1, -0.4));
    for core in cores {
        for truncation in [None, Some(TRUNC)] {
            let mut s = spec(truncation);
            s.core = core;
            let pair = VortexPair::new(s, DVec3::new(0.0, 0.0, -90.0), DVec3::X).unwrap();
            let right = pair.core_ned_m(VortexSide::Right);
            // Offsets to the right of the right core (east here), m.
            for offset_m in [0.0, 3.0, 9.0, 14.0, 25.0, 40.0, -SPACING / 2.0, 200.0] {
                let origin = right + DVec3::new(0.0, offset_m, 1.5);
                let query = |r: f64| {
                    let (mut ox, mut oy, mut oz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                    pair.wind_rigid_mps(
                        origin,
                        &ned_from_body,
                        [&px, &py, &pz],
                        r,
                        [&mut ox, &mut oy, &mut oz],
                    );
                    (ox, oy, oz)
                };
                let (a, b) = (query(radius), query(f64::INFINITY));
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&a.0), bits(&b.0), "{core:?} {truncation:?} {offset_m}");
                assert_eq!(bits(&a.1), bits(&b.1), "{core:?} {truncation:?} {offset_m}");
                assert_eq!(bits(&a.2), bits(&b.2), "{core:?} {truncation:?} {offset_m}");
                for (i, p) in pts.iter().enumerate() {
                    let ned = origin + ned_from_body * *p;
                    let want = ned_from_body.transpose() * pair.velocity_at_ned_mps(ned);
                    let got = DVec3::new(a.0[i], a.1[i], a.2[i]);
                    assert!(
                        (got - want).length() <= 1e-12 * (1.0 + want.length()),
                        "{core:?} {truncation:?} {offset_m} point {i}: {got} vs {want}"
                    );
                }
            }
        }
    }
}
