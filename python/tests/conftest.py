"""Shared paths and helpers of the Python tests (run from anywhere: `pytest python/tests`)."""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
from pathlib import Path

import pytest

# The Ctrl-C tests send SIGINT to this process. A runner started with SIGINT ignored (a
# background job of a shell without job control) gets no Python handler for it, so install
# Python's own.
signal.signal(signal.SIGINT, signal.default_int_handler)

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"
EXAMPLES = ROOT / "examples"
FIXTURES = ROOT / "crates" / "grainwave-signal" / "tests" / "fixtures"
CINE = SHARED / "data" / "cine"
HERTZ = EXAMPLES / "thesis" / "hertz_chain.toml"

# a short chain: 40 beads, window 10..30, duration from the wave's transit (about 0.3 s of CPU)
SMALL = {"chain.count": 40, "measure.window": [10, 30], "simulation.duration": "auto", "output.plots": False}


def grainwave_bin() -> Path | None:
    """The `grainwave` command: $GRAINWAVE_BIN, else target/{debug,release}/grainwave, else PATH."""
    env = os.environ.get("GRAINWAVE_BIN")
    if env:
        return Path(env)
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "grainwave"
        if p.exists():
            return p
    w = shutil.which("grainwave")
    return Path(w) if w else None


@pytest.fixture
def cli():
    """Runs the grainwave command line; skips when it has not been built."""
    exe = grainwave_bin()
    if exe is None or not exe.exists():
        pytest.skip("the grainwave binary is not built (cargo build, or set GRAINWAVE_BIN)")

    def run(*args, check=True):
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=300)
        if check and r.returncode != 0:
            raise AssertionError(f"grainwave {' '.join(map(str, args))} failed:\n{r.stdout}\n{r.stderr}")
        return r

    return run
