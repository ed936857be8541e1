#!/usr/bin/env bash
# Runs the commands of examples/video/README.md as written, in examples/video/work/ (ignored
# by git: the movies, drops.toml and every output folder); tracked files are left alone.
# Usage: bash examples/video/run.sh [--update]   (from the repository root; needs `cargo build --release`)
#   --update  also copy the README's pictures, summary and table into examples/video/out/
set -euo pipefail
GW=${GW:-target/release/grainwave}
[ -x "$GW" ] || { echo "$GW not found: run \`cargo build --release\` first (or set GW)" >&2; exit 1; }
GW="$(cd "$(dirname "$GW")" && pwd)/$(basename "$GW")"
OUT="$(pwd)/examples/video/out"
W=examples/video/work
rm -rf "$W"; mkdir -p "$W"; cd "$W"
grainwave() { "$GW" "$@"; }

# 1. A front in a packing of disks: a 40 kfps 8-bit CINE movie, front at 2 px/frame.
grainwave video synth drop.cine --width 128 --height 256 --frames 200 --speed 2 --disks
grainwave video info drop.cine
grainwave video front drop.cine --roi upper=strip:40 --roi lower=strip:200 --pixel-scale 2e-4
# 2. Difference frames around the passage of the front.
grainwave video diff drop.cine --frames 60:180 --every 4
# 3. Drop batches: 5 drops at each of 4 heights in two series; v = 20 m/s · u^0.25 (18 m/s).
mkdir -p drops
{
  echo 'rois = ["strip:10", "strip:100"]'
  echo 'pixel_scale_m_per_px = 1e-3'
  echo 'histogram_bins = 6'
} > drops.toml
for series in 0 1; do
  echo "[[series]]" >> drops.toml
  echo "name = \"$([ $series = 0 ] && echo '50/50 spheres/disks' || echo '70/30 spheres/disks')\"" >> drops.toml
  for h in 0.068 0.148 0.275 0.399; do
    for k in 0 1 2 3 4; do
      v=$(awk -v h=$h -v k=$k -v s=$series 'BEGIN{u=sqrt(2*9.81*h); j=1+0.02*(k-2)+0.01*((k*7+s*3)%5-2); print (20-2*s)*u^0.25*j/10}')
      grainwave video synth "drops/s${series}_h${h}_$k.cine" --width 16 --height 128 --frames 100 --rate 10000 --trigger 10 --start-frame 20 --speed "$v" --seed $((k+10*series)) > /dev/null
    done
    echo "[[series.height]]" >> drops.toml
    echo "height_m = $h" >> drops.toml
    echo "files = [\"drops/s${series}_h${h}_*.cine\"]" >> drops.toml
  done
done
grainwave video batch drops.toml

if [ "${1:-}" = --update ]; then
  cp runs/drop-front/roi_curves.png runs/drop-front/kymograph.png runs/drop-front/summary.json "$OUT/"
  cp runs/drop-diff/diff/diff_000112.png runs/drop-diff/diff_sum.png "$OUT/"
  cp runs/drops-batch/speed_vs_impact_0.png runs/drops-batch/histograms_0.png \
    runs/drops-batch/series_comparison.png runs/drops-batch/heights.csv "$OUT/"
  echo "pictures copied to $OUT"
fi
echo "outputs in $W/runs/ (movies and drops.toml in $W/)"
