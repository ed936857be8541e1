#!/usr/bin/env python3
"""Loose random mixture of PS-4 disks and PL-3 spheres for the photoelastic cell.

Places particles one by one at random, non-overlapping positions in a tall column (random
sequential addition, seeded), choosing the species so that the spheres cover the requested
fraction of the particles' projected area. The column then settles under gravity with
`grainwave run photoelastic_fill.toml` (see README.md).

    python3 loose_mixture.py --sphere-area 0.5 --out loose_50.csv
"""
import argparse
import math
import random

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--sphere-area", type=float, default=0.5, help="spheres' share of the projected area (0..1)")
p.add_argument("--width", type=float, default=0.100, help="column width [m]")
p.add_argument("--height", type=float, default=0.330, help="column height [m]")
p.add_argument("--area", type=float, default=0.0105, help="total projected particle area [m^2]")
p.add_argument("--disk-radius", type=float, default=3e-3, help="[m]")
p.add_argument("--sphere-radius", type=float, default=1.5e-3, help="[m]")
p.add_argument("--seed", type=int, default=1)
p.add_argument("--out", required=True)
a = p.parse_args()
if not 0.0 <= a.sphere_area <= 1.0:
    raise SystemExit(f"--sphere-area {a.sphere_area}: give a fraction between 0 and 1")

rng = random.Random(a.seed)
species = {"disk": a.disk_radius, "sphere": a.sphere_radius}
target = {"sphere": a.sphere_area * a.area, "disk": (1.0 - a.sphere_area) * a.area}
covered = {"sphere": 0.0, "disk": 0.0}
placed = []  # (x, y, r, species)
cell = 2.0 * a.disk_radius
grid = {}


def free(x, y, r):
    i, j = int(x / cell), int(y / cell)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            for (u, v, s) in grid.get((i + di, j + dj), ()):
                if (u - x) ** 2 + (v - y) ** 2 < (s + r) ** 2 * 1.0001:
                    return False
    return True


# bigger particles first, as RSA fills best that way
for name in ("disk", "sphere"):
    r = species[name]
    tries = 0
    while covered[name] + math.pi * r * r <= target[name] * 1.0000001:
        x = rng.uniform(r, a.width - r)
        y = rng.uniform(r, a.height - r)
        tries += 1
        if tries > 2_000_000:
            raise SystemExit(f"cannot place more {name}s: make the column taller (--height)")
        if free(x, y, r):
            placed.append((x, y, r, name))
            grid.setdefault((int(x / cell), int(y / cell)), []).append((x, y, r))
            covered[name] += math.pi * r * r

placed.sort(key=lambda q: (q[1], q[0]))
with open(a.out, "w") as f:
    f.write(f"# loose mixture: {a.sphere_area:.2f} of the area in spheres, seed {a.seed}\n")
    f.write("x,y,r,species\n")
    for x, y, r, s in placed:
        f.write(f"{x:.6e},{y:.6e},{r:.6e},{s}\n")
n_s = sum(1 for q in placed if q[3] == "sphere")
print(f"{a.out}: {len(placed)} particles ({len(placed) - n_s} disks, {n_s} spheres)")
