//! `campaign fly`: a campaign flown run by run, each followed by the questionnaire, stopping and
//! resuming where it left off. The session directory holds the campaign's inputs (as a sweep
//! does), `progress.json` (the runs answered, in order) and `runs/run-NNNNN/` per run: the run
//! directory the flyer wrote (`scenario.toml`, `inputs.csv`, `timeseries.csv`, `summary.json`),
//! then `answers.json` and `result.json` (conditions, metrics, outcome, the pilot's hazard).
//!
//! A run directory that exists but has no answers was flown and not yet rated (the session was
//! stopped during the questionnaire): resuming asks the questions again without flying it again,
//! since a pilot who has seen an encounter cannot fly it blind a second time.

use crate::error::{CampaignError, Result};
use crate::hazard::{HazardClass, Outcome};
use crate::matrix::RunPlan;
use crate::metrics::{Metrics, metrics_from_timeseries};
use crate::questionnaire::{Answers, ContinueOrAbort};
use crate::runner::{RunResult, RunSetup, crash_outcome};
use crate::sweep::{CAMPAIGN_FILE, PILOT_FILE, SCENARIO_FILE};
use flight::FlightStatus;
use serde::{Deserialize, Serialize};
use sim::summary::{Summary, sha256_hex};
use std::path::{Path, PathBuf};

pub const PROGRESS_FILE: &str = "progress.json";
pub const RUNS_DIR: &str = "runs";
pub const ANSWERS_FILE: &str = "answers.json";
pub const RESULT_FILE: &str = "result.json";

/// `progress.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Progress {
    pub campaign: String,
    pub campaign_sha256: String,
    pub scenario_sha256: String,
    pub pilot: String,
    pub runs: u64,
    /// Runs answered, in the order flown.
    pub completed: Vec<u64>,
}

/// A run flown and done: `result.json`. `answers` is None for a run the pilot model flew (it
/// answers nothing: its hazard class comes from the campaign's criteria, as in a sweep).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RatedRun {
    pub result: RunResult,
    #[serde(default)]
    pub answers: Option<Answers>,
}

impl RatedRun {
    /// A pilot's rating (flown in the cockpit and answered by the pilot): only these count
    /// in fits and counts of ratings. Scripted answers and pilot-model runs do not.
    pub fn is_pilot_rating(&self) -> bool {
        self.answers.as_ref().is_some_and(Answers::is_pilot_rating)
    }
}

/// Where a run of the session stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunState {
    /// Not flown yet.
    ToFly,
    /// Flown, questionnaire not answered.
    ToRate,
}

pub struct FlySession<'a> {
    pub dir: PathBuf,
    pub setup: &'a RunSetup,
    pub progress: Progress,
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| CampaignError::io(path, e))
}

fn write_atomic(path: &Path, text: &str) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(|e| CampaignError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| CampaignError::io(path, e))
}

fn json<T: Serialize>(v: &T) -> Result<String> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| CampaignError::Mismatch(e.to_string()))
}

