#!/usr/bin/env python3
"""grainwave from Python: a chain run, the thesis's Figs. 3.5, 3.6 and 3.7 as sweeps, and a
time-of-flight analysis with a fit of speed against amplitude.

    pip install ./python matplotlib          # or: cd python && maturin develop
    python examples/python/chain_and_tof.py  # writes examples/python/img/*.png

Without matplotlib it prints the numbers only.
"""
from pathlib import Path

import numpy as np

import grainwave
from grainwave import signal as gs

ROOT = Path(__file__).resolve().parents[2]
THESIS = ROOT / "examples" / "thesis"
IMG = Path(__file__).resolve().parent / "img"
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None

# --- 1. the thesis's Hertz chain (Table 3.1): velocity of every 10th bead against time
sc = grainwave.Scenario(THESIS / "hertz_chain.toml")
run = sc.run()  # a progress bar in a terminal; Ctrl-C stops it cleanly
w = run.summary["wave"]
print(f"wave speed {w['speed_m_per_s']:.4f} m/s (theory {w['theory_speed_m_per_s']:.4f} m/s)")
if plt:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for i in range(0, 100, 10):
        ax.plot(run.t_s * 1e3, run.v_m_per_s[:, i], lw=1, label=f"bead {i}")
    ax.set(xlabel="time [ms]", ylabel="velocity [m/s]", title="Hertz chain, struck at 1 m/s")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(IMG / "velocity_profiles.png", dpi=110)

# --- 2. Fig. 3.5: speed against the gap (linear cylinders), one sweep
gaps = np.linspace(-1e-3, 1e-3, 11)
sw = grainwave.sweep(THESIS / "linear_chain.toml", {"chain.gap": gaps, "output.plots": False})
tab = sw.table()
print("gap [mm]  speed [m/s]:", *(f"{g*1e3:+.1f} {v:.2f}" for g, v in zip(tab["chain.gap"], tab["speed_m_per_s"])))
if plt:
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(tab["chain.gap"] * 1e3, tab["speed_m_per_s"], "o-")
    ax.set(xlabel="gap d [mm]", ylabel="wave speed [m/s]", title="Fig. 3.5: linear cylinders")
    fig.tight_layout()
    fig.savefig(IMG / "fig3_5_gaps.png", dpi=110)

# --- 2b. Fig. 3.6: the same for Hertz spheres (Table 3.1's chain)
sw = grainwave.sweep(
    THESIS / "hertz_chain.toml",
    {"chain.gap": gaps, "simulation.duration": "auto", "measure.window": "auto", "output.plots": False},
)
tab = sw.table()
print("Hertz gap [mm]  speed [m/s]:", *(f"{g*1e3:+.1f} {v:.2f}" for g, v in zip(tab["chain.gap"], tab["speed_m_per_s"])))
if plt:
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(tab["chain.gap"] * 1e3, tab["speed_m_per_s"], "o-")
    ax.set(xlabel="gap d [mm]", ylabel="wave speed [m/s]", title="Fig. 3.6: Hertz spheres")
    fig.tight_layout()
    fig.savefig(IMG / "fig3_6_gaps.png", dpi=110)

# --- 3. Fig. 3.7 on a touching Hertz chain: V ∝ v0^(1/5) (Nesterenko)
v0 = np.logspace(-2, 0, 5)
sw = grainwave.sweep(sc, {"striker.velocity": v0, "simulation.duration": "auto", "output.plots": False})
tab = sw.table()
f = gs.fit(tab["striker.velocity"], tab["speed_m_per_s"], "power_law", amplitude_unit="m/s")
k, b = (p["value"] for p in f["params"])
print(f"V = {k:.3f} v0^{b:.5f} (Nesterenko: exponent 1/5)")
if plt:
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.loglog(tab["striker.velocity"], tab["speed_m_per_s"], "o", label="grainwave")
    ax.loglog(v0, k * v0**b, "-", label=f"fit: exponent {b:.4f}")
    ax.set(xlabel="striker speed v0 [m/s]", ylabel="wave speed [m/s]", title="Fig. 3.7: touching Hertz chain")
    ax.legend()
    fig.tight_layout()
    fig.savefig(IMG / "fig3_7_striker.png", dpi=110)

# --- 4. time of flight of a PicoScope-like record (two sensors 5 cm apart)
mat = ROOT / "crates" / "grainwave-signal" / "tests" / "fixtures" / "picoscope_like.mat"
r = gs.tof(mat, {"sensors.distance_m": 0.05, "picker.kind": "fraction"})
print(f"TOF {r['tof_s']*1e6:.1f} us, speed {r['speed_m_per_s']:.1f} m/s")
if plt:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for c in r["channels"]:
        (line,) = ax.plot(r["t_s"] * 1e6, c["conditioned"], lw=1, label=f"{c['name']} (filtered)")
        ax.axvline(c["arrival_s"] * 1e6, color=line.get_color(), ls="--", lw=0.8)
    ax.set(xlabel="time from trigger [us]", ylabel="signal [V]", title=f"TOF = {r['tof_s']*1e6:.1f} us")
    ax.legend()
    fig.tight_layout()
    fig.savefig(IMG / "tof.png", dpi=110)
