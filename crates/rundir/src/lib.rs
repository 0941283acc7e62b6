//! A run directory: the files one flight leaves, written by one writer whoever flies it
//! (`wakesim run`, `replay`, the recorder thread of `wakesim fly`, the campaign's cockpit runs
//! and its `--pilot-model` stand-in), so every run directory has the same files and the same
//! summary schema (`sim::summary::Summary`), and read back by the campaign and the tools.
//!
//! The writer only writes files: the motion packets of a run leave from the loop that steps the
//! simulation (`sim::MotionSink`), not from here.
//!
//! Files, in the order they are written: `scenario.toml` first, then one `inputs.csv` row per
//! tick, one `timeseries.csv` and `motion.csv` row (and `legs.csv` with a platform) per output
//! tick, `summary.json` last: its presence marks a complete run.

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};
use sha2::{Digest, Sha256};
use sim::Sim;
use sim::record::{self, Sample};
use sim::summary::{Extremes, Summary};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

pub const SCENARIO_FILE: &str = "scenario.toml";
pub const INPUTS_FILE: &str = "inputs.csv";
pub const TIMESERIES_FILE: &str = "timeseries.csv";
pub const MOTION_FILE: &str = "motion.csv";
pub const LEGS_FILE: &str = "legs.csv";
pub const SUMMARY_FILE: &str = "summary.json";

/// The files every complete run directory holds (`legs.csv` besides, with a platform).
pub const RUN_FILES: [&str; 5] = [
    SCENARIO_FILE,
    INPUTS_FILE,
    TIMESERIES_FILE,
    MOTION_FILE,
    SUMMARY_FILE,
];

#[derive(Debug, Error)]
pub enum RunDirError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A `summary.json` that does not read as a summary.
    #[error("{}: {source}", path.display())]
    Summary {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
}

type Result<T> = std::result::Result<T, RunDirError>;

fn io_at(path: &Path) -> impl FnOnce(std::io::Error) -> RunDirError + '_ {
    move |source| RunDirError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// One file of the run, buffered, with its path for errors.
struct Out {
    path: PathBuf,
    w: BufWriter<File>,
}

impl Out {
    fn create(dir: &Path, name: &str) -> Result<Out> {
        let path = dir.join(name);
        let f = File::create(&path).map_err(io_at(&path))?;
        Ok(Out {
            w: BufWriter::new(f),
            path,
        })
    }

    fn write(&mut self, bytes: &[u8]) -> Result<()> {
        self.w.write_all(bytes).map_err(io_at(&self.path))
    }

    fn flush(&mut self) -> Result<()> {
        self.w.flush().map_err(io_at(&self.path))
    }
}

/// What the summary needs to know of the simulation at the end of a run, and who flew it.
#[derive(Debug, Clone)]
pub struct RunInfo {
    pub scenario: String,
    pub rate_hz: f64,
    pub seed: u64,
    pub status: flight::FlightStatus,
    pub touchdown: Option<flight::Touchdown>,
    /// The encounter metrics (`encounter_h_m`, `min_core_dist_m`, `max_bank_deg`, ...) and the
    /// freeze-tick aim report, as top-level summary keys; empty without an encounter.
    pub encounter: Map<String, Value>,
    pub flown_by: Option<String>,
    pub go_around_reason: Option<String>,
}

impl RunInfo {
    pub fn of(sim: &Sim) -> RunInfo {
        let mut encounter = Map::new();
        if sim.scenario.encounter.as_ref().is_some_and(|e| e.enabled) {
            if let Ok(Value::Object(m)) = serde_json::to_value(sim.metrics) {
                encounter.extend(m);
            }
            encounter.insert(
                "aim".into(),
                serde_json::to_value(sim.aim).unwrap_or(Value::Null),
            );
        }
        RunInfo {
            scenario: sim.scenario.name.clone(),
            rate_hz: sim.scenario.sim.rate_hz,
            seed: sim.scenario.sim.seed,
            status: sim.aircraft.status.clone(),
            touchdown: sim.aircraft.touchdown,
            encounter,
            flown_by: None,
            go_around_reason: None,
        }
    }
}

/// Writes the files of a run directory as the run goes. Headless runs and the piloted mode
/// write through it, so both produce the same bytes for the same ticks.
pub struct RunWriter {
    dir: PathBuf,
    ts: Out,
    inp: Out,
    motion: Out,
    /// Stewart-platform leg lengths of each motion command, with a platform.
    hexapod: Option<(washout::Hexapod, Out)>,
    inputs_hash: Sha256,
    scenario_sha256: String,
    every: u64,
    extremes: Extremes,
    ticks: u64,
    line: String,
}