impl<'a> FlySession<'a> {
    /// Open `dir` for `pilot`: a new session, or the one there (same campaign, scenario, pilot).
    pub fn open(
        dir: &Path,
        setup: &'a RunSetup,
        campaign_text: &str,
        pilot_model_text: &str,
        pilot: &str,
    ) -> Result<FlySession<'a>> {
        if pilot.trim().is_empty() || pilot.contains(['/', '\\']) {
            return Err(CampaignError::value(
                "--pilot",
                "pilot",
                "a pilot name (no slashes)",
                pilot,
            ));
        }
        let scenario_text = setup.base.to_toml();
        let fresh = Progress {
            campaign: setup.campaign.name.clone(),
            campaign_sha256: sha256_hex(campaign_text),
            scenario_sha256: sha256_hex(&scenario_text),
            pilot: pilot.to_string(),
            runs: setup.plans.len() as u64,
            completed: Vec::new(),
        };
        let ppath = dir.join(PROGRESS_FILE);
        let progress = if ppath.exists() {
            let p: Progress =
                serde_json::from_str(&read(&ppath)?).map_err(|e| CampaignError::Parse {
                    origin: ppath.display().to_string(),
                    message: e.to_string(),
                })?;
            let same = (
                p.campaign_sha256.as_str(),
                p.scenario_sha256.as_str(),
                p.pilot.as_str(),
                p.runs,
            ) == (
                fresh.campaign_sha256.as_str(),
                fresh.scenario_sha256.as_str(),
                fresh.pilot.as_str(),
                fresh.runs,
            );
            if !same {
                return Err(CampaignError::Mismatch(format!(
                    "{}: a session of pilot `{}` on campaign `{}` with other files: resume it with the same campaign and --pilot, or choose another --out",
                    ppath.display(),
                    p.pilot,
                    p.campaign
                )));
            }
            for &i in &p.completed {
                if i >= p.runs {
                    return Err(CampaignError::row(
                        &ppath.display().to_string(),
                        1,
                        "completed",
                        format!("run {i} is not in the campaign"),
                    ));
                }
            }
            p
        } else {
            if dir.exists()
                && std::fs::read_dir(dir)
                    .map(|mut d| d.next().is_some())
                    .unwrap_or(false)
            {
                return Err(CampaignError::Mismatch(format!(
                    "{} exists and holds no campaign session: choose another --out",
                    dir.display()
                )));
            }
            std::fs::create_dir_all(dir.join(RUNS_DIR)).map_err(|e| CampaignError::io(dir, e))?;
            std::fs::write(dir.join(CAMPAIGN_FILE), campaign_text)
                .map_err(|e| CampaignError::io(dir, e))?;
            std::fs::write(dir.join(PILOT_FILE), pilot_model_text)
                .map_err(|e| CampaignError::io(dir, e))?;
            std::fs::write(dir.join(SCENARIO_FILE), &scenario_text)
                .map_err(|e| CampaignError::io(dir, e))?;
            write_atomic(&ppath, &json(&fresh)?)?;
            fresh
        };
        Ok(FlySession {
            dir: dir.to_path_buf(),
            setup,
            progress,
        })
    }

    /// The next run to fly or rate, in the campaign's order.
    pub fn next(&self) -> Option<(RunPlan, RunState)> {
        let plan = self
            .setup
            .plans
            .iter()
            .find(|p| !self.progress.completed.contains(&p.index))?;
        let d = self.run_dir(plan.index);
        let state = if d.join("summary.json").exists() {
            RunState::ToRate
        } else {
            RunState::ToFly
        };
        Some((*plan, state))
    }

    pub fn run_dir(&self, index: u64) -> PathBuf {
        self.dir.join(RUNS_DIR).join(format!("run-{index:05}"))
    }

    /// Make room for flying a run: a leftover directory without a summary (a flight cut off) is
    /// removed.
    pub fn prepare_run_dir(&self, index: u64) -> Result<PathBuf> {
        let d = self.run_dir(index);
        if d.exists() && !d.join("summary.json").exists() {
            std::fs::remove_dir_all(&d).map_err(|e| CampaignError::io(&d, e))?;
        }
        Ok(d)
    }

    /// Store the answers of a flown run: metrics from its recording, outcome from its summary
    /// and the answers, hazard from question 3. Then mark the run done.
    pub fn complete(&mut self, plan: &RunPlan, answers: &Answers) -> Result<RatedRun> {
        let (d, metrics, summary) = self.recorded(plan)?;
        // The pilot model's stand-in records the outcome its end rules decided (the sweep's);
        // its summaries written before the one run writer carried it as `outcome`.
        let outcome = summary
            .decided_outcome
            .or_else(|| Outcome::parse(&summary.outcome))
            .unwrap_or_else(|| outcome_of(&summary, answers));
        let hazard = match plan.encounter {
            Some(_) if !metrics.vortex_met => HazardClass::VortexNotMet,
            None if !answers.hazardous => HazardClass::NoEncounter,
            _ if answers.hazardous => HazardClass::Hazardous,
            _ => HazardClass::Nonhazardous,
        };
        let duration_s = summary.duration_s;
        let rated = RatedRun {
            result: RunResult {
                plan: *plan,
                metrics,
                outcome,
                hazard,
                duration_s,
            },
            answers: Some(answers.clone()),
        };
        write_atomic(&d.join(ANSWERS_FILE), &json(answers)?)?;
        self.store(rated)
    }

    /// Store a run the pilot model flew, unrated: no answers, its outcome the end rules'
    /// verdict in its summary, its hazard class from the campaign's criteria (the sweep's class
    /// of the same run index). Then mark the run done.
    pub fn complete_unrated(&mut self, plan: &RunPlan) -> Result<RatedRun> {
        let (d, metrics, summary) = self.recorded(plan)?;
        let outcome = summary.decided_outcome.ok_or_else(|| {
            CampaignError::Mismatch(format!(
                "{}: no decided_outcome: not a run the pilot model flew",
                d.join("summary.json").display()
            ))
        })?;
        let hazard = match plan.encounter {
            None => HazardClass::NoEncounter,
            Some(_) if metrics.max_bank_deg.is_none() => HazardClass::VortexNotMet,
            Some(_) => self.setup.boundary.classify(outcome, &metrics),
        };
        let rated = RatedRun {
            result: RunResult {
                plan: *plan,
                metrics,
                outcome,
                hazard,
                duration_s: summary.duration_s,
            },
            answers: None,
        };
        self.store(rated)
    }

    /// A flown run's directory, its metrics replayed from its recording, and its summary.
    fn recorded(&self, plan: &RunPlan) -> Result<(PathBuf, Metrics, Summary<Outcome>)> {
        let d = self.run_dir(plan.index);
        let sp = d.join("scenario.toml");
        let scenario = sim::Scenario::from_toml(&read(&sp)?, &sp.display().to_string())?;
        let tp = d.join("timeseries.csv");
        let metrics = metrics_from_timeseries(&scenario, &read(&tp)?, &tp.display().to_string())?;
        let summary: Summary<Outcome> = rundir::read_summary(&d)?;
        Ok((d, metrics, summary))
    }

    fn store(&mut self, rated: RatedRun) -> Result<RatedRun> {
        let d = self.run_dir(rated.result.plan.index);
        write_atomic(&d.join(RESULT_FILE), &json(&rated)?)?;
        self.progress.completed.push(rated.result.plan.index);
        write_atomic(&self.dir.join(PROGRESS_FILE), &json(&self.progress)?)?;
        Ok(rated)
    }
}

