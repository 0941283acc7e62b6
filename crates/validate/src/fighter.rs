//! The F-16-class fighter's bare airframe (`config/aircraft/f16.toml`): its tables at their
//! breakpoints against the numbers of the source (STEVENS, read from its DATA statements, not
//! computed by wakesim), its trim at seed 000's follower condition with the force balance written
//! out again from the tables, the relaxed static stability the seed describes, and the trim
//! against JSBSim's `f16` (the numbers `tools/jsbsim_f16_compare.py` printed, stored with their
//! date in `config/aircraft/f16-jsbsim-reference.toml`).

use crate::check::{Check, Group};
use flight::f16::{Surfaces, body_coefficients, thrust_n};
use flight::linear::{characteristic_polynomial, linearize, polynomial_roots};
use flight::{AircraftData, Params, TrimControl, TrimRequest, trim};
use serde::Deserialize;
use std::sync::Arc;

const SOURCE: &str = "STEVENS: Stevens & Lewis F-16 tables (NASA TP-1538), DATA statements of \
                      f16_aero.f / f16_engine.f (config/aircraft/f16.toml)";

/// The JSBSim trim stored in config, with where and when it was obtained.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JsbsimReference {
    source: String,
    date: String,
    alpha_deg: f64,
    elevator_deg: f64,
    throttle: f64,
    alpha_tolerance_deg: f64,
    elevator_tolerance_deg: f64,
    tolerance_note: String,
}

fn params() -> Arc<Params> {
    let data: AircraftData = toml::from_str(sim::presets::F16_TOML)
        .expect("the embedded config/aircraft/f16.toml parses");
    Arc::new(Params::new(data).expect("the embedded f16 is valid"))
}

/// Seed 000's follower condition: M 0.65 at 4.5 km ISA (331.4 KIAS), 5 deg climb, 1 g.
pub fn seed000_request() -> TrimRequest {
    TrimRequest {
        ias_kt: 331.4,
        gamma_deg: 5.0,
        flaps_deg: 0.0,
        gear_down: false,
        spoilers: 0.0,
        height_m: 4500.0,
        runway_elevation_m: 0.0,
        track_rad: 0.0,
        trim_with: TrimControl::Elevator,
        stabilizer_deg: 0.0,
        yaw_damper_on: false,
    }
}

fn table_checks(p: &Params) -> Vec<Check> {
    let Some(m) = p.f16.as_ref() else {
        return Vec::new();
    };
    // (id, what, measured, the source's entry)
    let rows = [
        (
            "cx_a10_el-12",
            "CX at alpha 10, stabilator -12 deg",
            m.cx.eval(10.0, -12.0),
            0.016,
        ),
        (
            "cx_a45_el24",
            "CX at alpha 45, stabilator 24 deg",
            m.cx.eval(45.0, 24.0),
            0.040,
        ),
        ("cz_a25", "CZ at alpha 25 deg", m.cz.eval(25.0, 0.0), -1.646),
        (
            "cm_a0_el12",
            "Cm at alpha 0, stabilator 12 deg",
            m.cm.eval(0.0, 12.0),
            -0.121,
        ),
        (
            "cm_a-10_el-24",
            "Cm at alpha -10, stabilator -24 deg",
            m.cm.eval(-10.0, -24.0),
            0.205,
        ),
        (
            "cl_a20_b10",
            "Cl at alpha 20, beta 10 deg",
            m.cl_beta.eval(20.0, 10.0),
            -0.040,
        ),
        (
            "cn_a35_b30",
            "Cn at alpha 35, beta 30 deg",
            m.cn_beta.eval(35.0, 30.0),
            0.015,
        ),
        (
            "dlda_a0_b-30",
            "Cl per aileron at alpha 0, beta -30 deg",
            m.cl_aileron.eval(0.0, -30.0),
            -0.053,
        ),
        (
            "dndr_a15_b0",
            "Cn per rudder at alpha 15, beta 0 deg",
            m.cn_rudder.eval(15.0, 0.0),
            -0.045,
        ),
        (
            "cmq_a-5",
            "Cm_q at alpha -5 deg (MORELLI's correction)",
            m.damping[6].eval(-5.0, 0.0),
            -5.40,
        ),
        (
            "clp_a10",
            "Cl_p at alpha 10 deg",
            m.damping[5].eval(10.0, 0.0),
            -0.383,
        ),
    ];
    let mut out: Vec<Check> = rows
        .iter()
        .map(|(id, what, measured, reference)| {
            Check::abs(
                &format!("fighter.table_{id}"),
                Group::Fighter,
                &format!("{what}, at the breakpoint"),
                SOURCE,
                *measured,
                *reference,
                0.0,
                "",
            )
        })
        .collect();
    if let Some(d) = p.data.f16.as_ref() {
        let lbf = |pow: f64, h_ft: f64, mach: f64| {
            thrust_n(m, &d.engine, pow, h_ft * flight::params::FT_M, mach) / flight::params::LBF_N
        };
        out.push(Check::abs(
            "fighter.thrust_mil_sl",
            Group::Fighter,
            "military thrust at sea level, Mach 0 (power 50 %)",
            SOURCE,
            lbf(50.0, 0.0, 0.0),
            12680.0,
            1e-6,
            "lbf",
        ));
        out.push(Check::abs(
            "fighter.thrust_max_30kft_m06",
            Group::Fighter,
            "maximum afterburner thrust at 30,000 ft, Mach 0.6 (power 100 %)",
            SOURCE,
            lbf(100.0, 30000.0, 0.6),
            9285.0,
            1e-6,
            "lbf",
        ));
    }
    out
}

