"""`tof_batch`'s summary and output folder against the summary.json of `grainwave tof`:
both come from grainwave-signal's `summary` module, so every number must be equal."""
from __future__ import annotations

import json

import numpy as np
import pytest

from grainwave import signal as gs
from test_signal import pulse_trace

# keys that differ between any two runs (wall time, who and when)
VOLATILE = ("elapsed_s", "provenance")


def stable(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in VOLATILE}


def write_records(folder, n=12):
    """`n` two-sensor records: faster and earlier pulses at larger amplitude (v ∝ a^{1/6})."""
    folder.mkdir()
    dt = 1e-6
    for i in range(n):
        amp = 0.2 * 1.35**i
        delay = int(round(250 * (amp / 0.2) ** (-1 / 6)))
        a = pulse_trace(amp=amp, seed=2 * i + 1)
        b = pulse_trace(at=1200 + delay, amp=0.6 * amp, seed=2 * i + 2)
        rec = gs.Record(np.vstack([a, b]), dt, n_pretrigger=1000, units=["m/s^2", "m/s^2"],
                        sensor_positions_m=[[0, 0, 0], [0.05, 0, 0]])
        rec.write_npz(folder / f"wave_{i + 1:03d}.npz")
    (folder / "broken.npz").write_bytes(b"PK\x03\x04not really")


def test_summary_equals_the_command_line(cli, tmp_path):
    data = tmp_path / "records"
    write_records(data)
    cfg = tmp_path / "tof.toml"
    cfg.write_text('[picker]\nkind = "fraction"\n[fit]\nbins = 3\n')
    cli("tof", data, "--config", cfg, "--out", tmp_path / "cli", "-q", "--no-plots")
    want = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert want["counts"]["analysed"] == 12 and want["counts"]["skipped"] == 1
    assert want["speed"]["n"] > 0 and any(f["model"] == "power_law" for f in want["fits"]["fits"])

    got = gs.tof_batch(str(data), str(cfg), progress=False)
    assert stable(got["summary"]) == stable(want)
    assert got["summary"]["provenance"]["version"] == want["provenance"]["version"]
    assert got["summary"]["fits"] == got["fits"]

    # the folder written from Python: the same summary.json, results.csv and skipped.csv
    out = tmp_path / "py"
    again = gs.tof_batch(str(data), str(cfg), progress=False, out=out, plots=False)
    written = json.loads((out / "summary.json").read_text())
    assert stable(written) == stable(want) == stable(again["summary"])
    for name in ("results.csv", "skipped.csv"):
        assert (out / name).read_text() == (tmp_path / "cli" / name).read_text(), name
    with pytest.raises(FileExistsError):
        gs.tof_batch(str(data), str(cfg), progress=False, out=out)
    gs.tof_batch(str(data), str(cfg), progress=False, out=out, overwrite=True)
    assert (out / "speed_vs_amplitude.png").exists() and (out / "traces.svg").exists()


def test_folder_without_analysable_record_fails(tmp_path):
    data = tmp_path / "bad"
    data.mkdir()
    (data / "empty.csv").write_text("")
    with pytest.raises(ValueError, match="no record could be analysed"):
        gs.tof_batch(str(data), progress=False, out=tmp_path / "out")
    assert (tmp_path / "out" / "failure.txt").exists()


def test_pickers_and_filters_come_from_the_registry(tmp_path):
    assert gs.PICKERS == tuple(gs.picker_names()) and "fraction" in gs.PICKERS
    assert gs.FILTERS == ("none", "lowpass", "highpass", "bandpass")
    data = tmp_path / "records"
    write_records(data, n=1)
    rec = data / "wave_001.npz"
    # every registered name is accepted by the config parser, and a name outside is refused
    for kind in gs.PICKERS:
        assert gs.tof(rec, {"picker.kind": kind})["picker"] == kind
    for kind in gs.FILTERS:
        gs.tof(rec, {"filter.kind": kind, "filter.band_hz": [1e3, 1e5]})
    with pytest.raises(Exception, match="kind"):
        gs.tof(rec, {"picker.kind": "magic"})
