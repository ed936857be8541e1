#!/usr/bin/env python3
"""Weak- and strong-scaling model of grainwave's decomposed runs (docs/scaling.md).

Per step and rank: compute c·N/P; ghosts G (slabs: 2 faces; bricks: 6 faces) of
120 bytes each (position, velocity, force, angular velocity, torque: 15 float64);
messages: one all-to-all of counts and one all-to-all of ghost updates (each rank
posts P−1 messages: the current `exchange`), and one allreduce (2·log2 P latencies).

    python3 bench/scaling_model.py [c_us alpha_us beta_GBps]

c_us: measured compute cost per particle-step [µs] (one rank); alpha_us: per-message
latency [µs]; beta_GBps: per-rank bandwidth [GB/s].
"""
import math
import sys

c_us = float(sys.argv[1]) if len(sys.argv) > 1 else 0.43  # 1 / 2.35e6 particle-steps/s (damped frictional deck)
alpha_us = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0  # InfiniBand-class latency (assumed)
beta = float(sys.argv[3]) if len(sys.argv) > 3 else 10.0  # GB/s per rank (assumed)
n_d3 = 1.22  # number density · d³ of a dense random packing (φ ≈ 0.64)
halo_d = 1.1  # halo / diameter: 2 r + skin, skin = 0.1 d (the benchmark's 0.3 mm of 3 mm)
bytes_per_ghost = 15 * 8


def ghosts(n, p, bricks):
    side = (n / n_d3) ** (1 / 3)  # box side in diameters
    if bricks:
        q = round(p ** (1 / 3))
        sub = side / q
        return 6 * sub * sub * halo_d * n_d3, sub
    return 2 * side * side * halo_d * n_d3, side / p


def per_step(n, p, bricks, neighbours_only):
    g, thick = ghosts(n, p, bricks)
    compute = c_us * (n / p + g) * 1e-6  # the ghosts' pairs are evaluated too
    peers = (6 if bricks else 2) if neighbours_only else p - 1
    latency = (2 * peers + 2 * math.log2(p)) * alpha_us * 1e-6
    volume = g * bytes_per_ghost / (beta * 1e9)
    return compute, latency + volume, g, thick


print(f"c = {c_us} µs/particle-step, α = {alpha_us} µs, β = {beta} GB/s\n")
print("| particles | ranks | layout | owned/rank | ghosts/rank | slab or brick [d] | compute [ms] | comm, all-to-all [ms] | comm, neighbours [ms] | comm share |")
print("|---|---|---|---|---|---|---|---|---|---|")
for n in (1e6, 1e7, 1e8):
    for p in (16, 64, 216, 1000):
        for bricks in (False, True):
            comp, comm, g, thick = per_step(n, p, bricks, False)
            _, comm_nb, _, _ = per_step(n, p, bricks, True)
            ok = thick >= halo_d
            layout = "bricks" if bricks else "slabs"
            if not ok:
                print(f"| {n:.0e} | {p} | {layout} | – | – | {thick:.2f} | (thinner than the halo: impossible) | | | |")
                continue
            share = comm_nb / (comp + comm_nb)
            print(f"| {n:.0e} | {p} | {layout} | {n / p:.3g} | {g:.3g} | {thick:.1f} | {comp * 1e3:.3g} | {comm * 1e3:.3g} | {comm_nb * 1e3:.3g} | {share:.0%} |")
