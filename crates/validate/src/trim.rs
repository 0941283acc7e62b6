//! Trim against the Learjet data sheet (`shared/reference/learjet-data.md`): the approach
//! trim's lift coefficient, angle of attack and thrust, the landing-configuration stall speed
//! and Vref, and an independent check that the trimmed state is in equilibrium.

use crate::check::{Check, Group};
use crate::smallpert::{self, TrimPoint};
use flight::atmosphere::{G0_MPS2, cas_from_impact_pressure_mps, impact_pressure_pa, isa};
use flight::config::AircraftData;
use flight::{Params, TrimControl, TrimError, TrimRequest, TrimResult, trim};

const SHEET: &str = "shared/reference/learjet-data.md";
const LBF_N: f64 = 4.448_221_615_260_5;
const KT_MPS: f64 = 1852.0 / 3600.0;

/// The shipped aircraft file.
pub(crate) fn learjet_data() -> AircraftData {
    toml::from_str(include_str!("../../../config/aircraft/learjet23.toml"))
        .expect("the shipped aircraft file parses")
}

pub(crate) fn params_at_weight(weight_lbf: Option<f64>) -> Params {
    let mut data = learjet_data();
    if let Some(w) = weight_lbf {
        data.mass.weight_lbf = w;
    }
    Params::new(data).expect("the shipped aircraft file validates")
}

/// A wings-level trim request, stabilizer trim, column centred.
pub(crate) fn request(ias_kt: f64, gamma_deg: f64, flaps_deg: f64, gear_down: bool) -> TrimRequest {
    TrimRequest {
        ias_kt,
        gamma_deg,
        flaps_deg,
        gear_down,
        spoilers: 0.0,
        height_m: 300.0,
        runway_elevation_m: 0.0,
        track_rad: 0.0,
        trim_with: TrimControl::Stabilizer,
        stabilizer_deg: 0.0,
        yaw_damper_on: false,
    }
}

/// The trim point as the independent model reads it.
pub(crate) fn trim_point(t: &TrimResult, req: &TrimRequest) -> TrimPoint {
    TrimPoint {
        density_kgpm3: isa(req.runway_elevation_m + req.height_m).density_kgpm3,
        tas_mps: t.tas_mps,
        alpha_rad: t.alpha_rad,
        theta_rad: t.theta_rad,
        stabilizer_rad: t.stabilizer_rad,
        elevator_rad: t.elevator_rad,
        flaps_deg: req.flaps_deg,
        gear_down: req.gear_down,
        yaw_damper_on: req.yaw_damper_on,
    }
}

