//! Errors of the campaign crate. Every one names where the problem is (file, line, field) and
//! what was expected, so a researcher can fix an input without reading code.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum CampaignError {
    /// A configuration file that does not parse (TOML syntax, unknown key, wrong type).
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    /// A parsed value that cannot describe a campaign.
    #[error("{origin}: `{field}` is {got}: expected {expected}")]
    Value {
        origin: String,
        field: String,
        expected: String,
        got: String,
    },
    /// A results or answers file with a bad line.
    #[error("{origin}:{line}: `{field}`: {problem}")]
    Row {
        origin: String,
        line: usize,
        field: String,
        problem: String,
    },
    /// Results that do not fit together (a missing or repeated run, another campaign).
    #[error("{0}")]
    Mismatch(String),
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Sim(#[from] sim::SimError),
    #[error(transparent)]
    RunDir(#[from] rundir::RunDirError),
    #[error(transparent)]
    Scenario(#[from] sim::ScenarioError),
    #[error(transparent)]
    Preset(#[from] sim::presets::PresetError),
    #[error("encounter of run {index}: {source}")]
    Wake {
        index: u64,
        #[source]
        source: wake::ConfigError,
    },
    #[error("figure `{figure}`: {source}")]
    Plot {
        figure: String,
        #[source]
        source: plot::PlotError,
    },
    /// Another sweep holds the directory's lock (`sweep.lock`): it is writing there now.
    #[error(
        "{path}: another sweep is writing this directory now ({holder}); wait for it to end, \
         or add --wait to start when it has (a requeued cluster task whose old copy still runs)"
    )]
    Locked { path: String, holder: String },
    /// The directory holds a sweep that has not flown every run of its shard.
    #[error(
        "{dir}: {missing} of {runs} runs of shard {shard} are missing (runs {list}): the sweep was \
         stopped or is still running; finish it with `wakesim sweep ... --resume` first"
    )]
    Incomplete {
        dir: String,
        missing: u64,
        runs: u64,
        shard: String,
        list: String,
    },
    /// The sweep was told to stop (the run limit of a test, or a cancel flag).
    #[error("stopped after {completed} runs (limit reached)")]
    Stopped { completed: u64 },
}

impl CampaignError {
    pub fn value(
        origin: &str,
        field: impl Into<String>,
        expected: impl Into<String>,
        got: impl ToString,
    ) -> Self {
        CampaignError::Value {
            origin: origin.to_string(),
            field: field.into(),
            expected: expected.into(),
            got: got.to_string(),
        }
    }

    pub fn row(
        origin: &str,
        line: usize,
        field: impl Into<String>,
        problem: impl Into<String>,
    ) -> Self {
        CampaignError::Row {
            origin: origin.to_string(),
            line,
            field: field.into(),
            problem: problem.into(),
        }
    }

    pub fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        CampaignError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}

pub type Result<T> = std::result::Result<T, CampaignError>;