impl RunWriter {
    /// Start a run directory in `dir` (which exists): `scenario.toml` holds `scenario_text`;
    /// `timeseries.csv` gets a row every `every_ticks` ticks.
    pub fn create(dir: &Path, scenario_text: &str, every_ticks: u64) -> Result<RunWriter> {
        let sp = dir.join(SCENARIO_FILE);
        std::fs::write(&sp, scenario_text).map_err(io_at(&sp))?;
        let mut r = RunWriter {
            dir: dir.to_path_buf(),
            ts: Out::create(dir, TIMESERIES_FILE)?,
            inp: Out::create(dir, INPUTS_FILE)?,
            motion: Out::create(dir, MOTION_FILE)?,
            hexapod: None,
            inputs_hash: Sha256::new(),
            scenario_sha256: sim::summary::sha256_hex(scenario_text),
            every: every_ticks.max(1),
            extremes: Extremes::default(),
            ticks: 0,
            line: String::with_capacity(1024),
        };
        let head = sim::inputs::recorded_header();
        r.inp.write(head.as_bytes())?;
        r.inputs_hash.update(head.as_bytes());
        r.ts.write(record::header().as_bytes())?;
        r.motion.write(washout::motion_csv_header().as_bytes())?;
        r.motion.write(b"\n")?;
        Ok(r)
    }

    /// Also write `legs.csv`: the six leg lengths of every recorded motion command.
    pub fn with_hexapod(&mut self, hexapod: washout::Hexapod) -> Result<()> {
        let mut w = Out::create(&self.dir, LEGS_FILE)?;
        w.write(b"t_s,leg1_m,leg2_m,leg3_m,leg4_m,leg5_m,leg6_m,reach_scale,reach_clamped\n")?;
        self.hexapod = Some((hexapod, w));
        Ok(())
    }

    /// Ticks recorded so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Record one tick: the controls the model consumed and the sample it produced.
    pub fn record(
        &mut self,
        tick: u64,
        dt_s: f64,
        c: &flight::PilotControls,
        sample: &Sample,
    ) -> Result<()> {
        self.line.clear();
        sim::inputs::recorded_row(&mut self.line, tick, tick as f64 * dt_s, c);
        self.inp.write(self.line.as_bytes())?;
        self.inputs_hash.update(self.line.as_bytes());
        self.extremes.add(sample);
        if tick.is_multiple_of(self.every) {
            self.line.clear();
            record::row(&mut self.line, sample);
            self.ts.write(self.line.as_bytes())?;
            if let Some(m) = &sample.motion {
                self.motion
                    .write(washout::format_motion_row(m).as_bytes())?;
                self.motion.write(b"\n")?;
                if let Some((hex, w)) = self.hexapod.as_mut() {
                    let ik = hex.solve(&washout::Pose::from_output(m));
                    self.line.clear();
                    record::push_f64(&mut self.line, m.time_s);
                    for l in ik.legs_m {
                        self.line.push(',');
                        record::push_f64(&mut self.line, l);
                    }
                    self.line.push(',');
                    record::push_f64(&mut self.line, ik.scale);
                    self.line.push_str(if ik.clamped { ",1\n" } else { ",0\n" });
                    w.write(self.line.as_bytes())?;
                }
            }
        }
        self.ticks = tick + 1;
        Ok(())
    }

    pub fn flush(&mut self) -> Result<()> {
        self.ts.flush()?;
        self.inp.flush()?;
        self.motion.flush()?;
        if let Some((_, w)) = self.hexapod.as_mut() {
            w.flush()?;
        }
        Ok(())
    }

    /// Flush everything and write `summary.json`. `decided_outcome` is the end rules' verdict
    /// of a run the campaign's unmanned loop flew (None otherwise); `extra` adds keys.
    pub fn finish<O: Serialize>(
        mut self,
        info: RunInfo,
        decided_outcome: Option<O>,
        extra: Map<String, Value>,
    ) -> Result<Summary<O>> {
        self.flush()?;
        let mut summary = Summary {
            scenario: info.scenario,
            ticks: self.ticks,
            duration_s: self.ticks as f64 / info.rate_hz,
            rate_hz: info.rate_hz,
            seed: info.seed,
            outcome: sim::summary::outcome_text(&info.status),
            status: info.status,
            touchdown: info.touchdown,
            extremes: self.extremes,
            scenario_sha256: self.scenario_sha256,
            inputs_sha256: self
                .inputs_hash
                .finalize()
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect(),
            flown_by: info.flown_by,
            go_around_reason: info.go_around_reason,
            decided_outcome,
            extra,
        };
        for (k, v) in info.encounter {
            summary.extra.entry(k).or_insert(v);
        }
        let p = self.dir.join(SUMMARY_FILE);
        let text = summary.to_json().map_err(|source| RunDirError::Summary {
            path: p.clone(),
            source,
        })?;
        std::fs::write(&p, text).map_err(io_at(&p))?;
        Ok(summary)
    }
}

/// Read the `summary.json` of a run directory.
pub fn read_summary<O: DeserializeOwned>(dir: &Path) -> Result<Summary<O>> {
    let p = dir.join(SUMMARY_FILE);
    let text = std::fs::read_to_string(&p).map_err(io_at(&p))?;
    Summary::from_json(&text).map_err(|source| RunDirError::Summary { path: p, source })
}
