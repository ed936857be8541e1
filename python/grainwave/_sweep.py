"""Sweeps: grids of scenario variants run in parallel (``grainwave sweep``)."""
from __future__ import annotations

import numpy as np

from ._grainwave import sweep_rows


class SweepResult(list):
    """The variants of a sweep, in grid order: a list of dicts with ``index``, ``sets`` (the
    swept ``{key: value}``), ``status`` (``"ok"``; ``"incomplete"`` when it ran but the wave
    was not measured, with ``error`` saying why; ``"failed"``), ``error``, ``summary``
    (the run's summary dict, or None) and ``arrival_s`` (arrival time of each bead [s], NaN
    where the wave did not arrive; chains only). :meth:`table` gives columns as arrays."""

    def __init__(self, rows, keys):
        super().__init__(rows)
        self.keys = list(keys)
        self.out = rows[0]["out"] if rows else None

    def table(self) -> dict:
        """Columns as NumPy arrays: each swept key, ``status``, and for chains
        ``speed_m_per_s``, ``speed_stderr_m_per_s``, ``theory_speed_m_per_s``,
        ``peak_force_n``, ``energy_drift`` (NaN for failed variants)."""
        cols: dict = {}
        for k in self.keys:
            vals = [r["sets"].get(k) for r in self]
            try:
                cols[k] = np.array(vals, dtype=float)
            except (TypeError, ValueError):
                cols[k] = np.array(vals, dtype=object)
        cols["status"] = np.array([r["status"] for r in self])

        def pick(path):
            out = []
            for r in self:
                v = r["summary"]
                for p in path:
                    v = v.get(p) if isinstance(v, dict) else None
                out.append(np.nan if v is None else float(v))
            return np.array(out)

        if any(isinstance(r["summary"], dict) and "wave" in r["summary"] for r in self):
            cols["speed_m_per_s"] = pick(("wave", "speed_m_per_s"))
            cols["speed_stderr_m_per_s"] = pick(("wave", "speed_stderr_m_per_s"))
            cols["theory_speed_m_per_s"] = pick(("wave", "theory_speed_m_per_s"))
            cols["peak_force_n"] = pick(("wave", "peak_force_n"))
            cols["energy_drift"] = pick(("energy", "max_relative_drift"))
        return cols

    def to_pandas(self):
        """The :meth:`table` as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd  # noqa: PLC0415

        return pd.DataFrame(self.table())

    def __repr__(self) -> str:
        ok = sum(r["status"] == "ok" for r in self)
        return f"SweepResult({len(self)} variants over {self.keys}, {ok} ok)"


def _keys_of(axes) -> list[str]:
    if isinstance(axes, dict):
        return [str(k) for k in axes]
    if isinstance(axes, str):
        axes = [axes]
    return [str(a).split("=", 1)[0].strip() for a in axes]


def sweep(
    scenario,
    axes,
    *,
    progress=None,
    threads: int | None = None,
    force: bool = False,
    out=None,
    overwrite: bool = False,
    scale: str = "log",
) -> SweepResult:
    """Runs the Cartesian grid of ``axes`` over ``scenario`` in parallel, without the GIL.

    ``scenario``: a :class:`~grainwave.Scenario` (its overrides apply to every variant) or a
    path/dict. ``axes``: ``{key: values}`` where values is a list, ``"lin:A:B:N"``,
    ``"log:A:B:N"`` or ``"v1,v2"``; or a list of ``"KEY=V1,V2"`` strings (the ``--set`` of
    ``grainwave sweep``). A key with a single value is fixed for all variants.
    ``threads``: worker threads (default: all cores). ``out``: also write the folder of
    ``grainwave sweep`` (chains only; ``scale`` picks the plot's axes, "log" or "linear").
    A failing variant is reported in its row, not raised. Ctrl-C stops every variant.
    """
    from ._grainwave import Scenario

    if not isinstance(scenario, Scenario):
        scenario = Scenario(scenario)
    rows = sweep_rows(
        scenario,
        axes,
        progress=progress,
        threads=threads,
        force=force,
        out=out,
        overwrite=overwrite,
        scale=scale,
    )
    keys = [k for k in _keys_of(axes) if any(k in r["sets"] for r in rows)]
    return SweepResult(rows, keys)
