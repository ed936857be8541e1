"""Scenarios, runs and sweeps from Python."""
from __future__ import annotations

import json
import math
import os
import signal
import sys
import threading
import time

import numpy as np
import pytest

import grainwave
from conftest import HERTZ, SMALL


def small(**extra):
    return grainwave.Scenario(HERTZ, set={**SMALL, **extra})


def test_version_and_exports():
    assert grainwave.__version__.count(".") == 2
    assert issubclass(grainwave.ScenarioError, ValueError)
    assert issubclass(grainwave.SimulationError, RuntimeError)
    for name in ("Scenario", "Run", "sweep", "signal", "video"):
        assert hasattr(grainwave, name)


def test_load_set_run_gives_summary_dict_and_arrays():
    sc = grainwave.Scenario(HERTZ)
    assert sc.dimension == 1
    assert sc["chain.count"] == 100
    sc.update(SMALL).set("striker.velocity", 0.5)
    assert sc["striker.velocity"] == 0.5 and sc["chain.count"] == 40
    plan = sc.plan()
    assert plan["particles"] == 40 and plan["steps"] > 100 and plan["timestep_s"] > 0
    r = sc.run(progress=False)
    s = r.summary
    assert isinstance(s, dict) and s["status"] == "ok" and s["particles"] == 40
    v = s["wave"]["speed_m_per_s"]
    vt = s["wave"]["theory_speed_m_per_s"]
    assert v > 0 and abs(v / vt - 1) < 0.02, (v, vt)
    assert json.dumps(s)  # plain JSON types only
    t = r.t_s
    assert isinstance(t, np.ndarray) and t.dtype == np.float64 and t.ndim == 1
    assert np.all(np.diff(t) > 0)
    for a in (r.x_m, r.v_m_per_s, r.f_n):
        assert a.shape == (t.size, 40) and np.isfinite(a).all()
    assert np.isclose(r.v_m_per_s[0, 0], 0.5)
    arr = r.arrivals
    assert arr["arrival_s"].shape == (40,)
    # arrival times increase along the chain inside the window
    assert np.all(np.diff(arr["arrival_s"][10:30]) > 0)
    # the speed from the arrivals agrees with the summary
    x = arr["x0_m"][10:30]
    slope = np.polyfit(arr["arrival_s"][10:30], x, 1)[0]
    assert abs(slope / s["wave"]["arrival_speed_m_per_s"] - 1) < 1e-6
    c = r.contacts
    assert c["touch_s"].size == c["max_force_n"].size > 0
    assert np.all(c["max_force_n"] >= 0)
    e = r.energy
    total = e["kinetic_j"] + e["elastic_j"]
    assert abs(total[-1] / total[0] - 1) < 1e-3  # elastic chain conserves energy
    st = r.state
    assert st["position_m"].shape == (40, 1) and st["radius_m"].shape == (40,)
    assert "[chain]" in r.resolved_toml


def test_dict_and_toml_sources_round_trip():
    a = small()
    b = grainwave.Scenario.from_dict(a.to_dict())
    c = grainwave.Scenario.from_toml(a.to_toml())
    d = grainwave.Scenario({
        "material": {"young_modulus": 1.4e6, "poisson_ratio": 0.4, "density": 800.0},
        "chain.count": 10, "chain.radius": 3e-3, "contact.model": "hertz",
        "striker.velocity": 0.1, "measure.window": [2, 8],
    })
    assert d["chain.count"] == 10 and d.run(progress=False).summary["particles"] == 10
    with pytest.raises(grainwave.ScenarioError, match="radius") as e:
        grainwave.Scenario({"chain.count": 10})
    assert e.value.key is None or "chain" in e.value.key
    ra, rb, rc = a.run(progress=False), b.run(progress=False), c.run(progress=False)
    for r in (rb, rc):
        assert r.summary["wave"] == ra.summary["wave"]
        np.testing.assert_array_equal(r.x_m, ra.x_m)


def test_run_matches_the_command_line(cli, tmp_path):
    sets = [f"{k}={json.dumps(v) if not isinstance(v, str) else json.dumps(v)}" for k, v in SMALL.items()]
    args = ["run", HERTZ, "--out", tmp_path / "cli", "-q"]
    for s in sets:
        args += ["--set", s]
    cli(*args)
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    r = small().run(progress=False, out=tmp_path / "py")
    py_summary = json.loads((tmp_path / "py" / "summary.json").read_text())
    for s in (cli_summary, py_summary):
        for k in ("wall_seconds", "particle_steps_per_second", "provenance", "git_commit"):
            s.pop(k, None)
    assert py_summary == cli_summary
    d = r.summary
    assert d["wave"] == cli_summary["wave"] and d["steps"] == cli_summary["steps"]
    # the arrays are those of timeseries.npz
    npz = np.load(tmp_path / "cli" / "timeseries.npz")
    np.testing.assert_array_equal(npz["t_s"], r.t_s)
    assert r.path == str(tmp_path / "py")


def test_out_folder_is_written_whole_and_not_replaced_silently(tmp_path):
    out = tmp_path / "run"
    r = small().run(progress=False, out=out)
    assert (out / "summary.json").exists() and (out / "arrivals.csv").exists()
    with pytest.raises(FileExistsError, match="overwrite"):
        small().run(progress=False, out=out)
    small().run(progress=False, out=out, overwrite=True)
    p = r.write(tmp_path / "again")
    assert os.path.exists(os.path.join(p, "timeseries.npz"))


