"""grainwave from Python: pressure waves in granular media.

- :class:`Scenario`, :class:`Run`, :func:`sweep`: DEM scenarios (the TOML files of
  ``grainwave run``), their runs with NumPy time series, arrivals and contacts, and sweeps;
  :func:`slurm_sweep`, :func:`sweep_variant`, :func:`sweep_status`, :func:`sweep_collect`:
  sweeps written for a Slurm job array and collected (``grainwave sweep --slurm``).
- :mod:`grainwave.signal`: SciPy-identical Butterworth filters, ObsPy-identical pickers,
  sensor records, time of flight and speed-against-amplitude fits (``grainwave tof``).
- :mod:`grainwave.video`: Phantom CINE files and image sequences as sequences of NumPy
  frames, ROI sums and wave fronts (``grainwave video``).
- :mod:`grainwave.photoelastic`: one loaded disk or a force-network frame rendered through
  the polariscope as NumPy images, and contact forces inverted from a disk's image
  (``grainwave photoelastic disk/render/invert``).

Units are SI and are in the names (``_s``, ``_m``, ``_n``, ``_j``, ``_m_per_s``, ``_hz``).
Bad input raises ordinary Python exceptions (``ValueError``, ``FileNotFoundError``,
:class:`ScenarioError` with the key path); see ``docs/python.md``.
"""
from __future__ import annotations

from . import _grainwave
from ._grainwave import (
    ConfigError,
    Run,
    RunInterrupted,
    Scenario,
    ScenarioError,
    SimulationError,
    __version__,
)
from ._sweep import SweepResult, slurm_sweep, sweep, sweep_collect, sweep_status, sweep_variant
from . import photoelastic, signal, video

__all__ = [
    "__version__",
    "Scenario",
    "Run",
    "sweep",
    "slurm_sweep",
    "sweep_variant",
    "sweep_status",
    "sweep_collect",
    "SweepResult",
    "load",
    "run",
    "ScenarioError",
    "ConfigError",
    "SimulationError",
    "RunInterrupted",
    "photoelastic",
    "signal",
    "video",
]


def load(source, set=None) -> Scenario:
    """A :class:`Scenario` from a TOML file path or a dict, with optional overrides ``set``."""
    return Scenario(source, set=set)


def run(source, set=None, **kwargs) -> Run:
    """Loads ``source`` (a path, a dict or a :class:`Scenario`), applies the overrides
    ``set`` (a dict ``{key: value}`` or ``"KEY=VALUE"`` strings, validated together) and
    runs it; ``kwargs`` go to :meth:`Scenario.run`
    (``progress``, ``out``, ``overwrite``, ``force``, ``serve``)."""
    if isinstance(source, Scenario):
        sc = source.copy()
        if set is not None:
            sc.update(set)
    else:
        sc = Scenario(source, set=set)
    return sc.run(**kwargs)