/// Body-axis force and moment balance of the trimmed state from the tables, the thrust table
/// and gravity, written out here (not through `flight::model::derivative`): X and Z over the
/// weight, and Cm.
fn independent_balance(p: &Params, t: &flight::TrimResult) -> [f64; 3] {
    let (Some(m), Some(d)) = (p.f16.as_ref(), p.data.f16.as_ref()) else {
        return [f64::NAN; 3];
    };
    let air = flight::atmosphere::isa(t.runway_elevation_m + t.state.height_m());
    let qs = 0.5 * air.density_kgpm3 * t.tas_mps * t.tas_mps * p.wing_area_m2;
    let c = body_coefficients(
        m,
        t.alpha_rad.to_degrees(),
        0.0,
        &Surfaces {
            stabilator_deg: t.elevator_rad.to_degrees(),
            ..Surfaces::default()
        },
        [0.0; 3],
        p.mac_m / p.span_m,
    );
    let thrust = thrust_n(
        m,
        &d.engine,
        t.rpm_pct,
        t.runway_elevation_m + t.state.height_m(),
        t.tas_mps / air.speed_of_sound_mps,
    );
    let w = p.mass_kg * flight::atmosphere::G0_MPS2;
    let theta = t.theta_rad;
    [
        (qs * c.cx + thrust - w * theta.sin()) / w,
        (qs * c.cz + w * theta.cos()) / w,
        c.cm,
    ]
}