def test_bad_keys_and_values_raise_scenario_error_with_the_key():
    sc = small()
    with pytest.raises(grainwave.ScenarioError) as e:
        sc.set("chain.radius", -3e-3)
    assert e.value.key == "chain.radius" and "radius" in str(e.value)
    # a failed set leaves the scenario unchanged
    assert sc["chain.radius"] == 3e-3 and len(sc.sets) == len(SMALL)
    with pytest.raises(grainwave.ScenarioError, match="radiuss"):
        sc.set("chain.radiuss", 1)
    with pytest.raises(grainwave.ScenarioError, match="poisson"):
        sc.set("material.poisson_ratio", 0.6)
    with pytest.raises(grainwave.ScenarioError, match="finite"):
        sc.set("striker.velocity", float("nan"))
    with pytest.raises(grainwave.ScenarioError):
        sc.set("contact.model", "hook")
    with pytest.raises(grainwave.ScenarioError, match="dotted key"):
        sc.set("chain..count", 3)
    with pytest.raises(grainwave.ScenarioError, match="None"):
        sc.set("chain.count", None)
    with pytest.raises(grainwave.ScenarioError, match="not valid TOML"):
        grainwave.Scenario.from_toml("[chain\ncount = 3")
    with pytest.raises(grainwave.ScenarioError, match="timestep"):
        small(**{"simulation.timestep": 1e-3}).run(progress=False)
    with pytest.raises(KeyError, match="no.such"):
        sc["no.such"]


def test_missing_files_and_folders_raise_os_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="nosuch.toml"):
        grainwave.Scenario(tmp_path / "nosuch.toml")
    with pytest.raises(ValueError, match="folder"):
        grainwave.Scenario(tmp_path)
    with pytest.raises(TypeError):
        grainwave.Scenario(42)


def test_unstable_run_raises_simulation_error_and_writes_failure(tmp_path):
    sc = grainwave.Scenario(HERTZ, set={"simulation.timestep": 4e-4, "striker.velocity": 10})
    out = tmp_path / "unstable"
    # the striker moves 1.3 radii in the first step: stopped as a step too long for it
    with pytest.raises(grainwave.SimulationError, match="particle 0 moved"):
        sc.run(progress=False, force=True, out=out)
    assert not (out / "summary.json").exists()
    assert (out / "failure.txt").exists()


def test_progress_callback_sees_steps_and_can_stop_the_run(tmp_path):
    seen = []

    def cb(done, total):
        seen.append((done, total))

    small().run(progress=cb)
    assert seen and seen[-1][0] <= seen[-1][1] and all(t == seen[0][1] for _, t in seen)

    out = tmp_path / "stopped"
    with pytest.raises(grainwave.RunInterrupted, match="returned False"):
        small().run(progress=lambda d, t: d < t // 3, out=out)
    assert not (out / "summary.json").exists()
    with pytest.raises(TypeError, match="progress"):
        small().run(progress="yes")


def test_exception_in_callback_propagates():
    def cb(done, total):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        small().run(progress=cb)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT delivery")
def test_ctrl_c_interrupts_a_long_run_without_writing(tmp_path):
    sc = grainwave.Scenario(HERTZ, set={"chain.count": 400, "measure.window": [20, 380], "simulation.duration": 10.0, "output.plots": False})
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    out = tmp_path / "interrupted"
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sc.run(progress=False, out=out)
    finally:
        timer.cancel()
    assert time.monotonic() - t0 < 30
    assert not out.exists() or not (out / "summary.json").exists()


def test_run_releases_the_gil():
    ticks = []
    stop = threading.Event()

    def other():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    th = threading.Thread(target=other)
    th.start()
    try:
        t0 = time.monotonic()
        grainwave.Scenario(HERTZ, set={"output.plots": False}).run(progress=False)
        t1 = time.monotonic()
    finally:
        stop.set()
        th.join()
    during = [t for t in ticks if t0 < t < t1]
    # with the GIL held the other thread would not tick at all during the run
    assert t1 - t0 < 0.05 or len(during) >= 3, (t1 - t0, len(during))


def test_sweep_returns_rows_and_a_table_and_keeps_failures(tmp_path):
    res = grainwave.sweep(small(), {"striker.velocity": [0.1, 1.0, -1.0]}, progress=False, out=tmp_path / "sw")
    assert isinstance(res, grainwave.SweepResult) and len(res) == 3
    assert [r["status"] for r in res] == ["ok", "ok", "failed"]
    assert "velocity" in res[2]["error"] and res[2]["summary"] is None
    assert res[0]["sets"] == {"striker.velocity": 0.1}
    tab = res.table()
    np.testing.assert_array_equal(tab["striker.velocity"], [0.1, 1.0, -1.0])
    v = tab["speed_m_per_s"]
    assert v[1] > v[0] > 0 and math.isnan(v[2])
    # Nesterenko: V ∝ v0^(1/5) for a Hertzian chain
    assert abs(math.log(v[1] / v[0]) / math.log(10) - 0.2) < 0.01
    assert res[0]["arrival_s"].shape == (40,)
    assert (tmp_path / "sw" / "sweep.csv").exists()
    with pytest.raises(ValueError, match="no swept key"):
        grainwave.sweep(small(), {"striker.velocity": [0.1]})
    with pytest.raises(ValueError):
        grainwave.sweep(small(), ["striker.velocity=lin:1:2"])


def test_top_level_run_helper():
    r = grainwave.run(HERTZ, set=SMALL, progress=False)
    assert r.summary["particles"] == 40
    r2 = grainwave.run(grainwave.Scenario(HERTZ), set=SMALL, progress=False)
    assert r2.summary["wave"] == r.summary["wave"]
