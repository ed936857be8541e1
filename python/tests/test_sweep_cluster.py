"""Cluster sweeps from Python: written for Slurm, run here variant by variant, collected into
the rows and files of a local sweep (scripts/slurm-test.sh runs them on a real Slurm)."""
from __future__ import annotations

import json
import os

import numpy as np
import pytest
from conftest import HERTZ, SMALL, grainwave_bin

import grainwave


def test_a_slurm_sweep_collects_to_the_local_sweep(tmp_path):
    sc = grainwave.Scenario(HERTZ, set=SMALL)
    axes = {"striker.velocity": [0.1, 0.5, 2.0]}
    local = grainwave.sweep(sc, axes, out=tmp_path / "local")
    w = grainwave.slurm_sweep(
        sc, axes, tmp_path / "cl", binary=grainwave_bin() or "grainwave", cpus_per_task=2, max_parallel=2, time="10:00"
    )
    assert w["variants"] == 3 and not w["existing"] and w["job_id"] is None
    script = open(w["script"]).read()
    assert "#SBATCH --array=0-2%2" in script and "#SBATCH --time=10:00" in script
    manifest = json.load(open(os.path.join(w["dir"], "manifest.json")))
    assert [v["sets"] for v in manifest["variants"]] == [[f"striker.velocity={v}"] for v in ("0.1", "0.5", "2.0")]
    assert [s["state"] for s in grainwave.sweep_status(w["dir"])] == ["pending"] * 3
    for k in range(3):
        assert grainwave.sweep_variant(w["dir"], k, threads=1)["state"] == "done"
    assert grainwave.sweep_variant(w["dir"], 1)["state"] == "done already"
    rows = grainwave.sweep_collect(w["dir"])
    assert [r["status"] for r in rows] == [r["status"] for r in local]
    np.testing.assert_array_equal(rows.table()["speed_m_per_s"], local.table()["speed_m_per_s"])
    np.testing.assert_array_equal(rows[2]["arrival_s"], local[2]["arrival_s"])
    assert rows.keys == ["striker.velocity"]
    assert open(tmp_path / "cl" / "sweep.csv").read() == open(tmp_path / "local" / "sweep.csv").read()


def test_bad_input_and_another_sweep_in_the_folder_are_refused(tmp_path):
    sc = grainwave.Scenario(HERTZ, set=SMALL)
    b = grainwave_bin() or "grainwave"
    grainwave.slurm_sweep(sc, {"striker.velocity": [0.1, 1.0]}, tmp_path / "cl", binary=b)
    again = grainwave.slurm_sweep(sc, {"striker.velocity": [0.1, 1.0]}, tmp_path / "cl", binary=b)
    assert again["existing"]
    with pytest.raises(ValueError, match="different sweep"):
        grainwave.slurm_sweep(sc, {"striker.velocity": [0.1, 2.0]}, tmp_path / "cl", binary=b)
    with pytest.raises(ValueError, match="HH:MM:SS"):
        grainwave.slurm_sweep(sc, {"striker.velocity": [0.1, 1.0]}, tmp_path / "x", binary=b, time="2h")
    with pytest.raises(ValueError, match="2-D/3-D"):
        grainwave.slurm_sweep(sc, {"striker.velocity": [0.1, 1.0]}, tmp_path / "x", binary=b, checkpoint_every="100")
    with pytest.raises(ValueError, match="0 to 1"):
        grainwave.sweep_variant(tmp_path / "cl", 5)
    with pytest.raises(ValueError, match="cannot read the manifest"):
        grainwave.sweep_status(tmp_path / "nothing")
    old = os.environ.get("PATH", "")
    os.environ["PATH"] = "/nonexistent"
    try:
        with pytest.raises(ValueError, match="sbatch is not on the PATH"):
            grainwave.slurm_sweep(sc, {"striker.velocity": [0.1, 1.0]}, tmp_path / "cl", binary=b, submit=True)
    finally:
        os.environ["PATH"] = old
