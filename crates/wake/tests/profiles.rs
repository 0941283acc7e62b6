//! Single-vortex profiles against their closed forms.

mod common;

use common::assert_close;
use std::f64::consts::{PI, TAU};
use wake::{CoreModel, LAMB_OSEEN_PEAK_X, Truncation, VortexProfile, lamb_oseen_peak_factor};

/// Locate the maximum of `v(r)` on `[lo, hi]` by golden-section search (independent of the
/// closed forms).
fn argmax(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let g = (5.0_f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let a = hi - g * (hi - lo);
        let b = lo + g * (hi - lo);
        if f(a) < f(b) { lo = a } else { hi = b }
    }
    0.5 * (lo + hi)
}

const GAMMA: f64 = 139.4;

fn seed_lamb_oseen(age_s: f64) -> VortexProfile {
    VortexProfile::new(CoreModel::lamb_oseen(GAMMA, 0.0002, age_s), None).unwrap()
}

#[test]
fn peak_constant_solves_its_equation() {
    // exp(x) = 1 + 2x defines the Lamb-Oseen peak.
    assert!((LAMB_OSEEN_PEAK_X.exp() - 1.0 - 2.0 * LAMB_OSEEN_PEAK_X).abs() < 1e-14);
    assert!((lamb_oseen_peak_factor() - 0.71533).abs() < 1e-5);
}

#[test]
fn lamb_oseen_matches_seed_eq1_and_peak() {
    for age_s in [1.0, 7.1, 30.0, 120.0] {
        let p = seed_lamb_oseen(age_s);
        let eps = 0.0002 * GAMMA;
        // Seed 001 eq. 1 evaluated directly.
        for r in [0.01, 0.3, 1.0, 2.5, 7.0, 20.0] {
            let direct = GAMMA / (TAU * r) * (1.0 - (-r * r / (4.0 * eps * age_s)).exp());
            // The direct form cancels at small r (the crate uses expm1): 1e-9.
            assert_close(
                p.tangential_speed_mps(GAMMA, r),
                direct,
                1e-9,
                "LO vs eq. 1",
            );
        }
        let r_peak_closed = (1.25643 * 4.0 * eps * age_s).sqrt();
        let r_peak_num = argmax(|r| p.tangential_speed_mps(GAMMA, r), 1e-4, 50.0);
        assert_close(r_peak_num, r_peak_closed, 1e-5, "LO peak radius");
        assert_close(
            p.peak_radius_m(),
            r_peak_closed,
            1e-5,
            "LO peak radius (api)",
        );
        let v_max = p.tangential_speed_mps(GAMMA, r_peak_num);
        assert_close(
            v_max,
            0.71533 * GAMMA / (TAU * r_peak_closed),
            1e-5,
            "LO peak speed",
        );
    }
    // The core grows with age: sqrt(tau).
    assert_close(
        seed_lamb_oseen(40.0).peak_radius_m(),
        2.0 * seed_lamb_oseen(10.0).peak_radius_m(),
        1e-12,
        "growth",
    );
}

#[test]
fn lamb_oseen_age_for_peak_radius_round_trips() {
    let eps = 0.0002 * GAMMA;
    let tau = CoreModel::lamb_oseen_age_for_peak_radius_s(eps, 1.0);
    let p = VortexProfile::new(
        CoreModel::LambOseen {
            eddy_viscosity_m2ps: eps,
            age_s: tau,
        },
        None,
    )
    .unwrap();
    assert_close(p.peak_radius_m(), 1.0, 1e-12, "round trip");
    // 1 / (1.25643 * 4 * 0.0002 * 139.4) = 7.14 s (quoted in config/wake/seed001-encounter.toml).
    assert_close(tau, 7.138, 1e-3, "age");
}

