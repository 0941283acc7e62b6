//! Scenario, deterministic stepping of aircraft + wake + turbulence, and the recording and
//! replay formats (`inputs.csv`, `timeseries.csv`, `summary.json`). Pure: it formats and parses
//! text, the binary decides which files to read and write.

pub mod airdata_recovery;
pub mod engine;
pub mod ils;
pub mod inputs;
pub mod metrics;
pub mod presets;
pub mod record;
pub mod runner;
pub mod scenario;
pub mod sink;
pub mod summary;
pub mod wake_map;
pub mod wakefield;

pub use inputs::{InputError, InputSchedule};
pub use runner::{Sim, SimError};
pub use scenario::{MetricSettings, Scenario, ScenarioError, WakeEffects};
pub use sink::MotionSink;
