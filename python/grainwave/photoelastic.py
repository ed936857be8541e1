"""Photoelasticity (``grainwave-photoelastic``, the library of ``grainwave photoelastic``).

:func:`render_network`: a frame of a force-network folder (``<run>/network`` of a 2-D/3-D
run with ``output.network = true``) rendered through the polariscope as a NumPy image.
"""
from __future__ import annotations

from ._grainwave import render_network

POLARISCOPES = ("dark", "bright", "plane", "plane-parallel")
"""The polariscope arrangements of :func:`render_network`."""

LIGHTS = ("mono", "white-gray", "white-rgb")
"""The light sources of :func:`render_network`."""

__all__ = ["render_network", "POLARISCOPES", "LIGHTS"]
