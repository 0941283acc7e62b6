//! The PyO3 layer: converts between Python and the core, nothing else. Input errors become
//! `ValueError`, file system errors `OSError`, both with the Rust message.

use crate::{Error, Overrides, ResultColumn, Session, SweepArgs};
use numpy::IntoPyArray;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use std::path::PathBuf;

fn to_py(e: Error) -> PyErr {
    if e.is_io() {
        PyOSError::new_err(e.to_string())
    } else {
        PyValueError::new_err(e.to_string())
    }
}

fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        serde_json::Value::Null => py.None().into_bound(py),
        serde_json::Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        serde_json::Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if !n.is_f64() => i.into_pyobject(py)?.into_any(),
            (_, Some(f)) => f.into_pyobject(py)?.into_any(),
            _ => n.to_string().into_pyobject(py)?.into_any(),
        },
        serde_json::Value::String(s) => s.into_pyobject(py)?.into_any(),
        serde_json::Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            pyo3::types::PyList::new(py, items)?.into_any()
        }
        serde_json::Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

fn pairs<'py, V: IntoPyObject<'py> + Copy>(
    py: Python<'py>,
    v: &[(&str, V)],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, x) in v {
        d.set_item(*k, *x)?;
    }
    Ok(d)
}

/// One simulation in this process: `Sim(scenario="approach", seed=None)`.
#[pyclass(name = "Sim", module = "wakesim", unsendable, subclass)]
struct PySim {
    inner: Session,
}

#[pymethods]
impl PySim {
    #[new]
    #[pyo3(signature = (scenario = "approach", seed = None, duration_s = None, rate_hz = None, out_rate_hz = None))]
    fn new(
        scenario: &str,
        seed: Option<u64>,
        duration_s: Option<f64>,
        rate_hz: Option<f64>,
        out_rate_hz: Option<f64>,
    ) -> PyResult<Self> {
        let sc = crate::load_scenario(scenario).map_err(to_py)?;
        let o = Overrides {
            seed,
            duration_s,
            rate_hz,
            out_rate_hz,
        };
        let prepared = crate::prepare_scenario(sc, &o).map_err(to_py)?;
        Ok(PySim {
            inner: Session::new(prepared).map_err(to_py)?,
        })
    }

    /// The trim solution of the initial condition (as `wakesim trim --json`), with its controls.
    fn trim<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t = &self.inner.sim.trim;
        let mut v = serde_json::to_value(t).map_err(|e| PyValueError::new_err(e.to_string()))?;
        v["controls"] =
            serde_json::to_value(t.controls).map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    /// Back to the trimmed initial condition; controls at trim, time series emptied.
    fn reset(&mut self) -> PyResult<()> {
        self.inner.reset().map_err(to_py)
    }

