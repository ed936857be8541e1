"""High-speed video (``grainwave-video``): Phantom CINE files (8/16-bit, P10, P12L) and
TIFF/PNG sequences as sequences of NumPy frames, in the spirit of pims::

    with grainwave.video.open("drop.cine") as v:
        print(len(v), v.frame_rate, v.frame_shape)
        frame = v[10]            # (height, width) uint8/uint16, row 0 at the top
        stack = v[10:20]         # (10, height, width)
        t = v.times_s            # seconds relative to the trigger
        front = v.front(["upper=strip:100", "lower=strip:400"], pixel_scale_m_per_px=2e-4)
"""
from __future__ import annotations

from ._grainwave import Video, open_video

open = open_video  # noqa: A001  (grainwave.video.open, like pims.open)

__all__ = ["Video", "open", "open_video"]


def _iterate(video, n):
    for i in range(n):
        yield video[i]
