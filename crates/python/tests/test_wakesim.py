"""The Python API against the command line: same inputs, same bits (and the same bytes where
both write files through the same Rust writers)."""

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import wakesim

RUN_FILES = ["scenario.toml", "inputs.csv", "timeseries.csv", "motion.csv", "summary.json"]


def run_cli(bin_, *args):
    p = subprocess.run([bin_, *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    # Empty cells (a quantity that does not apply, such as core_dist_m without a wake) are NaN.
    data = np.genfromtxt(path, delimiter=",", skip_header=1, ndmin=2)
    return header, data


def assert_same_bits(a, b, name):
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    assert a.shape == b.shape, name
    nan = np.isnan(a)
    assert np.array_equal(nan, np.isnan(b)), name
    assert np.array_equal(a[~nan].view(np.uint64), b[~nan].view(np.uint64)), name


@pytest.mark.parametrize("scenario,seed,duration_s", [
    ("approach", 7, 2.0),
    ("table5-g1500-r15-300ft", 11, 3.0),
])
def test_time_series_and_run_files_equal_wakesim_run(tmp_path, wakesim_bin, scenario, seed,
                                                     duration_s):
    cli = tmp_path / "cli"
    run_cli(wakesim_bin, "run", "--scenario", scenario, "--seed", str(seed),
            "--duration-s", str(duration_s), "--out", str(cli))
    header, data = read_csv(cli / "timeseries.csv")

    sim = wakesim.Sim(scenario, seed=seed, duration_s=duration_s)
    py = tmp_path / "py"
    sim.record(str(py))
    assert sim.run() == round(duration_s / sim.dt_s) == sim.duration_ticks
    summary = sim.finish()
    # The arrays hold the very bits the CSV text parses back to.
    ts = sim.time_series()
    assert list(ts) == header
    for j, name in enumerate(header):
        assert_same_bits(ts[name], data[:, j], name)
    # And the recording is the command line's, byte for byte, summary included.
    for f in RUN_FILES:
        assert (py / f).read_bytes() == (cli / f).read_bytes(), f
    assert summary == json.loads((cli / "summary.json").read_text())


def test_a_python_controlled_recording_replays_on_the_command_line(tmp_path, wakesim_bin):
    """Controls set from Python land in inputs.csv; `wakesim replay` flies them to the same bytes."""
    sim = wakesim.Sim("approach", duration_s=3.0)
    sim.record(str(tmp_path / "py"))
    for k in range(sim.duration_ticks):
        sim.set_controls(wheel=0.3 * math.sin(k * sim.dt_s), column=-0.05)
        sim.step()
    sim.finish()
    run_cli(wakesim_bin, "replay", str(tmp_path / "py"), "--out", str(tmp_path / "replay"))
    for f in RUN_FILES:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "replay" / f).read_bytes(), f


def test_bad_input_raises_with_a_clear_message(tmp_path):
    with pytest.raises(ValueError, match="no-such-scenario.*approach"):
        wakesim.Sim("no-such-scenario")
    bad = tmp_path / "bad.toml"
    bad.write_text("this is = = not toml\n")
    with pytest.raises(ValueError, match="bad.toml"):
        wakesim.Sim(str(bad))
    with pytest.raises(TypeError):
        wakesim.Sim(3)
    with pytest.raises(ValueError, match="duration_s"):
        wakesim.Sim("approach", duration_s=-1.0)
    sim = wakesim.Sim("approach")
    with pytest.raises(ValueError, match="unknown control `stick`.*wheel"):
        sim.set_controls(stick=1.0)
    with pytest.raises(ValueError, match="wheel.*expected a number"):
        sim.set_controls(wheel="left")
    with pytest.raises(ValueError, match="gear_down"):
        sim.set_controls(gear_down=1.0)
    with pytest.raises(ValueError, match="finite"):
        sim.set_controls(wheel=float("nan"))
    assert sim.controls["wheel"] == sim.trim()["controls"]["wheel"], "a refused set changes nothing"
    with pytest.raises(ValueError, match="no recording"):
        sim.finish()
    sim.step()
    with pytest.raises(ValueError, match="before the first tick"):
        sim.record(str(tmp_path / "late"))
    with pytest.raises(ValueError, match="table5"):
        wakesim.sweep("no-such-campaign", out=str(tmp_path / "x"))
    camp = tmp_path / "camp.toml"
    camp.write_text("scenario = 1\n")
    with pytest.raises(ValueError, match="camp.toml"):
        wakesim.sweep(str(camp), out=str(tmp_path / "y"))
    with pytest.raises(ValueError, match="shard"):
        wakesim.sweep("table5", out=str(tmp_path / "z"), shard="9/4")
    with pytest.raises(OSError):
        wakesim.read_results(str(tmp_path / "nothing-here"))


def test_trim_reset_state_and_readers():
    sim = wakesim.Sim("table5-g1500-r15-300ft", seed=3)
    t = sim.trim()
    assert t["residual"] < 1e-3 and 0.0 < t["throttle"] <= 1.0
    assert sim.controls == t["controls"]
    assert sim.outputs is None and sim.wake_loads is None and sim.washout is None
    sim.step(50)
    s = sim.state
    assert s["tick"] == 50 and math.isclose(s["t_s"], 50 * sim.dt_s)
    assert s["h_m"] > 50.0
    assert set(sim.wake_loads) >= {"wake_l_n_m", "wake_cl", "core_dist_m"}
    assert sim.outputs["tick"] == 49.0, "the row of the last tick stepped"
    w = sim.washout
    assert w is not None and w["t_s"] == sim.outputs["t_s"]
    first = sim.time_series()["phi_rad"].copy()
    sim.reset()
    assert sim.state["tick"] == 0 and len(sim.time_series()["t_s"]) == 0
    sim.step(50)
    assert_same_bits(sim.time_series()["phi_rad"], first, "phi_rad after reset")
    df = sim.to_pandas()
    assert list(df.columns) == list(sim.time_series()) and len(df) == 50
    assert_same_bits(df["phi_rad"].to_numpy(), first, "phi_rad in the DataFrame")


def test_sweep_results_equal_wakesim_sweep(tmp_path, wakesim_bin):
    # A full shard is the same whatever the job count; which runs a `limit` stops after depends
    # on the workers' order, so that one runs on one worker on both sides.
    for name, args, kw in [
        ("shard", ["--jobs", "2", "--shard", "0/120"], {"jobs": 1, "shard": "0/120"}),
        ("limit", ["--jobs", "1", "--limit", "3"], {"jobs": 1, "limit": 3}),
    ]:
        cli = tmp_path / f"cli-{name}"
        py = tmp_path / f"py-{name}"
        run_cli(wakesim_bin, "sweep", "table5", "--out", str(cli), *args)
        r = wakesim.sweep("table5", out=str(py), **kw)
        assert r["flown"] > 0
        assert (py / "results.csv").read_bytes() == (cli / "results.csv").read_bytes(), name
        cols = wakesim.read_results(str(py))
        assert len(cols["index"]) == r["flown"]
    assert r["complete"] is False, "a limited sweep is not complete"
    cols = wakesim.read_results(str(tmp_path / "py-shard"))
    assert all(i % 120 == 0 for i in cols["index"])


def test_a_sweep_and_a_run_let_other_python_threads_run():
    """The GIL is released while Rust flies: a Python thread counting meanwhile makes progress
    (with the GIL held it could not run at all until the call returned)."""
    import tempfile
    import threading
    import time

    count = 0
    stop = threading.Event()

    def counter():
        nonlocal count
        while not stop.is_set():
            count += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        with tempfile.TemporaryDirectory() as d:
            before, t0 = count, time.perf_counter()
            wakesim.sweep("table5", out=d + "/s", jobs=1, shard="0/120")
            during_sweep, sweep_s = count - before, time.perf_counter() - t0
        sim = wakesim.Sim("approach", duration_s=20.0)
        before = count
        sim.run()
        during_run = count - before
    finally:
        stop.set()
        t.join()
    assert during_sweep > 10_000, (during_sweep, sweep_s)
    assert during_run > 10_000, during_run


def test_parquet_files_read_in_pandas_and_pyarrow_equal_the_csv_files(tmp_path, wakesim_bin):
    """`--parquet` output as a data tool sees it: pandas (pyarrow) reads the same numbers as the
    CSV files, empty cells as nulls, and every column's unit is in the schema."""
    import pandas as pd
    import pyarrow.parquet as pq

    run = tmp_path / "run"
    run_cli(wakesim_bin, "run", "--scenario", "approach", "--duration-s", "1", "--parquet",
            "--out", str(run))
    header, data = read_csv(run / "timeseries.csv")
    df = pd.read_parquet(run / "timeseries.parquet")
    assert list(df.columns) == header
    for j, name in enumerate(header):
        assert_same_bits(df[name].to_numpy(dtype=np.float64, na_value=np.nan), data[:, j], name)
    assert df["core_dist_m"].isna().all(), "no wake: the distance to a core does not apply"
    schema = pq.read_schema(run / "timeseries.parquet")
    assert schema.field("p_radps").metadata == {b"unit": b"rad/s"}
    assert schema.field("wake_l_n_m").metadata == {b"unit": b"N.m"}
    assert json.loads(schema.metadata[b"wakesim"])["kind"] == "wakesim timeseries"

    sweep = tmp_path / "sweep"
    run_cli(wakesim_bin, "sweep", "table5", "--shard", "0/120", "--parquet", "--out", str(sweep))
    runs = pd.read_parquet(sweep / "results.parquet")
    csv = pd.read_csv(sweep / "results.csv", dtype={"crc32": str})
    assert list(runs.columns) == list(csv.columns)
    assert list(runs["index"]) == list(csv["index"])
    assert list(runs["hazard"]) == list(csv["hazard"])
    assert_same_bits(runs["max_bank_deg"].to_numpy(dtype=np.float64, na_value=np.nan),
                     csv["max_bank_deg"].to_numpy(dtype=np.float64), "max_bank_deg")
    schema = pq.read_schema(sweep / "results.parquet")
    assert schema.field("gamma0_m2ps").metadata == {b"unit": b"m^2/s"}
    assert schema.field("index").type == "uint64"


def docs_example():
    """The Python block under "## Example" in docs/python.md."""
    text = (Path(__file__).resolve().parents[3] / "docs" / "python.md").read_text()
    section = text[text.index("## Example"):]
    start = section.index("```python\n") + len("```python\n")
    return section[start:section.index("```", start)]


def test_the_docs_example_a_python_bank_controller_flies_a_table5_encounter():
    """The closed-loop controller of docs/python.md, run as written: it flies the whole Table V
    encounter, holding the bank well below what the hands-off aircraft reaches, and higher."""
    env = {}
    exec(compile(docs_example(), "docs/python.md", "exec"), env)
    held, free = env["held"], env["free"]
    assert (held["wake_l_n_m"].abs() > 0.0).any(), "the wake was met"
    assert held["core_dist_m"].min() < 5.0, "the vortex was flown through"
    held_deg = np.degrees(held["phi_rad"].abs().max())
    free_deg = np.degrees(free["phi_rad"].abs().max())
    assert held_deg < 0.6 * free_deg, (held_deg, free_deg)
    assert held["h_m"].min() > free["h_m"].min() > 0.0
