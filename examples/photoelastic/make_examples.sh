#!/usr/bin/env bash
# Regenerates the example outputs and the pictures of examples/photoelastic/README.md.
# Run from the repository root: bash examples/photoelastic/make_examples.sh
set -euo pipefail
# build once, then run the binaries (a cargo run per step would re-check the whole build)
cargo build -q --release -p grainwave -p grainwave-photoelastic --example pulse_network
GW=target/release/grainwave
OUT=${OUT:-/tmp/grainwave-photoelastic-examples}
HERE=examples/photoelastic
mkdir -p "$OUT"

# 1. Thesis Fig. B.2: R = L = 1 mm, 10 N (f_σ of a soft photoelastic polymer, 2 kN/m)
$GW photoelastic disk --force 10 --radius 1e-3 --thickness 1e-3 --fringe-value 2000 \
    --pixels 256 --out "$OUT/fig_b2" --overwrite
# 2. A 10 mm disk under 3 N as a camera sees it (dark-field circular polariscope, 550 nm)
$GW photoelastic disk --force 3 --radius 5e-3 --thickness 3e-3 --fringe-value 200 \
    --pixels 256 --out "$OUT/diametric" --overwrite
# 3. Three inclined contacts in white light (RGB)
$GW photoelastic disk --contact 90,3,0 --contact 210,3,20 --contact 330,2.5,-15 \
    --radius 5e-3 --thickness 3e-3 --fringe-value 200 --pixels 256 --light white-rgb \
    --out "$OUT/three_rgb" --overwrite
# 4. Force inversion of a noisy rendered disk (5 % noise, 0.1 mm pixels)
$GW photoelastic disk --contact 90,2 --contact 210,2 --contact 330,2 --radius 5e-3 \
    --thickness 3e-3 --fringe-value 200 --pixels 120 --pixel-size 1e-4 --supersample 1 \
    --noise 0.05 --seed 4 --bit-depth 16 --out "$OUT/to_invert" --overwrite
$GW photoelastic invert --image "$OUT/to_invert/disk.png" --centre-px 60,60 --radius-px 50 \
    --pixel-size 1e-4 --thickness 3e-3 --contacts 90,210,330 --fringe-value 200 \
    --out "$OUT/inverted" --overwrite
# 5. G² calibration
$GW photoelastic g2cal --radius 5e-3 --thickness 3e-3 --fringe-value 200 --pixel-size 1e-4 \
    --force-min 0.02 --force-max 20 --points 40 --out "$OUT/g2cal" --overwrite
# 6. A synthetic pressure pulse (300 m/s) through a packing, rendered as a movie
target/release/examples/pulse_network "$OUT/pulse_network" 24
$GW photoelastic render --network "$OUT/pulse_network" --fringe-value 600 --width 480 \
    --supersample 2 --g2 --out "$OUT/pulse_movie" --overwrite
# 7. The same as an 8-bit CINE with 2 % noise, timed by the video pipeline
$GW photoelastic render --network "$OUT/pulse_network" --fringe-value 600 --width 256 \
    --format cine --noise 0.02 --out "$OUT/pulse_cine" --overwrite
CAM="import json;c=json.load(open('$OUT/pulse_cine/summary.json'))['camera'];print"
PIXEL=$(python3 -c "$CAM(c['pixel_m'])")
H=$(python3 -c "$CAM(c['height'])")
$GW video front "$OUT/pulse_cine/movie.cine" --roi a=rect:50:0:20:$H --roi b=rect:170:0:20:$H \
    --pixel-scale "$PIXEL" --pick mid --baseline-frames 4 --out "$OUT/pulse_front" --overwrite

cp "$OUT/fig_b2/stress_maps.png" "$HERE/fig_b2_stress_maps.png"
cp "$OUT/diametric/disk.png" "$HERE/diametric_disk.png"
cp "$OUT/three_rgb/disk.png" "$HERE/three_contacts_rgb.png"
cp "$OUT/inverted/inversion.png" "$HERE/inversion.png"
cp "$OUT/g2cal/g2_calibration.png" "$HERE/g2_calibration.png"
cp "$OUT/pulse_movie/frames/frame_00012.png" "$HERE/pulse_frame_00012.png"
cp "$OUT/pulse_front/roi_curves.png" "$HERE/pulse_front_roi_curves.png"
cp "$OUT/pulse_movie/g2_vs_force.png" "$HERE/pulse_g2_vs_force.png"
cp "$OUT/inverted/forces.csv" "$HERE/inverted_forces.csv"
echo "outputs in $OUT; pictures copied to $HERE"
