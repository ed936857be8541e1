"""How long work reports progress (used by the native module).

``progress=None`` shows a bar on stderr when stderr is a terminal and nothing in a notebook
or a pipe; ``True`` always reports (a native bar in a terminal, a text line elsewhere);
``False`` never; a callable is called as ``f(done, total)`` and stops the work when it
returns ``False``.
"""
from __future__ import annotations

import sys
import time


def _in_notebook() -> bool:
    try:
        from IPython import get_ipython  # type: ignore
    except Exception:
        return False
    ip = get_ipython()
    return ip is not None and type(ip).__name__ == "ZMQInteractiveShell"


def _stderr_tty() -> bool:
    try:
        return sys.stderr is not None and sys.stderr.isatty()
    except Exception:
        return False


class _TextProgress:
    """A one-line text report, at most a few times a second."""

    def __init__(self, unit: str):
        self.unit = unit
        self.last = 0.0
        self.start = time.monotonic()

    def __call__(self, done: int, total: int) -> bool:
        now = time.monotonic()
        if now - self.last >= 0.5 or done >= total:
            self.last = now
            pct = 100.0 * done / total if total else 100.0
            end = "\n" if done >= total else ""
            print(
                f"\r{done}/{total} {self.unit} ({pct:5.1f} %, {now - self.start:.1f} s)",
                end=end,
                file=sys.stderr,
                flush=True,
            )
        return True


def resolve(progress, unit: str):
    """Returns ``(native_bar, callback_or_None)`` for a ``progress`` argument."""
    if progress is None:
        return (_stderr_tty() and not _in_notebook(), None)
    if progress is True:
        if _stderr_tty() and not _in_notebook():
            return (True, None)
        return (False, _TextProgress(unit))
    if progress is False:
        return (False, None)
    if callable(progress):
        return (False, progress)
    raise TypeError(
        f"progress must be None, True, False or a callable f(done, total), not {type(progress).__name__}"
    )
