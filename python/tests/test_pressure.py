"""`grainwave.signal.pressure` against closed-form phase means and against the files of
`grainwave pressure` on the same log (both come from `grainwave_signal::pressure::outputs`)."""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import grainwave
from grainwave import signal as gs

START = 1_772_359_200.0  # 2026-03-01T10:00:00Z
# (duration [s], gravity [g]) of a parabola: 1 g, 1.8 g, 0 g, 1.8 g, 1 g
SEGMENTS = [(20.0, 1.0), (20.0, 1.8), (22.0, 0.0), (20.0, 1.8), (20.0, 1.0)]
CONFIG = {"pressure": {"gravity_channel": "Gravity", "gain": [250.0], "offset": [0.2], "unit": "kPa"}}


def iso(t: float) -> str:
    from datetime import datetime, timezone

    return datetime.fromtimestamp(t, tz=timezone.utc).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def write_log(path):
    """10 Hz; p1 = 0.2 + 0.3 g [V], p2 = 0.1 + 0.1 g [V]: p1 calibrates to 75 g kPa."""
    rows, t = ["Date/Time,Gravity (g),p1 (V),p2 (V)"], 0.0
    for k, (dur, g) in enumerate(SEGMENTS):
        for i in range(int(dur * 10)):
            rows.append(f"{iso(START + round((t + i * 0.1) * 10) / 10)},{g},{0.2 + 0.3 * g},{0.1 + 0.1 * g}")
        t += dur
    path.write_text("\n".join(rows) + "\n")


def test_phases_and_means_follow_the_gravity_levels(tmp_path):
    log = tmp_path / "log.csv"
    write_log(log)
    got = gs.pressure(log, CONFIG)
    assert got["unit"] == "kPa" and got["phase_source"] == "gravity"
    assert list(got["channels"]) == ["p1", "p2"]
    n = int(sum(d for d, _ in SEGMENTS) * 10)
    assert got["t_unix_s"].shape == (n,) and got["gravity_g"].shape == (n,)
    assert got["t_unix_s"][0] == START
    labels = [p["phase"] for p in got["phases"] if p["phase"] != "transition"]
    assert labels == ["1g", "1.8g", "0g", "1.8g", "1g"]
    for p in got["phases"]:
        g = {"1g": 1.0, "1.8g": 1.8, "0g": 0.0}.get(p["phase"])
        if g is not None:
            # p1 = 250 (0.2 + 0.3 g − 0.2) = 75 g kPa, p2 = 250 (0.1 g − 0.1) kPa
            assert p["mean_pressure"][0] == pytest.approx(75.0 * g, abs=1e-9)
            assert p["mean_pressure"][1] == pytest.approx(25.0 * g - 25.0, abs=1e-9)
    zero = next(p for p in got["phases"] if p["phase"] == "0g")
    assert zero["parabola"] == 1 and 21.0 <= zero["duration_s"] <= 22.5
    stats = {s["channel"]: s for s in got["channel_stats"]}
    assert stats["p1"]["samples"] == n
    assert stats["p1"]["min"] == pytest.approx(0.0, abs=1e-9)
    assert stats["p1"]["max"] == pytest.approx(135.0, abs=1e-9)
    assert np.array_equal(got["channels"]["p1"], 250.0 * (0.3 * got["gravity_g"] + 0.2 - 0.2))


def test_equals_the_command_line(cli, tmp_path):
    log = tmp_path / "log.csv"
    write_log(log)
    cli("pressure", log, "--gravity", "Gravity", "--gain", "250", "--offset", "0.2", "--unit", "kPa",
        "--out", tmp_path / "cli", "--no-plots", "-q")
    want = json.loads((tmp_path / "cli" / "summary.json").read_text())
    got = gs.pressure(str(log), CONFIG)
    assert got["phases"] == want["phases"]
    assert got["channel_stats"] == want["channels"]
    with open(tmp_path / "cli" / "pressure.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == got["t_unix_s"].size
    for name in ("p1", "p2"):
        col = np.array([float(r[f"{name} [kPa]"]) for r in rows])
        assert np.allclose(col, got["channels"][name], rtol=1e-12, atol=1e-12)


def test_bad_input_raises_clear_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="pressure log"):
        gs.pressure(tmp_path / "missing.csv")
    log = tmp_path / "log.csv"
    write_log(log)
    with pytest.raises(grainwave.ConfigError, match="pressure.gain"):
        gs.pressure(log, {"pressure.gain": [0.0]})
    with pytest.raises(ValueError, match="nope"):
        gs.pressure(log, {"pressure.gravity_channel": "nope"})
