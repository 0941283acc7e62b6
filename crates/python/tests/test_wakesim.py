"""The Python API against the command line: same inputs, same bits."""

import math
import subprocess

import numpy as np
import pytest

import wakesim


def run_cli(bin_, *args):
    p = subprocess.run([bin_, *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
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
def test_time_series_equals_wakesim_run(tmp_path, wakesim_bin, scenario, seed, duration_s):
    out = tmp_path / "run"
    run_cli(wakesim_bin, "run", "--scenario", scenario, "--seed", str(seed),
            "--duration-s", str(duration_s), "--out", str(out))
    header, data = read_csv(out / "timeseries.csv")

    sim = wakesim.Sim(scenario, seed=seed, duration_s=duration_s)
    sim.step(round(duration_s / sim.dt_s))
    ts = sim.time_series()
    assert list(ts) == header
    for j, name in enumerate(header):
        assert_same_bits(ts[name], data[:, j], name)


def test_scenario_file_and_errors(tmp_path):
    with pytest.raises(ValueError, match="approach"):
        wakesim.Sim("no-such-scenario")
    bad = tmp_path / "bad.toml"
    bad.write_text("this is = = not toml\n")
    with pytest.raises(ValueError, match="bad.toml"):
        wakesim.Sim(str(bad))
    sim = wakesim.Sim("approach")
    with pytest.raises(ValueError, match="wheel"):
        sim.set_controls(stick=1.0)
    with pytest.raises(ValueError, match="duration_s"):
        wakesim.Sim("approach", duration_s=-1.0)


def test_trim_reset_state_and_readers():
    sim = wakesim.Sim("table5-g1500-r15-300ft", seed=3)
    t = sim.trim()
    assert t["residual"] < 1e-3 and 0.0 < t["throttle"] <= 1.0
    assert sim.controls == t["controls"]
    assert sim.outputs is None and sim.wake_loads is None
    sim.step(50)
    s = sim.state
    assert s["tick"] == 50 and math.isclose(s["t_s"], 50 * sim.dt_s)
    assert s["h_m"] > 50.0
    assert set(sim.wake_loads) >= {"wake_l_nm", "wake_cl", "core_dist_m"}
    w = sim.washout
    assert w is not None and "time_s" in w
    first = sim.time_series()["phi_rad"].copy()
    sim.reset()
    assert sim.state["tick"] == 0 and len(sim.time_series()["t_s"]) == 0
    sim.step(50)
    assert_same_bits(sim.time_series()["phi_rad"], first, "phi_rad after reset")


def test_sweep_equals_wakesim_sweep(tmp_path, wakesim_bin):
    cli = tmp_path / "cli"
    py = tmp_path / "py"
    run_cli(wakesim_bin, "sweep", "table5", "--out", str(cli), "--jobs", "2", "--shard", "0/40")
    r = wakesim.sweep("table5", out=str(py), jobs=1, shard="0/40")
    assert r["complete"] and r["flown"] == r["shard_runs"] > 0
    assert (py / "results.csv").read_bytes() == (cli / "results.csv").read_bytes()
    cols = wakesim.read_results(str(py))
    assert len(cols["index"]) == r["shard_runs"]
    assert all(i % 40 == 0 for i in cols["index"])
    with pytest.raises(ValueError, match="table5"):
        wakesim.sweep("no-such-campaign", out=str(tmp_path / "x"))


def test_python_bank_controller_flies_a_table5_encounter():
    """A PD controller on bank angle, written in Python, flies through the vortex and stays up."""
    sim = wakesim.Sim("table5-g1500-r15-300ft")
    trim_wheel = sim.controls["wheel"]
    kp, kd = 2.0, 0.5  # wheel per rad of bank, per rad/s of roll rate
    max_bank = 0.0
    for _ in range(int(12.0 / sim.dt_s)):
        s = sim.state
        wheel = trim_wheel - kp * s["phi_rad"] - kd * s["p_radps"]
        sim.set_controls(wheel=max(-1.0, min(1.0, wheel)))
        assert sim.step() == 1, "crashed"
        max_bank = max(max_bank, abs(sim.state["phi_rad"]))
    ts = sim.time_series()
    assert np.any(ts["wake_l_nm"] != 0.0), "the wake was met"
    assert sim.state["h_m"] > 0.0 and not sim.crashed
    assert max_bank < math.radians(60.0)
