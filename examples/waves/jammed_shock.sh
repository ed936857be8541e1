#!/bin/sh
# Shock speed against piston speed in a jammed 2-D packing at three pressures, with the
# Rankine–Hugoniot prediction of each packing's own stress–strain curve
# (examples/waves/README.md, "Shocks in a jammed packing"). About 5 min on 2 cores.
# GRAINWAVE=path/to/grainwave picks the binary (default: grainwave on PATH).
set -e
cd "$(dirname "$0")"
gw=${GRAINWAVE:-grainwave}
for p in 1e-6 1e-5 1e-4; do
    "$gw" prepare jammed_shock_prepare.toml --set prepare.steps.0.reduced_pressure=$p \
        --out jammed_shock/p$p.npz --overwrite -q
done
"$gw" sweep jammed_shock_2d.toml \
    --set 'walls.0.velocity=[0.003,0.0],[0.01,0.0],[0.03,0.0],[0.1,0.0],[0.3,0.0],[1.0,0.0],[3.0,0.0],[10.0,0.0],[30.0,0.0]' \
    --set particles.file=jammed_shock/p1e-6.npz,jammed_shock/p1e-5.npz,jammed_shock/p1e-4.npz \
    --against wave.piston_speed_m_per_s --reference-slopes 0.2 --fit-min 3 \
    --out jammed_shock/sweep --overwrite "$@"
