"""Photoelasticity (``grainwave-photoelastic``, the library of ``grainwave photoelastic``).

- :func:`render_disk`: one loaded disk (a diametric load or rim contacts with forces [N] and
  angles [deg]) through the polariscope as a NumPy image (``grainwave photoelastic disk``).
- :func:`render_network`: a frame of a force-network folder (``<run>/network`` of a 2-D/3-D
  run with ``output.network = true``) rendered through the polariscope as a NumPy image
  (``grainwave photoelastic render``).
- :func:`invert`: the contact forces [N] of one disk fitted to its image, with 1σ
  uncertainties and the residual (``grainwave photoelastic invert``).

Units: SI (m, N, N/m), angles in degrees counter-clockwise from +x with y up; image row 0
is the top. ``render_disk``'s ``info["centre_px"]`` and ``info["radius_px"]`` are exactly
what ``invert`` takes.
"""
from __future__ import annotations

from ._grainwave import invert, render_disk, render_network

POLARISCOPES = ("dark", "bright", "plane", "plane-parallel")
"""The polariscope arrangements of :func:`render_disk`, :func:`render_network`, :func:`invert`."""

LIGHTS = ("mono", "white-gray", "white-rgb")
"""The light sources of :func:`render_disk`, :func:`render_network`, :func:`invert`."""

BALANCES = ("exact", "penalty", "free")
"""How force balance enters :func:`invert`."""

__all__ = ["render_disk", "render_network", "invert", "POLARISCOPES", "LIGHTS", "BALANCES"]