    /// Step `n` ticks under the current controls (stops after a crash); returns the ticks stepped.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<u64> {
        // Many ticks without the GIL: other Python threads run while this one steps.
        let inner = &mut self.inner;
        py.detach(|| inner.step(n)).map_err(to_py)
    }

    /// Step to the end of the scenario's duration (as `wakesim run` without `--duration-s`);
    /// returns the ticks stepped.
    fn run(&mut self, py: Python<'_>) -> PyResult<u64> {
        let left = self
            .inner
            .duration_ticks()
            .saturating_sub(self.inner.sim.aircraft.tick);
        let inner = &mut self.inner;
        py.detach(|| inner.step(left)).map_err(to_py)
    }

    /// Write this run to the directory `out` with `wakesim run`'s writer (before the first tick).
    fn record(&mut self, out: PathBuf) -> PyResult<()> {
        self.inner.record(&out).map_err(to_py)
    }

    /// End the recording: `summary.json` is written; returns it as a dict.
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.inner.finish().map_err(to_py)?;
        let v: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    /// The ticks of the scenario's duration (the run length of `run()`).
    #[getter]
    fn duration_ticks(&self) -> u64 {
        self.inner.duration_ticks()
    }

    /// Set cockpit controls by name (the fields of `controls`); the others keep their values.
    #[pyo3(signature = (**kwargs))]
    fn set_controls(&mut self, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let mut values = Vec::new();
        if let Some(k) = kwargs {
            for (key, val) in k.iter() {
                let key: String = key.extract()?;
                let v = if val.is_instance_of::<PyBool>() {
                    serde_json::Value::Bool(val.extract()?)
                } else {
                    let f: f64 = val.extract().map_err(|_| {
                        PyValueError::new_err(format!("set_controls: `{key}`: expected a number"))
                    })?;
                    serde_json::Number::from_f64(f)
                        .map(serde_json::Value::Number)
                        .ok_or_else(|| {
                            PyValueError::new_err(format!(
                                "set_controls: `{key}` is {f}: expected a finite number"
                            ))
                        })?
                };
                values.push((key, v));
            }
        }
        self.inner.set_controls(&values).map_err(to_py)
    }

    /// The controls now, by name.
    #[getter]
    fn controls<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(self.inner.controls)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    #[getter]
    fn dt_s(&self) -> f64 {
        self.inner.sim.dt_s()
    }

    #[getter]
    fn tick(&self) -> u64 {
        self.inner.sim.aircraft.tick
    }

    #[getter]
    fn crashed(&self) -> bool {
        self.inner.sim.aircraft.is_crashed()
    }

    /// The aircraft's state now, SI, unit-suffixed names.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        pairs(py, &crate::state(&self.inner.sim))
    }

    /// The last tick's `timeseries.csv` row by column name (None before the first step).
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner
            .last
            .as_ref()
            .map(|s| pairs(py, &crate::sample_row(s)))
            .transpose()
    }

    /// The wake's loads on the last tick (None before the first step).
    #[getter]
    fn wake_loads<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner
            .last
            .as_ref()
            .map(|s| pairs(py, &crate::wake_loads(s)))
            .transpose()
    }

    /// The motion washout's output on the last tick, `motion.csv` names (None without one).
    #[getter]
    fn washout<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner
            .last
            .as_ref()
            .and_then(crate::washout)
            .map(|w| pairs(py, &w))
            .transpose()
    }

    /// The recorded time series: `timeseries.csv`'s columns as NumPy float64 arrays.
    fn time_series<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, v) in self.inner.time_series() {
            d.set_item(name, v.to_vec().into_pyarray(py))?;
        }
        Ok(d)
    }
}

/// Run (or resume) a sweep into `out`, as `wakesim sweep CAMPAIGN --out OUT` does.
// The arguments are the Python keywords, one per `wakesim sweep` option.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (campaign, out, jobs = None, shard = None, limit = None, resume = false, wait = false, parquet = false))]
fn sweep<'py>(
    py: Python<'py>,
    campaign: &str,
    out: PathBuf,
    jobs: Option<usize>,
    shard: Option<String>,
    limit: Option<u64>,
    resume: bool,
    wait: bool,
    parquet: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let args = SweepArgs {
        jobs,
        shard,
        limit,
        resume,
        wait,
        parquet,
    };
    // The GIL is released while the workers fly: other Python threads (a progress display, a
    // second sweep) run meanwhile; the sweep touches no Python object.
    let r = py
        .detach(|| crate::run_sweep(campaign, &out, &args))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("shard_runs", r.shard_runs)?;
    d.set_item("already_done", r.already_done)?;
    d.set_item("flown", r.flown)?;
    d.set_item("dropped_partial_line", r.dropped_partial_line)?;
    d.set_item("complete", r.complete)?;
    Ok(d)
}

/// `DIR/results.csv` by column (numbers as float64 arrays, empty fields NaN; text as lists).
#[pyfunction]
fn read_results<'py>(py: Python<'py>, dir: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let cols = crate::read_results(&dir).map_err(to_py)?;
    let d = PyDict::new(py);
    for (name, c) in cols {
        match c {
            ResultColumn::Numbers(v) => d.set_item(name, v.into_pyarray(py))?,
            ResultColumn::Text(v) => d.set_item(name, v)?,
        }
    }
    Ok(d)
}

/// Embedded scenario names.
#[pyfunction]
fn scenarios() -> Vec<&'static str> {
    crate::scenario_names()
}

#[pymodule]
fn _wakesim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySim>()?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(read_results, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    Ok(())
}
