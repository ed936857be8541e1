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


def slurm_sweep(
    scenario,
    axes,
    out,
    *,
    partition: str | None = None,
    time: str | None = None,
    cpus_per_task: int = 1,
    max_parallel: int | None = None,
    sbatch_extra=None,
    checkpoint_every: str | None = None,
    force: bool = False,
    scale: str = "log",
    binary=None,
    submit: bool = False,
    resubmit_failed: bool = False,
    overwrite: bool = False,
) -> dict:
    """Writes a sweep for a Slurm job array into the folder ``out``, as ``grainwave sweep
    SCENARIO --set ... --slurm --out OUT`` does: ``manifest.json`` (each variant with its
    resolved scenario) and ``sweep.sbatch`` (``--array=0-(N-1)%max_parallel``; each task runs
    ``grainwave sweep --variant $SLURM_ARRAY_TASK_ID OUT`` on ``cpus_per_task`` threads).

    ``scenario`` and ``axes`` are those of :func:`sweep`. ``partition``, ``time``
    (``"02:00:00"``), ``sbatch_extra`` (a file of extra ``#SBATCH`` lines) go into the
    script; ``checkpoint_every`` (steps or ``"2ms"``) lets a 2-D/3-D task killed at its time
    limit resume. ``binary``: the grainwave CLI the tasks run (default ``$GRAINWAVE_BIN``,
    else ``grainwave`` on the PATH). ``submit``: submit with ``sbatch`` (the first time all
    variants; later nothing, unless ``resubmit_failed``, which sends the failed, interrupted
    and missing ones). A folder holding the same sweep keeps its results; another sweep's
    folder is refused unless ``overwrite``.

    Returns ``{"dir", "script", "variants", "existing", "invalid", "job_id", "submitted"}``.
    Follow it with :func:`sweep_status`, collect it with :func:`sweep_collect`; without Slurm,
    :func:`sweep_variant` runs the variants here.
    """
    from ._grainwave import Scenario, slurm_sweep_write

    if not isinstance(scenario, Scenario):
        scenario = Scenario(scenario)
    return slurm_sweep_write(
        scenario,
        axes,
        out,
        partition=partition,
        time=time,
        cpus_per_task=cpus_per_task,
        max_parallel=max_parallel,
        sbatch_extra=sbatch_extra,
        checkpoint_every=checkpoint_every,
        force=force,
        scale=scale,
        binary=binary,
        submit=submit,
        resubmit_failed=resubmit_failed,
        overwrite=overwrite,
    )


def sweep_variant(dir, index: int, *, threads: int | None = None) -> dict:
    """Runs variant ``index`` of the cluster sweep folder ``dir`` here (what an array task
    runs; ``grainwave sweep --variant K DIR``): skipped when its summary exists, resumed
    from its checkpoint when it has one. A failing variant writes its ``failure.txt`` and
    returns ``state="failed"`` with the error, not an exception. Returns ``{"index",
    "state", "folder", "error"}``."""
    from ._grainwave import sweep_variant_run

    return sweep_variant_run(dir, index, threads=threads)


def sweep_status(dir) -> list[dict]:
    """Each variant's state in the cluster sweep folder ``dir`` (``grainwave sweep status``):
    dicts with ``index``, ``sets``, ``state`` (``"done"``, ``"failed"``, ``"running"``,
    ``"pending"``, ``"interrupted"``), ``note`` (the error, the job, the checkpoint),
    ``job_id`` and ``folder``; from the files and, where Slurm is, ``squeue``."""
    from ._grainwave import sweep_status_rows

    return sweep_status_rows(dir)


def sweep_collect(dir) -> SweepResult:
    """Writes ``sweep.csv``, the plots and ``summary.json`` of the cluster sweep folder
    ``dir`` (``grainwave sweep collect``: the files of a local sweep) and returns its rows as
    a :class:`SweepResult`, as :func:`sweep` does. Variants not finished have ``status`` of
    their state (``"pending"``, ``"running"``, ``"interrupted"``) and no summary."""
    from ._grainwave import sweep_collect_rows

    rows = sweep_collect_rows(dir)
    keys: list[str] = []
    for r in rows:
        for k in r["sets"]:
            if k not in keys:
                keys.append(k)
    return SweepResult(rows, keys)