#[test]
fn burnham_hallock_peak_and_far_field() {
    let rc = 0.41;
    let p = VortexProfile::new(CoreModel::BurnhamHallock { core_radius_m: rc }, None).unwrap();
    let r_peak = argmax(|r| p.tangential_speed_mps(GAMMA, r), 1e-4, 10.0);
    assert_close(r_peak, rc, 1e-6, "BH peak radius");
    assert_close(
        p.tangential_speed_mps(GAMMA, rc),
        GAMMA / (4.0 * PI * rc),
        1e-14,
        "BH peak speed",
    );
    // f = r/(rc^2+r^2) -> potential within (rc/r)^2.
    let r = 100.0;
    let pot = GAMMA / (TAU * r);
    assert_close(
        p.tangential_speed_mps(GAMMA, r),
        pot / (1.0 + (rc / r).powi(2)),
        1e-14,
        "BH far field",
    );
}

#[test]
fn gaussian_and_rankine_closed_forms() {
    let a = 1.5;
    let g = VortexProfile::new(CoreModel::Gaussian { core_radius_m: a }, None).unwrap();
    for r in [0.2, 1.0, 3.0] {
        let direct = GAMMA / TAU * (1.0 - (-r * r / (a * a)).exp()) / r;
        assert_close(
            g.tangential_speed_mps(GAMMA, r),
            direct,
            1e-12,
            "Gaussian eq. 2",
        );
    }
    let r_peak = argmax(|r| g.tangential_speed_mps(GAMMA, r), 1e-4, 20.0);
    assert_close(r_peak, a * 1.25643_f64.sqrt(), 1e-5, "Gaussian peak");

    let rk = VortexProfile::new(CoreModel::Rankine { core_radius_m: a }, None).unwrap();
    assert_close(
        rk.tangential_speed_mps(GAMMA, 0.5),
        GAMMA * 0.5 / (TAU * a * a),
        1e-14,
        "solid body",
    );
    assert_close(
        rk.tangential_speed_mps(GAMMA, a),
        GAMMA / (TAU * a),
        1e-14,
        "Rankine peak",
    );
    assert_close(
        rk.tangential_speed_mps(GAMMA, 4.0),
        GAMMA / (TAU * 4.0),
        1e-14,
        "Rankine potential",
    );
}

#[test]
fn far_field_is_exact_potential() {
    // Far outside the core the exponential saturates: exactly Gamma/(2 pi r).
    let p = seed_lamb_oseen(7.0);
    for r in [30.0, 100.0, 1000.0] {
        assert_eq!(
            p.tangential_speed_mps(GAMMA, r),
            GAMMA / TAU * r * (1.0 / (r * r))
        );
        assert_close(
            p.tangential_speed_mps(GAMMA, r),
            GAMMA / (TAU * r),
            1e-15,
            "LO far field",
        );
    }
    assert!(p.influence_radius_m().is_infinite());
}

#[test]
fn regular_at_the_axis() {
    let models = [
        CoreModel::lamb_oseen(GAMMA, 0.0002, 7.0),
        CoreModel::BurnhamHallock { core_radius_m: 0.4 },
        CoreModel::Gaussian { core_radius_m: 1.0 },
        CoreModel::Rankine { core_radius_m: 1.0 },
    ];
    for m in models {
        let p = VortexProfile::new(
            m,
            Some(Truncation {
                model_radius_m: 10.668,
                zero_radius_m: 21.336,
            }),
        )
        .unwrap();
        for r in [0.0, 1e-300, 1e-12, 1e-6] {
            let v = p.tangential_speed_mps(GAMMA, r);
            assert!(v.is_finite(), "{m:?} at r = {r}: {v}");
            assert!(v.abs() <= 1e-3, "{m:?} at r = {r}: {v}");
            assert!(p.shape_per_m2(r * r).is_finite());
        }
        assert_eq!(p.tangential_speed_mps(GAMMA, 0.0), 0.0);
    }
    // Near the axis the LO profile is solid-body rotation at Gamma/(2 pi 4 eps tau).
    let p = seed_lamb_oseen(7.0);
    let eps = 0.0002 * GAMMA;
    assert_close(
        p.tangential_speed_mps(GAMMA, 1e-5),
        GAMMA / TAU * 1e-5 / (4.0 * eps * 7.0),
        1e-9,
        "solid body",
    );
}