pub fn checks() -> Vec<Check> {
    let p = params();
    let mut out = table_checks(&p);
    let req = seed000_request();
    let t = match trim(&p, &req) {
        Ok(t) => t,
        Err(e) => {
            out.push(Check::holds(
                "fighter.trim",
                Group::Fighter,
                "trim at seed 000's follower condition (M 0.65, 4.5 km, 5 deg climb)",
                "seed 000 section 6",
                "a trim",
                e.to_string(),
                false,
            ));
            return out;
        }
    };
    out.push(Check::abs(
        "fighter.trim_residual",
        Group::Fighter,
        "trim at M 0.65, 4.5 km, 5 deg climb: largest body acceleration left",
        "seed 000 section 6 (the follower's condition); Newton on the full model",
        t.residual,
        0.0,
        1e-9,
        "m/s^2 or rad/s^2",
    ));
    let bal = independent_balance(&p, &t);
    for (i, (axis, unit)) in [("x_force", "of W"), ("z_force", "of W"), ("cm", "")]
        .iter()
        .enumerate()
    {
        out.push(Check::abs(
            &format!("fighter.trim_balance_{axis}"),
            Group::Fighter,
            &format!("trimmed {axis} from the tables, thrust table and gravity written out"),
            SOURCE,
            bal[i],
            0.0,
            1e-6,
            unit,
        ));
    }
    // Relaxed static stability: Cm rises with alpha at the trim (stabilator held).
    if let Some(m) = p.f16.as_ref() {
        let el = Surfaces {
            stabilator_deg: t.elevator_rad.to_degrees(),
            ..Surfaces::default()
        };
        let a = t.alpha_rad.to_degrees();
        let cm = |x: f64| body_coefficients(m, x, 0.0, &el, [0.0; 3], 0.38).cm;
        let cm_alpha = (cm(a + 0.1) - cm(a - 0.1)) / 0.2;
        out.push(
            Check::range(
                "fighter.cm_alpha_at_trim",
                Group::Fighter,
                "Cm_alpha at the seed 000 trim, c.g. 0.35 c-bar",
                "seed 000 section 1 (\"modern fighters are designed to be unstable\"); sign only",
                cm_alpha,
                0.0,
                f64::INFINITY,
                "per deg",
            )
            .with_note("Positive: statically unstable in pitch, as the seed says of its fighter."),
        );
    }
    let lin = linearize(&p, &t);
    let roots = polynomial_roots(&characteristic_polynomial(&lin.a_lon));
    let divergence = roots
        .iter()
        .filter(|r| r.im.abs() < 1e-9)
        .map(|r| r.re)
        .fold(f64::NEG_INFINITY, f64::max);
    out.push(
        Check::range(
            "fighter.pitch_divergence_root",
            Group::Fighter,
            "largest real root of the bare airframe's longitudinal modes",
            "seed 000 section 1: unstable bare airframe (a real positive root, split short period)",
            divergence,
            0.0,
            10.0,
            "1/s",
        )
        .with_note(&format!(
            "Time to double {:.2} s; the control laws (the next part of issue 12) must hold it.",
            std::f64::consts::LN_2 / divergence
        )),
    );
    out.extend(jsbsim_checks(&t));
    out
}

fn jsbsim_checks(t: &flight::TrimResult) -> Vec<Check> {
    let r: JsbsimReference = match toml::from_str(include_str!(
        "../../../config/aircraft/f16-jsbsim-reference.toml"
    )) {
        Ok(r) => r,
        Err(e) => {
            return vec![Check::holds(
                "fighter.jsbsim_reference",
                Group::Fighter,
                "config/aircraft/f16-jsbsim-reference.toml reads",
                "tools/jsbsim_f16_compare.py",
                "a reference",
                e.to_string(),
                false,
            )];
        }
    };
    let source = format!("{} ({})", r.source, r.date);
    vec![
        Check::abs(
            "fighter.jsbsim_trim_alpha",
            Group::Fighter,
            "trim alpha against JSBSim's f16 (direct mode) at the same condition",
            &source,
            t.alpha_rad.to_degrees(),
            r.alpha_deg,
            r.alpha_tolerance_deg,
            "deg",
        )
        .with_note(&r.tolerance_note),
        Check::abs(
            "fighter.jsbsim_trim_stabilator",
            Group::Fighter,
            "trim stabilator against JSBSim's f16 (direct mode)",
            &source,
            t.elevator_rad.to_degrees(),
            r.elevator_deg,
            r.elevator_tolerance_deg,
            "deg",
        )
        .with_note(&format!(
            "{} JSBSim's throttle {:.3} is not compared: its F100-PW-229 engine deck and throttle \
             scale are not the source's (wakesim {:.3}).",
            r.tolerance_note, r.throttle, t.throttle
        )),
    ]
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_fighter_check_passes() {
        let checks = super::checks();
        assert!(checks.len() > 15);
        for c in &checks {
            assert!(c.passed(), "{c:?}");
        }
    }
}
