//! Fly one Table V encounter with the pilot model and print its time history and result.
//! `cargo run --release -p campaign --example encounter -- GAMMA PSI THETA HEIGHT_FT left|right [none|moderate|high] [vfr|ifr]`
//! e.g. `-- 139.4 15 0 300 right`.

use campaign::config::{FlightRules, parse_turbulence, parse_vortex};
use campaign::runner::{Recording, RunSetup, fly_unmanned};
use campaign::{CampaignConfig, PilotConfig, RunPlan};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| {
        a.get(i)
            .map(|s| s.parse::<f64>())
            .transpose()
            .map(|v| v.unwrap_or(d))
    };
    let (gamma, psi, theta, h_ft) = (num(0, 139.4)?, num(1, 15.0)?, num(2, 0.0)?, num(3, 300.0)?);
    let side =
        parse_vortex(a.get(4).map(String::as_str).unwrap_or("right")).ok_or("left or right")?;
    let turb = parse_turbulence(a.get(5).map(String::as_str).unwrap_or("none"))
        .ok_or("none|moderate|high")?;
    let rules =
        FlightRules::parse(a.get(6).map(String::as_str).unwrap_or("vfr")).ok_or("vfr|ifr")?;
    let mut sc = sim::Scenario::from_toml(
        include_str!("../../../config/scenarios/approach.toml"),
        "approach.toml",
    )?;
    sc.aircraft_data = Some(toml::from_str(include_str!(
        "../../../config/aircraft/learjet23.toml"
    ))?);
    let c = CampaignConfig::from_toml(
        include_str!("../../../config/campaigns/table5.toml"),
        "table5.toml",
    )?;
    let p = PilotConfig::from_toml(
        include_str!("../../../config/pilot/default.toml"),
        "default.toml",
    )?;
    let t4 = toml::from_str(include_str!("../../../config/turbulence/table4.toml"))?;
    let setup = RunSetup::new(c, sc, p, Some(t4))?;
    let plan = RunPlan {
        index: 0,
        seed: 7,
        encounter: Some(campaign::matrix::Encounter {
            gamma0_m2ps: gamma,
            psi_wv_deg: psi,
            theta_wv_deg: theta,
            vortex: side,
        }),
        nominal_height_ft: h_ft,
        turbulence: turb,
        rules,
        replicate: 0,
        lead_time_s: 12.0,
    };
    let mut rec = Recording::new(20);
    let t0 = std::time::Instant::now();
    let r = fly_unmanned(&setup, &plan, Some(&mut rec))?;
    let wall = t0.elapsed();
    let mut lines = rec.timeseries_csv.lines();
    let names: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| names.iter().position(|x| *x == n).unwrap_or(0);
    let (ct, ch, cphi, cp, ccore, cl, cgs, cloc, cail, cth) = (
        col("t_s"),
        col("h_m"),
        col("phi_rad"),
        col("p_radps"),
        col("core_dist_m"),
        col("wake_l_n_m"),
        col("gs_dev_dots"),
        col("loc_dev_dots"),
        col("aileron_rad"),
        col("theta_rad"),
    );
    for l in lines {
        let f: Vec<f64> = l
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        println!(
            "t {:6.2} h {:6.1} core {:6.1} L {:9.0} phi {:+7.2} p {:+7.2} theta {:+6.2} ail {:+6.2} gs {:+.2} loc {:+.2}",
            f[ct],
            f[ch],
            f[ccore],
            f[cl],
            f[cphi].to_degrees(),
            f[cp].to_degrees(),
            f[cth].to_degrees(),
            f[cail].to_degrees(),
            f[cgs],
            f[cloc]
        );
    }
    println!(
        "{:#?}\ngo-around: {:?}\nwall {:?}",
        r, rec.go_around_reason, wall
    );
    Ok(())
}