#[test]
fn seed001_truncation() {
    let t = Truncation {
        model_radius_m: 10.668,
        zero_radius_m: 21.336,
    };
    let core = CoreModel::lamb_oseen(GAMMA, 0.0002, 7.0);
    let full = VortexProfile::new(core, None).unwrap();
    let cut = VortexProfile::new(core, Some(t)).unwrap();
    // Exact up to 35 ft.
    for r in [0.5, 1.0, 5.0, 10.0, 10.668] {
        assert_eq!(
            cut.tangential_speed_mps(GAMMA, r),
            full.tangential_speed_mps(GAMMA, r),
            "r = {r}"
        );
    }
    // Linear from v(35 ft) to zero at 70 ft.
    let v1 = full.tangential_speed_mps(GAMMA, 10.668);
    for frac in [0.1, 0.25, 0.5, 0.9] {
        let r = 10.668 + frac * (21.336 - 10.668);
        assert_close(
            cut.tangential_speed_mps(GAMMA, r),
            v1 * (1.0 - frac),
            1e-12,
            "ramp",
        );
    }
    // Continuity at 35 ft from above.
    assert_close(
        cut.tangential_speed_mps(GAMMA, 10.668 * (1.0 + 1e-12)),
        v1,
        1e-9,
        "continuity",
    );
    // Zero at and after 70 ft.
    for r in [21.336, 21.4, 50.0, 1e6] {
        assert_eq!(cut.tangential_speed_mps(GAMMA, r), 0.0, "r = {r}");
    }
    assert_eq!(cut.influence_radius_m(), 21.336);
}

#[test]
fn bad_profiles_are_rejected_with_the_field_named() {
    let e = VortexProfile::new(
        CoreModel::BurnhamHallock {
            core_radius_m: -1.0,
        },
        None,
    )
    .unwrap_err();
    assert_eq!(e.field, "core.core_radius_m");
    let e = VortexProfile::new(
        CoreModel::LambOseen {
            eddy_viscosity_m2ps: 0.02,
            age_s: 0.0,
        },
        None,
    )
    .unwrap_err();
    assert_eq!(e.field, "core.age_s");
    let e = VortexProfile::new(
        CoreModel::Rankine { core_radius_m: 1.0 },
        Some(Truncation {
            model_radius_m: 20.0,
            zero_radius_m: 10.0,
        }),
    )
    .unwrap_err();
    assert_eq!(e.field, "truncation.zero_radius_m");
    assert!(e.to_string().contains("larger than model_radius_m"), "{e}");
    let e = VortexProfile::new(
        CoreModel::Gaussian {
            core_radius_m: f64::NAN,
        },
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("core.core_radius_m"), "{e}");
}

/// The vectorizable exponential of the exponential cores stays within 2 ulp of the library's
/// over its whole range, is exact at 0 and saturates below it.
#[test]
fn fast_exponential_matches_the_library_to_two_ulp() {
    let mut worst = 0.0f64;
    let n = 200_000;
    for i in 0..=n {
        let x = -40.0 * i as f64 / n as f64;
        let want = x.exp();
        let got = wake::profile::exp_neg(x);
        worst = worst.max(((got - want) / want).abs());
    }
    for x in [-1e-300, -1e-12, -0.5 * std::f64::consts::LN_2, -0.346_573_6] {
        let want = f64::exp(x);
        worst = worst.max(((wake::profile::exp_neg(x) - want) / want).abs());
    }
    assert!(
        worst <= 2.0 * f64::EPSILON,
        "worst relative error {worst:e}"
    );
    assert_eq!(wake::profile::exp_neg(0.0), 1.0);
    assert_eq!(
        wake::profile::exp_neg(-1000.0),
        wake::profile::exp_neg(-40.0)
    );
    assert!(wake::profile::exp_neg(f64::NAN).is_nan());
}
