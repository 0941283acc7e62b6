//! Test fixture shared by the sim crate's integration tests.

use flight::AircraftData;
use sim::Scenario;

/// A scenario from its TOML text with the shipped aircraft, generators, turbulence and washout
/// files resolved (what the app does from `config/`).
pub fn resolved(text: &str) -> Scenario {
    let mut sc = Scenario::from_toml(text, "scenario").unwrap();
    let data: AircraftData =
        toml::from_str(include_str!("../../../../config/aircraft/learjet23.toml")).unwrap();
    sc.aircraft_data = Some(data);
    sc.generators =
        Some(toml::from_str(include_str!("../../../../config/wake/generators.toml")).unwrap());
    sc.turbulence_table4 =
        Some(toml::from_str(include_str!("../../../../config/turbulence/table4.toml")).unwrap());
    sc.turbulence_dryden =
        Some(toml::from_str(include_str!("../../../../config/turbulence/dryden.toml")).unwrap());
    sc.washout_data = Some(
        washout::S01Config::from_toml_str(include_str!("../../../../config/washout/s01.toml"))
            .unwrap(),
    );
    sc
}
