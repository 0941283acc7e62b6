//! `summary.json`: extremes of the key quantities, touchdown or crash, and hashes of the inputs,
//! accumulated tick by tick so a long run needs no second pass.

use crate::record::Sample;
use flight::{FlightStatus, Touchdown};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Extremes {
    pub max_abs_bank_deg: f64,
    pub max_abs_roll_rate_dps: f64,
    pub max_abs_pitch_rate_dps: f64,
    pub max_abs_yaw_rate_dps: f64,
    pub max_alpha_deg: f64,
    pub min_alpha_deg: f64,
    pub max_abs_beta_deg: f64,
    pub max_nz_g: f64,
    pub min_nz_g: f64,
    pub max_abs_ny_g: f64,
    pub min_ias_kt: f64,
    pub max_ias_kt: f64,
    pub min_h_m: f64,
    pub max_h_m: f64,
    pub max_abs_gs_dev_dots: f64,
    pub max_abs_loc_dev_dots: f64,
}

impl Default for Extremes {
    fn default() -> Self {
        Extremes {
            max_abs_bank_deg: 0.0,
            max_abs_roll_rate_dps: 0.0,
            max_abs_pitch_rate_dps: 0.0,
            max_abs_yaw_rate_dps: 0.0,
            max_alpha_deg: f64::MIN,
            min_alpha_deg: f64::MAX,
            max_abs_beta_deg: 0.0,
            max_nz_g: f64::MIN,
            min_nz_g: f64::MAX,
            max_abs_ny_g: 0.0,
            min_ias_kt: f64::MAX,
            max_ias_kt: f64::MIN,
            min_h_m: f64::MAX,
            max_h_m: f64::MIN,
            max_abs_gs_dev_dots: 0.0,
            max_abs_loc_dev_dots: 0.0,
        }
    }
}

impl Extremes {
    pub fn add(&mut self, s: &Sample) {
        let o = &s.out;
        let m = |a: &mut f64, v: f64| *a = a.max(v);
        let n = |a: &mut f64, v: f64| *a = a.min(v);
        m(&mut self.max_abs_bank_deg, o.phi_rad.to_degrees().abs());
        m(
            &mut self.max_abs_roll_rate_dps,
            o.omega_body_radps.x.to_degrees().abs(),
        );
        m(
            &mut self.max_abs_pitch_rate_dps,
            o.omega_body_radps.y.to_degrees().abs(),
        );
        m(
            &mut self.max_abs_yaw_rate_dps,
            o.omega_body_radps.z.to_degrees().abs(),
        );
        m(&mut self.max_alpha_deg, o.alpha_rad.to_degrees());
        n(&mut self.min_alpha_deg, o.alpha_rad.to_degrees());
        m(&mut self.max_abs_beta_deg, o.beta_rad.to_degrees().abs());
        m(&mut self.max_nz_g, o.nz_g);
        n(&mut self.min_nz_g, o.nz_g);
        m(&mut self.max_abs_ny_g, o.ny_g.abs());
        n(&mut self.min_ias_kt, o.ias_kt);
        m(&mut self.max_ias_kt, o.ias_kt);
        n(&mut self.min_h_m, o.h_m);
        m(&mut self.max_h_m, o.h_m);
        m(&mut self.max_abs_gs_dev_dots, s.gs_dev_dots.abs());
        m(&mut self.max_abs_loc_dev_dots, s.loc_dev_dots.abs());
    }
}

/// The whole summary of a run: one type for every writer (`wakesim run`, `replay`, `fly`, the
/// campaign's cockpit runs and its `--pilot-model` stand-in) and every reader.
///
/// `O` is the type of the verdict the campaign's end rules gave a run they decided
/// (`campaign::Outcome`; the campaign reads `Summary<Outcome>`); writers that decide none leave
/// it `None`, and a reader that does not care reads it as text. Fields added after the first
/// summaries are optional, so older summaries still read.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound(deserialize = "O: Deserialize<'de>"))]
pub struct Summary<O = String> {
    pub scenario: String,
    pub ticks: u64,
    pub duration_s: f64,
    pub rate_hz: f64,
    pub seed: u64,
    /// How the flight stood at the end, in words ("crashed: <reason>", "on the ground",
    /// "airborne at the end of the run").
    pub outcome: String,
    pub status: FlightStatus,
    pub touchdown: Option<Touchdown>,
    #[serde(default)]
    pub extremes: Extremes,
    /// SHA-256 of the resolved `scenario.toml` and of the recorded `inputs.csv`.
    #[serde(default)]
    pub scenario_sha256: String,
    #[serde(default)]
    pub inputs_sha256: String,
    /// Who flew the run ("pilot", "pilot model (headless, --pilot-model)"); absent for plain
    /// `run`, `replay` and `fly`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flown_by: Option<String>,
    /// Why the pilot model went around, if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub go_around_reason: Option<String>,
    /// The end rules' verdict, for a run the campaign's unmanned loop flew (the sweep's outcome
    /// of the same run index).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decided_outcome: Option<O>,
    /// Anything the caller adds (pacing statistics of a piloted run, wake metrics, ...).
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

impl<O> Summary<O> {
    /// The summary's text: pretty JSON with a final newline, as `summary.json` holds it.
    pub fn to_json(&self) -> Result<String, serde_json::Error>
    where
        O: Serialize,
    {
        serde_json::to_string_pretty(self).map(|s| s + "\n")
    }

    /// Read a `summary.json` text.
    pub fn from_json(text: &str) -> Result<Summary<O>, serde_json::Error>
    where
        O: serde::de::DeserializeOwned,
    {
        serde_json::from_str(text)
    }
}

/// The words of `Summary::outcome` for a status.
pub fn outcome_text(status: &FlightStatus) -> String {
    match status {
        FlightStatus::Crashed { reason, .. } => format!("crashed: {reason}"),
        FlightStatus::OnGround => "on the ground".to_string(),
        FlightStatus::Airborne => "airborne at the end of the run".to_string(),
    }
}

/// Hex SHA-256 of a text.
pub fn sha256_hex(text: &str) -> String {
    use sha2::{Digest, Sha256};
    let d = Sha256::digest(text.as_bytes());
    d.iter().map(|b| format!("{b:02x}")).collect()
}
