//! The default configuration files, embedded so the binary runs from any directory with no files,
//! and loading of user files with errors that name the file.

use anyhow::{Context, Result, bail};
use sim::Scenario;
use std::path::{Path, PathBuf};

pub use sim::presets::{APPROACH_TOML, GENERIC_HEXAPOD_TOML, S01_TOML, SCENARIOS, TABLE4_TOML};
pub const FLIGHT_DIRECTOR_TOML: &str = include_str!("../../../config/cockpit/flight_director.toml");
/// How `motion-listen` follows a stream (embedded `config/motion/receiver.toml`).
pub const RECEIVER_TOML: &str = include_str!("../../../config/motion/receiver.toml");

/// The ADI's flight-director gains and limits (embedded `config/cockpit/flight_director.toml`).
pub fn flight_director() -> Result<cockpit::FlightDirectorConfig> {
    let origin = "embedded config/cockpit/flight_director.toml";
    let cfg: cockpit::FlightDirectorConfig =
        toml::from_str(FLIGHT_DIRECTOR_TOML).context(origin)?;
    cfg.validate().context(origin)?;
    Ok(cfg)
}

pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

/// Load a scenario (the embedded default when `path` is None) and resolve its aircraft inline.
pub fn load_scenario(path: Option<&Path>) -> Result<Scenario> {
    // An embedded name wins unless a file of that name exists (a run directory named after its
    // scenario, as `--out seed000-trailing` makes, must not shadow the scenario).
    let embedded = path.and_then(|p| {
        let name = p.to_str()?;
        SCENARIOS.iter().find(|(n, _)| *n == name && !p.is_file())
    });
    let (text, origin, dir) = match (path, embedded) {
        (_, Some((name, text))) => (
            text.to_string(),
            format!("embedded config/scenarios/{name}.toml"),
            None,
        ),
        (Some(p), None) => (
            read_text(p)?,
            p.display().to_string(),
            p.parent().map(Path::to_path_buf),
        ),
        (None, _) => (
            APPROACH_TOML.to_string(),
            "embedded config/scenarios/approach.toml".to_string(),
            None,
        ),
    };
    let mut sc = Scenario::from_toml(&text, &origin)?;
    resolve_aircraft(&mut sc, dir.as_deref())?;
    resolve_data(&mut sc)?;
    sc.validate().with_context(|| format!("in {origin}"))?;
    Ok(sc)
}

/// Fill in the embedded data a scenario needs (generator presets, turbulence tables, washout),
/// so the resolved scenario replays with no other file.
pub fn resolve_data(sc: &mut Scenario) -> Result<()> {
    Ok(sim::presets::resolve_data(sc)?)
}

fn resolve_aircraft(sc: &mut Scenario, dir: Option<&Path>) -> Result<()> {
    if sc.aircraft_data.is_some() {
        return Ok(());
    }
    let (text, origin) = if let Some(t) = sim::presets::aircraft_toml(&sc.aircraft) {
        (
            t.to_string(),
            format!("embedded config/aircraft/{}.toml", sc.aircraft),
        )
    } else if sc.aircraft.ends_with(".toml") {
        let p = dir
            .map(|d| d.join(&sc.aircraft))
            .unwrap_or_else(|| PathBuf::from(&sc.aircraft));
        (read_text(&p)?, p.display().to_string())
    } else {
        bail!(
            "scenario `{}`: unknown aircraft `{}`: expected `learjet23` or a path to an aircraft .toml file",
            sc.name,
            sc.aircraft
        );
    };
    let data: flight::AircraftData = toml::from_str(&text).with_context(|| origin.to_string())?;
    data.validate().with_context(|| format!("in {origin}"))?;
    sc.aircraft_data = Some(data);
    Ok(())
}
