"""Signal analysis on NumPy arrays (``grainwave-signal``, the library of ``grainwave tof``).

Filters with SciPy's semantics: :func:`butter`, :func:`sosfilt`, :func:`sosfilt_zi`,
:func:`sosfiltfilt`, and :func:`butterworth` (the tof channel filter). Pickers with ObsPy's:
:func:`classic_sta_lta`, :func:`recursive_sta_lta`, :func:`trigger_onset`,
:func:`aic_simple`; every tof picker on a conditioned trace: :func:`pick`, :func:`pick_pair`.
Records and time of flight: :class:`Record`, :func:`read_record`, :func:`tof`,
:func:`tof_batch`; fits of speed against amplitude: :func:`fit`, :func:`bin`; pressure
logs and flight phases: :func:`pressure`.
"""
from __future__ import annotations

from ._grainwave import (
    Record,
    aic_simple,
    bin,
    butter,
    butterworth,
    classic_sta_lta,
    filter_names,
    fit,
    pick,
    pick_pair,
    picker_names,
    pressure,
    read_record,
    recursive_sta_lta,
    sosfilt,
    sosfilt_zi,
    sosfiltfilt,
    tof,
    tof_batch,
    trigger_onset,
)

PICKERS = tuple(picker_names())
"""The tof pickers (``[picker] kind`` of tof.toml), from grainwave-signal's registry."""

FILTERS = tuple(filter_names())
"""The tof filter kinds (``[filter] kind`` of tof.toml), from grainwave-signal's registry."""

FIT_MODELS = ("constant", "power_law_fixed", "power_law", "crossover")
"""The models of :func:`fit`."""

__all__ = [
    "Record",
    "read_record",
    "butter",
    "sosfilt",
    "sosfilt_zi",
    "sosfiltfilt",
    "butterworth",
    "classic_sta_lta",
    "recursive_sta_lta",
    "trigger_onset",
    "aic_simple",
    "pick",
    "pick_pair",
    "tof",
    "tof_batch",
    "fit",
    "bin",
    "pressure",
    "picker_names",
    "filter_names",
    "PICKERS",
    "FILTERS",
    "FIT_MODELS",
]
