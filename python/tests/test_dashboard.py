"""`Scenario.run(serve=...)`: the live page of a run, served while Python runs it."""
from __future__ import annotations

import json
import socket
import urllib.request
from pathlib import Path

import pytest

import grainwave

CELL = Path(__file__).resolve().parents[2] / "examples" / "waves" / "microgravity_cell.toml"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_run_serves_its_live_page_while_it_runs(tmp_path):
    port = free_port()
    seen = []

    def progress(step, steps):
        # the server answers from its own thread while the run holds no GIL
        if not seen:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/history", timeout=10) as r:
                seen.append(json.load(r))
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=10) as r:
                seen.append(r.read().decode())
        return True

    run = grainwave.run(CELL, progress=progress, out=tmp_path / "mg", serve=f"127.0.0.1:{port}")
    history, page = seen
    assert history["page"] == "run"
    meta = history["latest"]["meta"]
    assert meta["steps"] == run.summary["steps"]
    assert meta["particles"] == run.summary["particles"]
    assert [s["name"] for s in meta["sensors"]] == ["near", "far", "hammer"]
    assert any(e["event"] == "frame" for e in history["log"])
    assert 'data-page="run"' in page
    # the server stops with the run
    with pytest.raises(OSError):
        urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2)


def test_serve_is_refused_where_it_cannot_apply(tmp_path):
    with pytest.raises(ValueError, match="loopback"):
        grainwave.run(CELL, serve="0.0.0.0:0")
    with pytest.raises(ValueError, match="HOST:PORT"):
        grainwave.run(CELL, serve="nonsense")
    chain = Path(__file__).resolve().parents[2] / "examples" / "thesis" / "hertz_chain.toml"
    with pytest.raises(ValueError, match="chain"):
        grainwave.run(chain, serve="127.0.0.1:0")
