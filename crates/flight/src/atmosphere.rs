//! International Standard Atmosphere (ISO 2533 / ICAO Doc 7488), troposphere and lower
//! stratosphere (0 to 20 km geopotential). Approaches need only the troposphere; the
//! stratosphere layer keeps the seed 000 fighter case (4.5 km leader) and climbs valid.

/// Standard gravity, m/s^2 (ISO 80000-3).
pub const G0_MPS2: f64 = 9.80665;
/// Sea-level standard temperature, K.
pub const T0_K: f64 = 288.15;
/// Sea-level standard pressure, Pa.
pub const P0_PA: f64 = 101_325.0;
/// Sea-level standard density, kg/m^3.
pub const RHO0_KGPM3: f64 = 1.225;
/// Specific gas constant of dry air, J/(kg K).
pub const R_AIR_JPKGK: f64 = 287.052_87;
/// Ratio of specific heats of air.
pub const GAMMA_AIR: f64 = 1.4;
/// Tropospheric lapse rate, K/m.
pub const LAPSE_KPM: f64 = -0.0065;
/// Tropopause geopotential height, m.
pub const TROPOPAUSE_M: f64 = 11_000.0;
/// Top of the modelled lower stratosphere, m.
pub const STRATOSPHERE_TOP_M: f64 = 20_000.0;

/// Air properties at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density_kgpm3: f64,
    pub speed_of_sound_mps: f64,
}

/// ISA at a geopotential altitude (m). Altitudes outside 0..20 km are clamped to that range: the
/// simulator never flies there, and clamping keeps a diverging run from producing NaN air.
pub fn isa(altitude_m: f64) -> Air {
    let h = if altitude_m.is_finite() {
        altitude_m.clamp(-1000.0, STRATOSPHERE_TOP_M)
    } else {
        0.0
    };
    let t_trop = T0_K + LAPSE_KPM * TROPOPAUSE_M;
    let exp_trop = -G0_MPS2 / (LAPSE_KPM * R_AIR_JPKGK);
    let (t, p) = if h <= TROPOPAUSE_M {
        let t = T0_K + LAPSE_KPM * h;
        (t, P0_PA * (t / T0_K).powf(exp_trop))
    } else {
        let p11 = P0_PA * (t_trop / T0_K).powf(exp_trop);
        (
            t_trop,
            p11 * (-G0_MPS2 * (h - TROPOPAUSE_M) / (R_AIR_JPKGK * t_trop)).exp(),
        )
    };
    Air {
        temperature_k: t,
        pressure_pa: p,
        density_kgpm3: p / (R_AIR_JPKGK * t),
        speed_of_sound_mps: (GAMMA_AIR * R_AIR_JPKGK * t).sqrt(),
    }
}

/// Pressure altitude (m) from static pressure: the inverse of `isa`, as an altimeter set to
/// 1013.25 hPa computes it. Used by the air data computer.
pub fn pressure_altitude_m(pressure_pa: f64) -> f64 {
    let t_trop = T0_K + LAPSE_KPM * TROPOPAUSE_M;
    let exp_trop = -G0_MPS2 / (LAPSE_KPM * R_AIR_JPKGK);
    // The troposphere's law first (the air data computer's case every tick); the tropopause
    // pressure is only needed above it.
    let h_trop = (T0_K / LAPSE_KPM) * ((pressure_pa / P0_PA).powf(1.0 / exp_trop) - 1.0);
    if h_trop <= TROPOPAUSE_M || h_trop.is_nan() {
        h_trop
    } else {
        let p11 = P0_PA * (t_trop / T0_K).powf(exp_trop);
        TROPOPAUSE_M - (R_AIR_JPKGK * t_trop / G0_MPS2) * (pressure_pa / p11).ln()
    }
}

/// `x^(gamma/(gamma-1))` for air: with gamma = 1.4 the exponent is 3.5, so `x^3 sqrt(x)`. The
/// isentropic total-to-static pressure ratio for `x = 1 + (gamma-1)/2 M^2`, without a `pow`
/// (the air data computer evaluates it every tick).
pub fn isentropic_pressure_ratio(x: f64) -> f64 {
    const _: () = assert!(
        GAMMA_AIR == 1.4,
        "isentropic_pressure_ratio assumes gamma = 1.4"
    );
    x * x * x * x.sqrt()
}