/// 1-g stall speed (KCAS) of the lift model: the peak of CL over alpha (configuration
/// increments, the rounding into CLmax and the post-stall loss included; surfaces at zero).
pub(crate) fn stall_kcas(
    p: &Params,
    flaps_deg: f64,
    gear_down: bool,
    altitude_m: f64,
) -> (f64, f64) {
    let inputs = flight::aero::AeroInputs {
        flaps_deg,
        gear_pos: if gear_down { 1.0 } else { 0.0 },
        ..Default::default()
    };
    let cl_peak = (0..=3000)
        .map(|i| {
            let alpha = (i as f64 * 0.01).to_radians();
            flight::aero::coefficients(p, alpha, 0.0, 0.0, 0.0, 0.0, &inputs).cl
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let air = isa(altitude_m);
    let w = p.mass_kg * G0_MPS2;
    let v_tas = (2.0 * w / (air.density_kgpm3 * p.wing_area_m2 * cl_peak)).sqrt();
    (
        cas_from_impact_pressure_mps(impact_pressure_pa(v_tas, &air)) / KT_MPS,
        cl_peak,
    )
}

/// Body-axis force and moment residuals of a trimmed state from the aircraft file alone (its
/// coefficients, STENGEL's thrust law written out here, gravity), over weight and weight x chord.
fn independent_residuals(data: &AircraftData, t: &TrimResult, req: &TrimRequest) -> [f64; 3] {
    const FT: f64 = 0.3048;
    let tp = trim_point(t, req);
    let c = smallpert::coefficients(data, &tp).expect("approach trim below the lift break");
    let s = data.geometry.wing_area_ft2 * FT * FT;
    let cbar = data.geometry.mac_ft * FT;
    let qs = 0.5 * tp.density_kgpm3 * t.tas_mps * t.tas_mps * s;
    let (sa, ca) = t.alpha_rad.sin_cos();
    let e = data
        .engines
        .as_ref()
        .expect("the embedded Learjet has engines");
    let h_m = req.runway_elevation_m + req.height_m;
    let n = ((t.rpm_pct - e.idle_rpm_pct) / (e.max_rpm_pct - e.idle_rpm_pct)).clamp(0.0, 1.0);
    let frac =
        e.idle_thrust_fraction + (1.0 - e.idle_thrust_fraction) * n.powf(e.thrust_rpm_exponent);
    let thrust_each = e.static_thrust_each_lbf
        * LBF_N
        * (tp.density_kgpm3 / 1.225).powf(e.density_exponent)
        * (1.0 - ((h_m - e.altitude_cutoff_m) / e.altitude_scale_m).exp())
        * frac;
    let w = data.mass.weight_lbf * LBF_N;
    let x = qs * (c.cl * sa - c.cd * ca) + 2.0 * thrust_each - w * t.theta_rad.sin();
    let z = qs * (-c.cl * ca - c.cd * sa) + w * t.theta_rad.cos();
    // Thrust line above the c.g. (negative z): r x F gives r_z T about y.
    let z_engines = 0.5 * (e.left_engine_position_ft[2] + e.right_engine_position_ft[2]) * FT;
    let m = qs * cbar * c.cm + z_engines * 2.0 * thrust_each;
    [x / w, z / w, m / (w * cbar)]
}

pub fn checks() -> Vec<Check> {
    let mut out = Vec::new();
    let p = params_at_weight(None);
    let data = learjet_data();
    // The sheet's approach condition: flap 38 + gear, 10,500 lb, 115 kt, sea level, 3 deg path.
    let mut req = request(115.0, -3.0, 38.0, true);
    req.height_m = 30.0;
    let weight_ok = (data.mass.weight_lbf - 10_500.0).abs() < 1e-9;
    match trim(&p, &req) {
        Ok(t) => {
            out.push(
                Check::abs(
                    "trim.approach_cl",
                    Group::Trim,
                    "approach trim lift coefficient (flap 38, gear, 115 KIAS, 10,500 lb)",
                    SHEET,
                    t.cl,
                    1.02,
                    0.03,
                    "",
                )
                .with_note(
                    "The sheet's CL ~1.02 [D] is W cos(gamma)/(q S) rounded to two figures; it \
                     leaves out the lift share of the thrust (T sin alpha, ~0.01 in CL). \
                     Tolerance 0.03: that share plus the rounding.",
                ),
            );
            out.push(
                Check::abs(
                    "trim.approach_alpha",
                    Group::Trim,
                    "approach trim angle of attack",
                    SHEET,
                    t.alpha_rad.to_degrees(),
                    4.2,
                    0.5,
                    "deg",
                )
                .with_note(&format!(
                    "The sheet's ~4.2 deg [D] is (CL - CL0)/CL_alpha with the approach CL0 0.609 \
                     and CL_alpha 5.56; it leaves out the stabilizer's lift at the trim setting \
                     (CL_ds x {:.2} deg, about {:.2} deg of alpha) and rounds CL. Tolerance \
                     0.5 deg covers that term.",
                    t.stabilizer_rad.to_degrees(),
                    data.aero.as_ref().map_or(f64::NAN, |a| {
                        let ff = 38.0 / a.flaps.reference_deg;
                        -((a.cl_ds_per_rad + ff * a.flaps.cl_ds_per_rad) * t.stabilizer_rad
                            / (a.cl_alpha_per_rad + ff * a.flaps.cl_alpha_per_rad))
                            .to_degrees()
                    })
                )),
            );
            out.push(
                Check::rel(
                    "trim.approach_thrust",
                    Group::Trim,
                    "approach trim thrust, both engines",
                    SHEET,
                    t.thrust_total_n / LBF_N,
                    1620.0,
                    0.05,
                    "lbf",
                )
                .with_note(
                    "The sheet's ~1,620 lbf [D] is CD q S - W sin(3 deg) with CD = 0.128 + \
                     0.079 CL^2 at CL 1.02: 0.01 in CL moves it by ~16 lbf (1 %), and it takes \
                     thrust along the path (cos alpha). Tolerance 5 %.",
                ),
            );
            out.push(Check::holds(
                "trim.path_angle",
                Group::Trim,
                "trimmed state's own flight path equals the requested -3 deg",
                "the trim request",
                "-3 deg within 1e-6 deg",
                format!("{:.9} deg", t.gamma_rad.to_degrees()),
                (t.gamma_rad.to_degrees() + 3.0).abs() < 1e-6,
            ));
            let r = independent_residuals(&data, &t, &req);
            let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            out.push(
                Check::range(
                    "trim.independent_equilibrium",
                    Group::Trim,
                    "force and moment balance of the trimmed state, recomputed from the aircraft file",
                    "config/aircraft/learjet23.toml (coefficients, STENGEL thrust law, weight)",
                    worst,
                    0.0,
                    1e-6,
                    "of W (forces) or W c (moment)",
                )
                .with_note(
                    "Lift, drag and pitching moment from the file's coefficients (validate's own \
                     small-perturbation module), thrust from the file's engine law written out \
                     again, weight along the trim's pitch attitude: the residual X, Z and M the \
                     simulator's trim left, independently of its force code.",
                ),
            );
        }
        Err(e) => out.push(Check::holds(
            "trim.approach_cl",
            Group::Trim,
            "approach trim (flap 38, gear, 115 KIAS, 10,500 lb) exists",
            SHEET,
            "a trim",
            e.to_string(),
            false,
        )),
    }
    if !weight_ok {
        out.push(Check::holds(
            "trim.approach_weight",
            Group::Trim,
            "the aircraft file's weight is the sheet's approach weight",
            SHEET,
            "10,500 lb",
            format!("{} lb", data.mass.weight_lbf),
            false,
        ));
    }

    // Stall, landing configuration (flaps 40 = full, gear down), at MTOW.
    let heavy = params_at_weight(Some(12_499.0));
    let (vs_heavy, cl_peak) = stall_kcas(&heavy, 40.0, true, 0.0);
    let vs_1g_hi = 90.0 / 0.94;
    out.push(
        Check::range(
            "trim.stall_speed_mtow",
            Group::Trim,
            "1-g stall speed, gear down, full flaps (40 deg), 12,499 lb, sea level",
            "learjet-data.md: Learjet 23 90 kt gear and flaps down at 12,499 lb [V]",
            vs_heavy,
            90.0,
            vs_1g_hi,
            "KCAS",
        )
        .with_note(&format!(
            "The model's lift peak is CL {cl_peak:.3}. The sheet's 90 kt is a certification \
             stall speed of the 1960s rules: the minimum speed of a stall entered at 1 kt/s, \
             which lies below the 1-g stall speed; 14 CFR 25.103 (amendment 25-108) relates \
             the two by V_SR >= V_S/0.94. A 1-g model stall speed therefore belongs between \
             90 and 90/0.94 = {vs_1g_hi:.1} kt. (A 1-g stall at exactly 90 kt would need CL \
             1.98; the sheet's own 'CLmax ~1.8-1.9' corresponds to 92-95 kt.)"
        )),
    );
    // Vref = 1.3 Vs0 at the approach weight.
    let (vs_app, _) = stall_kcas(&p, 40.0, true, 0.0);
    let vref = 1.3 * vs_app;
    let vref_sheet = 1.3 * 90.0 * (data.mass.weight_lbf / 12_499.0).sqrt();
    out.push(
        Check::range(
            "trim.vref",
            Group::Trim,
            "Vref = 1.3 Vs0 at the approach weight",
            "learjet-data.md: Vref = 1.3 Vs0, ~107 kt at 10,500 lb [D]",
            vref,
            vref_sheet,
            vref_sheet / 0.94,
            "KCAS",
        )
        .with_note(
            "The sheet's Vref scales its 90 kt (a minimum-speed stall) to 10,500 lb; from the \
             model's 1-g stall the same band as the stall speed applies, up to /0.94.",
        ),
    );
    let mut at_vref = request(vref, -3.0, 40.0, true);
    at_vref.height_m = 30.0;
    let trims = trim(&p, &at_vref);
    out.push(Check::holds(
        "trim.trims_at_vref",
        Group::Trim,
        "the aircraft trims on a 3 deg path at its Vref, flaps 40, gear down",
        "learjet-data.md: approach 110-125 KIAS, Vref 1.3 Vs0",
        "a trim with throttle and stabilizer in range",
        match &trims {
            Ok(t) => format!(
                "alpha {:.2} deg, throttle {:.3}, {:.1} % rpm",
                t.alpha_rad.to_degrees(),
                t.throttle,
                t.rpm_pct
            ),
            Err(e) => e.to_string(),
        },
        trims.is_ok(),
    ));
    let mut below = request(0.95 * vs_app, -3.0, 40.0, true);
    below.height_m = 30.0;
    let refused = trim(&p, &below);
    out.push(Check::holds(
        "trim.refuses_below_stall",
        Group::Trim,
        "a trim request at 0.95 Vs0 is refused as below the stall speed",
        "the lift model's CLmax",
        "TrimError::BelowStall",
        match &refused {
            Ok(t) => format!("trimmed at alpha {:.2} deg", t.alpha_rad.to_degrees()),
            Err(e) => e.to_string(),
        },
        matches!(refused, Err(TrimError::BelowStall { .. })),
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stall_speed_scales_with_the_square_root_of_weight() {
        let (a, cl_a) = stall_kcas(&params_at_weight(Some(10_000.0)), 40.0, true, 0.0);
        let (b, cl_b) = stall_kcas(&params_at_weight(Some(12_100.0)), 40.0, true, 0.0);
        assert_eq!(cl_a, cl_b);
        // Equivalent airspeed scales exactly; calibrated differs by compressibility (< 0.1 %).
        assert!((b / a - 1.1).abs() < 1e-3, "{}", b / a);
    }

    #[test]
    fn every_trim_check_has_a_reference_and_a_source() {
        for c in checks() {
            assert!(!c.reference.is_empty() && !c.source.is_empty(), "{c:?}");
            assert_eq!(c.group, Group::Trim);
        }
    }
}