/// Outcome of a flown run from its summary and the pilot's answer to question 2.
pub fn outcome_of<O>(summary: &Summary<O>, answers: &Answers) -> Outcome {
    if let FlightStatus::Crashed { reason, .. } = &summary.status {
        return crash_outcome(reason);
    }
    if summary.touchdown.is_some() {
        return Outcome::Landed;
    }
    match answers.continue_or_abort {
        ContinueOrAbort::Aborted => Outcome::GoAround,
        ContinueOrAbort::Continued => Outcome::Continued,
    }
}

/// The done runs of a session directory (rated, answered by script, or flown by the pilot
/// model: `RatedRun::is_pilot_rating` tells).
pub fn rated_runs(dir: &Path) -> Result<Vec<RatedRun>> {
    let runs = dir.join(RUNS_DIR);
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&runs)
        .map_err(|e| CampaignError::io(&runs, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join(RESULT_FILE).exists())
        .collect();
    entries.sort();
    let mut out = Vec::with_capacity(entries.len());
    for d in entries {
        let p = d.join(RESULT_FILE);
        let r: RatedRun = serde_json::from_str(&read(&p)?).map_err(|e| CampaignError::Parse {
            origin: p.display().to_string(),
            message: e.to_string(),
        })?;
        out.push(r);
    }
    Ok(out)
}