/// Calibrated airspeed (m/s) from impact pressure (Pa), subsonic (St Venant), as an airspeed
/// indicator calibrated to sea-level standard computes it.
pub fn cas_from_impact_pressure_mps(qc_pa: f64) -> f64 {
    let ratio = (qc_pa.max(0.0) / P0_PA + 1.0).powf((GAMMA_AIR - 1.0) / GAMMA_AIR) - 1.0;
    let a0 = (GAMMA_AIR * R_AIR_JPKGK * T0_K).sqrt();
    a0 * (2.0 / (GAMMA_AIR - 1.0) * ratio).sqrt()
}

/// Impact pressure (Pa) the pitot tube sees at a true airspeed in given air (subsonic).
pub fn impact_pressure_pa(tas_mps: f64, air: &Air) -> f64 {
    let mach = tas_mps / air.speed_of_sound_mps;
    air.pressure_pa * (isentropic_pressure_ratio(1.0 + 0.5 * (GAMMA_AIR - 1.0) * mach * mach) - 1.0)
}

/// True airspeed (m/s) that shows a calibrated airspeed (m/s) in given air (subsonic): the
/// inverse of `cas_from_impact_pressure_mps(impact_pressure_pa(tas, air))`.
pub fn tas_from_cas_mps(cas_mps: f64, air: &Air) -> f64 {
    let a0 = (GAMMA_AIR * R_AIR_JPKGK * T0_K).sqrt();
    let k = (GAMMA_AIR - 1.0) / 2.0;
    let e = GAMMA_AIR / (GAMMA_AIR - 1.0);
    let qc = P0_PA * (isentropic_pressure_ratio(1.0 + k * (cas_mps / a0).powi(2)) - 1.0);
    let mach = ((1.0 / k) * ((qc / air.pressure_pa + 1.0).powf(1.0 / e) - 1.0)).sqrt();
    mach * air.speed_of_sound_mps
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ICAO standard atmosphere table values (Doc 7488), altitude m -> (T K, p Pa, rho kg/m^3, a m/s).
    const TABLE: &[(f64, f64, f64, f64, f64)] = &[
        (0.0, 288.15, 101_325.0, 1.2250, 340.294),
        (1000.0, 281.65, 89_874.6, 1.11164, 336.434),
        (2000.0, 275.15, 79_495.2, 1.00649, 332.529),
        (5000.0, 255.65, 54_019.9, 0.736_116, 320.529),
        (11_000.0, 216.65, 22_632.1, 0.363_918, 295.070),
        (15_000.0, 216.65, 12_044.6, 0.193_674, 295.070),
        (20_000.0, 216.65, 5_474.89, 0.088_035, 295.070),
    ];

    #[test]
    fn isa_matches_the_standard_table() {
        for &(h, t, p, rho, a) in TABLE {
            let air = isa(h);
            assert!((air.temperature_k - t).abs() < 0.01, "T at {h}");
            assert!(
                (air.pressure_pa - p).abs() / p < 2e-5,
                "p at {h}: {}",
                air.pressure_pa
            );
            assert!((air.density_kgpm3 - rho).abs() / rho < 2e-5, "rho at {h}");
            assert!((air.speed_of_sound_mps - a).abs() < 0.01, "a at {h}");
        }
    }

    #[test]
    fn pressure_altitude_inverts_isa() {
        for h in [0.0, 300.0, 4500.0, 11_000.0, 14_000.0, 19_000.0] {
            assert!((pressure_altitude_m(isa(h).pressure_pa) - h).abs() < 1e-6);
        }
    }

    #[test]
    fn cas_equals_tas_at_sea_level() {
        let air = isa(0.0);
        for v in [30.0, 60.0, 120.0, 200.0] {
            let cas = cas_from_impact_pressure_mps(impact_pressure_pa(v, &air));
            assert!((cas - v).abs() < 1e-9);
        }
    }

    #[test]
    fn tas_from_cas_inverts_the_pitot() {
        for h in [0.0, 1500.0, 4500.0] {
            let air = isa(h);
            for v in [50.0, 100.0, 200.0] {
                let cas = cas_from_impact_pressure_mps(impact_pressure_pa(v, &air));
                assert!((tas_from_cas_mps(cas, &air) - v).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn non_finite_altitude_gives_finite_air() {
        let air = isa(f64::NAN);
        assert!(air.density_kgpm3.is_finite());
    }
}
